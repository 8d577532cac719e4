"""Numba kernels of the planar platform dynamics (04-platform.md; docs/platform-dynamics.md).

One fixed step of the closed loop (controller + wheel units + tyres + planar body) is
:func:`platform_step`, built from small compiled stages (demand, kinematic steering, slip
feed-forward, drive command, resistance and bore torques, steering drive, wheel spin; the tyre's
relaxed slips and Magic Formula inline; then the body), inlined by numba (``inline="always"``);
:func:`platform_run` loops it over a whole reference record. Everything is scalar arithmetic on
flat float64 arrays, allocation-free, addressed only through the layouts below (the packer
``PlatformModel.parameter_array``, the state class ``PlatformState`` and the plain-Python
``reference_step`` use the same ones):

- ``par``: :data:`PAR`, with the steering drive's block :data:`STEER` at ``PAR.steering`` and the
  wheel drive's block :data:`DRIVE` at ``PAR.drive``;
- ``tp``: the Magic Formula parameter array (``MagicFormula.as_array()``);
- ``st``: :data:`STATE`, the body, the reference's memory and three :data:`WHEEL` records;
- ``ref``: one input row, :data:`REF`;
- ``out``: one output row, :data:`OUT` (body channels, then three :data:`WHEEL_OUT` records,
  named :data:`CHANNELS`);
- ``work``: :data:`WORK`, scratch the step needs between its wheel loop and the body update.

Frames: earth E, platform P (origin at the centroid of the wheel triangle, below the CoG), wheel
W_i (x along the wheel heading, ISO-W as the tyre). Steering angle delta_i: heading of wheel i in
P, continuous (not wrapped).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from wmds._geometry import contact_point_velocity_kernel
from wmds._layout import layout
from wmds.tyre import mf52_all, relaxed_slip_step

# ----------------------------------------------------------------------------- layouts
STEER = layout(
    "SteeringDrivePar",
    "inertia_kgm2",                 # about the steering axis
    "position_gain_1ps",            # kp: rate demand kp |e| in the position loop
    "rate_gain_1ps",                # kv, discretised exactly: (1 - exp(-kv dt)) / dt
    "rate_max_radps", "acc_max_radps2",
    "deceleration_fraction",        # the position loop brakes at this share of acc_max
)
DRIVE = layout(
    "WheelDrivePar",
    "inertia_kgm2",                 # reduced to the wheel
    "torque_lag_s", "torque_max_nm", "power_max_w",
)
PAR = layout(
    "PlatformPar",
    "mass_kg", "yaw_inertia_kgm2", "cog_height_m", "g_mps2",
    ("wheel_x_m", 3), ("wheel_y_m", 3),        # contact points in P
    ("tangent_x", 3), ("tangent_y", 3),        # unit tangents e_z x r_i / |r_i|
    "radius_sum_m",                            # sum of |r_i|
    ("load_inverse", 9),                       # inverse of the load balance matrix, row-major
    ("steering", STEER.size), ("drive", DRIVE.size),
    "k_v_1ps", "k_p_1ps2", "k_r_1ps", "k_psi_1ps2",
    "v_blend_mps", "f_blend_n", "carcass_damping_time_s", "kappa_max", "tan_alpha_max", "sigma_min_m",
    "mu_peak", "v_roll_smooth_mps", "slip_ff_iterations", "slip_ff_alpha_max_rad",
    "head_x_m", "head_y_m",
    "bore_radius_m", "bore_rate0_radps", "bore_v_fade_mps", "aligning_on", "steer_reference_weight",
    "wheels_per_unit",
    "resist_k0_mps2", "resist_k1_per_s", "drive_on",   # driving resistance F_R = m (k0 + k1 v); 0 = coast
    "steer_full_rate_force_n",                 # wheel force at which the steering target may jump
)
WHEEL = layout(
    "WheelState",
    "delta_rad", "delta_rate_radps", "omega_radps", "torque_nm",
    "u_m", "v_m",                              # contact-patch deflections (relaxed slip)
    "sigma_x_m", "sigma_y_m", "re_m", "kya_npr", "mux",   # tyre's last relaxation lengths, R_e, K_ya, mu_x
    "resist_nm",                               # driving-resistance torque of the last step
    "delta_kin_rad",                           # the (rate-limited) kinematic steering target
)
STATE = layout(
    "PlatformStateLayout",
    "x_m", "y_m", "psi_rad", "v_x_mps", "v_y_mps", "yaw_rate_radps",   # body in E
    "a_x_mps2", "a_y_mps2", "yaw_acc_radps2",  # last acceleration in P (loads) and yaw acceleration
    # the reference's last sample (a chunked run continues its differences and integrals)
    "ref_x_m", "ref_y_m", "ref_v_x_mps", "ref_v_y_mps", "ref_psi_rad", "ref_yaw_rate_radps",
    ("wheels", WHEEL, 3),
)
REF = layout(
    "PlatformRef",
    "a_ff_x_mps2", "a_ff_y_mps2",              # feed-forward acceleration (E)
    "v_x_mps", "v_y_mps", "x_m", "y_m", "psi_rad", "yaw_rate_radps", "yaw_acc_radps2",  # reference state
)
BODY_OUT = (
    "x_m", "y_m", "psi_rad", "v_x_mps", "v_y_mps", "yaw_rate_radps", "yaw_acc_radps2",
    "a_e_x_mps2", "a_e_y_mps2", "v_p_x_mps", "v_p_y_mps", "a_x_mps2", "a_y_mps2",
    "f_head_x_mps2", "f_head_y_mps2", "a_dem_x_mps2", "a_dem_y_mps2", "yaw_acc_dem_radps2",
    "beyond_friction", "lift_off",
)
_WHEEL_OUT_TEMPLATES = (
    ("fz_n", "fz{}_n"), ("fx_n", "fx{}_n"), ("fy_n", "fy{}_n"), ("mz_nm", "mz{}_nm"), ("kappa", "kappa{}"),
    ("alpha_rad", "alpha{}_rad"), ("delta_rad", "delta{}_rad"), ("delta_rate_radps", "delta_rate{}_radps"),
    ("delta_ref_rad", "delta_ref{}_rad"), ("steer_torque_nm", "steer_torque{}_nm"),
    ("omega_radps", "omega{}_radps"), ("torque_nm", "torque{}_nm"), ("torque_cmd_nm", "torque_cmd{}_nm"),
    ("mu_use", "mu_use{}"), ("mu_dem", "mu_dem{}"), ("resist_nm", "resist{}_nm"),
)
WHEEL_OUT = layout("WheelOut", *(name for name, _ in _WHEEL_OUT_TEMPLATES))
OUT = layout("PlatformOut", *BODY_OUT, ("wheels", WHEEL_OUT, 3))
CHANNELS: tuple[str, ...] = BODY_OUT + tuple(
    template.format(i + 1) for i in range(3) for _, template in _WHEEL_OUT_TEMPLATES)
"""Output channels of :func:`platform_run`, in the order of :data:`OUT` (``t_s`` is added by the
wrapper)."""
WORK = layout("PlatformWork", ("unit_torque_nm", 3))  # total torque on each wheel unit's steering axis


# ----------------------------------------------------------------------------- motion control
@njit(cache=True)
def qs_loads(par, ax, ay, i):  # pragma: no cover - jitted
    """Quasi-static load of wheel i for the platform acceleration (ax, ay) in P, N
    (``quasi_static_wheel_loads``; inverse of the load balance matrix precomputed)."""
    m = par[PAR.mass_kg]
    b0 = m * par[PAR.g_mps2]
    b1 = -m * ax * par[PAR.cog_height_m]
    b2 = -m * ay * par[PAR.cog_height_m]
    k = PAR.load_inverse + 3 * i
    return par[k] * b0 + par[k + 1] * b1 + par[k + 2] * b2


@njit(cache=True)
def distributed_force(par, ax, ay, rdot, i):  # pragma: no cover - jitted
    """Wheel i's force in P from the point-mass demand (``distribute_forces``); returns
    ``(fx, fy, quasi-static load)``."""
    m = par[PAR.mass_kg]
    load = qs_loads(par, ax, ay, i)
    share = load / (m * par[PAR.g_mps2])
    fyaw = par[PAR.yaw_inertia_kgm2] * rdot / par[PAR.radius_sum_m]
    fx = share * m * ax + fyaw * par[PAR.tangent_x + i]
    fy = share * m * ay + fyaw * par[PAR.tangent_y + i]
    return fx, fy, load


@njit(cache=True)
def nearest_heading(dx, dy, current):  # pragma: no cover - jitted
    """``kinematic_steering`` for one wheel: (angle, drive sign) rolling along (dx, dy),
    turning at most pi/2 from ``current``; a zero direction keeps the current angle."""
    if dx == 0.0 and dy == 0.0:
        return current, 1.0
    target = math.atan2(dy, dx)
    d = (target - current + math.pi) % (2.0 * math.pi) - math.pi
    sign = 1.0
    if abs(d) > 0.5 * math.pi:
        sign = -1.0
    if d > 0.5 * math.pi:
        d -= math.pi
    elif d < -0.5 * math.pi:
        d += math.pi
    return current + d, sign


@njit(cache=True)
def steering_direction(kx, ky, cv, wv, fx, fy, fmag, f_blend, f_full):  # pragma: no cover - jitted
    """Line the kinematic steering aligns wheel i with (``blend_steering_line``).

    The velocity's line (weight wv = min(|v|/v_blend, 1)) and the line of the wheel's share of
    the feed-forward force (weight (1 - wv) min(|F|/f_blend, 1)) are averaged as axial data, on
    doubled angles: the result does not depend on the sense of either (a wheel rolls along a
    line and pushes both ways) and turns continuously when the velocity passes 90 deg from the
    force. Returns ``(dx, dy, c)``: a vector along the line (zero: keep the heading) and the
    certainty c, the length of the same average with the force weighted by
    (1 - wv) min(|F|/f_full, 1) (0 ... 1; small where the demand is small or the two lines
    are perpendicular with about equal weights, 1 when rolling faster than v_blend or pushing
    with at least f_full). f_full = 0 gives c = 1.
    """
    vx2 = 0.0
    vy2 = 0.0
    if cv > 0.0:
        vx2 = wv * (kx * kx - ky * ky) / (cv * cv)
        vy2 = wv * 2.0 * kx * ky / (cv * cv)
    fx2 = 0.0
    fy2 = 0.0
    wf = 0.0
    wc = 0.0
    if fmag > 0.0:
        fx2 = (fx * fx - fy * fy) / (fmag * fmag)
        fy2 = 2.0 * fx * fy / (fmag * fmag)
        wf = (1.0 - wv) * min(fmag / f_blend, 1.0)
        wc = 1.0 - wv
        if f_full > 0.0:
            wc *= min(fmag / f_full, 1.0)
    cert = 1.0
    if f_full > 0.0:
        cert = math.hypot(vx2 + wc * fx2, vy2 + wc * fy2)
        if cert > 1.0 - 1e-9:  # round-off of unit vectors
            cert = 1.0
    dx2 = vx2 + wf * fx2
    dy2 = vy2 + wf * fy2
    dm = math.hypot(dx2, dy2)
    if dm == 0.0:
        return 0.0, 0.0, cert
    if dx2 + dm <= 1e-12 * dm:  # doubled angle pi: the line is the y axis
        return 0.0, 1.0, cert
    return dx2 + dm, dy2, cert  # along half the doubled angle


@njit(cache=True, inline="always")
def demand(par, st, ref, c, s):  # pragma: no cover - jitted
    """Controller: demanded acceleration in P and yaw acceleration (feed-forward plus velocity,
    position, yaw-rate and yaw feedback on the reference, E). Returns ``(apx, apy, rdd)``."""
    adx = (ref[REF.a_ff_x_mps2] + par[PAR.k_v_1ps] * (ref[REF.v_x_mps] - st[STATE.v_x_mps])
           + par[PAR.k_p_1ps2] * (ref[REF.x_m] - st[STATE.x_m]))
    ady = (ref[REF.a_ff_y_mps2] + par[PAR.k_v_1ps] * (ref[REF.v_y_mps] - st[STATE.v_y_mps])
           + par[PAR.k_p_1ps2] * (ref[REF.y_m] - st[STATE.y_m]))
    rdd = (ref[REF.yaw_acc_radps2] + par[PAR.k_r_1ps] * (ref[REF.yaw_rate_radps] - st[STATE.yaw_rate_radps])
           + par[PAR.k_psi_1ps2] * (ref[REF.psi_rad] - st[STATE.psi_rad]))
    return c * adx + s * ady, -s * adx + c * ady, rdd


@njit(cache=True, inline="always")
def kinematic_target(par, st, w, kx, ky, cv, wv, sfx, sfy, dt):  # pragma: no cover - jitted
    """Kinematic steering target of the wheel record at ``w``: the blended line
    (:func:`steering_direction`), its nearer heading seen from the last target, which moves at
    most at the steering rate limit times the certainty (a small or ill-defined demand is followed
    slowly). Stores the new target in the state; returns ``(delta_ref, drive sign)``."""
    smag = math.hypot(sfx, sfy)
    dx, dy, cert = steering_direction(kx, ky, cv, wv, sfx, sfy, smag, par[PAR.f_blend_n],
                                      par[PAR.steer_full_rate_force_n])
    dkin = st[w + WHEEL.delta_kin_rad]
    dref, dsign = nearest_heading(dx, dy, dkin)
    if cert < 1.0:
        lim = cert * par[PAR.steering + STEER.rate_max_radps] * dt
        if dref > dkin + lim:
            dref = dkin + lim
        elif dref < dkin - lim:
            dref = dkin - lim
    st[w + WHEEL.delta_kin_rad] = dref
    return dref, dsign


@njit(cache=True, inline="always")
def slip_feed_forward(par, st, w, dref, kx, ky, wv, fdx, fdy):  # pragma: no cover - jitted
    """Enhanced controller: the steering target turned by the slip angle the linearised tyre needs
    for the wheel's lateral demand (iterated; capped). Returns the new target."""
    nit = int(par[PAR.slip_ff_iterations])
    kya = st[w + WHEEL.kya_npr]
    if nit <= 0 or wv <= 0.0 or kya >= 0.0:
        return dref
    kin = dref
    # rolling forwards (+1) or backwards (-1) along the contact-point velocity
    dsign = 1.0 if math.cos(kin) * kx + math.sin(kin) * ky >= 0.0 else -1.0
    amax = par[PAR.slip_ff_alpha_max_rad]
    for _ in range(nit):
        fyw = -math.sin(dref) * fdx + math.cos(dref) * fdy
        alpha_ff = fyw / kya  # ISO-W: Kya < 0
        if alpha_ff > amax:
            alpha_ff = amax
        elif alpha_ff < -amax:
            alpha_ff = -amax
        dref = kin - dsign * wv * alpha_ff
    return dref


