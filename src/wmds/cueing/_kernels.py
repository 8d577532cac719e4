"""numba kernels of the motion-cueing algorithms (one time step at a time, 1 kHz loops).

The WMDS ideal MCA works on three arrays laid out once here: parameters :data:`PAR` (packed by
``IdealMca.parameter_array``), the state :data:`STATE` (``IdealMcaState``) and the output rows
:data:`OUT` (the channels of ``McaResult``); the kernel and its plain-Python reference read them by
these names only.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from wmds._layout import layout

PAR = layout(
    "IdealMcaPar",
    "scale", "yaw_scale",
    "alpha_x", "alpha_y",                   # tilt low-passes: 1 - exp(-dt / T), exact discretisation
    "g_mps2", "tilt_max_rad", "tilt_rate_max_radps", "tilt_acc_max_radps2",
    "washout_acc_max_mps2", "washout_jerk_max_mps3",
    "washout_kp_1ps2", "washout_kd_1ps",    # position loop: w^2 and 2 zeta w
)
STATE = layout(
    "IdealMcaStateLayout",
    "lp_x_mps2", "lp_y_mps2",               # tilt low-pass outputs
    "tilt_x_rad", "tilt_rate_x_radps", "tilt_y_rad", "tilt_rate_y_radps",
    "psi_rad", "x_m", "y_m", "v_x_mps", "v_y_mps",  # platform pose and velocity (E)
    "a_washout_x_mps2", "a_washout_y_mps2",
)
OUT = layout(
    "IdealMcaOut",
    "a_ref_x_mps2", "a_ref_y_mps2", "tilt_x_rad", "tilt_y_rad", "tilt_rate_x_radps",
    "tilt_rate_y_radps", "tilt_acc_x_radps2", "tilt_acc_y_radps2", "a_cmd_x_mps2", "a_cmd_y_mps2",
    "a_washout_x_mps2", "a_washout_y_mps2", "v_x_mps", "v_y_mps", "x_m", "y_m", "psi_rad",
)


@njit(cache=True)
def rate_limited_step(target, x, xdot, rate_max, acc_max, dt):
    """One step of a second-order rate limiter that tracks ``target`` without overshoot.

    The velocity is steered towards the fastest speed from which the discrete update can still
    stop at the target with ``acc_max``: stopping from ``v = n a dt`` takes the distance
    ``n (n + 1) a dt^2 / 2``, so ``v = a dt (sqrt(1/4 + 2 |e| / (a dt^2)) - 1/2)`` (the
    continuous ``sqrt(2 a |e|)`` overshoots by about ``v dt / 2``), capped by ``rate_max`` and
    ``|e|/dt``. The velocity changes by at most ``acc_max dt`` per step, so ``|xdot| <= rate_max``
    and ``|xddot| <= acc_max`` always.

    Returns
    -------
    x, xdot : float
        State after the step.
    """
    e = target - x
    adt = acc_max * dt
    desired = min(rate_max, adt * (math.sqrt(0.25 + 2.0 * abs(e) / (adt * dt)) - 0.5), abs(e) / dt)
    if e < 0.0:
        desired = -desired
    dv = desired - xdot
    step = acc_max * dt
    if dv > step:
        dv = step
    elif dv < -step:
        dv = -step
    xdot = xdot + dv
    x = x + xdot * dt
    return x, xdot


@njit(cache=True)
def ideal_mca_kernel(par, st, a_x, a_y, yaw_rate, dt, out):  # pragma: no cover - jitted
    """The WMDS "ideal" MCA over a record (see ``wmds.cueing.IdealMca``), advancing ``st`` in place.

    Row k of ``out`` (layout :data:`OUT`) is the state after input sample k.
    """
    n = a_x.size
    scale = par[PAR.scale]
    g = par[PAR.g_mps2]
    tilt_max = par[PAR.tilt_max_rad]
    rate_max = par[PAR.tilt_rate_max_radps]
    acc_max = par[PAR.tilt_acc_max_radps2]
    wo_acc_max = par[PAR.washout_acc_max_mps2]
    jstep = par[PAR.washout_jerk_max_mps3] * dt
    lp_x = st[STATE.lp_x_mps2]
    lp_y = st[STATE.lp_y_mps2]
    tx = st[STATE.tilt_x_rad]
    txd = st[STATE.tilt_rate_x_radps]
    ty = st[STATE.tilt_y_rad]
    tyd = st[STATE.tilt_rate_y_radps]
    psi = st[STATE.psi_rad]
    px = st[STATE.x_m]
    py = st[STATE.y_m]
    vx = st[STATE.v_x_mps]
    vy = st[STATE.v_y_mps]
    wx = st[STATE.a_washout_x_mps2]
    wy = st[STATE.a_washout_y_mps2]
    for k in range(n):
        ax_ref = scale * a_x[k]
        ay_ref = scale * a_y[k]
        # tilt channel: low-pass, tilt angle, clipping, rate limiting
        lp_x += par[PAR.alpha_x] * (ax_ref - lp_x)
        lp_y += par[PAR.alpha_y] * (ay_ref - lp_y)
        tgt_x = math.asin(min(1.0, max(-1.0, lp_x / g)))
        tgt_x = min(tilt_max, max(-tilt_max, tgt_x))
        tx_old = txd
        ty_old = tyd
        tx, txd = rate_limited_step(tgt_x, tx, txd, rate_max, acc_max, dt)
        # roll after pitch: gravity along y is g cos(tilt_x) sin(tilt_y)
        tgt_y = math.asin(min(1.0, max(-1.0, lp_y / (g * math.cos(tx)))))
        tgt_y = min(tilt_max, max(-tilt_max, tgt_y))
        ty, tyd = rate_limited_step(tgt_y, ty, tyd, rate_max, acc_max, dt)
        # translational channel (platform frame P), no high-pass: the platform acceleration
        # that makes the head's specific force equal a_ref exactly (see head_specific_force)
        atr_x = (ax_ref - g * math.sin(tx)) / math.cos(tx)
        atr_y = (ay_ref - math.sin(ty) * (g * math.cos(tx) - math.sin(tx) * atr_x)) / math.cos(ty)
        # yaw
        r = par[PAR.yaw_scale] * yaw_rate[k]
        c = math.cos(psi)
        s = math.sin(psi)
        # washout towards the centre (earth frame E), magnitude and jerk limited
        dwx = -par[PAR.washout_kp_1ps2] * px - par[PAR.washout_kd_1ps] * vx
        dwy = -par[PAR.washout_kp_1ps2] * py - par[PAR.washout_kd_1ps] * vy
        mag = math.hypot(dwx, dwy)
        if mag > wo_acc_max:
            dwx *= wo_acc_max / mag
            dwy *= wo_acc_max / mag
        jx = dwx - wx
        jy = dwy - wy
        jmag = math.hypot(jx, jy)
        if jmag > jstep:
            jx *= jstep / jmag
            jy *= jstep / jmag
        wx += jx
        wy += jy
        # platform acceleration in E, semi-implicit Euler
        aex = c * atr_x - s * atr_y + wx
        aey = s * atr_x + c * atr_y + wy
        vx += aex * dt
        vy += aey * dt
        px += vx * dt
        py += vy * dt
        psi += r * dt
        out[k, OUT.a_ref_x_mps2] = ax_ref
        out[k, OUT.a_ref_y_mps2] = ay_ref
        out[k, OUT.tilt_x_rad] = tx
        out[k, OUT.tilt_y_rad] = ty
        out[k, OUT.tilt_rate_x_radps] = txd
        out[k, OUT.tilt_rate_y_radps] = tyd
        out[k, OUT.tilt_acc_x_radps2] = (txd - tx_old) / dt
        out[k, OUT.tilt_acc_y_radps2] = (tyd - ty_old) / dt
        out[k, OUT.a_cmd_x_mps2] = atr_x
        out[k, OUT.a_cmd_y_mps2] = atr_y
        out[k, OUT.a_washout_x_mps2] = wx
        out[k, OUT.a_washout_y_mps2] = wy
        out[k, OUT.v_x_mps] = vx
        out[k, OUT.v_y_mps] = vy
        out[k, OUT.x_m] = px
        out[k, OUT.y_m] = py
        out[k, OUT.psi_rad] = psi
    st[STATE.lp_x_mps2] = lp_x
    st[STATE.lp_y_mps2] = lp_y
    st[STATE.tilt_x_rad] = tx
    st[STATE.tilt_rate_x_radps] = txd
    st[STATE.tilt_y_rad] = ty
    st[STATE.tilt_rate_y_radps] = tyd
    st[STATE.psi_rad] = psi
    st[STATE.x_m] = px
    st[STATE.y_m] = py
    st[STATE.v_x_mps] = vx
    st[STATE.v_y_mps] = vy
    st[STATE.a_washout_x_mps2] = wx
    st[STATE.a_washout_y_mps2] = wy
    return out


def ideal_mca_reference(par, st, a_x, a_y, yaw_rate, dt):
    """Plain-Python reference of :func:`ideal_mca_kernel` (for tests; slow). Returns the output
    rows; ``st`` is advanced in place."""
    P, S, O = PAR, STATE, OUT
    n = len(a_x)
    out = np.empty((n, O.size))
    scale, g = par[P.scale], par[P.g_mps2]
    tilt_max, rate_max, acc_max = par[P.tilt_max_rad], par[P.tilt_rate_max_radps], par[P.tilt_acc_max_radps2]
    lp = [st[S.lp_x_mps2], st[S.lp_y_mps2]]
    tilt = [st[S.tilt_x_rad], st[S.tilt_y_rad]]
    rate = [st[S.tilt_rate_x_radps], st[S.tilt_rate_y_radps]]
    psi = st[S.psi_rad]
    pos = np.array([st[S.x_m], st[S.y_m]])
    vel = np.array([st[S.v_x_mps], st[S.v_y_mps]])
    wo = np.array([st[S.a_washout_x_mps2], st[S.a_washout_y_mps2]])
    for k in range(n):
        ref = np.array([scale * a_x[k], scale * a_y[k]])
        lp[0] += par[P.alpha_x] * (ref[0] - lp[0])
        lp[1] += par[P.alpha_y] * (ref[1] - lp[1])
        old = list(rate)
        for i in range(2):
            lpi = lp[0] if i == 0 else lp[1] / math.cos(tilt[0])
            target = np.clip(math.asin(np.clip(lpi / g, -1, 1)), -tilt_max, tilt_max)
            e = target - tilt[i]
            steps = math.sqrt(0.25 + 2 * abs(e) / (acc_max * dt * dt)) - 0.5  # steps to stop
            want = math.copysign(min(rate_max, steps * acc_max * dt, abs(e) / dt), e)
            rate[i] += float(np.clip(want - rate[i], -acc_max * dt, acc_max * dt))
            tilt[i] += rate[i] * dt
        # platform acceleration such that R_x(roll)^T R_y(pitch)^T (a + g e_z) = a_ref horizontally
        (ct, sn), (cr, sr) = (math.cos(tilt[0]), math.sin(tilt[0])), (math.cos(tilt[1]), math.sin(tilt[1]))
        atr_x = (ref[0] - g * sn) / ct
        atr = np.array([atr_x, (ref[1] - sr * (g * ct - sn * atr_x)) / cr])
        rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
        desired = -par[P.washout_kp_1ps2] * pos - par[P.washout_kd_1ps] * vel
        if np.linalg.norm(desired) > par[P.washout_acc_max_mps2]:
            desired *= par[P.washout_acc_max_mps2] / np.linalg.norm(desired)
        jerk = desired - wo
        jmax = par[P.washout_jerk_max_mps3] * dt
        if np.linalg.norm(jerk) > jmax:
            jerk *= jmax / np.linalg.norm(jerk)
        wo = wo + jerk
        vel = vel + (rot @ atr + wo) * dt
        pos = pos + vel * dt
        psi += par[P.yaw_scale] * yaw_rate[k] * dt
        row = {"a_ref_x_mps2": ref[0], "a_ref_y_mps2": ref[1], "tilt_x_rad": tilt[0], "tilt_y_rad": tilt[1],
               "tilt_rate_x_radps": rate[0], "tilt_rate_y_radps": rate[1],
               "tilt_acc_x_radps2": (rate[0] - old[0]) / dt, "tilt_acc_y_radps2": (rate[1] - old[1]) / dt,
               "a_cmd_x_mps2": atr[0], "a_cmd_y_mps2": atr[1], "a_washout_x_mps2": wo[0], "a_washout_y_mps2": wo[1],
               "v_x_mps": vel[0], "v_y_mps": vel[1], "x_m": pos[0], "y_m": pos[1], "psi_rad": psi}
        out[k] = O.pack(row)
    st[:] = S.pack(lp_x_mps2=lp[0], lp_y_mps2=lp[1], tilt_x_rad=tilt[0], tilt_rate_x_radps=rate[0],
                   tilt_y_rad=tilt[1], tilt_rate_y_radps=rate[1], psi_rad=psi, x_m=pos[0], y_m=pos[1],
                   v_x_mps=vel[0], v_y_mps=vel[1], a_washout_x_mps2=wo[0], a_washout_y_mps2=wo[1])
    return out
