"""Vertical-dynamics control with the hexapod: CLC design, OLC analysis, robustness
(06-hexapod.md, "Control architectures").

**Loop (per DoF).** The IMU on the top plate measures its translational acceleration (heave) or
rotational rate (pitch, roll); the controller ``G_C`` turns it into a hexapod motion of the same
order (acceleration or rate), integrated into the set pose; the actuators ``G_act`` follow after
the dead time ``G_DT = exp(-s tau)``; the top plate answers with ``MRB``. All of these are motion
ratios (:mod:`wmds.hexapod._plant`), so the open loop is

    G_0 = G_C G_act G_DT MRB,      controlled disturbance response  DB / (1 + G_0).

**Controller.** The second-order lead compensator

    G_C(s) = K s^2 / (s^2 + 2 zeta_p omega_p s + omega_p^2)

has its zero pair at the origin (+180 deg, which cancels the -180 deg of the MRB pole above it;
at low frequency it switches the loop off, harmless because the floor excites little there; with
the integration into the set pose the two zeros cancel the double integrator, so the set pose
is a proper low-pass of the measured acceleration) and its pole pair at the MRB zero
(``omega_p = sqrt(C / m_B)``). "ideal": ``zeta_p`` is the zero's damping (exact cancellation);
"robust": ``zeta_p`` raised to ``robust_pole_damping`` (10 %) so natural-frequency drift does not
destabilise the loop (when the zero is already damped more, both coincide). ``K`` minimises the
relative attenuation subject to a phase margin >= 60 deg and a stable closed loop.

**Relative attenuation.** ``Lambda`` = weighted r.m.s. of the HTP acceleration controlled /
uncontrolled (hexapod locked), ISO 2631-1 weighting (Wk heave, We pitch and roll), 0.5-80 Hz,
for a floor of unit roughness: the floor's temporal displacement PSD at speed v is
``Phi_0 (2 pi / v)^(1 - w) f^-w`` (ISO 8608 form with waviness w), so the ratio does not depend on
the speed or the roughness, only on w; it is used for every DoF (the shape of the floor's
generalised pitch and roll spectra is taken to be the same; they differ from it only through
the floor's coherence across the track width).

**Stability.** From the Nyquist criterion on the exact frequency response (the loop's open-loop
poles are all stable, so the closed loop is stable iff ``1 + G_0(j w)`` does not wind around the
origin), with the true dead time; :func:`loop_tf` gives the rational loop with a Pade
approximation of the dead time for pole-based checks.

**OLC.** Open-loop compensation commands the hexapod with the negative measured HBP motion:
``Z_B = DB H / (1 + L)``, ``L = (Z_B / Z_H) G_act G_DT``; the top plate moves by
``Z_T = Z_B (1 - G_act G_DT)``.

**Command response.** With the pre-filter ``F = c (s^2 + 2 zeta_M omega_M s + omega_M^2) / s^2``
(two poles cancelling the controller zeros, two zeros at the MRB pole), the set pose reaches the
top plate through ``T = G_C F G_act G_DT MRB / (1 + G_0)``; ``c`` makes ``T`` 0 dB at low
frequency (above the washout, which by design takes sustained set values back out).
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass, field, replace

import control
import numpy as np
from numpy.typing import NDArray

from wmds._errors import ParameterError
from wmds._results import Result
from wmds.design import Design
from wmds.hexapod._plant import DOFS, WEIGHTINGS, DofPlant, HexapodPlant
from wmds.perception import weighting_factor
from wmds.vertical import VerticalParams


@dataclass(frozen=True)
class ControlSettings:
    """Settings of the control design and analysis.

    Attributes
    ----------
    phase_margin_min_deg : float, deg
        Smallest phase margin the gain may leave (60 deg, the thesis).
    robust_pole_damping : float
        Controller pole damping of the "robust" design (0.10, the thesis).
    robust_pole_damping_rings : float
        The same for pneumatic tyres (rigid rings) [chosen 0.20: the thesis raises it for the
        pneumatic tyre without a figure; see docs/hexapod.md].
    ring_zero_factors : tuple of float
        Rigid rings: candidate positions of the controller's second zero, as factors on the MRB
        pole frequency (0: at the origin); the design keeps the one with the smallest Lambda
        [chosen 0, 0.25 ... 2: around the optimum (0.5 ... 1) neighbouring candidates differ by at
        most 0.5 dB in Lambda; docs/hexapod.md].
    band_hz : (float, float), Hz
        Band of the relative attenuation (0.5-80 Hz, the thesis).
    waviness : float
        Exponent w of the floor's temporal PSD f^-w [chosen 2, most floors].
    gain_bounds : (float, float)
        Search range of the controller gain K [chosen 1e-3 ... 1e3].
    washout_frequency_hz : float, Hz
        Natural frequency of the washout on the set values that recentres the hexapod
        [chosen 0.1: its effect on the loop above 0.5 Hz is below 4 %].
    washout_damping : float
        Its damping ratio [chosen 1.0: no overshoot].
    pade_order : int
        Order of the Pade approximation of the dead time in :func:`loop_tf` [chosen 10: phase
        error below 1 deg up to omega tau = 10, i.e. 80 Hz at 20 ms].
    """

    phase_margin_min_deg: float = 60.0
    robust_pole_damping: float = 0.10
    robust_pole_damping_rings: float = 0.20
    ring_zero_factors: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0)
    band_hz: tuple[float, float] = (0.5, 80.0)
    waviness: float = 2.0
    gain_bounds: tuple[float, float] = (1e-3, 1e3)
    washout_frequency_hz: float = 0.1
    washout_damping: float = 1.0
    pade_order: int = 10

    def __post_init__(self) -> None:
        if not (0.0 < self.phase_margin_min_deg < 180.0):
            raise ParameterError("phase_margin_min_deg must be in (0, 180) deg")
        for name in ("robust_pole_damping", "robust_pole_damping_rings"):
            if not (0.0 < getattr(self, name) < 10.0):
                raise ParameterError(f"{name} must be in (0, 10)")
        lo, hi = self.band_hz
        if not (0.0 < lo < hi):
            raise ParameterError(f"band_hz {self.band_hz!r}: give 0 < low < high, Hz")
        zf = self.ring_zero_factors
        if not (len(zf) > 0 and all(math.isfinite(f) and f >= 0.0 for f in zf)):
            raise ParameterError(f"ring_zero_factors {zf!r}: give one or more factors >= 0")
        if not (0.0 < self.gain_bounds[0] < self.gain_bounds[1]):
            raise ParameterError("gain_bounds: give 0 < low < high")
        if not (self.washout_frequency_hz > 0.0 and self.washout_damping > 0.0):
            raise ParameterError("washout_frequency_hz and washout_damping must be > 0")
        if not (isinstance(self.pade_order, int) and 1 <= self.pade_order <= 20):
            raise ParameterError("pade_order must be an integer 1 ... 20")


# --------------------------------------------------------------------------------------------
# actuator response (the closed position loop of 06-hexapod.md)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ActuatorLoop:
    """What the loop needs of the actuators: ``G_act = K_x / (s (1 + a^2 T s + a^3 T^2 s^2 +
    a^3 T^3 s^3) + K_x)`` and the dead time.

    Attributes
    ----------
    position_gain_per_s : float, 1/s
        K_x.
    time_constant_s : float, s
        T, the equivalent time constant of the closed current loop.
    factor_a : float
        Symmetric-optimum factor a of the speed loop.
    dead_time_s : float, s
    """

    position_gain_per_s: float
    time_constant_s: float
    factor_a: float
    dead_time_s: float

    @classmethod
    def from_design(cls, design: Design, dead_time_s: float | None = None) -> ActuatorLoop:
        """The design's actuators (K_x calibrated to its rise time), with its dead time unless
        ``dead_time_s`` is given."""
        from wmds.hexapod._actuator import ActuatorParams

        p = ActuatorParams.from_design(design)
        tau = design.hexapod.dead_time_s if dead_time_s is None else float(dead_time_s)
        if not (math.isfinite(tau) and 0.0 <= tau <= 1.0):
            raise ParameterError(f"dead time {dead_time_s!r} s: must be in [0, 1] s")
        return cls(p.position_gain_per_s, p.T_s, p.factor_a, tau)

    def with_dead_time(self, dead_time_s: float) -> ActuatorLoop:
        """The same actuators with another dead time."""
        return ActuatorLoop(self.position_gain_per_s, self.time_constant_s, self.factor_a, float(dead_time_s))

    def response(self, s: NDArray[np.complex128], *, dead_time: bool = True) -> NDArray[np.complex128]:
        """``G_act(s) G_DT(s)`` (exact delay), or ``G_act`` alone."""
        kx, t, a = self.position_gain_per_s, self.time_constant_s, self.factor_a
        g = kx / (s * (1.0 + a * a * t * s + a**3 * t * t * s * s + a**3 * t**3 * s**3) + kx)
        return g * np.exp(-s * self.dead_time_s) if dead_time else g

    def tf(self, pade_order: int = 10) -> control.TransferFunction:
        """``G_act G_DT`` with the dead time as a Pade approximation of ``pade_order``."""
        kx, t, a = self.position_gain_per_s, self.time_constant_s, self.factor_a
        g = control.tf([kx], [a**3 * t**3, a**3 * t * t, a * a * t, 1.0, kx])
        if self.dead_time_s > 0.0:
            g = g * control.tf(*control.pade(self.dead_time_s, pade_order))
        return g


# --------------------------------------------------------------------------------------------
# controller, loop, margins, stability, attenuation
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class LeadCompensator:
    """``G_C(s) = K s (s + omega_z) / (s^2 + 2 zeta_p omega_p s + omega_p^2)``: the zero pair at
    the origin (``omega_z = 0``, solid tyres) or its second zero moved off it to ``-omega_z``
    (pneumatic tyres); followed by the washout on the set values ``W(s) = s^2 / (s^2 + 2 zeta_w
    omega_w s + omega_w^2)`` (high-pass: the hexapod returns to its centre; ``washout_radps = 0``:
    none).

    Attributes
    ----------
    gain : float
        K (dimensionless: hexapod motion per measured top-plate motion at high frequency).
    pole_radps : float, rad/s
    pole_damping : float
    washout_radps : float, rad/s
    washout_damping : float
    zero_radps : float, rad/s
        omega_z, the second zero's distance from the origin (0: both zeros at the origin).
    """

    gain: float
    pole_radps: float
    pole_damping: float
    washout_radps: float = 0.0
    washout_damping: float = 1.0
    zero_radps: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.zero_radps) and self.zero_radps >= 0.0):
            raise ParameterError(f"zero_radps = {self.zero_radps!r}: the second zero must lie at -omega_z, omega_z >= 0")

    @classmethod
    def for_plant(cls, plant: DofPlant, variant: str, gain: float = 1.0,
                  settings: ControlSettings | None = None, zero_radps: float = 0.0) -> LeadCompensator:
        """Poles at the MRB zero: exact ("ideal") or with damping raised to the robust value
        (rigid rings: ``settings.robust_pole_damping_rings``); the settings' washout; the second
        zero at ``-zero_radps``."""
        st = settings or ControlSettings()
        if variant == "ideal":
            zeta = plant.zero_damping
        elif variant == "robust":
            zeta = max(plant.zero_damping, st.robust_pole_damping_rings if plant.has_belt else st.robust_pole_damping)
        else:
            raise ParameterError(f"variant {variant!r}: use 'ideal' or 'robust'")
        return cls(float(gain), plant.zero_radps, zeta, 2.0 * math.pi * st.washout_frequency_hz, st.washout_damping,
                   float(zero_radps))

    def with_gain(self, gain: float) -> LeadCompensator:
        """The same compensator with another gain."""
        return replace(self, gain=float(gain))

    @property
    def numerator(self) -> list[float]:
        """``K s (s + omega_z)``, highest power first."""
        return [self.gain, self.gain * self.zero_radps, 0.0]

    def response(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """G_C W at complex frequencies ``s``."""
        w, z = self.pole_radps, self.pole_damping
        g = self.gain * s * (s + self.zero_radps) / (s * s + 2.0 * z * w * s + w * w)
        if self.washout_radps > 0.0:
            ww, zw = self.washout_radps, self.washout_damping
            g = g * s * s / (s * s + 2.0 * zw * ww * s + ww * ww)
        return g

    def tf(self) -> control.TransferFunction:
        """G_C W as a python-control transfer function."""
        w, z = self.pole_radps, self.pole_damping
        g = control.tf(self.numerator, [1.0, 2.0 * z * w, w * w])
        if self.washout_radps > 0.0:
            ww, zw = self.washout_radps, self.washout_damping
            g = g * control.tf([1.0, 0.0, 0.0], [1.0, 2.0 * zw * ww, ww * ww])
        return g


def clc_loop_response(plant: DofPlant, ctrl: LeadCompensator, act: ActuatorLoop,
                      s: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Open loop ``G_0 = G_C G_act G_DT MRB`` of closed-loop control (exact dead time)."""
    return ctrl.response(s) * act.response(s) * plant.mrb_response(s)


