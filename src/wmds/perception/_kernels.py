"""Numba kernels of the perception package (plain arrays in, plain arrays out)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def running_mean_square_linear(a: np.ndarray, n: int) -> np.ndarray:  # pragma: no cover - jitted
    """Mean of ``a**2`` over the last ``n`` samples, ``(1/n) sum_{k=i-n+1}^{i} a[k]^2``.

    Samples before the first are taken as zero (the window is always divided by ``n``). The
    sliding sum is recomputed from scratch once per window length, so rounding errors of the
    add/subtract update cannot accumulate over long records (cost: two passes in all).
    """
    m = a.shape[0]
    out = np.empty(m)
    s = 0.0
    for i in range(m):
        if i >= n and (i % n) == 0:
            # exact re-summation of the window ending at i
            s = 0.0
            for k in range(i - n + 1, i + 1):
                s += a[k] * a[k]
        else:
            s += a[i] * a[i]
            if i >= n:
                s -= a[i - n] * a[i - n]
        v = s / n
        out[i] = v if v > 0.0 else 0.0
    return out
