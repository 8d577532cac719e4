"""Input checks shared by every edge of wmds, with one tolerance policy.

Every public function that takes a time vector, a signal or a physical number checks it here, so
the same mistake gets the same message everywhere. The policy for sampled time:

- **Computed time vectors** (scenarios, model inputs): uniform when every step differs from the
  first by at most :data:`SIMULATION_STEP_RTOL` = 1e-6 of it. ``np.arange(n) * dt`` and
  ``t0 + k dt`` accumulate round-off of about 1e-16 relative per step, far below it, while a
  resampled or hand-assembled vector with a real jitter is refused: the fixed-step kernels would
  otherwise integrate with the wrong step.
- **Measured time columns** (files): uniform within :data:`MEASURED_STEP_RTOL` = 1 % of the
  median step, which data loggers keep; readers resample to an exact raster before simulating.

>>> time_vector([0.0, 0.1, 0.2])[1]
0.1
>>> time_vector([0.0, 0.1, 0.3])
Traceback (most recent call last):
...
wmds._errors.ParameterError: t_s: sampling is not uniform (steps from 0.1 to 0.2 s); resample to a constant step (uniformly sampled) first.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError, WmdsError

SIMULATION_STEP_RTOL = 1e-6
"""Largest relative deviation of any step from the first one in a computed time vector."""

MEASURED_STEP_RTOL = 0.01
"""Largest relative deviation of any step from the median one in a measured time column."""


def time_vector(t: ArrayLike, *, name: str = "t_s", min_samples: int = 2, rtol: float = SIMULATION_STEP_RTOL,
                error: type[WmdsError] = ParameterError) -> tuple[NDArray[np.float64], float]:
    """Check a sampled time vector; return it (float64) and its step ``t[1] - t[0]``, s.

    Parameters
    ----------
    t : array_like, s
    name : str
        How the message names the vector (a file column: ``"run.csv: column t_s"``).
    min_samples : int
    rtol : float
        :data:`SIMULATION_STEP_RTOL` (steps against the first) or :data:`MEASURED_STEP_RTOL`
        (steps against the median).
    error : WmdsError subclass
        ``ParameterError`` for arguments, ``InputFileError`` for file contents.

    Raises
    ------
    WmdsError
        (``error``) Not 1-D, too short, NaN or inf, not strictly increasing, not uniform.
    """
    arr = increasing(t, name=name, min_samples=min_samples, error=error)
    dt = np.diff(arr)
    ref = float(np.median(dt)) if rtol >= MEASURED_STEP_RTOL else float(dt[0])
    if np.max(np.abs(dt - ref)) > rtol * ref:
        raise error(f"{name}: sampling is not uniform (steps from {dt.min():.6g} to {dt.max():.6g} s); "
                    "resample to a constant step (uniformly sampled) first.")
    return arr, float(arr[1] - arr[0])


def increasing(t: ArrayLike, *, name: str = "t_s", min_samples: int = 2,
               error: type[WmdsError] = ParameterError) -> NDArray[np.float64]:
    """Check a finite, strictly increasing 1-D vector (time or position, not necessarily uniform);
    return it as float64.

    Raises
    ------
    WmdsError
        (``error``) Not 1-D, too short, NaN or inf, not strictly increasing.
    """
    arr = np.asarray(t, dtype=float)
    if arr.ndim != 1 or arr.size < min_samples:
        raise error(f"{name}: needs at least {min_samples} samples in a 1-D array, got shape {arr.shape}.")
    if not np.all(np.isfinite(arr)):
        raise error(f"{name}: contains NaN or inf; clean it first.")
    d = np.diff(arr)
    if np.any(d <= 0):
        i = int(np.flatnonzero(d <= 0)[0])
        raise error(f"{name}: must increase strictly; it does not between rows {i + 1} and {i + 2} "
                    f"({arr[i]!r}, {arr[i + 1]!r}).")
    return arr


def signal(x: ArrayLike, *, name: str, n: int | None = None, columns: int | None = None,
           error: type[WmdsError] = ParameterError) -> NDArray[np.float64]:
    """Check a finite float signal of ``n`` samples (and ``columns`` columns, if given); return it
    as a C-contiguous float64 array (a copy only where needed).

    Raises
    ------
    WmdsError
        (``error``) Wrong shape, NaN or inf.
    """
    arr = np.ascontiguousarray(x, dtype=np.float64)
    want = (n,) if columns is None else (n, columns)
    shape_ok = arr.ndim == len(want) and all(w is None or a == w for a, w in zip(arr.shape, want))
    if not shape_ok:
        shown = "(" + ", ".join("n" if w is None else str(w) for w in want) + ("," if len(want) == 1 else "") + ")"
        raise error(f"{name} must have shape {shown}, got {arr.shape}"
                    + ("" if n is None else f" (it needs {n} rows, one per time sample)"))
    if not np.all(np.isfinite(arr)):
        raise error(f"{name} contains NaN or inf")
    return arr