def olc_loop_response(plant: DofPlant, act: ActuatorLoop, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Loop ``L = (Z_B / Z_H) G_act G_DT`` of open-loop compensation (exact dead time)."""
    return plant.mrb_base_response(s) * act.response(s)


def loop_tf(plant: DofPlant, act: ActuatorLoop, ctrl: LeadCompensator | None = None,
            pade_order: int = 10) -> control.TransferFunction:
    """The open loop as a rational transfer function (dead time by Pade): CLC with ``ctrl``,
    OLC without. Its closed-loop poles, ``control.feedback(L, 1).poles()``, decide stability
    independently of the Nyquist count of :func:`nyquist_stable`."""
    if ctrl is None:
        return plant.mrb_base() * act.tf(pade_order)
    return ctrl.tf() * act.tf(pade_order) * plant.mrb()


def _frequency_grid(loop, dead_time_s: float) -> NDArray[np.float64]:
    """Frequencies (Hz) fine enough for the Nyquist count: log-spaced for the resonances, plus a
    linear grid on which the dead time turns the phase by at most 0.02 rad per step, up to
    where the loop has fallen well below 1."""
    f_log = np.logspace(-3.0, 5.0, 8001)
    mag = np.abs(loop(2j * np.pi * f_log))
    above = np.nonzero(mag >= 0.25)[0]
    f_end = 10.0 if above.size == 0 else max(10.0, 2.0 * f_log[above[-1]])
    grids = [np.array([0.0]), f_log[f_log <= f_end]]
    if dead_time_s > 0.0:
        step = 0.02 / (2.0 * np.pi * dead_time_s)
        grids.append(np.arange(0.0, f_end, step))
    return np.unique(np.concatenate(grids))


def nyquist_stable(loop, dead_time_s: float) -> bool:
    """Closed loop ``1 / (1 + L)`` stable, for an open-loop-stable ``loop(s)`` (callable on
    complex frequencies, rad/s), from the winding of ``1 + L(j w)`` about the origin."""
    f = _frequency_grid(loop, dead_time_s)
    return _winding_stable(loop(2j * np.pi * f))


def _winding_stable(lv: NDArray[np.complex128]) -> bool:
    """The Nyquist count on the loop's values ``lv`` on a grid from 0 Hz."""
    r = 1.0 + lv
    if np.min(np.abs(r)) < 1e-9:
        return False
    winding = 2.0 * (np.unwrap(np.angle(r))[-1] - np.angle(r[0])) / (2.0 * np.pi)
    return bool(abs(winding) < 0.5)


@dataclass(frozen=True)
class Margins:
    """Stability margins from a dense frequency sweep of the open loop.

    Attributes
    ----------
    phase_margin_deg : float, deg
        Smallest distance of the phase from -180 deg where |L| = 1 (inf without crossover).
    gain_margin_db : float, dB
        Smallest factor (dB) by which |L| may grow at a phase crossover with |L| < 1
        (inf if none).
    crossover_hz : float, Hz
        Frequency of the crossover that sets the phase margin (nan without crossover).
    """

    phase_margin_deg: float
    gain_margin_db: float
    crossover_hz: float


def loop_margins(loop, dead_time_s: float) -> Margins:
    """Phase and gain margins of ``loop(s)`` from a dense sweep (crossings refined linearly)."""
    f = _frequency_grid(loop, dead_time_s)[1:]
    return _margins(f, loop(2j * np.pi * f))


def _margins(f: NDArray[np.float64], lv: NDArray[np.complex128]) -> Margins:
    """Margins from the loop's values ``lv`` at the frequencies ``f`` > 0 (Hz)."""
    mag = np.abs(lv)
    pm, fc = math.inf, math.nan
    d = np.log(mag)
    idx = np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]
    for i in idx:
        w = d[i] / (d[i] - d[i + 1])
        lc = lv[i] + w * (lv[i + 1] - lv[i])
        m = 180.0 - abs(math.degrees(math.atan2(lc.imag, lc.real)))
        if m < pm:
            pm, fc = m, f[i] + w * (f[i + 1] - f[i])
    gm = math.inf
    im = lv.imag
    jdx = np.nonzero((np.sign(im[:-1]) != np.sign(im[1:])) & (lv.real[:-1] < 0.0))[0]
    for j in jdx:
        w = im[j] / (im[j] - im[j + 1])
        lr = abs(lv[j] + w * (lv[j + 1] - lv[j]))
        if 1e-6 < lr < 1.0:
            gm = min(gm, -20.0 * math.log10(lr))
    return Margins(pm, gm, fc)


