"""Planar platform dynamics in closed loop with the motion controller (04-platform.md).

:class:`PlatformModel` (a stepped model, contract of ``wmds._model``) runs the whole chain at a
fixed step (1 kHz by default): the motion controller turns the MCA reference into a demanded
acceleration, distributes it over the wheels, steers them and commands the drive torques; the
wheel units (steering drive :class:`SteeringDrive`, wheel drive :class:`WheelDrive` with torque lag
and envelope, wheel spin), the transient Magic Formula tyres and the planar rigid body answer. The
step itself is the numba kernel ``_kernels.platform_step``; this module packs its parameters,
builds the reference rows (:func:`build_reference`), and wraps the output as named channels
(:class:`PlatformResult`). :func:`simulate_platform` is the one-call shortcut; :func:`reference_step`
is a plain-Python version of the step for the tests. See docs/platform-dynamics.md for the
equations.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._geometry import load_balance_matrix
from wmds._model import ModelState, one_sample, run_times, step_time
from wmds._signals import Signals
from wmds._validate import signal
from wmds.design import G, Design
from wmds.platform._control import (
    blend_steering_line,
    distribute_forces,
    kinematic_steering,
    quasi_static_wheel_loads,
    wheel_frame_forces,
    wheel_velocities,
)
from wmds.platform._drives import SteeringDrive, WheelDrive
from wmds.platform._kernels import (
    CHANNELS,
    DRIVE,
    OUT,
    PAR,
    REF,
    STATE,
    STEER,
    WHEEL,
    WHEEL_OUT,
    distributed_force,
    platform_run,
    qs_loads,
    steering_torque,
)
from wmds.tyre import MagicFormula, VerticalCharacteristic, mf52_all, mf52_eval, relaxed_slip_step


@dataclass(frozen=True)
class PlatformParams:
    """Parameters of the closed loop that the design does not hold; all **[chosen]**.

    The drives' own parameters (steering drive tuning, wheel inertia, torque lag) are in the
    design (``wheel_unit.steering``, ``wheel_unit.drive``; :class:`SteeringDrive`,
    :class:`WheelDrive`).

    Attributes
    ----------
    k_v_1ps, k_p_1ps2 : float
        Velocity and position feedback on the MCA reference (E): a_dem = a_ff + k_v (v_ref - v)
        + k_p (p_ref - p) [chosen 4 1/s, 4 1/s^2: critically damped, 2 rad/s].
    k_r_1ps, k_psi_1ps2 : float
        Yaw-rate and yaw feedback [chosen 8 1/s, 16 1/s^2: critically damped, 4 rad/s].
    v_blend_mps : float, m/s
        Below this contact-point speed the wheel is steered towards its share of the
        feed-forward demand (MCA command and washout, without the feedback terms) instead of its
        velocity (linear blend of the two lines as axial data, ``blend_steering_line``)
        [chosen 0.1].
    f_blend_n : float, N
        Feed-forward wheel forces below this magnitude steer with a proportionally smaller
        weight [chosen 100: the 20-min parcours at s = 0.7 gives a perceived-tracking r.m.s. of
        0.14, 0.13, 0.12 m/s^2 for 10, 50, 100 N; steering towards the total demand, feedback
        included, made the wheels hunt while creeping (0.5 m/s^2)].
    steer_full_rate_accel_mps2 : float, m/s^2
        Below v_blend the kinematic steering target moves at most at c times the steering rate
        limit, with the certainty c of ``blend_steering_line`` computed with f_full = m a / 3
        for this a (c = 1 when rolling faster than v_blend or when the wheel's feed-forward
        force reaches f_full: then the target may jump as before). A small demand (washout
        creeping at 0.1 m/s^2: c = 0.1) is followed slowly, and where the velocity line and the
        force line are perpendicular with equal weights (the blend's direction is ill-defined
        there and would swing by 90 deg within a few ms) the target hardly moves. 0 switches
        the limit off [chosen 1.0: the smallest step of the latency campaign, so real steps
        re-orient the wheels as fast as before; the urban hour's perceived tracking does not
        get worse (docs/platform-dynamics.md, "Standstill and creeping")].
    carcass_damping_time_s : float, s
        Kelvin-Voigt damping of the contact-patch deflections: the slips fed to the Magic
        Formula are (u + tau du/dt)/sigma_x and -(v + tau dv/dt)/sigma_y [chosen 2 ms, damping
        ratio about 0.15 of the wheel-spin/tread mode]; steady state unaffected.
    kappa_max, alpha_max_rad, sigma_min_m : float
        Transient-slip bounds as in ``RelaxedSlip`` [chosen 1.0, pi/3, 1e-4 m].
    v_roll_smooth_mps : float, m/s
        The driving-resistance torque (design ``powertrain.resistance_k0_mps2``/``k1``: F_R =
        m (k0 + k1 v), each wheel its load share at its rolling speed omega R_e) takes the sign
        of the wheel speed, smoothed linearly below this rolling speed [chosen 0.1]. It replaces
        the Magic Formula's rolling-resistance moment My, which the identified F_R contains.
    slip_ff_iterations : int
        Enhanced controller: iterations of the slip-angle feed-forward with the linearised tyre
        (0 = basic controller) [chosen 3].
    slip_ff_alpha_max_rad : float, rad
        Cap of the feed-forward slip angle [chosen 0.2, below the peak at about 0.27].
    bore_radius_m : float or None, m
        Effective radius of the contact patch for the bore torque at standstill, M_bore =
        (2/3) mu F_z r_b [chosen None: sqrt(A/pi) with A = width x 2 sqrt(2 R0 F_z,static/c_z)].
    bore_rate0_radps : float, rad/s
        Regularisation of the bore friction (M = M_max q/sqrt(1+q^2), q = rate/rate0) [chosen 0.5].
    bore_v_fade_mps : float, m/s
        The bore torque fades linearly to zero at this rolling speed [chosen 0.5].
    aligning_moment : bool
        Whether the tyre aligning moment acts on the steering axis [chosen True].
    coast : bool
        Drive torques forced to zero (coasting tests) [chosen False].
    steer_reference_weight : float
        The kinematic steering aligns each wheel with the contact-point velocity of
        (1 - q) v_measured + q v_reference (and the same blend of yaw rates) [chosen q = 1: the
        reference, which the feedback keeps the platform close to; with q = 0 (measured
        velocity) the wheels' own lateral forces feed back into their steering targets and the
        loop hunts at speeds below about 0.5 m/s].
    """

    k_v_1ps: float = 4.0
    k_p_1ps2: float = 4.0
    k_r_1ps: float = 8.0
    k_psi_1ps2: float = 16.0
    v_blend_mps: float = 0.1
    f_blend_n: float = 100.0
    steer_full_rate_accel_mps2: float = 1.0
    carcass_damping_time_s: float = 0.002
    kappa_max: float = 1.0
    alpha_max_rad: float = math.pi / 3
    sigma_min_m: float = 1e-4
    v_roll_smooth_mps: float = 0.1
    slip_ff_iterations: int = 3
    slip_ff_alpha_max_rad: float = 0.2
    bore_radius_m: float | None = None
    bore_rate0_radps: float = 0.5
    bore_v_fade_mps: float = 0.5
    aligning_moment: bool = True
    steer_reference_weight: float = 1.0
    coast: bool = False

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if value is None or isinstance(value, bool):
                continue
            if not (math.isfinite(value) and value >= 0.0):
                raise ParameterError(f"PlatformParams.{name} must be finite and >= 0, got {value!r}")
        if self.steer_reference_weight > 1.0:
            raise ParameterError("PlatformParams.steer_reference_weight must be within 0 ... 1")
        for name in ("v_blend_mps", "f_blend_n", "kappa_max", "alpha_max_rad",
                     "sigma_min_m", "v_roll_smooth_mps", "bore_rate0_radps", "bore_v_fade_mps"):
            if getattr(self, name) <= 0.0:
                raise ParameterError(f"PlatformParams.{name} must be positive")
        if self.alpha_max_rad >= math.pi / 2:
            raise ParameterError("PlatformParams.alpha_max_rad must be below pi/2")


REFERENCE_INPUTS = ("a_cmd_x_mps2", "a_cmd_y_mps2", "a_washout_x_mps2", "a_washout_y_mps2", "psi_rad",
                    "v_x_mps", "v_y_mps", "x_m", "y_m")
"""Input channels of the platform (an MCA result's): ``a_cmd_*`` (P, required), the rest optional."""

INITIAL_KEYS = ("x_m", "y_m", "psi_rad", "v_x_mps", "v_y_mps", "yaw_rate_radps")
"""Keys of ``initial`` in :func:`simulate_platform`: pose and velocity (E), yaw rate."""


@dataclass(frozen=True, eq=False)
class PlatformState(ModelState):
    """State of :class:`PlatformModel`: body pose and velocity (E) ``x_m, y_m, psi_rad, v_x_mps,
    v_y_mps, yaw_rate_radps``, last acceleration (P) ``a_x_mps2, a_y_mps2, yaw_acc_radps2``, the
    reference's last sample ``ref_*``, and per wheel (one value each) ``delta_rad,
    delta_rate_radps, omega_radps, torque_nm``, the contact-patch deflections ``u_m, v_m``, the
    tyre's ``sigma_x_m, sigma_y_m, re_m, kya_npr, mux``, ``resist_nm`` and ``delta_kin_rad``."""

    LAYOUT = STATE


@dataclass(frozen=True, eq=False)
class PlatformResult(Signals):
    """Output of :meth:`PlatformModel.simulate` / :func:`simulate_platform`: named channels and a summary.

    Attributes
    ----------
    t_s : ndarray, s
    channels : dict of str to ndarray
        :data:`PLATFORM_CHANNELS`: pose ``x_m, y_m, psi_rad``, velocity ``v_x_mps, v_y_mps`` and
        acceleration ``a_e_x_mps2, a_e_y_mps2`` in E; velocity ``v_p_x_mps, v_p_y_mps`` and
        acceleration ``a_x_mps2, a_y_mps2`` in P; ``yaw_rate_radps, yaw_acc_radps2``; the
        specific force at the driver's head in P ``f_head_x_mps2, f_head_y_mps2`` (without
        hexapod tilt; vertical component g); the demand ``a_dem_x_mps2, a_dem_y_mps2`` (P),
        ``yaw_acc_dem_radps2``; flags ``beyond_friction`` (the demand needs more than mu F_z at
        some wheel) and ``lift_off`` (a wheel load <= 0); per wheel i = 1..3: load ``fz{i}_n``,
        tyre forces ``fx{i}_n, fy{i}_n`` and aligning moment ``mz{i}_nm`` (W_i), transient slips
        ``kappa{i}, alpha{i}_rad``, steering ``delta{i}_rad, delta_rate{i}_radps,
        delta_ref{i}_rad, steer_torque{i}_nm``, wheel speed ``omega{i}_radps``, drive torque at
        the wheel ``torque{i}_nm`` (actual) and ``torque_cmd{i}_nm``, friction utilisation
        ``mu_use{i}`` (actual |F|/(mu F_z)), ``mu_dem{i}`` (of the distributed demand) and the
        driving-resistance torque on the wheel ``resist{i}_nm`` (negative when rolling forwards).
        The drive torque is capped by the motor's peak power and by the accumulator's share
        (:func:`accumulator_wheel_power_limit_w`).
    summary : dict
        ``steps``, ``dt_s``, ``beyond_friction_steps``, ``lift_off_steps``, ``max_mu_use``,
        ``max_position_error_m``, ``wheel_inertia_kgm2`` (the drive's, :class:`WheelDrive`).
    state : PlatformState
        The state after the last step (resuming from it equals one pass).
    """

    summary: dict
    state: PlatformState | None = field(default=None, repr=False)


@dataclass(frozen=True)
class PlatformModel:
    """The platform with its wheel units, tyres and motion controller as a stepped model.

    Attributes
    ----------
    design : Design
    tyre : MagicFormula
    params : PlatformParams
        The [chosen] controller and model parameters.
    steering : SteeringDrive
    drive : WheelDrive
    """

    design: Design
    tyre: MagicFormula
    params: PlatformParams
    steering: SteeringDrive
    drive: WheelDrive

    @classmethod
    def from_design(cls, design: Design, *, tyre: MagicFormula | None = None,
                    params: PlatformParams | None = None) -> PlatformModel:
        """The design's platform. ``tyre`` defaults to ``MagicFormula.for_tyre(design.wheel_unit.tyre)``
        (the MORPHEUS solid-tyre estimate adapted to the design's radius, friction and stiffness,
        [chosen]); ``params`` to ``PlatformParams()``.

        Raises
        ------
        DesignError
            If the design leaves the drives no power (:func:`accumulator_wheel_power_limit_w`).
        """
        return cls(design, tyre or MagicFormula.for_tyre(design.wheel_unit.tyre), params or PlatformParams(),
                   SteeringDrive.from_design(design), WheelDrive.from_design(design))

    # ------------------------------------------------------------------ arrays
    def parameter_array(self, dt_s: float) -> NDArray[np.float64]:
        """The kernel's parameters at the step ``dt_s`` (layout ``_kernels.PAR``)."""
        d, p = self.design, self.params
        pl, wu = d.platform, d.wheel_unit
        w = pl.wheel_positions_m()
        rad = np.hypot(w[:, 0], w[:, 1])
        hx, hy, _ = d.cockpit.head_position_m
        return PAR.pack(
            mass_kg=pl.mass_kg, yaw_inertia_kgm2=pl.inertia_yaw_kgm2, cog_height_m=pl.cog_height_m, g_mps2=G,
            wheel_x_m=w[:, 0], wheel_y_m=w[:, 1], tangent_x=-w[:, 1] / rad, tangent_y=w[:, 0] / rad,
            radius_sum_m=rad.sum(), load_inverse=np.linalg.inv(load_balance_matrix(w)).ravel(),
            steering=self.steering.parameter_array(dt_s), drive=self.drive.parameter_array(),
            k_v_1ps=p.k_v_1ps, k_p_1ps2=p.k_p_1ps2, k_r_1ps=p.k_r_1ps, k_psi_1ps2=p.k_psi_1ps2,
            v_blend_mps=p.v_blend_mps, f_blend_n=p.f_blend_n, carcass_damping_time_s=p.carcass_damping_time_s,
            kappa_max=p.kappa_max, tan_alpha_max=math.tan(p.alpha_max_rad), sigma_min_m=p.sigma_min_m,
            mu_peak=wu.tyre.peak_friction, v_roll_smooth_mps=p.v_roll_smooth_mps,
            slip_ff_iterations=p.slip_ff_iterations, slip_ff_alpha_max_rad=p.slip_ff_alpha_max_rad,
            head_x_m=hx, head_y_m=hy, bore_radius_m=self.bore_radius_m, bore_rate0_radps=p.bore_rate0_radps,
            bore_v_fade_mps=p.bore_v_fade_mps, aligning_on=1.0 if p.aligning_moment else 0.0,
            steer_reference_weight=p.steer_reference_weight, wheels_per_unit=wu.tyre.wheels_per_unit,
            resist_k0_mps2=d.powertrain.resistance_k0_mps2, resist_k1_per_s=d.powertrain.resistance_k1_per_s,
            drive_on=0.0 if p.coast else 1.0, steer_full_rate_force_n=pl.mass_kg * p.steer_full_rate_accel_mps2 / 3.0,
        )

    def tyre_array(self) -> NDArray[np.float64]:
        """The Magic Formula parameter array of the tyre."""
        return np.ascontiguousarray(self.tyre.as_array())

    @property
    def bore_radius_m(self) -> float:
        """Effective contact-patch radius of the bore torque, m: ``params.bore_radius_m``, or
        sqrt(A/pi) with A = width x 2 sqrt(2 R0 F_z,static / c_z) [chosen]."""
        if self.params.bore_radius_m is not None:
            return float(self.params.bore_radius_m)
        pl, tyre = self.design.platform, self.design.wheel_unit.tyre
        fz0 = pl.mass_kg * G / 3.0 / tyre.wheels_per_unit
        cz = tyre.vertical_stiffness_datasheet_npm or VerticalCharacteristic.of(tyre).stiffness_npm(fz0)
        length = 2.0 * math.sqrt(2.0 * tyre.radius_m * fz0 / cz)
        return math.sqrt(length * tyre.width_m / math.pi)

    # ------------------------------------------------------------------ the contract
    def start(self, dt_s: float, reference: Mapping[str, ArrayLike], initial: Mapping[str, float] | None = None,
              steering_rad: ArrayLike | None = None) -> PlatformState:
        """:meth:`initial_state` at ``initial`` (pose and velocity, :data:`INITIAL_KEYS`) with the wheels
        along their share of the reference's first feed-forward demand (unless ``steering_rad``)."""
        ini = {k: float(v) for k, v in (initial or {}).items()}
        unknown = set(ini) - set(INITIAL_KEYS)
        if unknown:
            raise ParameterError(f"initial: unknown keys {sorted(unknown)}; allowed: {', '.join(INITIAL_KEYS)}")
        if "a_cmd_x_mps2" not in reference or "a_cmd_y_mps2" not in reference:
            raise ParameterError("reference needs a_cmd_x_mps2 and a_cmd_y_mps2 (platform frame, m/s^2)")
        head = {k: np.atleast_1d(np.asarray(reference[k], float))[:1] for k in REFERENCE_INPUTS if k in reference}
        first, _ = build_reference(np.zeros(1), dt_s, head, {k: ini.get(k[4:], 0.0) for k in _MEMORY})
        row = first[0]
        psi0 = ini.get("psi_rad", 0.0)
        c0, s0 = math.cos(psi0), math.sin(psi0)
        demand = (c0 * row[REF.a_ff_x_mps2] + s0 * row[REF.a_ff_y_mps2],
                  -s0 * row[REF.a_ff_x_mps2] + c0 * row[REF.a_ff_y_mps2])
        return self.initial_state(**ini, steering_rad=steering_rad, demand_mps2=demand,
                                  yaw_acc_demand_radps2=row[REF.yaw_acc_radps2])

    def initial_state(self, *, x_m: float = 0.0, y_m: float = 0.0, psi_rad: float = 0.0, v_x_mps: float = 0.0,
                      v_y_mps: float = 0.0, yaw_rate_radps: float = 0.0, steering_rad: ArrayLike | None = None,
                      demand_mps2: tuple[float, float] = (0.0, 0.0), yaw_acc_demand_radps2: float = 0.0) -> PlatformState:
        """Given pose and velocity (E), wheels rolling freely at their contact-point speeds, no tyre
        deflection, the reference starting where the platform is.

        ``steering_rad`` (one angle or three): the wheels' headings (and kinematic targets). Default:
        each wheel along its contact-point velocity, or at rest along its share of the demand
        ``demand_mps2`` (P) and ``yaw_acc_demand_radps2`` (zero demand: heading 0).
        """
        par = self.parameter_array(1e-3)
        tp = self.tyre_array()
        vals = STATE.empty()
        for name, v in (("x_m", x_m), ("y_m", y_m), ("psi_rad", psi_rad), ("v_x_mps", v_x_mps),
                        ("v_y_mps", v_y_mps), ("yaw_rate_radps", yaw_rate_radps)):
            vals[getattr(STATE, name)] = float(v)
            if name != "yaw_rate_radps":
                vals[getattr(STATE, "ref_" + name)] = float(v)
        vals[STATE.ref_yaw_rate_radps] = float(yaw_rate_radps)
        c, s = math.cos(psi_rad), math.sin(psi_rad)
        vpx, vpy = c * v_x_mps + s * v_y_mps, -s * v_x_mps + c * v_y_mps
        if steering_rad is None:
            delta = np.empty(3)
            for i in range(3):
                wx, wy = par[PAR.wheel_x_m + i], par[PAR.wheel_y_m + i]
                cvx, cvy = vpx - yaw_rate_radps * wy, vpy + yaw_rate_radps * wx
                if math.hypot(cvx, cvy) > 0.0:
                    delta[i] = math.atan2(cvy, cvx)
                else:
                    fx, fy, _ = distributed_force(par, demand_mps2[0], demand_mps2[1], yaw_acc_demand_radps2, i)
                    delta[i] = math.atan2(fy, fx) if (fx or fy) else 0.0
        else:
            delta = np.broadcast_to(np.asarray(steering_rad, float), (3,))
        nw = par[PAR.wheels_per_unit]
        for i in range(3):
            w = STATE.wheels + WHEEL.size * i
            fz = qs_loads(par, 0.0, 0.0, i)
            res = mf52_all(tp, fz / nw, 0.0, 0.0, 0.0, 0.0)
            wx, wy = par[PAR.wheel_x_m + i], par[PAR.wheel_y_m + i]
            cvx, cvy = vpx - yaw_rate_radps * wy, vpy + yaw_rate_radps * wx
            vals[w + WHEEL.delta_rad] = delta[i]
            vals[w + WHEEL.delta_kin_rad] = delta[i]
            vals[w + WHEEL.omega_radps] = (math.cos(delta[i]) * cvx + math.sin(delta[i]) * cvy) / res[9]
            vals[w + WHEEL.sigma_x_m], vals[w + WHEEL.sigma_y_m] = res[7], res[8]
            vals[w + WHEEL.re_m], vals[w + WHEEL.kya_npr], vals[w + WHEEL.mux] = res[9], nw * res[6], res[10]
        if not np.all(np.isfinite(vals)):
            raise ParameterError("initial_state: pose, velocity and steering angles must be finite")
        return PlatformState(vals)

    def step(self, state: PlatformState, inputs: Mapping[str, ArrayLike], dt_s: float) -> PlatformResult:
        """One step of ``dt_s`` after ``state`` with one reference sample (``inputs``: scalars)."""
        return self.simulate(step_time(state, dt_s), one_sample(inputs, REFERENCE_INPUTS), state, dt_s=dt_s)

    def simulate(self, t_s: ArrayLike, inputs: Mapping[str, ArrayLike], state: PlatformState | None = None, *,
                 record_every: int = 1, dt_s: float | None = None) -> PlatformResult:
        """Follow the MCA reference ``inputs`` (:data:`REFERENCE_INPUTS`; an MCA result will do) at the
        step of ``t_s``: one step per sample, ending at ``t_s[k]``.

        Parameters
        ----------
        t_s : ndarray, s
        inputs : mapping of str to ndarray
            ``a_cmd_x_mps2, a_cmd_y_mps2`` (P of the reference, required), optional
            ``a_washout_x_mps2, a_washout_y_mps2, v_x_mps, v_y_mps, x_m, y_m`` (E) and ``psi_rad``;
            see :func:`build_reference`.
        state : PlatformState, optional
            Default: :meth:`initial_state` at rest at the origin, the wheels along their share of the
            first demand.
        record_every : int
            Keep every n-th step (counted from the initial state, so chunks keep the same rows).

        Returns
        -------
        PlatformResult
        """
        record_every = int(record_every)
        if record_every < 1:
            raise ParameterError("record_every must be >= 1")
        t, dt = run_times(t_s, state, dt_s)
        if state is None:
            state = self.start(dt, inputs)
        memory = {k: state[k] for k in _MEMORY}
        ref, memory_after = build_reference(t, dt, inputs, memory)
        par = self.parameter_array(dt)
        st = state.writable()
        n = ref.shape[0]
        k0 = (record_every - 1 - state.steps) % record_every  # first recorded step of this chunk
        out = np.empty((len(range(k0, n, record_every)), OUT.size))
        platform_run(par, self.tyre_array(), st, ref, dt, record_every, state.steps, out)
        for k, v in memory_after.items():
            st[getattr(STATE, k)] = v
        ch = {name: out[:, j] for j, name in enumerate(CHANNELS)}
        keep = ref[k0 + 1::record_every]  # reference state at the recorded instants
        m = min(len(keep), out.shape[0])
        err = np.hypot(ch["x_m"][:m] - keep[:m, REF.x_m], ch["y_m"][:m] - keep[:m, REF.y_m])
        mu = np.column_stack([ch[f"mu_use{i}"] for i in (1, 2, 3)])
        summary = {
            "steps": n, "dt_s": dt,
            "beyond_friction_steps": int(np.count_nonzero(ch["beyond_friction"])) * record_every,
            "lift_off_steps": int(np.count_nonzero(ch["lift_off"])) * record_every,
            "max_mu_use": float(mu.max()) if mu.size else 0.0,
            "max_position_error_m": float(err.max()) if err.size else 0.0,
            "wheel_inertia_kgm2": float(self.drive.inertia_kgm2),
        }
        return PlatformResult(t[k0::record_every], ch, summary, state.after(st, t[-1], dt, n))


_MEMORY = ("ref_x_m", "ref_y_m", "ref_v_x_mps", "ref_v_y_mps", "ref_psi_rad", "ref_yaw_rate_radps")


def build_reference(t_s: ArrayLike, dt_s: float, reference: Mapping[str, ArrayLike],
                    memory: Mapping[str, float]) -> tuple[NDArray[np.float64], dict[str, float]]:
    """Kernel reference rows (n, REF.size) from MCA-style channels; returns ``(ref, memory)``.

    ``reference`` holds ``a_cmd_x_mps2``, ``a_cmd_y_mps2`` (platform frame P of the reference,
    required) and optionally ``a_washout_x_mps2``, ``a_washout_y_mps2`` (E), ``psi_rad``,
    ``v_x_mps``, ``v_y_mps``, ``x_m``, ``y_m`` (E) — the channels of ``ideal_mca``'s result.
    Row k (step from t_{k-1} to t_k): feed-forward a_ff = R(psi_ref,k-1) a_cmd,k + a_wo,k, the
    reference state at t_{k-1}, yaw rate and yaw acceleration of the reference by backward
    differences. Missing velocities/positions are integrated from a_ff like the MCA does
    (semi-implicit Euler). ``memory`` is the reference's state before the first sample
    (``ref_x_m, ref_y_m, ref_v_x_mps, ref_v_y_mps, ref_psi_rad, ref_yaw_rate_radps``); the returned
    one is after the last, so consecutive chunks build the rows of one pass.
    """
    t = np.asarray(t_s, float)
    n = t.size
    dt = float(dt_s)

    def chan(name, default=None):
        if name not in reference:
            return None if default is None else np.full(n, float(default))
        return signal(reference[name], name=f"reference {name!r}", n=n)

    ax, ay = chan("a_cmd_x_mps2"), chan("a_cmd_y_mps2")
    if ax is None or ay is None:
        raise ParameterError("reference needs a_cmd_x_mps2 and a_cmd_y_mps2 (platform frame, m/s^2)")
    x0, y0, vx0, vy0 = (float(memory[k]) for k in ("ref_x_m", "ref_y_m", "ref_v_x_mps", "ref_v_y_mps"))
    psi0, r0 = float(memory["ref_psi_rad"]), float(memory["ref_yaw_rate_radps"])
    wox, woy = chan("a_washout_x_mps2", 0.0), chan("a_washout_y_mps2", 0.0)
    psi = chan("psi_rad", psi0)
    psi_prev = np.concatenate([[psi0], psi[:-1]])
    r = np.diff(np.concatenate([[psi0], psi])) / dt
    rdot = np.diff(np.concatenate([[r0], r])) / dt
    c, s = np.cos(psi_prev), np.sin(psi_prev)
    affx = c * ax - s * ay + wox
    affy = s * ax + c * ay + woy

    def integrate(start, rate):  # v_k = v_{k-1} + a_k dt, sequentially (chunks add up exactly)
        return np.add.accumulate(np.concatenate([[start], rate * dt]))[1:]

    vx, vy = chan("v_x_mps"), chan("v_y_mps")
    if vx is None or vy is None:
        vx, vy = integrate(vx0, affx), integrate(vy0, affy)
    px, py = chan("x_m"), chan("y_m")
    if px is None or py is None:
        px, py = integrate(x0, vx), integrate(y0, vy)
    ref = np.empty((n, REF.size))
    ref[:, REF.a_ff_x_mps2], ref[:, REF.a_ff_y_mps2] = affx, affy
    ref[:, REF.v_x_mps] = np.concatenate([[vx0], vx[:-1]])
    ref[:, REF.v_y_mps] = np.concatenate([[vy0], vy[:-1]])
    ref[:, REF.x_m] = np.concatenate([[x0], px[:-1]])
    ref[:, REF.y_m] = np.concatenate([[y0], py[:-1]])
    ref[:, REF.psi_rad] = psi_prev
    ref[:, REF.yaw_rate_radps] = r
    ref[:, REF.yaw_acc_radps2] = rdot
    after = {"ref_x_m": float(px[-1]), "ref_y_m": float(py[-1]), "ref_v_x_mps": float(vx[-1]),
             "ref_v_y_mps": float(vy[-1]), "ref_psi_rad": float(psi[-1]), "ref_yaw_rate_radps": float(r[-1])}
    return ref, after


def simulate_platform(
    design: Design,
    t_s: ArrayLike,
    reference: Mapping[str, ArrayLike],
    *,
    tyre: MagicFormula | None = None,
    params: PlatformParams | None = None,
    initial: Mapping[str, float] | None = None,
    initial_steering_rad: ArrayLike | None = None,
    record_every: int = 1,
) -> PlatformResult:
    """Simulate the platform following an MCA reference, at the time step of ``t_s``.

    The shortcut of ``PlatformModel.from_design(design, tyre=..., params=...).simulate(t_s,
    reference, model.initial_state(...))``.

    Parameters
    ----------
    design : Design
    t_s : ndarray, s
        Uniform time vector (1 ms for 1 kHz); the platform starts one step before ``t_s[0]`` at the
        reference's initial state (at rest at the origin for an MCA result).
    reference : mapping of str to ndarray
        ``ideal_mca``'s result (or a dict): ``a_cmd_x_mps2, a_cmd_y_mps2`` (P, required),
        optional ``a_washout_x_mps2, a_washout_y_mps2, v_x_mps, v_y_mps, x_m, y_m`` (E) and
        ``psi_rad``; see :func:`build_reference`.
    tyre : MagicFormula, optional
        Default ``MagicFormula.for_tyre(design.wheel_unit.tyre)``: the MORPHEUS solid-tyre
        estimate adapted to the design's radius, width, friction and stiffness ([chosen]).
    params : PlatformParams, optional
        The [chosen] controller and model parameters.
    initial : mapping, optional
        Initial state of platform and reference (default at rest at the origin): any of
        ``x_m, y_m, psi_rad, v_x_mps, v_y_mps`` (E) and ``yaw_rate_radps``.
    initial_steering_rad : float or array (3,), rad, optional
        Default: every wheel aligned with its initial contact-point velocity, or at rest with
        its first wanted force.
    record_every : int
        Keep every n-th step in the output (long runs).

    Returns
    -------
    PlatformResult
    """
    model = PlatformModel.from_design(design, tyre=tyre, params=params)
    t, dt = run_times(t_s, None)
    state = model.start(dt, reference, initial, initial_steering_rad)
    return model.simulate(t, reference, state, record_every=record_every)


# ----------------------------------------------------------------------------- test reference
def reference_step(par, tp, st, ref, dt):
    """Plain-Python/numpy version of ``_kernels.platform_step`` (slow; for the tests).

    Uses the numpy motion-control functions of ``_control`` (loads, force distribution, contact
    velocities, kinematic steering, wheel-frame forces) and writes the dynamics out again, reading
    the arrays through the same layouts. Returns ``(new_state, out_row)``.
    """
    P, S, Wl, O, Wo = PAR, STATE, WHEEL, OUT, WHEEL_OUT
    st = np.array(st, float)
    out = np.zeros(O.size)
    w = np.column_stack([par[P.block("wheel_x_m")], par[P.block("wheel_y_m")]])
    m, jz, h = par[P.mass_kg], par[P.yaw_inertia_kgm2], par[P.cog_height_m]
    sp, dp = PAR.steering, PAR.drive
    psi, r = st[S.psi_rad], st[S.yaw_rate_radps]
    rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    pos, vel = st[[S.x_m, S.y_m]], st[[S.v_x_mps, S.v_y_mps]]
    a_ff_e = ref[[REF.a_ff_x_mps2, REF.a_ff_y_mps2]]
    a_dem_e = a_ff_e + par[P.k_v_1ps] * (ref[[REF.v_x_mps, REF.v_y_mps]] - vel) + par[P.k_p_1ps2] * (
        ref[[REF.x_m, REF.y_m]] - pos)
    rdd = (ref[REF.yaw_acc_radps2] + par[P.k_r_1ps] * (ref[REF.yaw_rate_radps] - r)
           + par[P.k_psi_1ps2] * (ref[REF.psi_rad] - psi))
    a_dem = rot.T @ a_dem_e
    vp = rot.T @ vel
    mu_peak, g = par[P.mu_peak], par[P.g_mps2]
    dist = distribute_forces(w, m, jz, h, a_dem[0], a_dem[1], rdd, peak_friction=mu_peak, g=g)
    a_ff = rot.T @ a_ff_e  # feed-forward demand in P: the steering direction at standstill
    dist_ff = distribute_forces(w, m, jz, h, a_ff[0], a_ff[1], ref[REF.yaw_acc_radps2], peak_friction=mu_peak, g=g)
    fz_all = quasi_static_wheel_loads(w, m, h, st[S.a_x_mps2], st[S.a_y_mps2], g=g)
    cv_all = wheel_velocities(w, vp[0], vp[1], r)
    q = par[P.steer_reference_weight]
    vref_p = rot.T @ ref[[REF.v_x_mps, REF.v_y_mps]]
    kv_all = (1 - q) * cv_all + q * wheel_velocities(w, vref_p[0], vref_p[1], ref[REF.yaw_rate_radps])
    b = S.wheels + Wl.size * np.arange(3)
    delta = st[b + Wl.delta_rad]
    fw_dem = wheel_frame_forces(dist.forces_n, delta)
    fsum = np.zeros(2)
    msum = 0.0
    react = 0.0
    unit_torque = np.zeros(3)
    for i in range(3):
        bi = b[i]
        fd = dist.forces_n[i]
        cv = kv_all[i]
        spd = float(np.hypot(*cv))
        wv = min(spd / par[P.v_blend_mps], 1.0)
        d, cert = blend_steering_line(cv, dist_ff.forces_n[i], par[P.v_blend_mps], par[P.f_blend_n],
                                      par[P.steer_full_rate_force_n])
        dkin = st[bi + Wl.delta_kin_rad]
        dref, dsign = kinematic_steering(d, dkin)
        dref, dsign = float(dref), float(dsign)
        if cert < 1.0:  # the target moves at most at cert times the steering rate limit
            lim = float(cert) * par[sp + STEER.rate_max_radps] * dt
            dref = float(np.clip(dref, dkin - lim, dkin + lim))
        st[bi + Wl.delta_kin_rad] = dref
        kya = st[bi + Wl.kya_npr]
        if par[P.slip_ff_iterations] > 0 and wv > 0 and kya < 0:
            kin = dref
            dsign = 1.0 if math.cos(kin) * cv[0] + math.sin(kin) * cv[1] >= 0.0 else -1.0
            for _ in range(int(par[P.slip_ff_iterations])):
                fyw = float(wheel_frame_forces(fd, dref)[1])
                a_slip = float(np.clip(fyw / kya, -par[P.slip_ff_alpha_max_rad], par[P.slip_ff_alpha_max_rad]))
                dref = kin - dsign * wv * a_slip
        re, omega, drate = st[bi + Wl.re_m], st[bi + Wl.omega_radps], st[bi + Wl.delta_rate_radps]
        cd, sd = math.cos(delta[i]), math.sin(delta[i])
        along = cd * (a_dem[0] - rdd * w[i, 1]) + sd * (a_dem[1] + rdd * w[i, 0])
        jw = par[dp + DRIVE.inertia_kgm2]
        tcmd = (fw_dem[i, 0] * re + jw * along / re - st[bi + Wl.resist_nm]) * par[P.drive_on]
        tlim = par[dp + DRIVE.torque_max_nm]
        if omega != 0:
            tlim = min(tlim, par[dp + DRIVE.power_max_w] / abs(omega))
        tcmd = float(np.clip(tcmd, -tlim, tlim))
        fz = float(fz_all[i])
        vw = wheel_frame_forces(cv_all[i], delta[i])
        vxw, vyw = float(vw[0]), float(vw[1])
        u0, v0 = st[bi + Wl.u_m], st[bi + Wl.v_m]
        smin = par[P.sigma_min_m]
        sx, sy = max(st[bi + Wl.sigma_x_m], smin), max(st[bi + Wl.sigma_y_m], smin)
        kmax, tmax = par[P.kappa_max], par[P.tan_alpha_max]
        u1, v1, kap, tal = relaxed_slip_step(u0, v0, vxw - omega * re, vyw, vxw, sx, sy, dt, kmax, tmax, smin)
        tau = par[P.carcass_damping_time_s]
        kap = float(np.clip(kap + tau * (u1 - u0) / dt / sx, -kmax, kmax))
        tal = float(np.clip(tal - tau * (v1 - v0) / dt / sy, -tmax, tmax))
        alp = math.atan(tal)
        sv = -1.0 if vxw < 0 else 1.0
        nw = par[P.wheels_per_unit]
        res = [float(x) for x in mf52_eval(tp, np.float64(fz / nw), np.float64(kap), np.float64(alp), np.float64(0.0),
                                           np.float64(abs(vxw)))]
        ftx, fty = nw * res[0], nw * res[1]
        mz = nw * sv * res[2] * par[P.aligning_on]
        vwh = omega * re
        my = (-float(np.clip(vwh / par[P.v_roll_smooth_mps], -1.0, 1.0)) * max(fz, 0.0) / g
              * (par[P.resist_k0_mps2] + par[P.resist_k1_per_s] * abs(vwh)) * re)
        st[bi + Wl.u_m], st[bi + Wl.v_m], st[bi + Wl.resist_nm] = u1, v1, my
        if fz > 0:
            st[bi + Wl.sigma_x_m], st[bi + Wl.sigma_y_m], st[bi + Wl.re_m] = res[7], res[8], res[9]
            st[bi + Wl.kya_npr], st[bi + Wl.mux] = nw * res[6], res[10]
        mux = st[bi + Wl.mux]
        mu_use = math.hypot(ftx, fty) / (mux * fz) if (fz > 0 and mux > 0) else 0.0
        fade = max(0.0, 1.0 - abs(vxw) / par[P.bore_v_fade_mps])
        mb = 0.0
        if fz > 0 and fade > 0:
            qb = (drate + r) / par[P.bore_rate0_radps]
            mb = -(2 / 3) * mux * fz * par[P.bore_radius_m] * fade * qb / math.sqrt(1 + qb * qb)
        tst = steering_torque.py_func(par, sp, dref - delta[i], drate)
        react += tst
        fp = rot2(delta[i]) @ np.array([ftx, fty])
        fsum += fp
        msum += w[i, 0] * fp[1] - w[i, 1] * fp[0]
        tact = st[bi + Wl.torque_nm]
        st[bi + Wl.omega_radps] = omega + (tact - ftx * re + my) / jw * dt
        lag = par[dp + DRIVE.torque_lag_s]
        st[bi + Wl.torque_nm] = tcmd + (tact - tcmd) * math.exp(-dt / lag) if lag > 0 else tcmd
        unit_torque[i] = tst + mz + mb
        o = O.wheels + Wo.size * i
        row = {"fz_n": fz, "fx_n": ftx, "fy_n": fty, "mz_nm": mz, "kappa": kap, "alpha_rad": alp, "delta_rad": 0.0,
               "delta_rate_radps": 0.0, "delta_ref_rad": dref, "steer_torque_nm": tst, "omega_radps": 0.0,
               "torque_nm": tact, "torque_cmd_nm": tcmd, "mu_use": mu_use,
               "mu_dem": float(dist.friction_utilisation[i]), "resist_nm": my}
        out[o:o + Wo.size] = Wo.pack(row)
        out[O.lift_off] = max(out[O.lift_off], 1.0 if fz <= 0 else 0.0)
    a_e = rot @ fsum / m
    rdot = (msum - react) / jz
    js = par[sp + STEER.inertia_kgm2]
    for i in range(3):
        bi = b[i]
        o = O.wheels + Wo.size * i
        st[bi + Wl.delta_rate_radps] += (unit_torque[i] / js - rdot) * dt
        st[bi + Wl.delta_rad] += st[bi + Wl.delta_rate_radps] * dt
        out[o + Wo.delta_rad] = st[bi + Wl.delta_rad]
        out[o + Wo.delta_rate_radps] = st[bi + Wl.delta_rate_radps]
        out[o + Wo.omega_radps] = st[bi + Wl.omega_radps]
    st[S.v_x_mps], st[S.v_y_mps] = vel + a_e * dt
    st[S.yaw_rate_radps] = r + rdot * dt
    st[S.x_m] += st[S.v_x_mps] * dt
    st[S.y_m] += st[S.v_y_mps] * dt
    st[S.psi_rad] = psi + st[S.yaw_rate_radps] * dt
    ap = fsum / m
    st[S.a_x_mps2], st[S.a_y_mps2], st[S.yaw_acc_radps2] = ap[0], ap[1], rdot
    hx, hy = par[P.head_x_m], par[P.head_y_m]
    vpn = rot.T @ st[[S.v_x_mps, S.v_y_mps]]
    rn = st[S.yaw_rate_radps]
    body = {"x_m": st[S.x_m], "y_m": st[S.y_m], "psi_rad": st[S.psi_rad], "v_x_mps": st[S.v_x_mps],
            "v_y_mps": st[S.v_y_mps], "yaw_rate_radps": rn, "yaw_acc_radps2": rdot, "a_e_x_mps2": a_e[0],
            "a_e_y_mps2": a_e[1], "v_p_x_mps": vpn[0], "v_p_y_mps": vpn[1], "a_x_mps2": ap[0], "a_y_mps2": ap[1],
            "f_head_x_mps2": ap[0] - rdot * hy - rn * rn * hx, "f_head_y_mps2": ap[1] + rdot * hx - rn * rn * hy,
            "a_dem_x_mps2": a_dem[0], "a_dem_y_mps2": a_dem[1], "yaw_acc_dem_radps2": rdd,
            "beyond_friction": 1.0 if bool(dist.beyond_friction) else 0.0}
    for k, v in body.items():
        out[getattr(O, k)] = v
    return st, out


def rot2(a: float) -> NDArray[np.float64]:
    """Rotation matrix by angle a (W_i to P)."""
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
