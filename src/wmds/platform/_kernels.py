"""Numba kernels of the planar platform dynamics (04-platform.md; docs/platform-dynamics.md).

One fixed step of the closed loop (controller + wheel units + tyres + planar body) is
:func:`platform_step`; :func:`platform_run` loops it over a whole reference record. Everything
is scalar arithmetic on flat float64 arrays, allocation-free:

- ``par``: platform/controller parameters, index map :data:`PAR` (built by
  ``_dynamics.pack_parameters``);
- ``tp``: the Magic Formula parameter array (``MagicFormula.as_array()``);
- ``st``: the state, owned by the simulation, index map :data:`ST` (body) and per wheel
  ``WHEEL0 + WSTRIDE * i + W_*``;
- ``ref``: one row of the reference, columns :data:`REF`;
- ``out``: one output row, columns :data:`CHANNELS`.

Frames: earth E, platform P (origin at the centroid of the wheel triangle, below the CoG), wheel
W_i (x along the wheel heading, ISO-W as the tyre). Steering angle delta_i: heading of wheel i in
P, continuous (not wrapped).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from wmds.tyre._kernels import mf52_all, relaxed_slip_step

# ----------------------------------------------------------------------------- index maps
_PAR_NAMES = (
    "mass", "yaw_inertia", "cog_height", "g",
    "w1x", "w1y", "w2x", "w2y", "w3x", "w3y",          # wheel contact points in P, m
    "t1x", "t1y", "t2x", "t2y", "t3x", "t3y",          # unit tangents e_z x r_i/|r_i|
    "radius_sum",                                      # sum of |r_i|, m
    "inv00", "inv01", "inv02", "inv10", "inv11", "inv12", "inv20", "inv21", "inv22",  # load matrix^-1
    "steer_inertia", "steer_kp", "steer_kv", "steer_rate_max", "steer_acc_max", "steer_dec_frac",
    "wheel_inertia", "torque_lag", "wheel_torque_max", "power_max",
    "k_v", "k_p", "k_r", "k_psi",
    "v_blend", "f_blend", "carcass_damping_time", "kappa_max", "tan_alpha_max", "sigma_min",
    "mu_peak", "v_roll_smooth", "slip_ff_iterations", "slip_ff_alpha_max",
    "head_x", "head_y",
    "bore_radius", "bore_rate0", "bore_v_fade", "aligning_on", "steer_reference_weight",
    "wheels_per_unit",
    "resist_k0", "resist_k1", "drive_on",              # driving resistance F_R = m (k0 + k1 v); 0 = coast
    "steer_full_rate_force",                           # wheel force at which the target may jump, N
)
PAR: dict[str, int] = {n: i for i, n in enumerate(_PAR_NAMES)}
N_PAR = len(_PAR_NAMES)

_ST_NAMES = ("x", "y", "psi", "vx", "vy", "r", "apx", "apy", "rdot")
ST: dict[str, int] = {n: i for i, n in enumerate(_ST_NAMES)}
WHEEL0 = 10
WSTRIDE = 13
_W_NAMES = ("delta", "delta_rate", "omega", "torque", "u", "v", "sigx", "sigy", "re", "kya", "mux", "my",
            "delta_kin")  # delta_kin: the (rate-limited) kinematic steering target
W: dict[str, int] = {n: i for i, n in enumerate(_W_NAMES)}
N_ST = WHEEL0 + 3 * WSTRIDE

_REF_NAMES = ("a_ff_x", "a_ff_y", "v_x", "v_y", "x", "y", "psi", "r", "rdot")
REF: dict[str, int] = {n: i for i, n in enumerate(_REF_NAMES)}
N_REF = len(_REF_NAMES)

_BODY_CHANNELS = (
    "x_m", "y_m", "psi_rad", "v_x_mps", "v_y_mps", "yaw_rate_radps", "yaw_acc_radps2",
    "a_e_x_mps2", "a_e_y_mps2", "v_p_x_mps", "v_p_y_mps", "a_x_mps2", "a_y_mps2",
    "f_head_x_mps2", "f_head_y_mps2", "a_dem_x_mps2", "a_dem_y_mps2", "yaw_acc_dem_radps2",
    "beyond_friction", "lift_off",
)
_WHEEL_CHANNELS = (
    "fz{}_n", "fx{}_n", "fy{}_n", "mz{}_nm", "kappa{}", "alpha{}_rad", "delta{}_rad",
    "delta_rate{}_radps", "delta_ref{}_rad", "steer_torque{}_nm", "omega{}_radps", "torque{}_nm",
    "torque_cmd{}_nm", "mu_use{}", "mu_dem{}", "resist{}_nm",
)
CHANNELS: tuple[str, ...] = _BODY_CHANNELS + tuple(
    c.format(i + 1) for i in range(3) for c in _WHEEL_CHANNELS)
"""Output columns of :func:`platform_run` (``t_s`` is added by the wrapper)."""
NB = len(_BODY_CHANNELS)
NW = len(_WHEEL_CHANNELS)
N_OUT = len(CHANNELS)


# ----------------------------------------------------------------------------- small pieces
@njit(cache=True)
def qs_loads(par, ax, ay, i):  # pragma: no cover - jitted
    """Quasi-static load of wheel i for the platform acceleration (ax, ay) in P, N
    (``quasi_static_wheel_loads``; inverse of the support matrix precomputed)."""
    m = par[0]
    b0 = m * par[3]
    b1 = -m * ax * par[2]
    b2 = -m * ay * par[2]
    k = 17 + 3 * i
    return par[k] * b0 + par[k + 1] * b1 + par[k + 2] * b2


@njit(cache=True)
def distributed_force(par, ax, ay, rdot, i):  # pragma: no cover - jitted
    """Wheel i's force in P from the point-mass demand (``distribute_forces``); returns
    ``(fx, fy, quasi-static load)``."""
    m = par[0]
    load = qs_loads(par, ax, ay, i)
    share = load / (m * par[3])
    fyaw = par[1] * rdot / par[16]
    fx = share * m * ax + fyaw * par[10 + 2 * i]
    fy = share * m * ay + fyaw * par[11 + 2 * i]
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


@njit(cache=True)
def steering_torque(par, e, rate):  # pragma: no cover - jitted
    """Position-controlled steering drive: cascade of a position loop (rate demand
    sign(e) min(rate_max, kp |e|, sqrt(2 a_dec |e|))) and a rate loop (torque J kv (rate_dem -
    rate)), torque limited to J acc_max. Returns the torque at the steering axis, N m."""
    js = par[26]
    ae = abs(e)
    rd = min(par[29], par[27] * ae, math.sqrt(2.0 * par[31] * par[30] * ae))
    if e < 0.0:
        rd = -rd
    t = js * par[28] * (rd - rate)
    tmax = js * par[30]
    if t > tmax:
        t = tmax
    elif t < -tmax:
        t = -tmax
    return t


@njit(cache=True)
def steering_step_run(par, angle, n, dt):  # pragma: no cover - jitted
    """Steering rig: a wheel unit alone (no tyre moments) answering a step of ``angle`` from
    rest; returns the angle history (n samples, semi-implicit Euler)."""
    d = 0.0
    rate = 0.0
    out = np.empty(n)
    for k in range(n):
        t = steering_torque(par, angle - d, rate)
        rate += t / par[26] * dt
        d += rate * dt
        out[k] = d
    return out


# ----------------------------------------------------------------------------- the step
@njit(cache=True)
def platform_step(par, tp, st, ref, dt, out):  # pragma: no cover - jitted
    """Advance the closed loop by one step dt; writes one row of :data:`CHANNELS` to ``out``."""
    m = par[0]
    jz = par[1]
    psi = st[2]
    c = math.cos(psi)
    s = math.sin(psi)
    vex = st[3]
    vey = st[4]
    r = st[5]
    # ---------------- controller: demanded acceleration (E), yaw acceleration
    adx = ref[0] + par[36] * (ref[2] - vex) + par[37] * (ref[4] - st[0])
    ady = ref[1] + par[36] * (ref[3] - vey) + par[37] * (ref[5] - st[1])
    rdd = ref[8] + par[38] * (ref[7] - r) + par[39] * (ref[6] - psi)
    apx = c * adx + s * ady  # demand in P
    apy = -s * adx + c * ady
    afx = c * ref[0] + s * ref[1]  # feed-forward demand in P (steering direction at standstill)
    afy = -s * ref[0] + c * ref[1]
    vpx = c * vex + s * vey  # platform velocity in P
    vpy = -s * vex + c * vey
    # velocity that the kinematic steering aligns the wheels with: measured, or (weight q) the
    # reference velocity, which keeps the tyres' own forces out of the steering loop
    q = par[56]
    kvx = (1.0 - q) * vpx + q * (c * ref[2] + s * ref[3])
    kvy = (1.0 - q) * vpy + q * (-s * ref[2] + c * ref[3])
    kr = (1.0 - q) * r + q * ref[7]
    fsum_x = 0.0
    fsum_y = 0.0
    msum = 0.0
    steer_react = 0.0
    beyond = 0.0
    lift = 0.0
    for i in range(3):
        b = 10 + 13 * i
        wx = par[4 + 2 * i]
        wy = par[5 + 2 * i]
        delta = st[b]
        drate = st[b + 1]
        omega = st[b + 2]
        # ---- force distribution (demand) and kinematic steering
        fdx, fdy, qload = distributed_force(par, apx, apy, rdd, i)
        fmag = math.hypot(fdx, fdy)
        if qload > 0.0:
            mu_dem = fmag / (par[46] * qload)
        else:
            mu_dem = math.inf
        if mu_dem > 1.0:
            beyond = 1.0
        cvx = vpx - r * wy  # contact-point velocity in P
        cvy = vpy + r * wx
        kx = kvx - kr * wy  # the one the steering aligns with
        ky = kvy + kr * wx
        cv = math.hypot(kx, ky)
        wv = min(cv / par[40], 1.0)
        # at standstill the wheel turns towards its share of the feed-forward demand; the
        # feedback part follows creeping errors and made the steering hunt
        sfx, sfy, _ = distributed_force(par, afx, afy, ref[8], i)
        smag = math.hypot(sfx, sfy)
        dx, dy, cert = steering_direction(kx, ky, cv, wv, sfx, sfy, smag, par[41], par[61])
        # the nearer heading seen from the last target, which moves at most at the steering
        # rate limit times the certainty (a small or ill-defined demand is followed slowly)
        dkin = st[b + 12]
        dref, dsign = nearest_heading(dx, dy, dkin)
        if cert < 1.0:
            lim = cert * par[29] * dt
            if dref > dkin + lim:
                dref = dkin + lim
            elif dref < dkin - lim:
                dref = dkin - lim
        st[b + 12] = dref
        # ---- enhanced controller: slip-angle feed-forward from the linearised tyre
        nit = int(par[48])
        if nit > 0 and wv > 0.0 and st[b + 9] < 0.0:
            kin = dref
            # rolling forwards (+1) or backwards (-1) along the contact-point velocity
            dsign = 1.0 if math.cos(kin) * kx + math.sin(kin) * ky >= 0.0 else -1.0
            alpha_ff = 0.0
            for _ in range(nit):
                fyw = -math.sin(dref) * fdx + math.cos(dref) * fdy
                alpha_ff = fyw / st[b + 9]  # ISO-W: Kya < 0
                amax = par[49]
                if alpha_ff > amax:
                    alpha_ff = amax
                elif alpha_ff < -amax:
                    alpha_ff = -amax
                dref = kin - dsign * wv * alpha_ff
        # ---- drive torque command from the wheel-frame longitudinal force (actual heading)
        cd = math.cos(delta)
        sd = math.sin(delta)
        re = st[b + 8]
        fxw_dem = cd * fdx + sd * fdy
        along = cd * (apx - rdd * wy) + sd * (apy + rdd * wx)  # demanded contact acceleration
        tcmd = (fxw_dem * re + par[32] * along / re - st[b + 11]) * par[60]  # + resistance feed-forward
        tlim = par[34]
        if abs(omega) * tlim > par[35]:
            tlim = par[35] / abs(omega)
        if tcmd > tlim:
            tcmd = tlim
        elif tcmd < -tlim:
            tcmd = -tlim
        # ---- tyre: load, slip velocities, relaxed slips, Magic Formula
        fz = qs_loads(par, st[6], st[7], i)
        if fz <= 0.0:
            lift = 1.0
        vxw = cd * cvx + sd * cvy
        vyw = -sd * cvx + cd * cvy
        vsx = vxw - omega * re
        u0 = st[b + 4]
        v0 = st[b + 5]
        sx = max(st[b + 6], par[45])
        sy = max(st[b + 7], par[45])
        u1, v1, kap, tal = relaxed_slip_step(u0, v0, vsx, vyw, vxw, sx, sy, dt, par[43], par[44], par[45])
        kap += par[42] * (u1 - u0) / dt / sx  # Kelvin-Voigt carcass damping
        tal -= par[42] * (v1 - v0) / dt / sy
        kap = min(max(kap, -par[43]), par[43])
        tal = min(max(tal, -par[44]), par[44])
        alp = math.atan(tal)
        sv = 1.0
        if vxw < 0.0:
            sv = -1.0
        nw = par[57]  # twin wheels: each carries fz / nw at the unit's slips
        res = mf52_all(tp, fz / nw, kap, alp, 0.0, abs(vxw))
        ftx = nw * res[0]
        fty = nw * res[1]
        mz = nw * sv * res[2] * par[55]
        # driving resistance (powertrain model): this wheel's load share of m (k0 + k1 |v|) at
        # its rolling speed omega re, against the wheel speed with a linearly smoothed sign
        vwh = omega * re
        sgn = min(max(vwh / par[47], -1.0), 1.0)
        my = -sgn * max(fz, 0.0) / par[3] * (par[58] + par[59] * abs(vwh)) * re
        st[b + 4] = u1
        st[b + 5] = v1
        st[b + 11] = my
        if fz > 0.0:
            st[b + 6] = res[7]
            st[b + 7] = res[8]
            st[b + 8] = res[9]
            st[b + 9] = nw * res[6]
            st[b + 10] = res[10]
        mux = st[b + 10]
        if fz > 0.0 and mux > 0.0:
            mu_use = math.hypot(ftx, fty) / (mux * fz)
        else:
            mu_use = 0.0
        # ---- bore torque (standstill), fading with the rolling speed
        wsr = drate + r  # yaw rate of the wheel unit relative to the ground
        fade = max(0.0, 1.0 - abs(vxw) / par[54])
        mb = 0.0
        if fz > 0.0 and fade > 0.0:
            q = wsr / par[53]
            mb = -(2.0 / 3.0) * mux * fz * par[52] * fade * q / math.sqrt(1.0 + q * q)
        # ---- steering drive (position control)
        tst = steering_torque(par, dref - delta, drate)
        steer_react += tst
        # ---- forces to P
        fpx = cd * ftx - sd * fty
        fpy = sd * ftx + cd * fty
        fsum_x += fpx
        fsum_y += fpy
        msum += wx * fpy - wy * fpx
        # ---- wheel-unit states (semi-implicit Euler; torque lag exact)
        tact = st[b + 3]
        domega = (tact - ftx * re + my) / par[32]
        st[b + 2] = omega + domega * dt
        if par[33] > 0.0:
            st[b + 3] = tcmd + (tact - tcmd) * math.exp(-dt / par[33])
        else:
            st[b + 3] = tcmd
        o = NB + NW * i
        out[o + 0] = fz
        out[o + 1] = ftx
        out[o + 2] = fty
        out[o + 3] = mz
        out[o + 4] = kap
        out[o + 5] = alp
        out[o + 8] = dref
        out[o + 9] = tst
        out[o + 11] = tact
        out[o + 12] = tcmd
        out[o + 13] = mu_use
        out[o + 14] = mu_dem
        out[o + 15] = my
        # steering acceleration needs the platform's yaw acceleration: stash the torques
        out[o + 6] = tst + mz + mb  # temporarily: total torque on the wheel unit
    # ---------------- body
    aex = (c * fsum_x - s * fsum_y) / m
    aey = (s * fsum_x + c * fsum_y) / m
    rdot = (msum - steer_react) / jz
    for i in range(3):
        b = 10 + 13 * i
        o = NB + NW * i
        dacc = out[o + 6] / par[26] - rdot
        st[b + 1] += dacc * dt
        st[b] += st[b + 1] * dt
        out[o + 6] = st[b]
        out[o + 7] = st[b + 1]
        out[o + 10] = st[b + 2]
    st[3] = vex + aex * dt
    st[4] = vey + aey * dt
    st[5] = r + rdot * dt
    st[0] += st[3] * dt
    st[1] += st[4] * dt
    st[2] = psi + st[5] * dt
    apx_act = fsum_x / m
    apy_act = fsum_y / m
    st[6] = apx_act
    st[7] = apy_act
    st[8] = rdot
    # specific force at the head (planar): a + rdot e_z x h - r^2 h (yaw rate after the step,
    # as recorded)
    hx = par[50]
    hy = par[51]
    r = st[5]
    out[0] = st[0]
    out[1] = st[1]
    out[2] = st[2]
    out[3] = st[3]
    out[4] = st[4]
    out[5] = st[5]
    out[6] = rdot
    out[7] = aex
    out[8] = aey
    out[9] = c * st[3] + s * st[4]
    out[10] = -s * st[3] + c * st[4]
    out[11] = apx_act
    out[12] = apy_act
    out[13] = apx_act - rdot * hy - r * r * hx
    out[14] = apy_act + rdot * hx - r * r * hy
    out[15] = apx
    out[16] = apy
    out[17] = rdd
    out[18] = beyond
    out[19] = lift
    return 0


@njit(cache=True)
def platform_run(par, tp, st, ref, dt, every, out):  # pragma: no cover - jitted
    """Run :func:`platform_step` over every row of ``ref`` (n, N_REF); store every ``every``-th
    output row in ``out`` (n // every, N_OUT). ``st`` is advanced in place."""
    row = np.empty(N_OUT)
    n = ref.shape[0]
    j = 0
    for k in range(n):
        platform_step(par, tp, st, ref[k], dt, row)
        if (k + 1) % every == 0 and j < out.shape[0]:
            out[j, :] = row
            j += 1
    return j