def attenuation_band(settings: ControlSettings | None = None, n: int = 1500):
    """Frequencies (Hz) of the attenuation band and the floor's PSD shape f^-w on them."""
    st = settings or ControlSettings()
    f = np.logspace(math.log10(st.band_hz[0]), math.log10(st.band_hz[1]), n)
    return f, f ** (-st.waviness)


def relative_attenuation(plant: DofPlant, controlled, settings: ControlSettings | None = None) -> float:
    """``Lambda``: weighted r.m.s. of the HTP acceleration with ``controlled(s)`` (the controlled
    motion ratio Z_T / H) over that of the locked hexapod (``DB``), 0.5-80 Hz, ISO weighting of
    the DoF, floor PSD f^-w (the s^2 from motion to acceleration is kept on both)."""
    f, psd = attenuation_band(settings)
    s = 2j * np.pi * f
    w2 = weighting_factor(WEIGHTINGS[plant.dof], f) ** 2 * np.abs(s) ** 4 * psd
    num = np.trapezoid(w2 * np.abs(controlled(s)) ** 2, f)
    den = np.trapezoid(w2 * np.abs(plant.db_response(s)) ** 2, f)
    return float(math.sqrt(num / den))


# --------------------------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ClcDof(Result):
    """Closed-loop control of one DoF.

    Attributes
    ----------
    relative_attenuation : float
        Lambda, controlled / uncontrolled weighted r.m.s. (a fraction; < 1 attenuates).
    relative_attenuation_db : float, dB
    phase_margin_deg, gain_margin_db : float
        Margins of the open loop (gain margin None when no phase crossover limits it).
    crossover_hz : float, Hz
    stable : bool
        Closed loop stable (Nyquist, exact dead time).
    gain : float
        Controller gain K.
    pole_hz, pole_damping : float
        Controller pole pair (at the MRB zero).
    second_zero_hz : float, Hz
        Distance of the controller's second zero from the origin (0: both zeros at the origin).
    mrb_zero_hz, mrb_zero_damping, mrb_pole_hz, mrb_pole_damping : float
        The plant's MRB zero and pole pairs.
    """

    relative_attenuation: float
    relative_attenuation_db: float
    phase_margin_deg: float
    gain_margin_db: float
    crossover_hz: float
    stable: bool
    gain: float
    pole_hz: float
    pole_damping: float
    second_zero_hz: float
    mrb_zero_hz: float
    mrb_zero_damping: float
    mrb_pole_hz: float
    mrb_pole_damping: float


