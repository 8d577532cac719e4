"""numba kernels of the 6-6 Stewart-platform kinematics (used by :class:`wmds.hexapod.Hexapod` and
the 1 kHz time-domain simulation).

Arrays (all float64, C order):

- ``base``: (6, 3) base joints b_i in the base frame, m;
- ``top``: (6, 3) top joints p_i in the top frame, m; leg i joins ``base[i]`` and ``top[i]``;
- ``pose6``: (6,) ``(x, y, z, roll, pitch, yaw)``: the top-frame origin in the base frame, m, and
  the rotation R = Rz(yaw) Ry(pitch) Rx(roll) (top frame to base frame), rad.

Leg vectors L_i = t + R p_i - b_i, lengths l_i = |L_i|, unit vectors u_i = L_i / l_i (base joint
to top joint). The twist Jacobian has rows [u_i, (R p_i) x u_i] (twist: velocity of the top-frame
origin and angular velocity, both in the base frame); the pose Jacobian d l / d pose6 is the twist
Jacobian times blockdiag(I, E), with omega = E d(roll, pitch, yaw)/dt,
E = [R e_x(after pitch, yaw), Rz(yaw) e_y, e_z] (singular at pitch = +-90 deg).

No kernel allocates except :func:`forward_newton` (one small work array; pass your own to
:func:`forward_newton_work` in a hot loop) and :func:`pose_jacobian_kernel` (six lengths).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

FK_NOT_CONVERGED = -1
""":func:`forward_newton`: ``max_iter`` steps without reaching ``tol``."""
FK_SINGULAR = -2
""":func:`forward_newton`: the pose Jacobian became singular (a pivot below ``PIVOT_RTOL``)."""
FK_STALLED = -3
""":func:`forward_newton`: no step along the Newton direction reduced the residual (``tol`` below
round-off, or a non-finite value)."""

PIVOT_RTOL = 1.0e-13
"""A pivot of the 6x6 elimination below this times the matrix's largest entry counts as zero."""
STEP_MAX_RAD = 0.25
"""Largest change of an angle in one Newton step, rad (step limiting)."""
STEP_MAX_LENGTH_FRACTION = 0.25
"""Largest change of a position coordinate in one Newton step, as a fraction of the mean leg length."""
LINE_SEARCH_HALVINGS = 30
WORK_SHAPE = (10, 6)
"""Shape of the work array of :func:`forward_newton_work`."""


@njit(cache=True)
def rotation_entries(roll, pitch, yaw):  # pragma: no cover - jitted
    """The nine entries of R = Rz(yaw) Ry(pitch) Rx(roll), row by row (a tuple: no allocation)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
            -sp, cp * sr, cp * cr)


@njit(cache=True)
def rotation_kernel(roll, pitch, yaw, r_out):  # pragma: no cover - jitted
    """Write R = Rz(yaw) Ry(pitch) Rx(roll) into the (3, 3) ``r_out``."""
    e = rotation_entries(roll, pitch, yaw)
    for k in range(9):
        r_out[k // 3, k % 3] = e[k]


@njit(cache=True)
def leg_lengths(base, top, pose6, out):  # pragma: no cover - jitted
    """Leg lengths l_i = |t + R p_i - b_i| of ``pose6`` into ``out`` (6,), m."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(pose6[3], pose6[4], pose6[5])
    for i in range(6):
        px, py, pz = top[i, 0], top[i, 1], top[i, 2]
        wx = r00 * px + r01 * py + r02 * pz  # R p_i (the same expressions as in _jacobian)
        wy = r10 * px + r11 * py + r12 * pz
        wz = r20 * px + r21 * py + r22 * pz
        lx = pose6[0] + wx - base[i, 0]
        ly = pose6[1] + wy - base[i, 1]
        lz = pose6[2] + wz - base[i, 2]
        out[i] = math.sqrt(lx * lx + ly * ly + lz * lz)


