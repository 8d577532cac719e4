"""Numba kernels of the scenario package (plain arrays in, plain arrays out)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def speed_profile(cap: np.ndarray, ds: float, acc: np.ndarray, dec: np.ndarray) -> np.ndarray:  # pragma: no cover - jitted
    """Forward-backward speed profile on a uniform arc-length grid.

    ``cap[k]`` (m/s) is the highest speed allowed at node ``k``; the result ``v`` satisfies
    ``v <= cap``, ``v[k+1]**2 - v[k]**2 <= 2 acc[k] ds`` and ``v[k]**2 - v[k+1]**2 <= 2 dec[k] ds``
    (constant acceleration within each cell). The backward pass (braking limits) runs first, the
    forward pass (acceleration limits) on its result, so both hold at once.
    """
    n = cap.shape[0]
    v = cap.copy()
    for k in range(n - 2, -1, -1):
        lim = math.sqrt(v[k + 1] * v[k + 1] + 2.0 * dec[k] * ds)
        if v[k] > lim:
            v[k] = lim
    for k in range(n - 1):
        lim = math.sqrt(v[k] * v[k] + 2.0 * acc[k] * ds)
        if v[k + 1] > lim:
            v[k + 1] = lim
    return v


@njit(cache=True)
def node_times(v: np.ndarray, ds: float, dwell: np.ndarray) -> np.ndarray:  # pragma: no cover - jitted
    """Arrival time at every node (s): constant acceleration per cell plus the dwell at nodes."""
    n = v.shape[0]
    t = np.empty(n)
    t[0] = 0.0
    for k in range(n - 1):
        vs = v[k] + v[k + 1]
        # two standing nodes in a row cannot be passed: report an (effectively) infinite time
        t[k + 1] = t[k] + dwell[k] + (2.0 * ds / vs if vs > 0.0 else 1e30)
    return t


@njit(cache=True)
def sample_profile(
    v: np.ndarray, ds: float, dwell: np.ndarray, dt: float, n_samples: int
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - jitted
    """Sample speed (m/s) and arc length (m) of a node profile on a uniform time grid.

    Within a cell the acceleration is constant, ``a = (v1^2 - v0^2) / (2 ds)``, so speed is linear
    and arc length quadratic in time (exact). At node ``k`` the vehicle first stands for
    ``dwell[k]`` seconds. After the last node it stands at the end of the route.
    """
    n = v.shape[0]
    vt = np.zeros(n_samples)
    st = np.empty(n_samples)
    i = 0
    t0 = 0.0
    for k in range(n - 1):
        s0 = k * ds
        # dwell at node k
        t1 = t0 + dwell[k]
        while i < n_samples and i * dt < t1:
            vt[i] = 0.0
            st[i] = s0
            i += 1
        t0 = t1
        v0 = v[k]
        v1 = v[k + 1]
        h = 2.0 * ds / (v0 + v1)
        a = (v1 - v0) / h
        t1 = t0 + h
        while i < n_samples and i * dt < t1:
            tau = i * dt - t0
            vv = v0 + a * tau
            if vv < 0.0:
                vv = 0.0
            vt[i] = vv
            ss = s0 + v0 * tau + 0.5 * a * tau * tau
            if ss > s0 + ds:
                ss = s0 + ds
            st[i] = ss
            i += 1
        t0 = t1
    s_end = (n - 1) * ds
    while i < n_samples:
        vt[i] = v[n - 1]
        st[i] = s_end
        i += 1
    return vt, st


@njit(cache=True)
def moving_average(x: np.ndarray, n: int) -> np.ndarray:  # pragma: no cover - jitted
    """Centred moving average over ``n`` (odd) samples, edges padded with the end values.

    A window holding only exact zeros gives an exact zero (a counter of non-zero samples is
    kept), so standstill stays exactly at rest. The running sum is recomputed from scratch once
    per window length so that rounding errors cannot accumulate.
    """
    m = x.shape[0]
    h = n // 2
    out = np.empty(m)
    # padded access: x[min(max(j, 0), m - 1)]
    s = 0.0
    nz = 0
    for j in range(-h, h + 1):
        xv = x[min(max(j, 0), m - 1)]
        s += xv
        if xv != 0.0:
            nz += 1
    for i in range(m):
        if i > 0:
            xin = x[min(i + h, m - 1)]
            xout = x[min(max(i - h - 1, 0), m - 1)]
            if i % n == 0:
                s = 0.0
                for j in range(i - h, i + h + 1):
                    s += x[min(max(j, 0), m - 1)]
            else:
                s += xin - xout
            if xin != 0.0:
                nz += 1
            if xout != 0.0:
                nz -= 1
        out[i] = 0.0 if nz == 0 else s / n
    return out