@njit(cache=True, inline="always")
def drive_torque_limit(par, o, omega):  # pragma: no cover - jitted
    """Largest drive torque at the wheel speed ``omega`` (drive block at offset ``o``): the torque
    limit, and the power limit above the corner speed, N m."""
    tlim = par[o + DRIVE.torque_max_nm]
    if abs(omega) * tlim > par[o + DRIVE.power_max_w]:
        tlim = par[o + DRIVE.power_max_w] / abs(omega)
    return tlim


@njit(cache=True, inline="always")
def drive_command(par, st, w, cd, sd, fdx, fdy, along):  # pragma: no cover - jitted
    """Drive torque command of the wheel record at ``w``: its share of the demand along its actual
    heading (cd, sd) times R_e, plus the wheel inertia times the demanded contact acceleration
    ``along``, minus the resistance torque (feed-forward), limited. N m."""
    re = st[w + WHEEL.re_m]
    fxw_dem = cd * fdx + sd * fdy
    tcmd = ((fxw_dem * re + par[PAR.drive + DRIVE.inertia_kgm2] * along / re - st[w + WHEEL.resist_nm])
            * par[PAR.drive_on])
    tlim = drive_torque_limit(par, PAR.drive, st[w + WHEEL.omega_radps])
    if tcmd > tlim:
        tcmd = tlim
    elif tcmd < -tlim:
        tcmd = -tlim
    return tcmd


