"""Numba kernels of the depth gauge (``_depth_gauge.py``): plain arrays in, plain arrays out.

Window w of a depth-gauge scan covers the samples ``z[i], ..., z[i + m]`` with ``i = w * step``.
A window holding a non-finite sample gives NaN.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _n_windows(n: int, m: int, step: int) -> int:
    if n <= m:
        return 0
    return (n - m - 1) // step + 1


@njit(cache=True)
def chord_depths(z: np.ndarray, m: int, step: int) -> np.ndarray:
    """Depth below the chord through the window's end points, per window (m units of z)."""
    n_win = _n_windows(z.size, m, step)
    out = np.empty(n_win)
    for w in range(n_win):
        i = w * step
        z0 = z[i]
        slope = (z[i + m] - z0) / m
        best = 0.0
        bad = False
        for j in range(m + 1):
            v = z[i + j]
            if not np.isfinite(v):
                bad = True
                break
            gap = z0 + slope * j - v
            if gap > best:
                best = gap
        out[w] = np.nan if bad else best
    return out


@njit(cache=True)
def straightedge_depths(z: np.ndarray, m: int, step: int) -> np.ndarray:
    """Depth below a straightedge resting on the window's upper convex hull, per window.

    The straightedge balances where the hull passes over the window's midpoint (sample
    coordinate m / 2): it lies along the hull edge spanning the midpoint; if the midpoint is a
    hull vertex, it passes through that vertex with the mean slope of the two edges that meet
    there (the middle of the range of supporting lines, the tangent for a smooth crest).
    """
    n_win = _n_windows(z.size, m, step)
    out = np.empty(n_win)
    hull = np.empty(m + 1, dtype=np.int64)
    mid2 = m  # twice the midpoint, integer arithmetic for the vertex test
    for w in range(n_win):
        i = w * step
        bad = False
        for j in range(m + 1):
            if not np.isfinite(z[i + j]):
                bad = True
                break
        if bad:
            out[w] = np.nan
            continue
        # upper hull by the monotone chain (points sorted by j); collinear points dropped
        top = 0
        for j in range(m + 1):
            zj = z[i + j]
            while top >= 2:
                a = hull[top - 2]
                b = hull[top - 1]
                cross = (b - a) * (zj - z[i + a]) - (z[i + b] - z[i + a]) * (j - a)
                if cross >= 0.0:
                    top -= 1
                else:
                    break
            hull[top] = j
            top += 1
        # find the edge (or vertex) over the midpoint
        s = 0
        while 2 * hull[s + 1] < mid2:
            s += 1
        # now hull[s] * 2 < mid2 <= hull[s + 1] * 2
        right = hull[s + 1]
        if 2 * right == mid2 and s + 2 < top:
            left = hull[s]
            after = hull[s + 2]
            slope_left = (z[i + right] - z[i + left]) / (right - left)
            slope_right = (z[i + after] - z[i + right]) / (after - right)
            slope = 0.5 * (slope_left + slope_right)
            j0 = right
        else:
            left = hull[s]
            slope = (z[i + right] - z[i + left]) / (right - left)
            j0 = left
        z0 = z[i + j0]
        best = 0.0
        for j in range(m + 1):
            gap = z0 + slope * (j - j0) - z[i + j]
            if gap > best:
                best = gap
        out[w] = best
    return out