@dataclass(frozen=True)
class OlcDof(Result):
    """Open-loop compensation of one DoF.

    Attributes
    ----------
    stable_without_dead_time : bool
    stable : bool
        With the dead time of the analysis.
    relative_attenuation : float
        Lambda at that dead time (None if unstable).
    relative_attenuation_without_dead_time : float
    """

    stable_without_dead_time: bool
    stable: bool
    relative_attenuation: float | None
    relative_attenuation_without_dead_time: float | None


@dataclass(frozen=True)
class ClcDofs(Result):
    """CLC per DoF."""

    heave: ClcDof
    pitch: ClcDof
    roll: ClcDof


@dataclass(frozen=True)
class OlcDofs(Result):
    """OLC per DoF."""

    heave: OlcDof
    pitch: OlcDof
    roll: OlcDof


@dataclass(frozen=True)
class Washout(Result):
    """Washout on the set values (recentres the hexapod).

    Attributes
    ----------
    frequency_hz : float, Hz
    damping : float
    """

    frequency_hz: float
    damping: float


@dataclass(frozen=True)
class ControlDesign(Result):
    """``wmds control design``: CLC per DoF, OLC per DoF, command response, washout.

    Attributes
    ----------
    design, tire, variant : str
    dead_time_s : float, s
        Dead time the loops were designed and analysed with.
    actuator_position_gain_per_s : float, 1/s
    clc : ClcDofs
    olc : OlcDofs
    command_bandwidth_hz : float, Hz
        Highest frequency up to which the pre-filtered heave command response stays within
        +-3 dB of 0 dB.
    command_bandwidth_pitch_hz, command_bandwidth_roll_hz : float, Hz
    washout : Washout
    elapsed_s : float, s
    """

    design: str
    tire: str
    variant: str
    dead_time_s: float
    actuator_position_gain_per_s: float
    clc: ClcDofs
    olc: OlcDofs
    command_bandwidth_hz: float
    command_bandwidth_pitch_hz: float
    command_bandwidth_roll_hz: float
    washout: Washout
    elapsed_s: float
    controllers: dict = field(default_factory=dict, metadata={"json": False})
    plant: HexapodPlant | None = field(default=None, metadata={"json": False})
    actuator: ActuatorLoop | None = field(default=None, metadata={"json": False})


