"""High-voltage accumulator: ideal (the thesis) or a simple equivalent circuit with limits."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._signals import Signals
from wmds.powertrain import _kernels as K

#: [chosen] open-circuit voltage of a generic Li-ion/Li-polymer cell over state of charge
#: (0, 0.1, ..., 1), V; the pack curve is this times max_voltage_v / 4.2 (its mean, 3.74 V per
#: cell, reproduces MORPHEUS's 532.8 V nominal from 600 V maximum within 0.3 %).
CELL_OCV_V: tuple[float, ...] = (3.00, 3.45, 3.58, 3.65, 3.70, 3.75, 3.80, 3.87, 3.95, 4.05, 4.20)


@dataclass(frozen=True)
class Accumulator:
    """Accumulator parameters (build with :meth:`from_design`).

    Attributes
    ----------
    capacity_ah : float, A h
    nominal_voltage_v, max_voltage_v : float, V
    energy_wh : float, W h
    internal_resistance_ohm : float, ohm
    nominal_current_a, peak_current_a : float, A
        Continuous current and the short-time peak current (charge and discharge alike [chosen]).
    peak_current_duration_s : float, s
        How long the peak current may flow (200 A for 2 s on MORPHEUS).
    recovery_ratio : float, -
        The overload timer counts down at this rate while the current is at most nominal
        [chosen 0.1: a 2 s peak needs 20 s at or below nominal current to be available again].
    max_power_w : float, W
        Terminal power limit.
    ideal : bool
        Constant nominal voltage, no resistance, no limits; SoC from energy (the thesis).
    soc_initial : float
        State of charge at the start [chosen 1: full].
    ocv_soc, ocv_v : tuple of float
        Open-circuit voltage table of the pack.
    """

    capacity_ah: float
    nominal_voltage_v: float
    max_voltage_v: float
    energy_wh: float
    internal_resistance_ohm: float
    nominal_current_a: float
    peak_current_a: float
    peak_current_duration_s: float
    max_power_w: float
    ideal: bool = False
    recovery_ratio: float = 0.1
    soc_initial: float = 1.0
    ocv_soc: tuple[float, ...] = tuple(np.linspace(0.0, 1.0, len(CELL_OCV_V)))
    ocv_v: tuple[float, ...] = field(default=())

    def __post_init__(self) -> None:
        if not self.ocv_v:
            object.__setattr__(self, "ocv_v", tuple(v * self.max_voltage_v / CELL_OCV_V[-1] for v in CELL_OCV_V))
        if len(self.ocv_v) != len(self.ocv_soc) or np.any(np.diff(self.ocv_soc) <= 0):
            raise ParameterError("Accumulator: ocv_soc must increase and match ocv_v in length")
        for name in ("capacity_ah", "nominal_voltage_v", "energy_wh", "nominal_current_a", "peak_current_a",
                     "peak_current_duration_s", "max_power_w", "recovery_ratio"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ParameterError(f"Accumulator.{name} must be finite and positive, got {v!r}")
        if self.internal_resistance_ohm < 0 or not 0 <= self.soc_initial <= 1:
            raise ParameterError("Accumulator: internal_resistance_ohm >= 0 and soc_initial within 0 ... 1")

    @classmethod
    def from_design(cls, design, *, ideal: bool | None = None, **overrides) -> Accumulator:
        """From the design's ``[accumulator]`` and ``powertrain.internal_resistance_ohm`` /
        ``accumulator_model`` (``ideal`` overrides the latter)."""
        a, pt = design.accumulator, design.powertrain
        kw = dict(capacity_ah=a.capacity_ah, nominal_voltage_v=a.nominal_voltage_v, max_voltage_v=a.max_voltage_v,
                  energy_wh=a.energy_wh, internal_resistance_ohm=pt.internal_resistance_ohm,
                  nominal_current_a=a.nominal_current_a, peak_current_a=a.peak_current_a,
                  peak_current_duration_s=a.peak_current_duration_s, max_power_w=a.max_power_w,
                  ideal=(pt.accumulator_model == "ideal") if ideal is None else bool(ideal))
        kw.update(overrides)
        return cls(**kw)

    def ocv(self, soc: ArrayLike) -> NDArray[np.float64]:
        """Open-circuit voltage at a state of charge, V."""
        return np.interp(soc, self.ocv_soc, self.ocv_v)

    def pack(self) -> NDArray[np.float64]:
        """Kernel parameter array (``_kernels.ACC``)."""
        par = np.zeros(K.N_ACC)
        vals = dict(capacity_as=self.capacity_ah * 3600.0, r_ohm=self.internal_resistance_ohm,
                    i_nom=self.nominal_current_a, i_peak=self.peak_current_a, t_peak=self.peak_current_duration_s,
                    recovery=self.recovery_ratio, p_max=self.max_power_w, soc0=self.soc_initial,
                    ideal=1.0 if self.ideal else 0.0, v_nom=self.nominal_voltage_v, e_nom_j=self.energy_wh * 3600.0)
        for k, v in vals.items():
            par[K.ACC[k]] = v
        return par


@dataclass(frozen=True, eq=False)
class AccumulatorResult(Signals):
    """Accumulator over time: channels ``soc`` (-), ``v_terminal_v``, ``current_a``,
    ``p_terminal_w`` (delivered), ``p_demand_w``, ``p_internal_loss_w`` (R I^2), ``limited`` (1 where
    the demand was cut by a limit or an empty/full accumulator); ``summary`` with ``min_soc``,
    ``final_soc``, ``min_voltage_v``, ``max_current_a``, ``limited_s``, ``unserved_kwh``,
    ``internal_loss_kwh``, ``empty_at_s`` (None if never empty)."""

    summary: dict


def simulate_accumulator(p_demand_w: ArrayLike, dt_s: float, accumulator: Accumulator,
                         t_s: ArrayLike | None = None) -> AccumulatorResult:
    """Serve a terminal power demand (W, positive = discharge) sampled every ``dt_s``.

    See ``_kernels.accumulator_run`` for the per-step rules (power limit, current from the
    equivalent circuit, peak-current timer, empty/full).
    """
    p = np.ascontiguousarray(np.asarray(p_demand_w, float))
    if p.ndim != 1 or p.size == 0 or not np.all(np.isfinite(p)):
        raise ParameterError("p_demand_w must be a non-empty 1-D array of finite powers (W)")
    if not dt_s > 0:
        raise ParameterError("dt_s must be positive")
    n = p.size
    soc, v, i, po, lim = (np.empty(n) for _ in range(5))
    K.accumulator_run(accumulator.pack(), np.asarray(accumulator.ocv_soc, float), np.asarray(accumulator.ocv_v, float),
                      p, float(dt_s), soc, v, i, po, lim)
    t = np.arange(1, n + 1) * dt_s if t_s is None else np.asarray(t_s, float)
    loss = 0.0 if accumulator.ideal else accumulator.internal_resistance_ohm
    loss = loss * i * i
    empty = np.flatnonzero(soc <= 0.0)
    unserved = np.where(p > 0, np.maximum(p - po, 0.0), 0.0)
    summary = {
        "min_soc": float(soc.min()), "final_soc": float(soc[-1]), "min_voltage_v": float(v.min()),
        "max_current_a": float(np.abs(i).max()), "limited_s": float(lim.sum() * dt_s),
        "unserved_kwh": float(unserved.sum() * dt_s / 3.6e6), "internal_loss_kwh": float(loss.sum() * dt_s / 3.6e6),
        "empty_at_s": float(t[empty[0]]) if empty.size else None,
    }
    ch = {"soc": soc, "v_terminal_v": v, "current_a": i, "p_terminal_w": po, "p_demand_w": p,
          "p_internal_loss_w": loss, "limited": lim}
    return AccumulatorResult(t, ch, summary)


def accumulator_reference(p_demand_w, dt_s, accumulator: Accumulator):
    """Plain-Python version of ``_kernels.accumulator_run`` for the tests; returns
    ``(soc, v, i, p_out, limited)`` arrays."""
    a = accumulator
    cap, r = a.capacity_ah * 3600.0, a.internal_resistance_ohm
    s, timer, locked = a.soc_initial, 0.0, False
    out = []
    for p in np.asarray(p_demand_w, float):
        lim = 0.0
        if a.ideal:
            v = a.nominal_voltage_v
            i = p / v
            s_new = s - p * dt_s / (a.energy_wh * 3600.0)
        else:
            ocv = float(a.ocv(s))
            if abs(p) > a.max_power_w:
                p, lim = math.copysign(a.max_power_w, p), 1.0
            if (s <= 0 and p > 0) or (s >= 1 and p < 0):
                p, lim = 0.0, 1.0
            if r > 0:
                disc = ocv * ocv - 4 * r * p
                if disc < 0:
                    disc, lim = 0.0, 1.0
                i = (ocv - math.sqrt(disc)) / (2 * r)
            else:
                i = p / ocv
            imax = a.nominal_current_a if locked else a.peak_current_a
            if abs(i) > imax:
                i, lim = math.copysign(imax, i), 1.0
            if abs(i) > a.nominal_current_a:
                timer += dt_s
                locked = locked or timer >= a.peak_current_duration_s
            else:
                timer = max(0.0, timer - a.recovery_ratio * dt_s)
                locked = locked and timer > 0.0
            v = ocv - r * i
            s_new = s - i * dt_s / cap
        s = s_new
        out.append((s, v, i, v * i, lim))
    return tuple(np.array(c) for c in zip(*out))
