"""Planar platform dynamics in closed loop with the motion controller (04-platform.md).

:func:`simulate_platform` runs the whole chain at a fixed step (1 kHz by default): the motion
controller turns the MCA reference into a demanded acceleration, distributes it over the wheels,
steers them and commands the drive torques; the wheel units (steering drive, drive with torque
lag and envelope, wheel spin), the transient Magic Formula tyres and the planar rigid body
answer. The step itself is the numba kernel ``_kernels.platform_step``; this module packs the
parameters (:func:`pack_parameters`), builds the reference, and wraps the output as named
channels (:class:`PlatformResult`). :func:`reference_step` is a plain-Python version of the step
for the tests. See docs/platform-dynamics.md for the equations.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import DesignError, ParameterError
from wmds._signals import Signals
from wmds.design import G, Design
from wmds.platform import _kernels as K
from wmds.platform._control import (
    blend_steering_line,
    distribute_forces,
    kinematic_steering,
    quasi_static_wheel_loads,
    wheel_frame_forces,
    wheel_velocities,
)
from wmds.tyre import MagicFormula
from wmds.tyre._kernels import relaxed_slip_step

EMRAX228_ROTOR_INERTIA_KGM2 = 0.0421
"""Rotor inertia of the EMRAX 228 (manufacturer's datasheet, 421 kg cm^2; not in the theses)."""


@dataclass(frozen=True)
class PlatformParams:
    """Parameters of the closed loop that the design does not hold; all **[chosen]**.

    Attributes
    ----------
    k_v_1ps, k_p_1ps2 : float
        Velocity and position feedback on the MCA reference (E): a_dem = a_ff + k_v (v_ref - v)
        + k_p (p_ref - p) [chosen 4 1/s, 4 1/s^2: critically damped, 2 rad/s].
    k_r_1ps, k_psi_1ps2 : float
        Yaw-rate and yaw feedback [chosen 8 1/s, 16 1/s^2: critically damped, 4 rad/s].
    wheel_inertia_kgm2 : float or None, kg m^2
        Rotational inertia reduced to the wheel: motor rotor times gear_ratio^2 plus wheel,
        rim and gearbox [chosen None: 0.0421 i^2 + 0.15, i.e. 1.2 kg m^2 for MORPHEUS].
    steer_time_fraction : float
        The steering torque limit is J_s acc_max with acc_max = 4 (pi/2) / (f T_90)^2, i.e. the
        time-optimal 90 deg step takes f T_90 [chosen 1.05]; the rate limit is 1.25 sqrt(acc_max
        pi/2) and the loop gains are kp = 12/T_90, kv = 50/T_90 (rate loop discretised exactly,
        (1 - exp(-kv dt))/dt, so it does not depend on the step); the position loop
        decelerates at 0.8 acc_max. Together a 90 deg step settles (within 2 %) in about T_90.
    steer_rate_max_radps : float or None, rad/s
        Override of the rate limit.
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
    wheel_inertia_kgm2: float | None = None
    steer_time_fraction: float = 1.05
    steer_rate_max_radps: float | None = None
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
        for name in ("steer_time_fraction", "v_blend_mps", "f_blend_n", "kappa_max", "alpha_max_rad",
                     "sigma_min_m", "v_roll_smooth_mps", "bore_rate0_radps", "bore_v_fade_mps"):
            if getattr(self, name) <= 0.0:
                raise ParameterError(f"PlatformParams.{name} must be positive")
        if self.alpha_max_rad >= math.pi / 2:
            raise ParameterError("PlatformParams.alpha_max_rad must be below pi/2")


def pack_parameters(design: Design, tyre: MagicFormula, params: PlatformParams, dt: float) -> NDArray[np.float64]:
    """Flat parameter array of the kernel (index map ``_kernels.PAR``)."""
    pl = design.platform
    wu = design.wheel_unit
    w = pl.wheel_positions_m()
    par = np.zeros(K.N_PAR)
    P = K.PAR
    par[P["mass"]] = pl.mass_kg
    par[P["yaw_inertia"]] = pl.inertia_yaw_kgm2
    par[P["cog_height"]] = pl.cog_height_m
    par[P["g"]] = G
    rad = np.hypot(w[:, 0], w[:, 1])
    tang = np.column_stack([-w[:, 1], w[:, 0]]) / rad[:, None]
    par[P["w1x"]:P["w1x"] + 6] = w.ravel()
    par[P["t1x"]:P["t1x"] + 6] = tang.ravel()
    par[P["radius_sum"]] = rad.sum()
    par[P["inv00"]:P["inv00"] + 9] = np.linalg.inv(np.vstack([np.ones(3), w[:, 0], w[:, 1]])).ravel()
    # steering drive
    t90 = wu.steering.step_90deg_time_s
    acc = 4.0 * (math.pi / 2) / (params.steer_time_fraction * t90) ** 2
    par[P["steer_inertia"]] = wu.steering.inertia_kgm2
    par[P["steer_kp"]] = 12.0 / t90
    kv = 50.0 / t90
    par[P["steer_kv"]] = -math.expm1(-kv * dt) / dt  # rate loop discretised exactly: dt-independent
    par[P["steer_rate_max"]] = (params.steer_rate_max_radps if params.steer_rate_max_radps is not None
                                else 1.25 * math.sqrt(acc * math.pi / 2))
    par[P["steer_acc_max"]] = acc
    par[P["steer_dec_frac"]] = 0.8
    # drive
    dr = wu.drive
    par[P["wheel_inertia"]] = wheel_inertia_kgm2(design, params)
    par[P["torque_lag"]] = dr.torque_lag_s
    par[P["wheel_torque_max"]] = min(dr.motor_peak_torque_nm * dr.gear_ratio, dr.gearbox_short_torque_nm)
    par[P["power_max"]] = min(dr.motor_peak_power_w, accumulator_wheel_power_limit_w(design))
    # controller
    par[P["k_v"]] = params.k_v_1ps
    par[P["k_p"]] = params.k_p_1ps2
    par[P["k_r"]] = params.k_r_1ps
    par[P["k_psi"]] = params.k_psi_1ps2
    par[P["v_blend"]] = params.v_blend_mps
    par[P["f_blend"]] = params.f_blend_n
    par[P["carcass_damping_time"]] = params.carcass_damping_time_s
    par[P["kappa_max"]] = params.kappa_max
    par[P["tan_alpha_max"]] = math.tan(params.alpha_max_rad)
    par[P["sigma_min"]] = params.sigma_min_m
    par[P["mu_peak"]] = wu.tyre.peak_friction
    par[P["v_roll_smooth"]] = params.v_roll_smooth_mps
    par[P["slip_ff_iterations"]] = params.slip_ff_iterations
    par[P["slip_ff_alpha_max"]] = params.slip_ff_alpha_max_rad
    hx, hy, _ = design.cockpit.head_position_m
    par[P["head_x"]] = hx
    par[P["head_y"]] = hy
    rb = params.bore_radius_m
    if rb is None:
        fz0 = pl.mass_kg * G / 3.0 / wu.tyre.wheels_per_unit
        cz = wu.tyre.vertical_stiffness_datasheet_npm or wu.tyre.linearised_stiffness_npm(fz0)
        length = 2.0 * math.sqrt(2.0 * wu.tyre.radius_m * fz0 / cz)
        rb = math.sqrt(length * wu.tyre.width_m / math.pi)
    par[P["bore_radius"]] = rb
    par[P["bore_rate0"]] = params.bore_rate0_radps
    par[P["bore_v_fade"]] = params.bore_v_fade_mps
    par[P["aligning_on"]] = 1.0 if params.aligning_moment else 0.0
    par[P["steer_reference_weight"]] = params.steer_reference_weight
    par[P["wheels_per_unit"]] = wu.tyre.wheels_per_unit
    par[P["resist_k0"]] = design.powertrain.resistance_k0_mps2
    par[P["resist_k1"]] = design.powertrain.resistance_k1_per_s
    par[P["drive_on"]] = 0.0 if params.coast else 1.0
    par[P["steer_full_rate_force"]] = pl.mass_kg * params.steer_full_rate_accel_mps2 / 3.0
    return par


def accumulator_wheel_power_limit_w(design: Design) -> float:
    """Mechanical power one drive may take from the accumulator, W.

    eta (P_acc,max - P_aux) / 3 with the design's ``powertrain.limit_efficiency`` eta and
    ``auxiliary_power_w``; ``inf`` (no cap) with ``powertrain.accumulator_model = "ideal"``,
    which has no limits. Only the **drives** are capped: the steering drives and the hexapod
    are not reserved a share although their peaks are not small (steering transients reach
    26-32 kW on MORPHEUS and 100-150 kW on the full-scale concept, more than the drives' peaks
    in urban driving, docs/powertrain.md). Whether the sum of all consumers was deliverable is
    checked afterwards by the accumulator model of ``wmds.powertrain.evaluate_energy``
    (``accumulator_limited_s``, ``unserved_kwh``).

    Raises
    ------
    DesignError
        If the auxiliaries take the accumulator's whole power (nothing is left to drive).
    """
    pt = design.powertrain
    if pt.accumulator_model == "ideal":
        return math.inf
    p_acc, p_aux = design.accumulator.max_power_w, pt.auxiliary_power_w
    if p_aux >= p_acc:
        raise DesignError(f"powertrain.auxiliary_power_w = {p_aux:g} W is not below the accumulator's "
                          f"max_power_w = {p_acc:g} W: no power is left for the drives; lower the "
                          "auxiliary power or raise accumulator.max_power_w")
    return pt.limit_efficiency * (p_acc - p_aux) / 3.0


def wheel_inertia_kgm2(design: Design, params: PlatformParams | None = None) -> float:
    """Rotational inertia reduced to one wheel, kg m^2: ``params.wheel_inertia_kgm2`` if given,
    else the EMRAX 228 rotor times gear_ratio^2 plus 0.15 kg m^2 for wheel, rim and gearbox
    [chosen; 1.2 kg m^2 for MORPHEUS]. The platform, the energy model and the identification
    use this one value (the platform records it as ``summary["wheel_inertia_kgm2"]``)."""
    jw = None if params is None else params.wheel_inertia_kgm2
    if jw is None:
        jw = EMRAX228_ROTOR_INERTIA_KGM2 * design.wheel_unit.drive.gear_ratio ** 2 + 0.15
    return float(jw)


def initial_state(par: NDArray[np.float64], tp: NDArray[np.float64], *, x_m: float = 0.0, y_m: float = 0.0,
                  psi_rad: float = 0.0, v_x_mps: float = 0.0, v_y_mps: float = 0.0, yaw_rate_radps: float = 0.0,
                  steering_rad: ArrayLike = 0.0) -> NDArray[np.float64]:
    """State array (index map ``_kernels.ST``/``W``): given pose and velocity (E), wheels rolling
    freely at the initial contact-point speeds, steering angles (and
    kinematic steering targets) as given, no tyre deflection."""
    from wmds.tyre._kernels import mf52_all

    st = np.zeros(K.N_ST)
    st[K.ST["x"]], st[K.ST["y"]], st[K.ST["psi"]] = x_m, y_m, psi_rad
    st[K.ST["vx"]], st[K.ST["vy"]], st[K.ST["r"]] = v_x_mps, v_y_mps, yaw_rate_radps
    delta = np.broadcast_to(np.asarray(steering_rad, float), (3,))
    c, s = math.cos(psi_rad), math.sin(psi_rad)
    vpx, vpy = c * v_x_mps + s * v_y_mps, -s * v_x_mps + c * v_y_mps
    for i in range(3):
        b = K.WHEEL0 + K.WSTRIDE * i
        fz = K.qs_loads(par, 0.0, 0.0, i)
        nw = par[K.PAR["wheels_per_unit"]]
        res = mf52_all(tp, fz / nw, 0.0, 0.0, 0.0, 0.0)
        wx, wy = par[K.PAR["w1x"] + 2 * i], par[K.PAR["w1y"] + 2 * i]
        cvx, cvy = vpx - yaw_rate_radps * wy, vpy + yaw_rate_radps * wx
        st[b + K.W["delta"]] = delta[i]
        st[b + K.W["delta_kin"]] = delta[i]
        st[b + K.W["omega"]] = (math.cos(delta[i]) * cvx + math.sin(delta[i]) * cvy) / res[9]
        st[b + K.W["sigx"]], st[b + K.W["sigy"]] = res[7], res[8]
        st[b + K.W["re"]], st[b + K.W["kya"]], st[b + K.W["mux"]] = res[9], nw * res[6], res[10]
    return st


def build_reference(t_s: ArrayLike, reference: Mapping[str, ArrayLike], *, x0: float = 0.0, y0: float = 0.0,
                    psi0: float = 0.0, vx0: float = 0.0, vy0: float = 0.0,
                    r0: float = 0.0) -> tuple[NDArray[np.float64], float]:
    """Kernel reference rows (n, N_REF) from MCA-style channels; returns ``(ref, dt)``.

    ``reference`` holds ``a_cmd_x_mps2``, ``a_cmd_y_mps2`` (platform frame P of the reference,
    required) and optionally ``a_washout_x_mps2``, ``a_washout_y_mps2`` (E), ``psi_rad``,
    ``v_x_mps``, ``v_y_mps``, ``x_m``, ``y_m`` (E) — the channels of ``ideal_mca``'s result.
    Row k (step from t_{k-1} to t_k): feed-forward a_ff = R(psi_ref,k-1) a_cmd,k + a_wo,k, the
    reference state at t_{k-1} (x0, ... before the first sample), yaw rate and yaw acceleration
    of the reference by backward differences. Missing velocities/positions are integrated from
    a_ff like the MCA does (semi-implicit Euler).
    """
    t = np.asarray(t_s, float)
    n = t.size
    if t.ndim != 1 or n < 2:
        raise ParameterError("t_s must be a 1-D array of at least two samples")
    dt = float(t[1] - t[0])
    if not dt > 0 or np.ptp(np.diff(t)) > 1e-6 * dt:
        raise ParameterError("t_s must increase uniformly; resample the reference first")

    def chan(name, default=None):
        try:
            a = reference[name]
        except KeyError:
            return None if default is None else np.full(n, float(default))
        a = np.asarray(a, float)
        if a.shape != (n,):
            raise ParameterError(f"reference {name!r} must have the shape of t_s ({n},), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ParameterError(f"reference {name!r} contains NaN or inf")
        return a

    ax, ay = chan("a_cmd_x_mps2"), chan("a_cmd_y_mps2")
    if ax is None or ay is None:
        raise ParameterError("reference needs a_cmd_x_mps2 and a_cmd_y_mps2 (platform frame, m/s^2)")
    wox, woy = chan("a_washout_x_mps2", 0.0), chan("a_washout_y_mps2", 0.0)
    psi = chan("psi_rad", psi0)
    psi_prev = np.concatenate([[psi0], psi[:-1]])
    r = np.diff(np.concatenate([[psi0], psi])) / dt
    rdot = np.diff(np.concatenate([[r0], r])) / dt
    c, s = np.cos(psi_prev), np.sin(psi_prev)
    affx = c * ax - s * ay + wox
    affy = s * ax + c * ay + woy
    vx, vy = chan("v_x_mps"), chan("v_y_mps")
    if vx is None or vy is None:
        vx = vx0 + np.cumsum(affx) * dt
        vy = vy0 + np.cumsum(affy) * dt
    px, py = chan("x_m"), chan("y_m")
    if px is None or py is None:
        px = x0 + np.cumsum(vx) * dt
        py = y0 + np.cumsum(vy) * dt
    ref = np.empty((n, K.N_REF))
    R = K.REF
    ref[:, R["a_ff_x"]], ref[:, R["a_ff_y"]] = affx, affy
    ref[:, R["v_x"]] = np.concatenate([[vx0], vx[:-1]])
    ref[:, R["v_y"]] = np.concatenate([[vy0], vy[:-1]])
    ref[:, R["x"]] = np.concatenate([[x0], px[:-1]])
    ref[:, R["y"]] = np.concatenate([[y0], py[:-1]])
    ref[:, R["psi"]] = psi_prev
    ref[:, R["r"]] = r
    ref[:, R["rdot"]] = rdot
    return ref, dt


@dataclass(frozen=True, eq=False)
class PlatformResult(Signals):
    """Output of :func:`simulate_platform`: named channels over time and a summary.

    Attributes
    ----------
    t_s : ndarray, s
    channels : dict of str to ndarray
        ``_kernels.CHANNELS``: pose ``x_m, y_m, psi_rad``, velocity ``v_x_mps, v_y_mps`` and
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
        ``max_position_error_m``, ``wheel_inertia_kgm2`` (the inertia used, :func:`wheel_inertia_kgm2`).
    """

    summary: dict
    state: NDArray[np.float64] = field(repr=False)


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

    Parameters
    ----------
    design : Design
    t_s : ndarray, s
        Uniform time vector (1 ms for 1 kHz); the platform starts at the reference's initial
        state (at rest at the origin for an MCA result).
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
    tyre = tyre or MagicFormula.for_tyre(design.wheel_unit.tyre)
    params = params or PlatformParams()
    record_every = int(record_every)
    if record_every < 1:
        raise ParameterError("record_every must be >= 1")
    ini = {"x_m": 0.0, "y_m": 0.0, "psi_rad": 0.0, "v_x_mps": 0.0, "v_y_mps": 0.0, "yaw_rate_radps": 0.0}
    unknown = set(initial or {}) - set(ini)
    if unknown:
        raise ParameterError(f"initial: unknown keys {sorted(unknown)}; allowed: {', '.join(ini)}")
    ini.update({k: float(v) for k, v in (initial or {}).items()})
    ref, dt = build_reference(t_s, reference, x0=ini["x_m"], y0=ini["y_m"], psi0=ini["psi_rad"],
                              vx0=ini["v_x_mps"], vy0=ini["v_y_mps"], r0=ini["yaw_rate_radps"])
    par = pack_parameters(design, tyre, params, dt)
    tp = np.ascontiguousarray(tyre.as_array())
    if initial_steering_rad is None:
        r0 = ref[0]
        c0, s0 = math.cos(ini["psi_rad"]), math.sin(ini["psi_rad"])
        apx, apy = c0 * r0[0] + s0 * r0[1], -s0 * r0[0] + c0 * r0[1]
        vpx = c0 * ini["v_x_mps"] + s0 * ini["v_y_mps"]
        vpy = -s0 * ini["v_x_mps"] + c0 * ini["v_y_mps"]
        delta0 = np.empty(3)
        for i in range(3):
            wx, wy = par[K.PAR["w1x"] + 2 * i], par[K.PAR["w1y"] + 2 * i]
            cvx, cvy = vpx - ini["yaw_rate_radps"] * wy, vpy + ini["yaw_rate_radps"] * wx
            if math.hypot(cvx, cvy) > 0.0:
                delta0[i] = math.atan2(cvy, cvx)
            else:
                fx, fy, _ = K.distributed_force(par, apx, apy, r0[K.REF["rdot"]], i)
                delta0[i] = math.atan2(fy, fx) if (fx or fy) else 0.0
    else:
        delta0 = initial_steering_rad
    st = initial_state(par, tp, x_m=ini["x_m"], y_m=ini["y_m"], psi_rad=ini["psi_rad"], v_x_mps=ini["v_x_mps"],
                       v_y_mps=ini["v_y_mps"], yaw_rate_radps=ini["yaw_rate_radps"], steering_rad=delta0)
    n = ref.shape[0]
    out = np.empty((n // record_every, K.N_OUT))
    K.platform_run(par, tp, st, ref, dt, record_every, out)
    t = np.asarray(t_s, float)[record_every - 1::record_every][: out.shape[0]]
    ch = {name: out[:, j] for j, name in enumerate(K.CHANNELS)}
    keep = ref[record_every::record_every]  # reference state at the recorded instants
    m = min(len(keep), out.shape[0])
    err = np.hypot(ch["x_m"][:m] - keep[:m, K.REF["x"]], ch["y_m"][:m] - keep[:m, K.REF["y"]])
    mu = np.column_stack([ch[f"mu_use{i}"] for i in (1, 2, 3)])
    summary = {
        "steps": n, "dt_s": dt,
        "beyond_friction_steps": int(np.count_nonzero(ch["beyond_friction"])) * record_every,
        "lift_off_steps": int(np.count_nonzero(ch["lift_off"])) * record_every,
        "max_mu_use": float(mu.max()) if mu.size else 0.0,
        "max_position_error_m": float(err.max()) if err.size else 0.0,
        "wheel_inertia_kgm2": float(par[K.PAR["wheel_inertia"]]),
    }
    return PlatformResult(t, ch, summary, st)


# ----------------------------------------------------------------------------- test reference
def reference_step(par, tp, st, ref, dt):
    """Plain-Python/numpy version of ``_kernels.platform_step`` (slow; for the tests).

    Uses the numpy motion-control functions of ``_control`` (loads, force distribution, contact
    velocities, kinematic steering, wheel-frame forces) and writes the dynamics out again.
    Returns ``(new_state, out_row)``.
    """
    from wmds.tyre._kernels import mf52_eval

    P, S, Wi = K.PAR, K.ST, K.W
    st = np.array(st, float)
    out = np.zeros(K.N_OUT)
    w = par[P["w1x"]:P["w1x"] + 6].reshape(3, 2)
    m, jz, h = par[P["mass"]], par[P["yaw_inertia"]], par[P["cog_height"]]
    psi, r = st[S["psi"]], st[S["r"]]
    rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    pos, vel = st[[S["x"], S["y"]]], st[[S["vx"], S["vy"]]]
    a_dem_e = ref[[0, 1]] + par[P["k_v"]] * (ref[[2, 3]] - vel) + par[P["k_p"]] * (ref[[4, 5]] - pos)
    rdd = ref[8] + par[P["k_r"]] * (ref[7] - r) + par[P["k_psi"]] * (ref[6] - psi)
    a_dem = rot.T @ a_dem_e
    vp = rot.T @ vel
    dist = distribute_forces(w, m, jz, h, a_dem[0], a_dem[1], rdd, peak_friction=par[P["mu_peak"]], g=par[P["g"]])
    a_ff = rot.T @ ref[[0, 1]]  # feed-forward demand in P: the steering direction at standstill
    dist_ff = distribute_forces(w, m, jz, h, a_ff[0], a_ff[1], ref[8], peak_friction=par[P["mu_peak"]], g=par[P["g"]])
    fz_all = quasi_static_wheel_loads(w, m, h, st[S["apx"]], st[S["apy"]], g=par[P["g"]])
    cv_all = wheel_velocities(w, vp[0], vp[1], r)
    q = par[P["steer_reference_weight"]]
    vref_p = rot.T @ ref[[2, 3]]
    kv_all = (1 - q) * cv_all + q * wheel_velocities(w, vref_p[0], vref_p[1], ref[7])
    b = K.WHEEL0 + K.WSTRIDE * np.arange(3)
    delta = st[b + Wi["delta"]]
    fw_dem = wheel_frame_forces(dist.forces_n, delta)
    fsum = np.zeros(2)
    msum = 0.0
    react = 0.0
    wheel_torque_total = np.zeros(3)
    for i in range(3):
        bi = b[i]
        fd = dist.forces_n[i]
        cv = kv_all[i]
        spd = float(np.hypot(*cv))
        wv = min(spd / par[P["v_blend"]], 1.0)
        d, cert = blend_steering_line(cv, dist_ff.forces_n[i], par[P["v_blend"]], par[P["f_blend"]],
                                      par[P["steer_full_rate_force"]])
        dkin = st[bi + Wi["delta_kin"]]
        dref, dsign = kinematic_steering(d, dkin)
        dref, dsign = float(dref), float(dsign)
        if cert < 1.0:  # the target moves at most at cert times the steering rate limit
            lim = float(cert) * par[P["steer_rate_max"]] * dt
            dref = float(np.clip(dref, dkin - lim, dkin + lim))
        st[bi + Wi["delta_kin"]] = dref
        if par[P["slip_ff_iterations"]] > 0 and wv > 0 and st[bi + Wi["kya"]] < 0:
            kin = dref
            dsign = 1.0 if math.cos(kin) * cv[0] + math.sin(kin) * cv[1] >= 0.0 else -1.0
            for _ in range(int(par[P["slip_ff_iterations"]])):
                fyw = float(wheel_frame_forces(fd, dref)[1])
                a_ff = float(np.clip(fyw / st[bi + Wi["kya"]], -par[P["slip_ff_alpha_max"]],
                                     par[P["slip_ff_alpha_max"]]))
                dref = kin - dsign * wv * a_ff
        re, omega, drate = st[bi + Wi["re"]], st[bi + Wi["omega"]], st[bi + Wi["delta_rate"]]
        cd, sd = math.cos(delta[i]), math.sin(delta[i])
        along = cd * (a_dem[0] - rdd * w[i, 1]) + sd * (a_dem[1] + rdd * w[i, 0])
        tcmd = (fw_dem[i, 0] * re + par[P["wheel_inertia"]] * along / re - st[bi + Wi["my"]]) * par[P["drive_on"]]
        tlim = par[P["wheel_torque_max"]]
        if omega != 0:
            tlim = min(tlim, par[P["power_max"]] / abs(omega))
        tcmd = float(np.clip(tcmd, -tlim, tlim))
        fz = float(fz_all[i])
        vw = wheel_frame_forces(cv_all[i], delta[i])
        vxw, vyw = float(vw[0]), float(vw[1])
        u0, v0 = st[bi + Wi["u"]], st[bi + Wi["v"]]
        sx, sy = max(st[bi + Wi["sigx"]], par[P["sigma_min"]]), max(st[bi + Wi["sigy"]], par[P["sigma_min"]])
        u1, v1, kap, tal = relaxed_slip_step(u0, v0, vxw - omega * re, vyw, vxw, sx, sy, dt,
                                             par[P["kappa_max"]], par[P["tan_alpha_max"]], par[P["sigma_min"]])
        tau, kmax, tmax = par[P["carcass_damping_time"]], par[P["kappa_max"]], par[P["tan_alpha_max"]]
        kap = float(np.clip(kap + tau * (u1 - u0) / dt / sx, -kmax, kmax))
        tal = float(np.clip(tal - tau * (v1 - v0) / dt / sy, -tmax, tmax))
        alp = math.atan(tal)
        sv = -1.0 if vxw < 0 else 1.0
        nw = par[P["wheels_per_unit"]]
        res = [float(x) for x in mf52_eval(tp, np.float64(fz / nw), np.float64(kap), np.float64(alp), np.float64(0.0),
                                           np.float64(abs(vxw)))]
        ftx, fty = nw * res[0], nw * res[1]
        mz = nw * sv * res[2] * par[P["aligning_on"]]
        vwh = omega * re
        my = (-float(np.clip(vwh / par[P["v_roll_smooth"]], -1.0, 1.0)) * max(fz, 0.0) / par[P["g"]]
              * (par[P["resist_k0"]] + par[P["resist_k1"]] * abs(vwh)) * re)
        res[6] *= nw
        st[bi + Wi["u"]], st[bi + Wi["v"]], st[bi + Wi["my"]] = u1, v1, my
        if fz > 0:
            st[bi + Wi["sigx"]], st[bi + Wi["sigy"]], st[bi + Wi["re"]] = res[7], res[8], res[9]
            st[bi + Wi["kya"]], st[bi + Wi["mux"]] = res[6], res[10]
        mux = st[bi + Wi["mux"]]
        mu_use = math.hypot(ftx, fty) / (mux * fz) if (fz > 0 and mux > 0) else 0.0
        fade = max(0.0, 1.0 - abs(vxw) / par[P["bore_v_fade"]])
        mb = 0.0
        if fz > 0 and fade > 0:
            q = (drate + r) / par[P["bore_rate0"]]
            mb = -(2 / 3) * mux * fz * par[P["bore_radius"]] * fade * q / math.sqrt(1 + q * q)
        tst = K.steering_torque.py_func(par, dref - delta[i], drate)
        react += tst
        fp = rot2(delta[i]) @ np.array([ftx, fty])
        fsum += fp
        msum += w[i, 0] * fp[1] - w[i, 1] * fp[0]
        tact = st[bi + Wi["torque"]]
        st[bi + Wi["omega"]] = omega + (tact - ftx * re + my) / par[P["wheel_inertia"]] * dt
        lag = par[P["torque_lag"]]
        st[bi + Wi["torque"]] = tcmd + (tact - tcmd) * math.exp(-dt / lag) if lag > 0 else tcmd
        wheel_torque_total[i] = tst + mz + mb
        o = K.NB + K.NW * i
        out[o:o + 16] = [fz, ftx, fty, mz, kap, alp, 0, 0, dref, tst, 0, tact, tcmd, mu_use,
                         float(dist.friction_utilisation[i]), my]
        out[K.NB - 1] = max(out[K.NB - 1], 1.0 if fz <= 0 else 0.0)
    a_e = rot @ fsum / m
    rdot = (msum - react) / jz
    for i in range(3):
        bi = b[i]
        o = K.NB + K.NW * i
        st[bi + Wi["delta_rate"]] += (wheel_torque_total[i] / par[P["steer_inertia"]] - rdot) * dt
        st[bi + Wi["delta"]] += st[bi + Wi["delta_rate"]] * dt
        out[o + 6], out[o + 7], out[o + 10] = st[bi + Wi["delta"]], st[bi + Wi["delta_rate"]], st[bi + Wi["omega"]]
    st[S["vx"]], st[S["vy"]] = vel + a_e * dt
    st[S["r"]] = r + rdot * dt
    st[S["x"]] += st[S["vx"]] * dt
    st[S["y"]] += st[S["vy"]] * dt
    st[S["psi"]] = psi + st[S["r"]] * dt
    ap = fsum / m
    st[S["apx"]], st[S["apy"]], st[S["rdot"]] = ap[0], ap[1], rdot
    hx, hy = par[P["head_x"]], par[P["head_y"]]
    vpn = rot.T @ st[[S["vx"], S["vy"]]]
    rn = st[S["r"]]
    out[:18] = [st[S["x"]], st[S["y"]], st[S["psi"]], st[S["vx"]], st[S["vy"]], rn, rdot,
                a_e[0], a_e[1], vpn[0], vpn[1], ap[0], ap[1],
                ap[0] - rdot * hy - rn * rn * hx, ap[1] + rdot * hx - rn * rn * hy, a_dem[0], a_dem[1], rdd]
    out[18] = 1.0 if bool(dist.beyond_friction) else 0.0
    return st, out


def rot2(a: float) -> NDArray[np.float64]:
    """Rotation matrix by angle a (W_i to P)."""
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])