@njit(cache=True, inline="always")
def resistance_torque(par, fz, vwh, re):  # pragma: no cover - jitted
    """Driving-resistance torque on a wheel (powertrain model): its load share of m (k0 + k1 |v|)
    at its rolling speed ``vwh`` = omega R_e, against the wheel speed with a linearly smoothed
    sign. N m."""
    sgn = min(max(vwh / par[PAR.v_roll_smooth_mps], -1.0), 1.0)
    return -sgn * max(fz, 0.0) / par[PAR.g_mps2] * (par[PAR.resist_k0_mps2] + par[PAR.resist_k1_per_s] * abs(vwh)) * re


@njit(cache=True, inline="always")
def bore_torque(par, fz, mux, vxw, wsr):  # pragma: no cover - jitted
    """Bore torque of the contact patch turning at ``wsr`` relative to the ground, fading with the
    rolling speed |vxw| (regularised Coulomb friction, (2/3) mu F_z r_b at most). N m."""
    fade = max(0.0, 1.0 - abs(vxw) / par[PAR.bore_v_fade_mps])
    if fz <= 0.0 or fade <= 0.0:
        return 0.0
    q = wsr / par[PAR.bore_rate0_radps]
    return -(2.0 / 3.0) * mux * fz * par[PAR.bore_radius_m] * fade * q / math.sqrt(1.0 + q * q)


