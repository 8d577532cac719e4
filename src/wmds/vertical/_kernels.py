"""numba kernel of the nonlinear tyre-sprung vertical model (fixed-step RK4)."""

from __future__ import annotations

import numpy as np
from numba import njit

# parameter array layout (VerticalParams.as_array)
_M, _JX, _JY, _C1, _C2, _RHO, _D, _FS, _DS, _X0, _Y0, _LOSS = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 15


@njit(cache=True)
def tyre_force(p, delta, delta_dot):
    """Vertical tyre force for the additional deflection ``delta`` (m) and its rate, N.

    F = F_s + rho [F(delta_s + delta) - F(delta_s)] + d delta_dot with the static law
    F(x) = c1 x^2 + c2 x, continued below x = 0 by its tangent c2 x (the quadratic would turn up
    again there). With contact loss (flag) the force is clipped at zero: the tyre cannot pull
    (spec: F_i >= 0). With rho < 1 the rolling force reaches zero only at a total deflection
    below zero, -(1 - rho) F_s / (rho c2): the rolling characteristic is the reduced-stiffness
    law about the static point, not the static law itself.
    """
    ds = p[_DS]
    c1 = p[_C1]
    c2 = p[_C2]
    d_tot = ds + delta
    f_tot = c1 * d_tot * d_tot + c2 * d_tot if d_tot > 0.0 else c2 * d_tot
    f = p[_FS] + p[_RHO] * (f_tot - (c1 * ds * ds + c2 * ds)) + p[_D] * delta_dot
    if p[_LOSS] != 0.0 and f < 0.0:
        return 0.0
    return f


@njit(cache=True)
def _rhs(p, x, h, hd, out, forces):
    z, th, ph, zd, thd, phd = x[0], x[1], x[2], x[3], x[4], x[5]
    fz = 0.0
    mth = 0.0
    mph = 0.0
    for i in range(3):
        xi = p[_X0 + i]
        yi = p[_Y0 + i]
        zi = z - xi * th + yi * ph
        zid = zd - xi * thd + yi * phd
        f = tyre_force(p, h[i] - zi, hd[i] - zid)
        forces[i] = f
        df = f - p[_FS]
        fz += df
        mth -= xi * df
        mph += yi * df
    out[0] = zd
    out[1] = thd
    out[2] = phd
    out[3] = fz / p[_M]
    out[4] = mth / p[_JY]
    out[5] = mph / p[_JX]


@njit(cache=True)
def vertical_run(p, h, hd, dt, x0, out):
    """Integrate the model over the floor heights ``h`` and rates ``hd`` (n, 3) with RK4.

    Inputs are linear between samples (midpoints averaged). ``out`` (n, 12) receives per sample
    z, theta, phi, their rates, their accelerations and the three tyre forces; ``x0`` (6,) is the
    state at the first sample and is overwritten with the state at the last one (a chunked run
    continues from there, starting its next chunk with that last sample again).
    """
    n = h.shape[0]
    x = x0.copy()
    k1 = np.empty(6)
    k2 = np.empty(6)
    k3 = np.empty(6)
    k4 = np.empty(6)
    xt = np.empty(6)
    f = np.empty(3)
    hm = np.empty(3)
    hdm = np.empty(3)
    for k in range(n):
        _rhs(p, x, h[k], hd[k], k1, f)
        for j in range(6):
            out[k, j] = x[j]
        for j in range(3):
            out[k, 6 + j] = k1[3 + j]
            out[k, 9 + j] = f[j]
        if k == n - 1:
            break
        hn = h[k + 1]
        hdn = hd[k + 1]
        for j in range(3):
            hm[j] = 0.5 * (h[k, j] + hn[j])
            hdm[j] = 0.5 * (hd[k, j] + hdn[j])
        for j in range(6):
            xt[j] = x[j] + 0.5 * dt * k1[j]
        _rhs(p, xt, hm, hdm, k2, f)
        for j in range(6):
            xt[j] = x[j] + 0.5 * dt * k2[j]
        _rhs(p, xt, hm, hdm, k3, f)
        for j in range(6):
            xt[j] = x[j] + dt * k3[j]
        _rhs(p, xt, hn, hdn, k4, f)
        for j in range(6):
            x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    for j in range(6):
        x0[j] = x[j]
    return out