# --------------------------------------------------------------------------------------------
# design
# --------------------------------------------------------------------------------------------


def _evaluate(plant: DofPlant, ctrl: LeadCompensator, act: ActuatorLoop, st: ControlSettings):
    def loop(s):
        return clc_loop_response(plant, ctrl, act, s)

    f = _frequency_grid(loop, act.dead_time_s)  # one sweep for both the Nyquist count and the margins
    lv = loop(2j * np.pi * f)
    stable = _winding_stable(lv)
    lam = relative_attenuation(plant, lambda s: plant.db_response(s) / (1.0 + loop(s)), st) if stable else math.inf
    return lam, _margins(f[1:], lv[1:]), stable


def design_gain(plant: DofPlant, variant: str, act: ActuatorLoop,
                settings: ControlSettings | None = None) -> LeadCompensator:
    """The lead compensator of ``variant`` whose gain minimises Lambda subject to the phase
    margin and a stable loop: a log-spaced scan of the gain range, then golden-section
    refinement inside the feasible neighbourhood of the best point. Solid tyres: both zeros at
    the origin (the thesis); rigid rings: the second zero at each of ``settings.ring_zero_factors``
    times the MRB pole frequency, scanned so, and the best of them refined."""
    return _design_gain(plant, variant, act, settings or ControlSettings())