@njit(cache=True, inline="always")
def wheel_spin_step(par, st, w, ftx, re, my, tcmd, dt):  # pragma: no cover - jitted
    """Wheel spin (semi-implicit Euler; tyre force ``ftx`` at the effective radius ``re`` it acted
    at, resistance torque ``my``) and the drive's first-order torque lag (exact) of the wheel record
    at ``w``. Returns the torque that acted, N m."""
    tact = st[w + WHEEL.torque_nm]
    o = PAR.drive
    domega = (tact - ftx * re + my) / par[o + DRIVE.inertia_kgm2]
    st[w + WHEEL.omega_radps] = st[w + WHEEL.omega_radps] + domega * dt
    if par[o + DRIVE.torque_lag_s] > 0.0:
        st[w + WHEEL.torque_nm] = tcmd + (tact - tcmd) * math.exp(-dt / par[o + DRIVE.torque_lag_s])
    else:
        st[w + WHEEL.torque_nm] = tcmd
    return tact


# ----------------------------------------------------------------------------- steering drive
@njit(cache=True)
def steering_torque(sp, o, e, rate):  # pragma: no cover - jitted
    """Position-controlled steering drive (parameter block :data:`STEER` at offset ``o`` of ``sp``):
    a position loop (rate demand sign(e) min(rate_max, kp |e|, sqrt(2 a_dec |e|))) and a rate loop
    (torque J kv (rate_dem - rate)), torque limited to J acc_max. Returns the torque at the
    steering axis, N m."""
    js = sp[o + STEER.inertia_kgm2]
    acc = sp[o + STEER.acc_max_radps2]
    ae = abs(e)
    rd = min(sp[o + STEER.rate_max_radps], sp[o + STEER.position_gain_1ps] * ae,
             math.sqrt(2.0 * sp[o + STEER.deceleration_fraction] * acc * ae))
    if e < 0.0:
        rd = -rd
    t = js * sp[o + STEER.rate_gain_1ps] * (rd - rate)
    tmax = js * acc
    if t > tmax:
        t = tmax
    elif t < -tmax:
        t = -tmax
    return t