@njit(cache=True)
def leg_lengths_many(base, top, poses, out):  # pragma: no cover - jitted
    """Leg lengths of each row of ``poses`` (n, 6) into ``out`` (n, 6), m."""
    for k in range(poses.shape[0]):
        leg_lengths(base, top, poses[k], out[k])


@njit(cache=True)
def _jacobian(base, top, pose6, jac_out, lengths_out, pose_coordinates):  # pragma: no cover - jitted
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_entries(pose6[3], pose6[4], pose6[5])
    # omega = E d(roll, pitch, yaw)/dt: the columns of E (roll axis, pitch axis, z)
    cp, sp = math.cos(pose6[4]), math.sin(pose6[4])
    cy, sy = math.cos(pose6[5]), math.sin(pose6[5])
    e0x, e0y, e0z = cy * cp, sy * cp, -sp
    e1x, e1y = -sy, cy
    for i in range(6):
        px, py, pz = top[i, 0], top[i, 1], top[i, 2]
        wx = r00 * px + r01 * py + r02 * pz
        wy = r10 * px + r11 * py + r12 * pz
        wz = r20 * px + r21 * py + r22 * pz
        lx = pose6[0] + wx - base[i, 0]
        ly = pose6[1] + wy - base[i, 1]
        lz = pose6[2] + wz - base[i, 2]
        n = math.sqrt(lx * lx + ly * ly + lz * lz)
        lengths_out[i] = n
        ux, uy, uz = lx / n, ly / n, lz / n
        cx = wy * uz - wz * uy  # (R p_i) x u_i
        cy_ = wz * ux - wx * uz
        cz = wx * uy - wy * ux
        jac_out[i, 0] = ux
        jac_out[i, 1] = uy
        jac_out[i, 2] = uz
        if pose_coordinates:
            jac_out[i, 3] = cx * e0x + cy_ * e0y + cz * e0z
            jac_out[i, 4] = cx * e1x + cy_ * e1y
            jac_out[i, 5] = cz
        else:
            jac_out[i, 3] = cx
            jac_out[i, 4] = cy_
            jac_out[i, 5] = cz


@njit(cache=True)
def twist_jacobian_kernel(base, top, pose6, jac_out, lengths_out):  # pragma: no cover - jitted
    """Twist Jacobian (rows [u_i, (R p_i) x u_i]) into ``jac_out`` (6, 6) and the leg lengths
    into ``lengths_out`` (6,): leg rates = J (v, omega), v and omega in the base frame."""
    _jacobian(base, top, pose6, jac_out, lengths_out, False)


@njit(cache=True)
def twist_jacobian_many(base, top, poses, jac_out, lengths_out):  # pragma: no cover - jitted
    """:func:`twist_jacobian_kernel` for each row of ``poses`` (n, 6): ``jac_out`` (n, 6, 6),
    ``lengths_out`` (n, 6)."""
    for k in range(poses.shape[0]):
        _jacobian(base, top, poses[k], jac_out[k], lengths_out[k], False)


@njit(cache=True)
def pose_jacobian_kernel(base, top, pose6, jac_out):  # pragma: no cover - jitted
    """Pose Jacobian d l_i / d pose6_j into ``jac_out`` (6, 6), m per m and m per rad."""
    lengths = np.empty(6)
    _jacobian(base, top, pose6, jac_out, lengths, True)