@functools.lru_cache(maxsize=64)
def _design_gain(plant: DofPlant, variant: str, act: ActuatorLoop, st: ControlSettings) -> LeadCompensator:
    """:func:`design_gain`, remembered: the design is a pure function of its (frozen) arguments,
    and studies design the same loops once per point."""
    factors = st.ring_zero_factors if plant.has_belt else (0.0,)
    grid = np.linspace(math.log(st.gain_bounds[0]), math.log(st.gain_bounds[1]), 49)
    best = (math.inf, None, None)
    for fz in factors:
        base = LeadCompensator.for_plant(plant, variant, 1.0, st, zero_radps=fz * plant.pole_radps)
        costs = np.array([_gain_cost(plant, base, act, st, g) for g in grid])
        i = int(np.argmin(costs))
        if costs[i] < best[0]:
            best = (costs[i], base, i)
    if best[1] is None:
        raise ParameterError(f"{plant.dof}: no controller gain in {st.gain_bounds} gives a stable loop with a phase "
                             f"margin of {st.phase_margin_min_deg:g} deg; widen gain_bounds or lower the margin")
    best_c, base, i = best

    def cost(log_k: float) -> float:
        return _gain_cost(plant, base, act, st, log_k)

    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    invphi = (math.sqrt(5.0) - 1.0) / 2.0
    best_x = grid[i]
    a, b = lo, hi
    c, d = b - invphi * (b - a), a + invphi * (b - a)
    fc, fd = cost(c), cost(d)
    for _ in range(18):
        for x, fx in ((c, fc), (d, fd)):
            if fx < best_c:
                best_x, best_c = x, fx
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - invphi * (b - a)
            fc = cost(c)
        else:
            a, c, fc = c, d, fd
            d = a + invphi * (b - a)
            fd = cost(d)
    return base.with_gain(math.exp(best_x))


def _gain_cost(plant: DofPlant, base: LeadCompensator, act: ActuatorLoop, st: ControlSettings, log_k: float) -> float:
    """Lambda of ``base`` at gain ``exp(log_k)``; inf where unstable or short of the phase margin."""
    lam, mg, stable = _evaluate(plant, base.with_gain(math.exp(log_k)), act, st)
    return lam if (stable and mg.phase_margin_deg >= st.phase_margin_min_deg) else math.inf


def command_response(plant: DofPlant, ctrl: LeadCompensator, act: ActuatorLoop, s: NDArray[np.complex128]):
    """Set pose -> top-plate pose with the pre-filter (module docstring), at ``s``."""
    wm, zm = plant.pole_radps, plant.pole_damping
    c = ctrl.pole_radps**2 / (ctrl.gain * wm * wm)
    prefilter = c * (s * s + 2.0 * zm * wm * s + wm * wm) / (s * (s + ctrl.zero_radps))
    path = prefilter * replace(ctrl, washout_radps=0.0).response(s) * act.response(s) * plant.mrb_response(s)
    return path / (1.0 + clc_loop_response(plant, ctrl, act, s))


def command_bandwidth_hz(plant: DofPlant, ctrl: LeadCompensator, act: ActuatorLoop, tol_db: float = 3.0) -> float:
    """Highest frequency up to which ``|T|`` stays within ``tol_db`` of 0 dB (from 0.01 Hz)."""
    f = np.logspace(-2.0, 2.5, 4000)
    mag_db = 20.0 * np.log10(np.abs(command_response(plant, ctrl, act, 2j * np.pi * f)))
    bad = np.nonzero(np.abs(mag_db) > tol_db)[0]
    return float(f[-1] if bad.size == 0 else (f[bad[0] - 1] if bad[0] > 0 else 0.0))


def _clc_dof(plant: DofPlant, ctrl: LeadCompensator, act: ActuatorLoop, st: ControlSettings) -> ClcDof:
    lam, mg, stable = _evaluate(plant, ctrl, act, st)
    return ClcDof(
        relative_attenuation=lam, relative_attenuation_db=20.0 * math.log10(lam) if math.isfinite(lam) else math.inf,
        phase_margin_deg=mg.phase_margin_deg, gain_margin_db=mg.gain_margin_db, crossover_hz=mg.crossover_hz,
        stable=stable, gain=ctrl.gain, pole_hz=ctrl.pole_radps / (2.0 * math.pi), pole_damping=ctrl.pole_damping,
        second_zero_hz=ctrl.zero_radps / (2.0 * math.pi), mrb_zero_hz=plant.zero_radps / (2.0 * math.pi), mrb_zero_damping=plant.zero_damping,
        mrb_pole_hz=plant.pole_radps / (2.0 * math.pi), mrb_pole_damping=plant.pole_damping,
    )