STEER_STATE = layout("SteeringDriveStateLayout", "delta_rad", "delta_rate_radps")
STEER_OUT = layout("SteeringDriveOut", "delta_rad", "delta_rate_radps", "torque_nm")


@njit(cache=True)
def steering_run(sp, st, target, external, dt, out):  # pragma: no cover - jitted
    """Steering rig: a wheel unit alone (no tyre moments) following the angle ``target`` with the
    external torque ``external`` on its axis (n samples each; semi-implicit Euler, as in the
    platform). Advances ``st`` (:data:`STEER_STATE`); rows of ``out``: :data:`STEER_OUT` after each
    step (``torque_nm`` is the drive's torque during the step)."""
    d = st[STEER_STATE.delta_rad]
    rate = st[STEER_STATE.delta_rate_radps]
    js = sp[STEER.inertia_kgm2]
    for k in range(target.shape[0]):
        t = steering_torque(sp, 0, target[k] - d, rate)
        rate += (t + external[k]) / js * dt
        d += rate * dt
        out[k, STEER_OUT.delta_rad] = d
        out[k, STEER_OUT.delta_rate_radps] = rate
        out[k, STEER_OUT.torque_nm] = t
    st[STEER_STATE.delta_rad] = d
    st[STEER_STATE.delta_rate_radps] = rate


