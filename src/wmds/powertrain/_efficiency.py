"""Motor + controller: a physical loss model and the efficiency map eta(speed, torque).

The virtual prototype's drive is :class:`MotorLossModel` (copper, iron, friction and a
constant controller loss): that is the truth the experiments measure. The energy model, as in
the feasibility thesis, uses an **efficiency map** (:class:`EfficiencyMap`) on a speed x torque
grid, motor side, with bilinear interpolation: motoring P_el = P_mech / eta, generating
P_el = P_mech * eta. A map cannot represent idle losses (P_mech = 0, P_el > 0 is no
efficiency): the controller's constant loss is therefore booked separately
(``evaluate_energy`` adds ``controller_loss_w`` per drive) and left out of the map, and the
speed-dependent no-load loss at zero torque (iron, friction) is lost where the map's eta falls
below ``eta_min`` (docs/powertrain.md). The map is either sampled from the loss model without
its constant term (the default) or identified from constant-acceleration runs
(``_identify.identify_efficiency_map``) and stored as CSV.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import InputFileError, ParameterError
from wmds._io import atomic_write_text


@dataclass(frozen=True)
class MotorLossModel:
    """Losses of one motor with its controller, motor side.

    P_loss(w, T) = c_cu T^2 + c_fe |w| + c_fr w^2 + c_0; the electric power is
    P_el = T w + P_loss in every quadrant (motoring and generating).

    Attributes
    ----------
    copper_w_per_nm2 : float, W/(N m)^2
        Copper (and controller conduction) losses, proportional to current^2 ~ T^2.
    iron_w_s : float, W per rad/s
        Hysteresis/iron losses, proportional to speed.
    friction_w_s2 : float, W per (rad/s)^2
        Eddy current, windage and bearing friction, proportional to speed^2.
    constant_w : float, W
        Controller in operation (gate drivers, logic).
    """

    copper_w_per_nm2: float
    iron_w_s: float
    friction_w_s2: float
    constant_w: float

    @classmethod
    def from_design(cls, design) -> MotorLossModel:
        """The design's ``[powertrain]`` loss coefficients."""
        pt = design.powertrain
        return cls(pt.motor_copper_loss_w_per_nm2, pt.motor_iron_loss_w_s, pt.motor_friction_loss_w_s2,
                   pt.controller_loss_w)

    def loss_w(self, speed_radps: ArrayLike, torque_nm: ArrayLike) -> NDArray[np.float64]:
        """P_loss at motor speed (rad/s) and torque (N m), W."""
        w = np.abs(np.asarray(speed_radps, float))
        t = np.asarray(torque_nm, float)
        return self.copper_w_per_nm2 * t * t + self.iron_w_s * w + self.friction_w_s2 * w * w + self.constant_w

    def electric_power_w(self, speed_radps: ArrayLike, torque_nm: ArrayLike) -> NDArray[np.float64]:
        """P_el = T w + P_loss, W (negative: generating into the accumulator)."""
        return np.asarray(torque_nm, float) * np.asarray(speed_radps, float) + self.loss_w(speed_radps, torque_nm)

    def motoring_efficiency(self, speed_radps: ArrayLike, torque_nm: ArrayLike) -> NDArray[np.float64]:
        """eta = P_mech / P_el for motoring at |w|, |T| (0 where no mechanical power, also at
        (0, 0) without any loss)."""
        w = np.abs(np.asarray(speed_radps, float))
        t = np.abs(np.asarray(torque_nm, float))
        p = w * t
        den = p + self.loss_w(w, t)
        return np.divide(p, den, out=np.zeros(np.broadcast(p, den).shape), where=den > 0)

    def without_constant(self) -> MotorLossModel:
        """The same model without the constant (idle) loss: what an efficiency map can hold."""
        return MotorLossModel(self.copper_w_per_nm2, self.iron_w_s, self.friction_w_s2, 0.0)