def olc_dof(plant: DofPlant, act: ActuatorLoop, settings: ControlSettings | None = None) -> OlcDof:
    """Stability and attenuation of open-loop compensation, without and with the dead time."""
    st = settings or ControlSettings()
    out = {}
    for key, a in (("0", act.with_dead_time(0.0)), ("tau", act)):
        def loop(s, a=a):
            return olc_loop_response(plant, a, s)

        stable = nyquist_stable(loop, a.dead_time_s)
        lam = None
        if stable:
            lam = relative_attenuation(
                plant, lambda s, a=a, loop=loop: plant.db_response(s) * (1.0 - a.response(s)) / (1.0 + loop(s)), st)
        out[key] = (stable, lam)
    return OlcDof(stable_without_dead_time=out["0"][0], stable=out["tau"][0], relative_attenuation=out["tau"][1],
                  relative_attenuation_without_dead_time=out["0"][1])


CONTROL_TIRES = ("design", "solid", "solid-worn", "pneumatic")
"""Tyres the control design handles (or the path of an MF-Swift ``.tir``): the solid-tyre law,
new or worn, linearised in rolling; pneumatic tyres as rigid rings linearised at the static load;
"design": the design's own (rings for ``kind = "pneumatic"``)."""


def resolve_tire(design: Design, tire: str) -> str:
    """The tyre of the control design for ``tire`` ("design" resolved; a ``.tir`` path checked)."""
    if tire == "design":
        return "pneumatic" if design.wheel_unit.tyre.kind == "pneumatic" else "solid"
    if tire in CONTROL_TIRES:
        return tire
    if str(tire).lower().endswith(".tir"):
        from pathlib import Path

        if not Path(tire).is_file():
            raise ParameterError(f"tyre file {tire!r} not found")
        return str(tire)
    raise ParameterError(f"tire {tire!r}: the control design handles {', '.join(CONTROL_TIRES)} or the path of an "
                         "MF-Swift .tir file")


def design_control(design: Design, *, tire: str = "design", variant: str = "ideal", dead_time_s: float | None = None,
                   settings: ControlSettings | None = None) -> ControlDesign:
    """CLC designed per DoF (gain for the smallest Lambda at phase margin >= 60 deg), OLC
    analysed with and without the dead time, the pre-filtered command bandwidth, the washout.

    Parameters
    ----------
    design : Design
    tire : {"design", "solid", "solid-worn", "pneumatic"} or path of a ``.tir``
        The design's solid-tyre law, new or worn, linearised at the static load in rolling; or
        rigid rings (:data:`CONTROL_TIRES`), whose controllers move the second zero off the origin.
    variant : {"ideal", "robust"}
    dead_time_s : float, s, optional
        Dead time to design for (default: the design's).
    settings : ControlSettings, optional
    """
    t0 = time.perf_counter()
    st = settings or ControlSettings()
    tire = resolve_tire(design, tire)
    if variant not in ("ideal", "robust"):
        raise ParameterError(f"variant {variant!r}: use 'ideal' or 'robust'")
    plant = HexapodPlant.from_design(design, VerticalParams.from_design(design, tire))
    act = ActuatorLoop.from_design(design, dead_time_s)
    ctrls, clc, olc, bw = {}, {}, {}, {}
    for dof in DOFS:
        p = plant.dof(dof)
        if p.damping <= 0.0:
            raise ParameterError("the tyre has no damping: the loop's open-loop poles lie on the imaginary axis; "
                                 "give wheel_unit.tyre.damping_ratio > 0")
        ctrls[dof] = design_gain(p, variant, act, st)
        clc[dof] = _clc_dof(p, ctrls[dof], act, st)
        olc[dof] = olc_dof(p, act, st)
        bw[dof] = command_bandwidth_hz(p, ctrls[dof], act)
    return ControlDesign(
        design=design.name, tire=tire, variant=variant, dead_time_s=act.dead_time_s,
        actuator_position_gain_per_s=act.position_gain_per_s, clc=ClcDofs(**clc), olc=OlcDofs(**olc),
        command_bandwidth_hz=bw["heave"], command_bandwidth_pitch_hz=bw["pitch"], command_bandwidth_roll_hz=bw["roll"],
        washout=Washout(st.washout_frequency_hz, st.washout_damping), elapsed_s=time.perf_counter() - t0,
        controllers=ctrls, plant=plant, actuator=act,
    )