@njit(cache=True)
def solve_inplace(a, b):  # pragma: no cover - jitted
    """Solve a x = b (n x n, n) by Gaussian elimination with partial pivoting, overwriting ``a``
    and leaving x in ``b``. Returns False (and garbage) when a pivot is below
    ``PIVOT_RTOL`` times the largest entry of ``a`` (singular), True otherwise."""
    n = b.shape[0]
    amax = 0.0
    for i in range(n):
        for j in range(n):
            v = abs(a[i, j])
            if v > amax:
                amax = v
    if not (amax > 0.0) or not math.isfinite(amax):
        return False
    floor = PIVOT_RTOL * amax
    for k in range(n):
        p = k
        best = abs(a[k, k])
        for i in range(k + 1, n):
            v = abs(a[i, k])
            if v > best:
                best, p = v, i
        if best <= floor:
            return False
        if p != k:
            for j in range(k, n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
            b[k], b[p] = b[p], b[k]
        piv = a[k, k]
        for i in range(k + 1, n):
            f = a[i, k] / piv
            if f != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= f * a[k, j]
                b[i] -= f * b[k]
            a[i, k] = 0.0
    for k in range(n - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, n):
            s -= a[k, j] * b[j]
        b[k] = s / a[k, k]
    return True


@njit(cache=True)
def _residual(base, top, lengths, pose6, l_work, r_out):  # pragma: no cover - jitted
    """r = l(pose6) - lengths into ``r_out``; returns (2-norm, max-norm)."""
    leg_lengths(base, top, pose6, l_work)
    s2 = 0.0
    smax = 0.0
    for i in range(6):
        r = l_work[i] - lengths[i]
        r_out[i] = r
        s2 += r * r
        if abs(r) > smax:
            smax = abs(r)
    return math.sqrt(s2), smax


@njit(cache=True)
def forward_newton_work(base, top, lengths, pose6_inout, tol, max_iter, work):  # pragma: no cover
    """Forward kinematics by damped Newton iteration on the six leg lengths, in place.

    ``pose6_inout`` holds the guess on entry and the solution on a successful return. Each step
    solves J_pose d = -(l(pose) - lengths), limits it (no angle changes by more than
    ``STEP_MAX_RAD``, no coordinate by more than ``STEP_MAX_LENGTH_FRACTION`` of the mean leg
    length; the direction is kept) and halves it until the residual's 2-norm decreases; so the
    iteration stays in the basin of the assembly mode nearest the guess. Converged when every
    |l_i(pose) - lengths_i| <= ``tol`` (m).

    Returns the number of Newton steps taken (>= 0; 0 when the guess already fits), or a negative
    code: ``FK_NOT_CONVERGED``, ``FK_SINGULAR``, ``FK_STALLED``; then ``pose6_inout`` holds the
    last iterate. ``work`` is a float64 array of shape ``WORK_SHAPE`` (10, 6), overwritten.
    """
    jac = work[0:6]
    l_w = work[6]
    r = work[7]
    d = work[8]
    trial = work[9]
    mean_len = 0.0
    for i in range(6):
        mean_len += lengths[i]
    step_m = STEP_MAX_LENGTH_FRACTION * mean_len / 6.0
    rn, rmax = _residual(base, top, lengths, pose6_inout, l_w, r)
    if not math.isfinite(rn):
        return FK_STALLED
    for it in range(max_iter + 1):
        if rmax <= tol:
            return it
        if it == max_iter:
            break
        _jacobian(base, top, pose6_inout, jac, l_w, True)
        for i in range(6):
            d[i] = -r[i]
        if not solve_inplace(jac, d):
            return FK_SINGULAR
        dt = max(abs(d[0]), abs(d[1]), abs(d[2]))
        da = max(abs(d[3]), abs(d[4]), abs(d[5]))
        alpha = 1.0
        if dt * alpha > step_m:
            alpha = step_m / dt
        if da * alpha > STEP_MAX_RAD:
            alpha = STEP_MAX_RAD / da
        accepted = False
        for _ in range(LINE_SEARCH_HALVINGS):
            for i in range(6):
                trial[i] = pose6_inout[i] + alpha * d[i]
            tn, tmax = _residual(base, top, lengths, trial, l_w, r)
            if tn < rn:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            return FK_STALLED
        for i in range(6):
            pose6_inout[i] = trial[i]
        rn, rmax = tn, tmax
    return FK_NOT_CONVERGED


@njit(cache=True)
def forward_newton(base, top, lengths, pose6_inout, tol, max_iter):  # pragma: no cover - jitted
    """:func:`forward_newton_work` with its own work array (one small allocation)."""
    work = np.empty(WORK_SHAPE)
    return forward_newton_work(base, top, lengths, pose6_inout, tol, max_iter, work)