# ----------------------------------------------------------------------------- the step
@njit(cache=True)
def platform_step(par, tp, st, ref, dt, out, work):  # pragma: no cover - jitted
    """Advance the closed loop by one step dt; writes one row of :data:`OUT` to ``out``."""
    m = par[PAR.mass_kg]
    psi = st[STATE.psi_rad]
    c = math.cos(psi)
    s = math.sin(psi)
    vex = st[STATE.v_x_mps]
    vey = st[STATE.v_y_mps]
    r = st[STATE.yaw_rate_radps]
    # ---------------- controller: demanded acceleration (P), yaw acceleration
    apx, apy, rdd = demand(par, st, ref, c, s)
    afx = c * ref[REF.a_ff_x_mps2] + s * ref[REF.a_ff_y_mps2]  # feed-forward in P (steering at standstill)
    afy = -s * ref[REF.a_ff_x_mps2] + c * ref[REF.a_ff_y_mps2]
    vpx = c * vex + s * vey  # platform velocity in P
    vpy = -s * vex + c * vey
    # velocity that the kinematic steering aligns the wheels with: measured, or (weight q) the
    # reference velocity, which keeps the tyres' own forces out of the steering loop
    q = par[PAR.steer_reference_weight]
    rvx = ref[REF.v_x_mps]
    rvy = ref[REF.v_y_mps]
    kvx = (1.0 - q) * vpx + q * (c * rvx + s * rvy)
    kvy = (1.0 - q) * vpy + q * (-s * rvx + c * rvy)
    kr = (1.0 - q) * r + q * ref[REF.yaw_rate_radps]
    fsum_x = 0.0
    fsum_y = 0.0
    msum = 0.0
    steer_react = 0.0
    beyond = 0.0
    lift = 0.0
    for i in range(3):
        w = STATE.wheels + WHEEL.size * i
        o = OUT.wheels + WHEEL_OUT.size * i
        wx = par[PAR.wheel_x_m + i]
        wy = par[PAR.wheel_y_m + i]
        delta = st[w + WHEEL.delta_rad]
        # ---- force distribution (demand) and kinematic steering
        fdx, fdy, qload = distributed_force(par, apx, apy, rdd, i)
        fmag = math.hypot(fdx, fdy)
        if qload > 0.0:
            mu_dem = fmag / (par[PAR.mu_peak] * qload)
        else:
            mu_dem = math.inf
        if mu_dem > 1.0:
            beyond = 1.0
        cvx, cvy = contact_point_velocity_kernel(vpx, vpy, r, wx, wy)
        kx, ky = contact_point_velocity_kernel(kvx, kvy, kr, wx, wy)  # the one the steering aligns with
        cv = math.hypot(kx, ky)
        wv = min(cv / par[PAR.v_blend_mps], 1.0)
        # at standstill the wheel turns towards its share of the feed-forward demand; the
        # feedback part follows creeping errors and made the steering hunt
        sfx, sfy, _ = distributed_force(par, afx, afy, ref[REF.yaw_acc_radps2], i)
        dref, _ = kinematic_target(par, st, w, kx, ky, cv, wv, sfx, sfy, dt)
        dref = slip_feed_forward(par, st, w, dref, kx, ky, wv, fdx, fdy)
        # ---- drive torque command from the wheel-frame longitudinal force (actual heading)
        cd = math.cos(delta)
        sd = math.sin(delta)
        along = cd * (apx - rdd * wy) + sd * (apy + rdd * wx)  # demanded contact acceleration
        tcmd = drive_command(par, st, w, cd, sd, fdx, fdy, along)
        # ---- tyre: load, slip velocities, relaxed slips, Magic Formula
        fz = qs_loads(par, st[STATE.a_x_mps2], st[STATE.a_y_mps2], i)
        if fz <= 0.0:
            lift = 1.0
        vxw = cd * cvx + sd * cvy
        vyw = -sd * cvx + cd * cvy
        re = st[w + WHEEL.re_m]  # the effective radius of the last step (the tyre updates it)
        omega = st[w + WHEEL.omega_radps]
        # (inline rather than a stage function: measured 1-2 % faster in the hour-long loop)
        smin = par[PAR.sigma_min_m]
        kmax = par[PAR.kappa_max]
        tmax = par[PAR.tan_alpha_max]
        tau = par[PAR.carcass_damping_time_s]
        u0 = st[w + WHEEL.u_m]
        v0 = st[w + WHEEL.v_m]
        sx = max(st[w + WHEEL.sigma_x_m], smin)
        sy = max(st[w + WHEEL.sigma_y_m], smin)
        u1, v1, kap, tal = relaxed_slip_step(u0, v0, vxw - omega * re, vyw, vxw, sx, sy, dt, kmax, tmax, smin)
        kap += tau * (u1 - u0) / dt / sx  # Kelvin-Voigt carcass damping
        tal -= tau * (v1 - v0) / dt / sy
        kap = min(max(kap, -kmax), kmax)
        tal = min(max(tal, -tmax), tmax)
        alp = math.atan(tal)
        sv = 1.0
        if vxw < 0.0:
            sv = -1.0
        nw = par[PAR.wheels_per_unit]  # twin wheels: each carries fz / n at the unit's slips
        res = mf52_all(tp, fz / nw, kap, alp, 0.0, abs(vxw))
        st[w + WHEEL.u_m] = u1
        st[w + WHEEL.v_m] = v1
        if fz > 0.0:
            st[w + WHEEL.sigma_x_m] = res[7]
            st[w + WHEEL.sigma_y_m] = res[8]
            st[w + WHEEL.re_m] = res[9]
            st[w + WHEEL.kya_npr] = nw * res[6]
            st[w + WHEEL.mux] = res[10]
        ftx = nw * res[0]
        fty = nw * res[1]
        mz = nw * sv * res[2] * par[PAR.aligning_on]
        my = resistance_torque(par, fz, omega * re, re)
        st[w + WHEEL.resist_nm] = my
        mux = st[w + WHEEL.mux]
        if fz > 0.0 and mux > 0.0:
            mu_use = math.hypot(ftx, fty) / (mux * fz)
        else:
            mu_use = 0.0
        # ---- bore torque (standstill) and steering drive (position control)
        drate = st[w + WHEEL.delta_rate_radps]
        mb = bore_torque(par, fz, mux, vxw, drate + r)  # the unit's yaw rate relative to the ground
        tst = steering_torque(par, PAR.steering, dref - delta, drate)
        steer_react += tst
        # ---- forces to P
        fpx = cd * ftx - sd * fty
        fpy = sd * ftx + cd * fty
        fsum_x += fpx
        fsum_y += fpy
        msum += wx * fpy - wy * fpx
        # ---- wheel spin and drive torque lag
        tact = wheel_spin_step(par, st, w, ftx, re, my, tcmd, dt)
        work[WORK.unit_torque_nm + i] = tst + mz + mb
        out[o + WHEEL_OUT.fz_n] = fz
        out[o + WHEEL_OUT.fx_n] = ftx
        out[o + WHEEL_OUT.fy_n] = fty
        out[o + WHEEL_OUT.mz_nm] = mz
        out[o + WHEEL_OUT.kappa] = kap
        out[o + WHEEL_OUT.alpha_rad] = alp
        out[o + WHEEL_OUT.delta_ref_rad] = dref
        out[o + WHEEL_OUT.steer_torque_nm] = tst
        out[o + WHEEL_OUT.torque_nm] = tact
        out[o + WHEEL_OUT.torque_cmd_nm] = tcmd
        out[o + WHEEL_OUT.mu_use] = mu_use
        out[o + WHEEL_OUT.mu_dem] = mu_dem
        out[o + WHEEL_OUT.resist_nm] = my
    # ---------------- body
    aex = (c * fsum_x - s * fsum_y) / m
    aey = (s * fsum_x + c * fsum_y) / m
    rdot = (msum - steer_react) / par[PAR.yaw_inertia_kgm2]
    js = par[PAR.steering + STEER.inertia_kgm2]
    for i in range(3):
        w = STATE.wheels + WHEEL.size * i
        o = OUT.wheels + WHEEL_OUT.size * i
        dacc = work[WORK.unit_torque_nm + i] / js - rdot  # steering acceleration relative to P
        st[w + WHEEL.delta_rate_radps] += dacc * dt
        st[w + WHEEL.delta_rad] += st[w + WHEEL.delta_rate_radps] * dt
        out[o + WHEEL_OUT.delta_rad] = st[w + WHEEL.delta_rad]
        out[o + WHEEL_OUT.delta_rate_radps] = st[w + WHEEL.delta_rate_radps]
        out[o + WHEEL_OUT.omega_radps] = st[w + WHEEL.omega_radps]
    st[STATE.v_x_mps] = vex + aex * dt
    st[STATE.v_y_mps] = vey + aey * dt
    st[STATE.yaw_rate_radps] = r + rdot * dt
    st[STATE.x_m] += st[STATE.v_x_mps] * dt
    st[STATE.y_m] += st[STATE.v_y_mps] * dt
    st[STATE.psi_rad] = psi + st[STATE.yaw_rate_radps] * dt
    apx_act = fsum_x / m
    apy_act = fsum_y / m
    st[STATE.a_x_mps2] = apx_act
    st[STATE.a_y_mps2] = apy_act
    st[STATE.yaw_acc_radps2] = rdot
    # specific force at the head (planar): a + rdot e_z x h - r^2 h (yaw rate after the step,
    # as recorded)
    hx = par[PAR.head_x_m]
    hy = par[PAR.head_y_m]
    r = st[STATE.yaw_rate_radps]
    out[OUT.x_m] = st[STATE.x_m]
    out[OUT.y_m] = st[STATE.y_m]
    out[OUT.psi_rad] = st[STATE.psi_rad]
    out[OUT.v_x_mps] = st[STATE.v_x_mps]
    out[OUT.v_y_mps] = st[STATE.v_y_mps]
    out[OUT.yaw_rate_radps] = r
    out[OUT.yaw_acc_radps2] = rdot
    out[OUT.a_e_x_mps2] = aex
    out[OUT.a_e_y_mps2] = aey
    out[OUT.v_p_x_mps] = c * st[STATE.v_x_mps] + s * st[STATE.v_y_mps]
    out[OUT.v_p_y_mps] = -s * st[STATE.v_x_mps] + c * st[STATE.v_y_mps]
    out[OUT.a_x_mps2] = apx_act
    out[OUT.a_y_mps2] = apy_act
    out[OUT.f_head_x_mps2] = apx_act - rdot * hy - r * r * hx
    out[OUT.f_head_y_mps2] = apy_act + rdot * hx - r * r * hy
    out[OUT.a_dem_x_mps2] = apx
    out[OUT.a_dem_y_mps2] = apy
    out[OUT.yaw_acc_dem_radps2] = rdd
    out[OUT.beyond_friction] = beyond
    out[OUT.lift_off] = lift
    return 0


@njit(cache=True)
def platform_run(par, tp, st, ref, dt, every, first, out):  # pragma: no cover - jitted
    """Run :func:`platform_step` over every row of ``ref`` (n, REF.size); store the output of every
    step whose count (from the initial state, ``first`` steps done before this call) is a multiple
    of ``every`` in ``out`` (rows as needed). ``st`` is advanced in place; returns the rows stored."""
    row = np.empty(OUT.size)
    work = np.empty(WORK.size)
    n = ref.shape[0]
    j = 0
    for k in range(n):
        platform_step(par, tp, st, ref[k], dt, row, work)
        if (first + k + 1) % every == 0 and j < out.shape[0]:
            out[j, :] = row
            j += 1
    return j
