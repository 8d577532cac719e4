"""Linear time-invariant systems sampled at a fixed step, written once.

:func:`discretise` turns a continuous state space into the exact discrete one for a held
(``"zoh"``) or piecewise-linear (``"foh"``) input; :func:`lti_run` runs a discrete state space over
an input record in a numba loop (the slow reference is ``scipy.signal.dlsim`` / ``lsim``).
"""

from __future__ import annotations

import numpy as np
import scipy.signal
from numba import njit
from numpy.typing import ArrayLike, NDArray


def discretise(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike, dt_s: float,
               method: str = "foh") -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Discrete (Ad, Bd, Cd, Dd) of ``x' = A x + B u, y = C x + D u`` at step ``dt_s`` (s): exact
    for an input held over each step (``"zoh"``) or linear between samples (``"foh"``, the
    default: then the output at the samples equals the continuous system's for the linearly
    interpolated input)."""
    if method not in ("zoh", "foh"):
        raise ValueError(f"method {method!r}: use 'zoh' or 'foh'")
    ad, bd, cd, dd, _ = scipy.signal.cont2discrete(
        tuple(np.atleast_2d(np.asarray(m, float)) for m in (a, b, c, d)), float(dt_s), method=method)
    return (np.ascontiguousarray(ad), np.ascontiguousarray(bd), np.ascontiguousarray(cd),
            np.ascontiguousarray(dd))


@njit(cache=True)
def lti_run(ad, bd, cd, dd, u, x0, y):  # pragma: no cover - jitted
    """``y[k] = Cd x[k] + Dd u[k]``, ``x[k+1] = Ad x[k] + Bd u[k]`` from ``x[0] = x0``.

    ``u`` (n, n_in), ``y`` (n, n_out) written in place; returns the state after the last sample.
    """
    n = u.shape[0]
    ns, ni, no = ad.shape[0], bd.shape[1], cd.shape[0]
    x = x0.copy()
    xn = np.empty(ns)
    for k in range(n):
        for r in range(no):
            acc = 0.0
            for j in range(ns):
                acc += cd[r, j] * x[j]
            for j in range(ni):
                acc += dd[r, j] * u[k, j]
            y[k, r] = acc
        for r in range(ns):
            acc = 0.0
            for j in range(ns):
                acc += ad[r, j] * x[j]
            for j in range(ni):
                acc += bd[r, j] * u[k, j]
            xn[r] = acc
        for r in range(ns):
            x[r] = xn[r]
    return x


def simulate(system: tuple, dt_s: float, u: ArrayLike, method: str = "foh") -> NDArray[np.float64]:
    """Outputs (n, n_out) of the continuous ``system = (A, B, C, D)`` at rest at the first sample,
    for the inputs ``u`` (n, n_in) sampled every ``dt_s`` s (linear between samples with
    ``"foh"``, held with ``"zoh"``). (cont2discrete's "foh" state is not the continuous one; rest
    maps to rest.)"""
    ad, bd, cd, dd = discretise(*system, dt_s, method)
    uu = np.ascontiguousarray(np.asarray(u, float).reshape(len(u), -1))
    y = np.empty((uu.shape[0], cd.shape[0]))
    lti_run(ad, bd, cd, dd, uu, np.zeros(ad.shape[0]), y)
    return y
