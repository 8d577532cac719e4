"""The electric linear actuators of the hexapod (06-hexapod.md, "Actuator model"; thesis ch. 7.3).

Each actuator is a cascade designed from the inside out (T: equivalent time constant of the
closed current loop, a: the symmetric-optimum factor, K_x: the position gain):

- current loop: converter and current sensor as first-order lags (T_sigma = T / 2, the sum of
  their time constants), motor (1/R) / (1 + s L/R), PI by the magnitude optimum (T_i = L/R,
  K_p = L / (2 T_sigma)) -> closed loop 1 / (1 + 2 T_sigma s + 2 T_sigma^2 s^2) ~ 1 / (1 + T s);
- speed loop: plant = (1 / (1 + T s)) * K_F / (m s) (current loop, force constant, moved mass),
  PI by the symmetric optimum (T_n = a^2 T, K_p = m / (a T K_F)) -> closed loop
  (1 + a^2 T s) / D(s), D(s) = 1 + a^2 T s + a^3 T^2 s^2 + a^3 T^3 s^3
  = (1 + a T s)(1 + (a^2 - a) T s + a^2 T^2 s^2); the set-point filter 1 / (1 + a^2 T s) cancels
  the zero, leaving 1 / D(s);
- position loop: P gain K_x on the screw, v_set = K_x (x_set - x) ->
  G_act(s) = K_x / (s D(s) + K_x), K_x calibrated so that the 10-90 % rise time of its step
  response is the design's ``rise_time_s`` without overshoot (:func:`calibrate_position_gain`);
- dead time: exact in the time domain (the hexapod model delays the set values), a Padé
  approximant of documented order in the frequency domain (:func:`dead_time_tf`,
  :func:`pade_order_for`).

The motor constants (R, L, force constant, moved mass) fix the PI gains that
:func:`actuator_report` prints, not the closed-loop shapes; they are [chosen] values like an
Exlar GSM30 with a 5 mm roller-screw lead (:data:`RESISTANCE_OHM` ...).

Time domain: :class:`ActuatorBank` steps all six legs at once with the numba kernel
``wmds.hexapod._act_kernels.actuator_step`` (limits on the velocity set value, its rate and the
stroke; see that module's doc for the state layout).

Positions ``x`` are actuator extensions from mid-stroke (the neutral pose), m.

>>> from wmds.design import load_design
>>> p = ActuatorParams.from_design(load_design("morpheus"))
>>> round(p.T_s * 1e3, 4), p.factor_a, p.pade_order
(0.4545, 2.0, 8)
>>> round(actuator_report(p).rise_time_s, 6)
0.018
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import control
import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq, minimize_scalar

from wmds._errors import ParameterError
from wmds._results import Result
from wmds.hexapod._act_kernels import LEG, N_SPEED, actuator_run, actuator_step

# ----------------------------------------------------------------------------- [chosen] constants
RESISTANCE_OHM = 2.0
"""Motor winding resistance R [chosen, GSM30-like], ohm."""
INDUCTANCE_H = 6.0e-3
"""Motor winding inductance L [chosen, GSM30-like; L/R = 3 ms >> T_sigma], H."""
FORCE_CONSTANT_N_PER_A = 628.0
"""Force constant K_F: torque constant 0.5 N m/A through a 5 mm lead (2 pi / 0.005 m) [chosen], N/A."""
ROTOR_EQUIVALENT_MASS_KG = 63.0
"""Rotor and screw inertia reflected to the rod (4e-5 kg m^2 through a 5 mm lead) [chosen], kg;
:meth:`ActuatorParams.from_design` adds a sixth of the top-plate mass."""
CONVERTER_SHARE = 0.5
"""Share of T_sigma that is the converter's lag (the rest is the current sensor's) [chosen]."""

OVERSHOOT_TOL = 1.0e-3
"""Largest step overshoot (fraction of the step) that counts as "no overshoot"."""
PADE_BAND_HZ = 80.0
"""Band over which the Padé order is chosen: up to 80 Hz (the upper end of ISO 2631 weighting)."""
PADE_PHASE_TOL_DEG = 1.0
"""Largest phase error of the Padé approximant over :data:`PADE_BAND_HZ`, deg."""
PADE_MAX_ORDER = 24
"""Highest Padé order offered (the coefficients span ~1e66 at 60 ms; higher is ill-conditioned)."""
DEFAULT_DT_S = 1.0e-3
"""Outer step of the time-domain model (1 kHz), s."""
DEFAULT_SUBSTEPS = 4
"""Sub-steps per outer step: the position loop, limits and end stops run at 4 kHz."""


def _positive(name: str, value: float, hint: str) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0.0):
        raise ParameterError(f"{name} = {value!r}: must be a finite number > 0 ({hint})")
    return v


# ----------------------------------------------------------------------------- parameters
@dataclass(frozen=True)
class ActuatorParams:
    """Parameters of one electric linear actuator (all six are alike).

    Attributes
    ----------
    T_s : float, s
        Equivalent time constant T of the closed current loop (T = 1 / (2 f_cl) = 2 T_sigma).
    factor_a : float
        Symmetric-optimum factor a of the speed loop (> 1).
    position_gain_per_s : float, 1/s
        Position gain K_x (calibrated by :meth:`from_design`).
    dead_time_s : float, s
        Dead time from set pose to actuator response.
    input_rate_hz : float, Hz
        Rate at which set values are sampled and held.
    stroke_min_m, stroke_max_m : float, m
        End stops as extension from mid-stroke (-stroke/2, +stroke/2 from a design).
    velocity_max_mps : float, m/s
        Limit of the velocity set value.
    acceleration_max_mps2 : float, m/s^2
        Limit of the rate of the velocity set value.
    pade_order : int
        Order of the Padé approximant of the dead time (0: none).
    resistance_ohm, inductance_h : float, ohm, H
        Motor winding [chosen].
    force_constant_n_per_a : float, N/A
        Force per current at the rod [chosen].
    moved_mass_kg : float, kg
        Mass the speed loop accelerates (reflected rotor inertia and load share) [chosen].
    converter_share : float
        Share of T_sigma in the converter lag, the rest in the sensor lag (0..1) [chosen].
    """

    T_s: float
    factor_a: float
    position_gain_per_s: float
    dead_time_s: float = 0.02
    input_rate_hz: float = 500.0
    stroke_min_m: float = -0.125
    stroke_max_m: float = 0.125
    velocity_max_mps: float = 0.6
    acceleration_max_mps2: float = 10.0
    pade_order: int = 8
    resistance_ohm: float = RESISTANCE_OHM
    inductance_h: float = INDUCTANCE_H
    force_constant_n_per_a: float = FORCE_CONSTANT_N_PER_A
    moved_mass_kg: float = ROTOR_EQUIVALENT_MASS_KG + 190.0 / 6.0
    converter_share: float = CONVERTER_SHARE

    def __post_init__(self) -> None:
        _positive("T_s", self.T_s, "the closed current loop's time constant, e.g. 4.5e-4 s")
        if not (math.isfinite(self.factor_a) and self.factor_a > 1.0):
            raise ParameterError(f"factor_a = {self.factor_a!r}: the symmetric optimum needs a > 1 (usually 2)")
        _positive("position_gain_per_s", self.position_gain_per_s, "calibrate it with calibrate_position_gain")
        limit = stability_limit_per_s(self.T_s, self.factor_a)
        if self.position_gain_per_s >= limit:
            raise ParameterError(f"position_gain_per_s = {self.position_gain_per_s:.6g} 1/s: the position loop "
                                 f"is unstable at or above {limit:.6g} 1/s; lower it")
        if not (math.isfinite(self.dead_time_s) and self.dead_time_s >= 0.0):
            raise ParameterError(f"dead_time_s = {self.dead_time_s!r}: must be finite and >= 0")
        _positive("input_rate_hz", self.input_rate_hz, "the set-value rate, e.g. 500 Hz")
        if not (math.isfinite(self.stroke_min_m) and math.isfinite(self.stroke_max_m)
                and self.stroke_min_m < 0.0 < self.stroke_max_m):
            raise ParameterError(f"stroke limits [{self.stroke_min_m!r}, {self.stroke_max_m!r}] m: need "
                                 "stroke_min_m < 0 < stroke_max_m (extension from mid-stroke)")
        _positive("velocity_max_mps", self.velocity_max_mps, "the actuator's velocity limit")
        _positive("acceleration_max_mps2", self.acceleration_max_mps2, "the actuator's acceleration limit")
        if isinstance(self.pade_order, bool) or int(self.pade_order) != self.pade_order \
                or not (0 <= self.pade_order <= PADE_MAX_ORDER):
            raise ParameterError(f"pade_order = {self.pade_order!r}: must be an integer 0..{PADE_MAX_ORDER}")
        for name in ("resistance_ohm", "inductance_h", "force_constant_n_per_a", "moved_mass_kg"):
            _positive(name, getattr(self, name), "a motor constant")
        if not (0.0 <= self.converter_share <= 1.0):
            raise ParameterError(f"converter_share = {self.converter_share!r}: must be in [0, 1]")

    @classmethod
    def from_design(cls, design: Any, *, pade_order: int | None = None) -> ActuatorParams:
        """Parameters from a design's ``hexapod`` section, K_x calibrated to its ``rise_time_s``.

        Parameters
        ----------
        design : wmds.design.Design
        pade_order : int, optional
            Padé order of the dead time; default: :func:`pade_order_for` the design's dead time
            (phase error <= :data:`PADE_PHASE_TOL_DEG` up to :data:`PADE_BAND_HZ`), or
            :data:`PADE_MAX_ORDER` where none is good enough (dead times above ~70 ms; the
            report's ``pade_phase_error_deg`` tells the actual error).

        Raises
        ------
        ParameterError
            The design's rise time needs overshoot (too fast) or is out of reach.
        """
        h = design.hexapod
        T = float(h.current_loop_time_constant_s)
        a = float(h.speed_loop_factor_a)
        kx = calibrate_position_gain(T, a, float(h.rise_time_s))
        if pade_order is None:
            try:
                order = pade_order_for(float(h.dead_time_s))
            except ParameterError:  # a long dead time: the best offered (see actuator_report's error)
                order = PADE_MAX_ORDER
        else:
            order = pade_order
        return cls(
            T_s=T, factor_a=a, position_gain_per_s=kx, dead_time_s=float(h.dead_time_s),
            input_rate_hz=float(h.input_rate_hz), stroke_min_m=-0.5 * float(h.stroke_m),
            stroke_max_m=0.5 * float(h.stroke_m), velocity_max_mps=float(h.velocity_max_mps),
            acceleration_max_mps2=float(h.acceleration_max_mps2), pade_order=order,
            moved_mass_kg=ROTOR_EQUIVALENT_MASS_KG + float(h.top_plate_mass_kg) / 6.0,
        )

    # -- derived time constants and gains
    @property
    def sigma_time_constant_s(self) -> float:
        """T_sigma = T / 2, the sum of the converter and sensor lags, s."""
        return 0.5 * self.T_s

    @property
    def converter_lag_s(self) -> float:
        """Converter lag, s."""
        return self.converter_share * self.sigma_time_constant_s

    @property
    def sensor_lag_s(self) -> float:
        """Current-sensor lag, s."""
        return (1.0 - self.converter_share) * self.sigma_time_constant_s

    @property
    def current_kp_v_per_a(self) -> float:
        """Current PI gain by the magnitude optimum, K_p = L / (2 T_sigma), V/A."""
        return self.inductance_h / (2.0 * self.sigma_time_constant_s)

    @property
    def current_ti_s(self) -> float:
        """Current PI integral time T_i = L / R (cancels the motor's time constant), s."""
        return self.inductance_h / self.resistance_ohm

    @property
    def speed_kp_a_s_per_m(self) -> float:
        """Speed PI gain by the symmetric optimum, K_p = m / (a T K_F), A/(m/s)."""
        return self.moved_mass_kg / (self.factor_a * self.T_s * self.force_constant_n_per_a)

    @property
    def speed_tn_s(self) -> float:
        """Speed PI integral time T_n = a^2 T, s."""
        return self.factor_a ** 2 * self.T_s

    @property
    def speed_denominator(self) -> tuple[float, float, float, float]:
        """Coefficients of D(s) = 1 + a^2 T s + a^3 T^2 s^2 + a^3 T^3 s^3, highest power first."""
        a, T = self.factor_a, self.T_s
        return (a ** 3 * T ** 3, a ** 3 * T ** 2, a ** 2 * T, 1.0)


def stability_limit_per_s(T_s: float, a: float) -> float:
    """Position gain at which G_act = K_x / (s D(s) + K_x) becomes unstable (Routh), 1/s:
    K_x < (a^2 - 1) / (a^3 T)."""
    return (a * a - 1.0) / (a ** 3 * T_s)


# ----------------------------------------------------------------------------- transfer functions
def current_loop_tf(params: ActuatorParams, *, approximate: bool = False) -> control.TransferFunction:
    """Closed current loop, current set value -> current.

    Parameters
    ----------
    params : ActuatorParams
    approximate : bool
        False: the magnitude-optimum closed loop 1 / (1 + 2 T_sigma s + 2 T_sigma^2 s^2);
        True: its first-order equivalent 1 / (1 + T s) (what the speed loop is designed on).
    """
    if approximate:
        return control.tf([1.0], [params.T_s, 1.0])
    ts = params.sigma_time_constant_s
    return control.tf([1.0], [2.0 * ts * ts, 2.0 * ts, 1.0])


def speed_loop_tf(params: ActuatorParams, *, setpoint_filter: bool = True) -> control.TransferFunction:
    """Closed speed loop, velocity set value -> velocity (on the first-order current loop).

    Parameters
    ----------
    params : ActuatorParams
    setpoint_filter : bool
        True: with the set-point filter 1 / (1 + a^2 T s), i.e. 1 / D(s);
        False: (1 + a^2 T s) / D(s).
    """
    den = list(params.speed_denominator)
    num = [1.0] if setpoint_filter else [params.speed_tn_s, 1.0]
    return control.tf(num, den)


def actuator_tf(params: ActuatorParams, *, with_dead_time: bool = False) -> control.TransferFunction:
    """G_act(s) = K_x / (s D(s) + K_x), position set value -> position.

    Parameters
    ----------
    params : ActuatorParams
    with_dead_time : bool
        Multiply by :func:`dead_time_tf` (``params.dead_time_s``, ``params.pade_order``).
    """
    b3, b2, b1, _ = params.speed_denominator
    kx = params.position_gain_per_s
    g = control.tf([kx], [b3, b2, b1, 1.0, kx])
    if with_dead_time:
        g = g * dead_time_tf(params.dead_time_s, params.pade_order)
    return g


def dead_time_tf(dead_time_s: float, order: int) -> control.TransferFunction:
    """Padé approximant (``order``/``order``, all-pass) of the dead time e^(-s tau).

    Parameters
    ----------
    dead_time_s : float, s
    order : int
        0 .. :data:`PADE_MAX_ORDER`; 0 (or a zero dead time) gives 1. :func:`pade_order_for`
        chooses one for a band and phase tolerance.
    """
    tau = float(dead_time_s)
    if not (math.isfinite(tau) and tau >= 0.0):
        raise ParameterError(f"dead_time_s = {dead_time_s!r}: must be finite and >= 0")
    if isinstance(order, bool) or int(order) != order or not (0 <= order <= PADE_MAX_ORDER):
        raise ParameterError(f"Padé order {order!r}: must be an integer 0..{PADE_MAX_ORDER}")
    if tau == 0.0 or order == 0:
        return control.tf([1.0], [1.0])
    num, den = control.pade(tau, int(order))
    return control.tf(num, den)


def pade_phase_error_deg(dead_time_s: float, order: int, band_hz: float = PADE_BAND_HZ) -> float:
    """Largest |phase(Padé) + omega tau| over 0 < f <= ``band_hz``, deg.

    The approximant is N(s)/D(s) with N(s) = D(-s), so its phase is -2 arg D(j omega) =
    -2 sum arg(j omega - p_k) over the (left-half-plane) poles p_k: continuous, no unwrapping.
    """
    tau = float(dead_time_s)
    if tau == 0.0:
        return 0.0
    w = 2.0 * math.pi * np.linspace(0.0, float(band_hz), 4001)[1:]
    if order == 0:
        return float(np.degrees(np.max(w * tau)))
    poles = dead_time_tf(tau, order).poles()
    phase = -2.0 * np.sum(np.angle(1j * w[:, None] - poles[None, :]), axis=1)
    return float(np.degrees(np.max(np.abs(phase + w * tau))))


def pade_order_for(dead_time_s: float, band_hz: float = PADE_BAND_HZ,
                   phase_tol_deg: float = PADE_PHASE_TOL_DEG) -> int:
    """Smallest Padé order whose phase error stays within ``phase_tol_deg`` up to ``band_hz``.

    For 20 ms, 80 Hz and 1 deg: 8 (0.28 deg; 7 gives 2.1 deg).

    Raises
    ------
    ParameterError
        No order up to :data:`PADE_MAX_ORDER` is good enough (a long dead time over a wide band).
    """
    tau = float(dead_time_s)
    if not (math.isfinite(tau) and tau >= 0.0):
        raise ParameterError(f"dead_time_s = {dead_time_s!r}: must be finite and >= 0")
    _positive("band_hz", band_hz, "the band the approximant must cover")
    _positive("phase_tol_deg", phase_tol_deg, "the allowed phase error")
    for n in range(PADE_MAX_ORDER + 1):
        if pade_phase_error_deg(tau, n, band_hz) <= phase_tol_deg:
            return n
    raise ParameterError(f"dead time {tau:g} s: no Padé order up to {PADE_MAX_ORDER} keeps the phase error "
                         f"within {phase_tol_deg:g} deg up to {band_hz:g} Hz; narrow the band or allow more error")


# ----------------------------------------------------------------------------- step metrics
def _companion(num: NDArray[np.float64], den: NDArray[np.float64]) -> tuple[NDArray, NDArray, NDArray]:
    """Controllable canonical form (A, B, C) of a strictly proper num/den (highest power first)."""
    den = np.asarray(den, float)
    num = np.asarray(num, float) / den[0]
    den = den / den[0]
    n = den.size - 1
    num = np.concatenate([np.zeros(n - num.size), num])
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = -den[:0:-1]
    B = np.zeros(n)
    B[-1] = 1.0
    return A, B, num[::-1].copy()


def _step_metrics(num: ArrayLike, den: ArrayLike, n_grid: int = 6000) -> tuple[float, float]:
    """(10-90 % rise time, overshoot fraction) of the unit-step response of a stable, strictly
    proper num/den with unit DC gain, in the time unit of its coefficients.

    The response is exact (matrix exponential of the augmented system) on a grid over 30 time
    constants of the slowest pole; crossings and the peak are refined on the exact continuous
    response.
    """
    num = np.asarray(num, float)
    den = np.asarray(den, float)
    A, B, C = _companion(num, den)
    n = A.shape[0]
    slow = float(np.min(np.abs(np.roots(den).real)))
    t_end = 30.0 / slow
    h = t_end / n_grid
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = A
    M[:n, n] = B
    phi = scipy.linalg.expm(M * h)
    m = int(math.ceil(math.sqrt(n_grid + 1)))
    Z = np.empty((n + 1, (n_grid // m + 2) * m))
    Z[:, 0] = 0.0
    Z[n, 0] = 1.0
    for k in range(1, m):
        Z[:, k] = phi @ Z[:, k - 1]
    phi_m = np.linalg.matrix_power(phi, m)
    for b in range(1, Z.shape[1] // m):
        Z[:, b * m:(b + 1) * m] = phi_m @ Z[:, (b - 1) * m:b * m]
    y = C @ Z[:n, :n_grid + 1]
    t = h * np.arange(n_grid + 1)

    def y_at(tt: float) -> float:
        return float(C @ scipy.linalg.expm(M * tt)[:n, n])

    def crossing(level: float) -> float:
        k = int(np.argmax(y >= level))
        if y[k] < level:
            raise ParameterError("step response does not reach 90 % (internal: horizon too short)")
        if k == 0:
            return 0.0
        return brentq(lambda tt: y_at(tt) - level, t[k - 1], t[k], xtol=1e-14 * t_end, rtol=1e-13)

    rise = crossing(0.9) - crossing(0.1)
    k = int(np.argmax(y))
    peak = float(y[k])
    if 0 < k < n_grid:
        r = minimize_scalar(lambda tt: -y_at(tt), bounds=(t[k - 1], t[k + 1]), method="bounded",
                            options={"xatol": 1e-10 * t_end})
        peak = max(peak, -float(r.fun))
    return rise, max(0.0, peak - 1.0)


def _act_metrics(a: float, kappa: float) -> tuple[float, float]:
    """Step metrics of G_act in units of T (kappa = K_x T)."""
    return _step_metrics([kappa], [a ** 3, a ** 3, a * a, 1.0, kappa])


def position_step_metrics(T_s: float, a: float, position_gain_per_s: float) -> tuple[float, float]:
    """(10-90 % rise time in s, overshoot fraction) of the step response of G_act.

    Parameters
    ----------
    T_s : float, s
    a : float
    position_gain_per_s : float, 1/s
    """
    T = _positive("T_s", T_s, "the closed current loop's time constant")
    kx = _positive("position_gain_per_s", position_gain_per_s, "K_x")
    if not a > 1.0:
        raise ParameterError(f"a = {a!r}: the symmetric optimum needs a > 1")
    if kx >= stability_limit_per_s(T, a):
        raise ParameterError(f"position gain {kx:g} 1/s: unstable (limit {stability_limit_per_s(T, a):g} 1/s)")
    rise, os_ = _act_metrics(float(a), kx * T)
    return rise * T, os_


@functools.lru_cache(maxsize=64)
def _calibrate(T: float, a: float, rise: float) -> float:
    r = rise / T                                   # target in units of T
    k_hi = 0.5 * (a * a - 1.0) / a ** 3            # half the stability limit, kappa = K_x T
    k_lo = 0.1 / r                                 # rise >= 2.2 / kappa >> r
    fastest = _act_metrics(a, k_hi)[0] * T
    if k_lo >= k_hi or fastest >= rise:
        raise ParameterError(f"rise time {rise:g} s: out of reach of this speed loop (T = {T:g} s, a = {a:g}); "
                             f"even with overshoot the fastest is about {fastest:.3g} s. Ask for a slower rise "
                             "or a faster current loop")
    kappa = brentq(lambda k: _act_metrics(a, k)[0] - r, k_lo, k_hi, xtol=1e-15, rtol=1e-14)
    os_ = _act_metrics(a, kappa)[1]
    if os_ > OVERSHOOT_TOL:
        k_os = brentq(lambda k: _act_metrics(a, k)[1] - OVERSHOOT_TOL, k_lo, k_hi, xtol=1e-12)
        best = _act_metrics(a, k_os)[0] * T
        raise ParameterError(
            f"rise time {rise:g} s needs {os_:.2%} overshoot (K_x = {kappa / T:.4g} 1/s, T = {T:g} s, a = {a:g}); "
            f"the fastest rise without overshoot (<= {OVERSHOOT_TOL:g}) is {best:.4g} s at K_x = {k_os / T:.4g} 1/s. "
            "Ask for a rise time at least that long (hexapod.rise_time_s)")
    return kappa / T


def calibrate_position_gain(T_s: float, a: float, rise_time_s: float) -> float:
    """Position gain K_x (1/s) whose G_act step response rises 10-90 % in ``rise_time_s``.

    Root finding (Brent) on the exact step response; the rise time falls monotonically with K_x.

    Parameters
    ----------
    T_s : float, s
        Equivalent time constant of the closed current loop.
    a : float
        Symmetric-optimum factor (> 1).
    rise_time_s : float, s
        Wanted 10-90 % rise time.

    Raises
    ------
    ParameterError
        The rise time needs overshoot above :data:`OVERSHOOT_TOL` (too fast; the message gives
        the fastest one without), or is out of reach altogether.
    """
    T = _positive("T_s", T_s, "the closed current loop's time constant, e.g. 4.5e-4 s")
    rise = _positive("rise_time_s", rise_time_s, "the wanted 10-90 % rise time, e.g. 0.018 s")
    if not (math.isfinite(a) and a > 1.0):
        raise ParameterError(f"a = {a!r}: the symmetric optimum needs a > 1 (usually 2)")
    return _calibrate(T, float(a), rise)


# ----------------------------------------------------------------------------- report
@dataclass(frozen=True)
class ActuatorReport(Result):
    """Design figures of the actuator cascade (:func:`actuator_report`).

    Attributes
    ----------
    current_loop_time_constant_s : float, s
        T (closed current loop ~ 1 / (1 + T s)).
    speed_loop_factor_a : float
    rise_time_s : float, s
        10-90 % rise time of G_act's step response (without dead time).
    overshoot : float
        Overshoot of that response, fraction of the step.
    bandwidth_hz : float, Hz
        -3 dB frequency of G_act.
    phase_delay_at_1hz_s : float, s
        -phase(G_act(j 2 pi 1 Hz)) / (2 pi 1 Hz): the actuator's delay at low frequency.
    total_delay_at_1hz_s : float, s
        That plus the dead time and half the input sampling period (the hold's mean delay).
    speed_loop_bandwidth_hz : float, Hz
        -3 dB frequency of the closed speed loop with set-point filter.
    speed_loop_overshoot : float
        Step overshoot of the closed speed loop with set-point filter.
    speed_loop_overshoot_unfiltered : float
        ... and without it.
    dead_time_s : float, s
    pade_order : int
    pade_band_hz : float, Hz
    pade_phase_error_deg : float, deg
        Largest phase error of the Padé approximant up to ``pade_band_hz``.
    current_kp_v_per_a, current_ti_s : float
        Current PI (magnitude optimum).
    speed_kp_a_s_per_m, speed_tn_s : float
        Speed PI (symmetric optimum).
    position_gain_per_s : float, 1/s
        K_x.
    resistance_ohm, inductance_h, force_constant_n_per_a, moved_mass_kg : float
        The [chosen] motor constants behind the PI gains.
    """

    current_loop_time_constant_s: float
    speed_loop_factor_a: float
    rise_time_s: float
    overshoot: float
    bandwidth_hz: float
    phase_delay_at_1hz_s: float
    total_delay_at_1hz_s: float
    speed_loop_bandwidth_hz: float
    speed_loop_overshoot: float
    speed_loop_overshoot_unfiltered: float
    dead_time_s: float
    pade_order: int
    pade_band_hz: float
    pade_phase_error_deg: float
    current_kp_v_per_a: float
    current_ti_s: float
    speed_kp_a_s_per_m: float
    speed_tn_s: float
    position_gain_per_s: float
    resistance_ohm: float
    inductance_h: float
    force_constant_n_per_a: float
    moved_mass_kg: float


def _tf_coeffs(g: control.TransferFunction) -> tuple[NDArray, NDArray]:
    return np.asarray(g.num[0][0], float), np.asarray(g.den[0][0], float)


def _bandwidth_hz(g: control.TransferFunction) -> float:
    """First frequency at which |g(j omega)| falls to 1/sqrt(2) of its DC value, Hz."""
    num, den = _tf_coeffs(g)
    dc = abs(np.polyval(num, 0.0) / np.polyval(den, 0.0))

    def mag2(logf: float) -> float:
        s = 2j * math.pi * 10.0 ** logf
        return abs(np.polyval(num, s) / np.polyval(den, s)) ** 2 / dc ** 2 - 0.5

    grid = np.linspace(-3.0, 6.0, 1801)
    vals = np.array([mag2(v) for v in grid])
    k = int(np.argmax(vals < 0.0))
    if vals[k] >= 0.0 or k == 0:
        raise ParameterError("no -3 dB frequency between 1 mHz and 1 MHz")
    return float(10.0 ** brentq(mag2, grid[k - 1], grid[k], xtol=1e-13))


def actuator_report(params: ActuatorParams) -> ActuatorReport:
    """Rise time, overshoot, bandwidth, delays and gains of the actuator cascade."""
    T, a = params.T_s, params.factor_a
    rise, os_ = position_step_metrics(T, a, params.position_gain_per_s)
    g = actuator_tf(params)
    num, den = _tf_coeffs(g)
    w1 = 2.0 * math.pi
    phase1 = float(np.angle(np.polyval(num, 1j * w1) / np.polyval(den, 1j * w1)))
    delay1 = -phase1 / w1
    sden = [a ** 3, a ** 3, a * a, 1.0]
    return ActuatorReport(
        current_loop_time_constant_s=T,
        speed_loop_factor_a=a,
        rise_time_s=rise,
        overshoot=os_,
        bandwidth_hz=_bandwidth_hz(g),
        phase_delay_at_1hz_s=delay1,
        total_delay_at_1hz_s=delay1 + params.dead_time_s + 0.5 / params.input_rate_hz,
        speed_loop_bandwidth_hz=_bandwidth_hz(speed_loop_tf(params)),
        speed_loop_overshoot=_step_metrics([1.0], sden)[1],
        speed_loop_overshoot_unfiltered=_step_metrics([a * a, 1.0], sden)[1],
        dead_time_s=params.dead_time_s,
        pade_order=int(params.pade_order),
        pade_band_hz=PADE_BAND_HZ,
        pade_phase_error_deg=pade_phase_error_deg(params.dead_time_s, params.pade_order),
        current_kp_v_per_a=params.current_kp_v_per_a,
        current_ti_s=params.current_ti_s,
        speed_kp_a_s_per_m=params.speed_kp_a_s_per_m,
        speed_tn_s=params.speed_tn_s,
        position_gain_per_s=params.position_gain_per_s,
        resistance_ohm=params.resistance_ohm,
        inductance_h=params.inductance_h,
        force_constant_n_per_a=params.force_constant_n_per_a,
        moved_mass_kg=params.moved_mass_kg,
    )


# ----------------------------------------------------------------------------- time domain
def speed_loop_discretisation(params: ActuatorParams, dt_s: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exact zero-order-hold discretisation of ``(x, v, a, j)`` over ``dt_s`` for a held v_set.

    The system is b3 v''' + b2 v'' + b1 v' + v = v_set (b: :attr:`ActuatorParams.speed_denominator`),
    x' = v. The matrix exponential is taken of the time-scaled system (states x/T, v, T a, T^2 j,
    time in units of T: entries of order one) and transformed back exactly.

    Returns
    -------
    ad : (4, 4) ndarray, bd : (4,) ndarray
        ``s_next = ad @ s + bd * v_set`` with ``s = (x, v, a, j)``.
    """
    dt = _positive("dt_s", dt_s, "the sub-step")
    T, a = params.T_s, params.factor_a
    M = np.zeros((N_SPEED + 1, N_SPEED + 1))
    M[0, 1] = M[1, 2] = M[2, 3] = 1.0
    M[3, 1:4] = [-1.0 / a ** 3, -1.0 / a, -1.0]
    M[3, 4] = 1.0 / a ** 3
    phi = scipy.linalg.expm(M * (dt / T))
    scale = np.array([1.0 / T, 1.0, T, T * T])     # z = scale * s
    ad = phi[:N_SPEED, :N_SPEED] * scale[None, :] / scale[:, None]
    bd = phi[:N_SPEED, N_SPEED] / scale
    return np.ascontiguousarray(ad), np.ascontiguousarray(bd)


@dataclass(frozen=True)
class ActuatorBank:
    """The six actuators in the time domain: the compiled step of all legs at once.

    Sample-and-hold at ``input_rate_hz`` and the dead time act on the set values before the
    actuators (the hexapod model does them); the bank consumes position set values (extension
    from mid-stroke, m) once per outer step ``dt_s``, with ``n_sub`` sub-steps of position loop,
    limits and end stops each (module doc of ``wmds.hexapod._act_kernels``).

    Parameters
    ----------
    params : ActuatorParams
    dt_s : float, s
        Outer step (default 1 ms).
    n_sub : int
        Sub-steps per outer step (default 4: a 4 kHz position loop).
    n_legs : int
        Number of actuators (6).
    limits : bool
        False: no velocity, acceleration or stroke limits (the linear actuator, for checks).

    Attributes
    ----------
    ad, bd : ndarray
        :func:`speed_loop_discretisation` over ``dt_s / n_sub`` (read-only).
    x_min_m, x_max_m : ndarray (n_legs,)
        End stops (``-inf``/``inf`` without limits).
    v_max_mps, a_max_mps2 : float
        Limits of the velocity set value (``inf`` without limits).

    Notes
    -----
    The limits act on the velocity set value of a plain P position loop: once the acceleration
    limit is active the rate-limited set value cannot brake in time and the position overshoots
    (morpheus, from rest: a 5 mm step by ~18 %, 20 mm by ~50 %, 200 mm by ~7 %). Set values
    that respect the limits (washout, motion cueing) do not meet this. The actual velocity may
    exceed ``v_max`` by at most ``a_max`` times the integral of |step response - 1| of the speed
    loop (0.2 % in the 200 mm step), and the acceleration ``a_max`` by the speed loop's L1 gain
    (~15 %). A leg resting at an end stop keeps its velocity set value (the position loop still
    pushes), so it leaves the stop only after the set value has turned round.

    Examples
    --------
    >>> from wmds.design import load_design
    >>> bank = ActuatorBank(ActuatorParams.from_design(load_design("morpheus")))
    >>> st = bank.initial_state()
    >>> acc = bank.step(st, np.full(6, 0.01))
    >>> bool(0.0 < st[0, 0] < 0.01)
    True
    """

    LAYOUT = LEG

    params: ActuatorParams
    dt_s: float = DEFAULT_DT_S
    n_sub: int = DEFAULT_SUBSTEPS
    n_legs: int = 6
    limits: bool = True
    ad: NDArray[np.float64] = field(init=False, repr=False)
    bd: NDArray[np.float64] = field(init=False, repr=False)
    x_min_m: NDArray[np.float64] = field(init=False, repr=False)
    x_max_m: NDArray[np.float64] = field(init=False, repr=False)
    v_max_mps: float = field(init=False)
    a_max_mps2: float = field(init=False)

    def __post_init__(self) -> None:
        _positive("dt_s", self.dt_s, "the outer step, e.g. 1e-3 s")
        for name in ("n_sub", "n_legs"):
            v = getattr(self, name)
            if isinstance(v, bool) or int(v) != v or v < 1:
                raise ParameterError(f"{name} = {v!r}: must be an integer >= 1")
        ad, bd = speed_loop_discretisation(self.params, self.dt_s / self.n_sub)
        p = self.params
        inf = math.inf
        lo = np.full(int(self.n_legs), p.stroke_min_m if self.limits else -inf)
        hi = np.full(int(self.n_legs), p.stroke_max_m if self.limits else inf)
        for arr in (ad, bd, lo, hi):
            arr.flags.writeable = False
        object.__setattr__(self, "ad", ad)
        object.__setattr__(self, "bd", bd)
        object.__setattr__(self, "x_min_m", lo)
        object.__setattr__(self, "x_max_m", hi)
        object.__setattr__(self, "v_max_mps", p.velocity_max_mps if self.limits else inf)
        object.__setattr__(self, "a_max_mps2", p.acceleration_max_mps2 if self.limits else inf)

    @property
    def dt_sub_s(self) -> float:
        """Sub-step, s."""
        return self.dt_s / self.n_sub

    def initial_state(self, x0_m: ArrayLike = 0.0) -> NDArray[np.float64]:
        """Legs at rest at ``x0_m`` (scalar or one per leg, m): a writable (n_legs, LEG.size) array."""
        st = np.zeros((int(self.n_legs), LEG.size))
        x0 = np.broadcast_to(np.asarray(x0_m, float), (int(self.n_legs),))
        if not np.all(np.isfinite(x0)):
            raise ParameterError("x0_m: initial positions must be finite")
        st[:, LEG.x_m] = x0
        return st

    def _check_state(self, state: NDArray[np.float64]) -> None:
        if (not isinstance(state, np.ndarray) or state.dtype != np.float64 or state.shape != (self.n_legs, LEG.size)
                or not state.flags.c_contiguous or not state.flags.writeable):
            raise ParameterError(f"state: need a writable C-contiguous float64 array of shape "
                                 f"({self.n_legs}, {LEG.size}) (ActuatorBank.initial_state())")

    def step(self, state: NDArray[np.float64], x_cmd_m: ArrayLike,
             out: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
        """One outer step of all legs; ``state`` is updated in place.

        Parameters
        ----------
        state : ndarray (n_legs, LEG.size)
        x_cmd_m : array (n_legs,), m
            Position set values, held over the step.
        out : ndarray (n_legs,), optional
            Where to write the accelerations.

        Returns
        -------
        ndarray (n_legs,), m/s^2
            Mean acceleration of each leg over the step.
        """
        self._check_state(state)
        x = np.ascontiguousarray(x_cmd_m, dtype=float)
        if x.shape != (self.n_legs,):
            raise ParameterError(f"x_cmd_m: need shape ({self.n_legs},), got {x.shape}")
        acc = np.empty(self.n_legs) if out is None else out
        actuator_step(x, state, self.ad, self.bd, self.params.position_gain_per_s, self.v_max_mps,
                      self.a_max_mps2, self.x_min_m, self.x_max_m, int(self.n_sub), self.dt_sub_s, acc)
        return acc

    def run(self, state: NDArray[np.float64], x_cmd_m: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """Outer steps for each row of ``x_cmd_m`` ((n, n_legs), m); ``state`` is updated in place.

        Returns
        -------
        x_m, v_mps, acc_mps2 : ndarray (n, n_legs)
            Position and velocity after each step, mean acceleration over it.
        """
        self._check_state(state)
        x = np.ascontiguousarray(x_cmd_m, dtype=float)
        if x.ndim != 2 or x.shape[1] != self.n_legs:
            raise ParameterError(f"x_cmd_m: need shape (n, {self.n_legs}), got {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ParameterError("x_cmd_m: position set values must be finite")
        xs, vs, acc = (np.empty_like(x) for _ in range(3))
        actuator_run(x, state, self.ad, self.bd, self.params.position_gain_per_s, self.v_max_mps,
                     self.a_max_mps2, self.x_min_m, self.x_max_m, int(self.n_sub), self.dt_sub_s, xs, vs, acc)
        return xs, vs, acc