# --------------------------------------------------------------------------------------------
# robustness
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RobustnessDof(Result):
    """Robustness of one DoF's fixed CLC design.

    Attributes
    ----------
    attenuation_db : list of list of float, dB
        20 log10 Lambda on the map ``[damping_factor][frequency_factor]`` (None: unstable).
    dead_time_attenuation_db : list of float, dB
        20 log10 Lambda against ``dead_times_s`` (None: unstable), nominal plant.
    max_stable_frequency_increase : float
        Largest relative natural-frequency increase (e.g. 0.3 = +30 %) on the sweep up to
        which the nominal-damping loop stays stable (the sweep's end if it never fails).
    dead_time_break_even_s : float, s
        Largest dead time on the sweep up to which control still beats no control
        (Lambda < 1 and stable from 0 s on).
    """

    attenuation_db: list
    dead_time_attenuation_db: list
    max_stable_frequency_increase: float
    dead_time_break_even_s: float


@dataclass(frozen=True)
class Robustness(Result):
    """``wmds control robustness``: maps of Lambda (dB) for a fixed design.

    Attributes
    ----------
    design, tire, variant : str
    dead_time_s : float, s
        Dead time the controllers were designed for.
    frequency_factors, damping_factors : list of float
        Natural-frequency and damping-ratio factors of the plant (1 = nominal).
    dead_times_s : list of float, s
    heave, pitch, roll : RobustnessDof
    elapsed_s : float, s
    """

    design: str
    tire: str
    variant: str
    dead_time_s: float
    frequency_factors: list
    damping_factors: list
    dead_times_s: list
    heave: RobustnessDof
    pitch: RobustnessDof
    roll: RobustnessDof
    elapsed_s: float


def robustness(design: Design, *, tire: str = "design", variant: str = "robust", dead_time_s: float | None = None,
               frequency_factors=None, damping_factors=None, dead_times_s=None,
               settings: ControlSettings | None = None) -> Robustness:
    """Lambda (dB) of the fixed CLC design when the plant's natural frequency and damping drift
    (tyre wear: the worn solid tyre is stiffer) and against the dead time.

    Defaults: frequency factors 0.8 ... 2.0, damping factors 0.25 ... 2, dead times 0 ... 60 ms.
    """
    t0 = time.perf_counter()
    st = settings or ControlSettings()
    ff = np.round(np.linspace(0.8, 2.0, 25), 6) if frequency_factors is None else np.asarray(frequency_factors, float)
    df = np.round(np.linspace(0.25, 2.0, 8), 6) if damping_factors is None else np.asarray(damping_factors, float)
    dts = np.round(np.linspace(0.0, 0.06, 13), 6) if dead_times_s is None else np.asarray(dead_times_s, float)
    for name, v in (("frequency_factors", ff), ("damping_factors", df)):
        if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)) or np.any(v <= 0):
            raise ParameterError(f"{name}: give positive factors")
    if dts.ndim != 1 or dts.size == 0 or np.any(dts < 0) or np.any(dts > 1) or np.any(np.diff(dts) <= 0):
        raise ParameterError("dead_times_s: give increasing dead times in [0, 1] s")
    des = design_control(design, tire=tire, variant=variant, dead_time_s=dead_time_s, settings=st)
    act = des.actuator
    per = {}
    for dof in DOFS:
        p, ctrl = des.plant.dof(dof), des.controllers[dof]

        def lam_db(plant, a):
            lam, _, stable = _evaluate(plant, ctrl, a, st)
            return 20.0 * math.log10(lam) if stable else None

        grid = [[lam_db(p.deviated(fk, dk), act) for fk in ff] for dk in df]
        j_nom = int(np.argmin(np.abs(df - 1.0)))
        up = [fk for fk in ff if fk >= 1.0]
        ok = [grid[j_nom][list(ff).index(fk)] is not None for fk in up]
        first_bad = next((i for i, v in enumerate(ok) if not v), None)
        f_max = up[-1] if first_bad is None else (up[first_bad - 1] if first_bad > 0 else 1.0)
        dt_curve = [lam_db(p, act.with_dead_time(float(t))) for t in dts]
        good = [v is not None and v < 0.0 for v in dt_curve]
        k_bad = next((i for i, v in enumerate(good) if not v), None)
        be = float(dts[-1] if k_bad is None else (dts[k_bad - 1] if k_bad > 0 else 0.0))
        per[dof] = RobustnessDof(attenuation_db=grid, dead_time_attenuation_db=dt_curve,
                                 max_stable_frequency_increase=float(f_max - 1.0), dead_time_break_even_s=be)
    return Robustness(design=design.name, tire=tire, variant=variant, dead_time_s=act.dead_time_s,
                      frequency_factors=ff.tolist(), damping_factors=df.tolist(), dead_times_s=dts.tolist(),
                      elapsed_s=time.perf_counter() - t0, **per)
