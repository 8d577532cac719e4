"""numba kernels of the motion-cueing algorithms (one time step at a time, 1 kHz loops)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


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
def ideal_mca_kernel(a_x, a_y, yaw_rate, dt, scale, yaw_scale, alpha_x, alpha_y, g,
                     tilt_max, tilt_rate_max, tilt_acc_max,
                     wo_acc_max, wo_jerk_max, wo_kp, wo_kd, out):
    """The WMDS "ideal" MCA over a whole record (see ``wmds.cueing.ideal_mca``).

    ``alpha_x``/``alpha_y`` are the exact discretisation factors 1 - exp(-dt/T) of the tilt
    low-passes. ``out`` has shape (n, 17); its columns are listed in ``_ideal.COLUMNS``.
    """
    n = a_x.size
    lp_x = scale * a_x[0]
    lp_y = scale * a_y[0]
    tx = 0.0
    txd = 0.0
    ty = 0.0
    tyd = 0.0
    psi = 0.0
    px = 0.0
    py = 0.0
    vx = 0.0
    vy = 0.0
    wx = 0.0
    wy = 0.0
    for k in range(n):
        ax_ref = scale * a_x[k]
        ay_ref = scale * a_y[k]
        # tilt channel: low-pass, tilt angle, clipping, rate limiting
        lp_x += alpha_x * (ax_ref - lp_x)
        lp_y += alpha_y * (ay_ref - lp_y)
        tgt_x = math.asin(min(1.0, max(-1.0, lp_x / g)))
        tgt_x = min(tilt_max, max(-tilt_max, tgt_x))
        tx_old = txd
        ty_old = tyd
        tx, txd = rate_limited_step(tgt_x, tx, txd, tilt_rate_max, tilt_acc_max, dt)
        # roll after pitch: gravity along y is g cos(tilt_x) sin(tilt_y)
        tgt_y = math.asin(min(1.0, max(-1.0, lp_y / (g * math.cos(tx)))))
        tgt_y = min(tilt_max, max(-tilt_max, tgt_y))
        ty, tyd = rate_limited_step(tgt_y, ty, tyd, tilt_rate_max, tilt_acc_max, dt)
        # translational channel (platform frame P), no high-pass: the platform acceleration
        # that makes the head's specific force equal a_ref exactly (see head_specific_force)
        atr_x = (ax_ref - g * math.sin(tx)) / math.cos(tx)
        atr_y = (ay_ref - math.sin(ty) * (g * math.cos(tx) - math.sin(tx) * atr_x)) / math.cos(ty)
        # yaw
        r = yaw_scale * yaw_rate[k]
        c = math.cos(psi)
        s = math.sin(psi)
        # washout towards the centre (earth frame E), magnitude and jerk limited
        dwx = -wo_kp * px - wo_kd * vx
        dwy = -wo_kp * py - wo_kd * vy
        mag = math.hypot(dwx, dwy)
        if mag > wo_acc_max:
            dwx *= wo_acc_max / mag
            dwy *= wo_acc_max / mag
        jx = dwx - wx
        jy = dwy - wy
        jmag = math.hypot(jx, jy)
        jstep = wo_jerk_max * dt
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
        out[k, 0] = ax_ref
        out[k, 1] = ay_ref
        out[k, 2] = tx
        out[k, 3] = ty
        out[k, 4] = txd
        out[k, 5] = tyd
        out[k, 6] = (txd - tx_old) / dt
        out[k, 7] = (tyd - ty_old) / dt
        out[k, 8] = atr_x
        out[k, 9] = atr_y
        out[k, 10] = wx
        out[k, 11] = wy
        out[k, 12] = vx
        out[k, 13] = vy
        out[k, 14] = px
        out[k, 15] = py
        out[k, 16] = psi
    return out


def ideal_mca_reference(a_x, a_y, yaw_rate, dt, scale, yaw_scale, alpha_x, alpha_y, g,
                        tilt_max, tilt_rate_max, tilt_acc_max,
                        wo_acc_max, wo_jerk_max, wo_kp, wo_kd):
    """Plain-Python reference of :func:`ideal_mca_kernel` (for tests; slow)."""
    n = len(a_x)
    out = np.empty((n, 17))
    state = dict(lp_x=scale * a_x[0], lp_y=scale * a_y[0])
    tilt = [0.0, 0.0]
    rate = [0.0, 0.0]
    psi = 0.0
    pos = np.zeros(2)
    vel = np.zeros(2)
    wo = np.zeros(2)
    for k in range(n):
        ref = np.array([scale * a_x[k], scale * a_y[k]])
        state["lp_x"] += alpha_x * (ref[0] - state["lp_x"])
        state["lp_y"] += alpha_y * (ref[1] - state["lp_y"])
        old = list(rate)
        for i, lp in enumerate((state["lp_x"], state["lp_y"] / math.cos(tilt[0]))):
            target = np.clip(math.asin(np.clip(lp / g, -1, 1)), -tilt_max, tilt_max)
            e = target - tilt[i]
            n = math.sqrt(0.25 + 2 * abs(e) / (tilt_acc_max * dt * dt)) - 0.5  # steps to stop
            want = math.copysign(min(tilt_rate_max, n * tilt_acc_max * dt, abs(e) / dt), e)
            rate[i] += float(np.clip(want - rate[i], -tilt_acc_max * dt, tilt_acc_max * dt))
            tilt[i] += rate[i] * dt
        # platform acceleration such that R_x(roll)^T R_y(pitch)^T (a + g e_z) = a_ref horizontally
        (ct, st), (cr, sr) = (math.cos(tilt[0]), math.sin(tilt[0])), (math.cos(tilt[1]), math.sin(tilt[1]))
        atr_x = (ref[0] - g * st) / ct
        atr = np.array([atr_x, (ref[1] - sr * (g * ct - st * atr_x)) / cr])
        rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
        desired = -wo_kp * pos - wo_kd * vel
        if np.linalg.norm(desired) > wo_acc_max:
            desired *= wo_acc_max / np.linalg.norm(desired)
        jerk = desired - wo
        if np.linalg.norm(jerk) > wo_jerk_max * dt:
            jerk *= wo_jerk_max * dt / np.linalg.norm(jerk)
        wo = wo + jerk
        vel = vel + (rot @ atr + wo) * dt
        pos = pos + vel * dt
        psi += yaw_scale * yaw_rate[k] * dt
        out[k] = [ref[0], ref[1], tilt[0], tilt[1], rate[0], rate[1], (rate[0] - old[0]) / dt,
                  (rate[1] - old[1]) / dt, atr[0], atr[1], wo[0], wo[1], vel[0], vel[1], pos[0], pos[1], psi]
    return out