@dataclass(frozen=True, eq=False)
class EfficiencyMap:
    """Efficiency eta of motor + controller on a grid of |motor speed| x |motor torque|.

    Attributes
    ----------
    speed_radps : ndarray (ns,), rad/s
        Increasing motor speeds (>= 0).
    torque_nm : ndarray (nt,), N m
        Increasing motor torques (>= 0).
    efficiency : ndarray (ns, nt), -
        eta at the grid points, within (0, 1]; NaN is not allowed (fill gaps before).
    eta_min : float
        Floor applied when evaluating (near zero torque or speed the map tends to 0, and
        P_mech / eta must stay finite) [chosen 0.05].

    The map is used for both quadrants (motoring and generating), as a measured map is.
    Outside the grid the nearest edge value is used.
    """

    speed_radps: NDArray[np.float64]
    torque_nm: NDArray[np.float64]
    efficiency: NDArray[np.float64]
    eta_min: float = 0.05

    def __post_init__(self) -> None:
        s, t, e = (np.asarray(a, float) for a in (self.speed_radps, self.torque_nm, self.efficiency))
        if s.ndim != 1 or t.ndim != 1 or s.size < 2 or t.size < 2:
            raise ParameterError("EfficiencyMap: speed and torque axes need at least two points each")
        if np.any(np.diff(s) <= 0) or np.any(np.diff(t) <= 0) or s[0] < 0 or t[0] < 0:
            raise ParameterError("EfficiencyMap: speed and torque axes must be >= 0 and strictly increasing")
        if e.shape != (s.size, t.size):
            raise ParameterError(f"EfficiencyMap: efficiency must have shape {(s.size, t.size)}, got {e.shape}")
        if not np.all(np.isfinite(e)) or np.any(e < 0) or np.any(e > 1):
            raise ParameterError("EfficiencyMap: efficiencies must be finite and within 0 ... 1")
        if not 0 < self.eta_min <= 1:
            raise ParameterError("EfficiencyMap: eta_min must be within (0, 1]")
        object.__setattr__(self, "speed_radps", s)
        object.__setattr__(self, "torque_nm", t)
        object.__setattr__(self, "efficiency", e)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_loss_model(cls, loss: MotorLossModel, speed_max_radps: float, torque_max_nm: float, *,
                        n_speed: int = 21, n_torque: int = 21, eta_min: float = 0.05) -> EfficiencyMap:
        """Sample the motoring efficiency of ``loss`` on a grid 0 ... max (both axes), spaced
        quadratically (x_k = max (k / (n - 1))^2) so that the light-load region, where eta
        changes fastest and urban driving spends most time, is resolved [chosen]."""
        if not (speed_max_radps > 0 and torque_max_nm > 0 and n_speed >= 2 and n_torque >= 2):
            raise ParameterError("from_loss_model: maxima must be positive and the grid at least 2 x 2")
        s = speed_max_radps * np.linspace(0.0, 1.0, n_speed) ** 2
        t = torque_max_nm * np.linspace(0.0, 1.0, n_torque) ** 2
        return cls(s, t, loss.motoring_efficiency(s[:, None], t[None, :]), eta_min)

    @classmethod
    def constant(cls, eta: float, speed_max_radps: float = 1.0e4, torque_max_nm: float = 1.0e5) -> EfficiencyMap:
        """A flat map (for hand-computable checks)."""
        return cls(np.array([0.0, speed_max_radps]), np.array([0.0, torque_max_nm]), np.full((2, 2), float(eta)),
                   min(0.05, float(eta)))

    @classmethod
    def for_design(cls, design) -> EfficiencyMap:
        """The map the design names (``powertrain.efficiency_map``): ``"loss-model"`` samples
        the loss model **without its constant term** (the controller's idle loss is booked
        separately by ``evaluate_energy``) up to 1.25 x the motor speed at the design's top
        speed and the motor's peak torque; anything else is read as a map CSV file (identified
        from P_el less the controller's idle power, ``identify_efficiency_map(idle_w=...)``)."""
        choice = design.powertrain.efficiency_map
        if choice == "loss-model":
            dr = design.wheel_unit.drive
            w_max = 1.25 * design.operation.max_speed_mps / design.wheel_unit.tyre.radius_m * dr.gear_ratio
            return cls.from_loss_model(MotorLossModel.from_design(design).without_constant(), w_max,
                                       dr.motor_peak_torque_nm)
        return cls.read_csv(choice)

    # ------------------------------------------------------------------ evaluation
    def __call__(self, speed_radps: ArrayLike, torque_nm: ArrayLike) -> NDArray[np.float64]:
        """eta at |speed|, |torque| (bilinear, clamped to the grid; floored at eta_min)."""
        s = np.clip(np.abs(np.asarray(speed_radps, float)), self.speed_radps[0], self.speed_radps[-1])
        t = np.clip(np.abs(np.asarray(torque_nm, float)), self.torque_nm[0], self.torque_nm[-1])
        i = np.clip(np.searchsorted(self.speed_radps, s, side="right") - 1, 0, self.speed_radps.size - 2)
        j = np.clip(np.searchsorted(self.torque_nm, t, side="right") - 1, 0, self.torque_nm.size - 2)
        fs = (s - self.speed_radps[i]) / (self.speed_radps[i + 1] - self.speed_radps[i])
        ft = (t - self.torque_nm[j]) / (self.torque_nm[j + 1] - self.torque_nm[j])
        e = self.efficiency
        eta = ((1 - fs) * (1 - ft) * e[i, j] + fs * (1 - ft) * e[i + 1, j]
               + (1 - fs) * ft * e[i, j + 1] + fs * ft * e[i + 1, j + 1])
        return np.maximum(eta, self.eta_min)

    def electric_power_w(self, speed_radps: ArrayLike, torque_nm: ArrayLike) -> NDArray[np.float64]:
        """P_el from P_mech = T w: P_mech / eta when motoring, P_mech * eta when generating, W."""
        p = np.asarray(torque_nm, float) * np.asarray(speed_radps, float)
        eta = self(speed_radps, torque_nm)
        return np.where(p >= 0.0, p / eta, p * eta)

    # ------------------------------------------------------------------ CSV
    def write_csv(self, path: str | Path) -> Path:
        """Long format: one row per grid point, columns ``speed_radps, torque_nm, efficiency``."""
        rows = ["speed_radps,torque_nm,efficiency"]
        for a, s in enumerate(self.speed_radps):
            for b, t in enumerate(self.torque_nm):
                rows.append(f"{s:.10g},{t:.10g},{self.efficiency[a, b]:.10g}")
        return atomic_write_text(path, "\n".join(rows) + "\n")

    @classmethod
    def read_csv(cls, path: str | Path) -> EfficiencyMap:
        """Read a map written by :meth:`write_csv` (any row order; the grid must be complete)."""
        p = Path(path)
        try:
            with p.open(newline="", encoding="utf-8") as fh:
                rows = list(csv.DictReader(fh))
        except OSError as exc:
            raise InputFileError(f"cannot read efficiency map {p}: {exc.strerror}; give a CSV with columns "
                                 "speed_radps, torque_nm, efficiency or use efficiency_map = \"loss-model\"") from None
        try:
            data = np.array([[float(r["speed_radps"]), float(r["torque_nm"]), float(r["efficiency"])] for r in rows])
        except (KeyError, ValueError, TypeError):
            raise InputFileError(f"{p}: an efficiency map needs numeric columns speed_radps, torque_nm, "
                                 "efficiency") from None
        if data.size == 0:
            raise InputFileError(f"{p}: the efficiency map is empty")
        s, t = np.unique(data[:, 0]), np.unique(data[:, 1])
        e = np.full((s.size, t.size), math.nan)
        e[np.searchsorted(s, data[:, 0]), np.searchsorted(t, data[:, 1])] = data[:, 2]
        if np.isnan(e).any():
            raise InputFileError(f"{p}: the efficiency map does not cover the full speed x torque grid")
        try:
            return cls(s, t, e)
        except ParameterError as exc:
            raise InputFileError(f"{p}: {exc}") from None
