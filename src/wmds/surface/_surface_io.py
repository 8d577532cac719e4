"""Reading and writing rectangular 2-D surface windows.

* ``.npz``: :func:`save_surface_npz` / :func:`load_surface_npz` with the keys ``x_m`` (nx,),
  ``y_m`` (ny,) and ``z_m`` (ny, nx), ``z_m[i, j]`` the height at ``(x_m[j], y_m[i])``.
* OpenCRG export (optional extra ``wmds[opencrg]``): :func:`save_surface_crg`. OpenCRG is what
  driving-simulator and tyre-simulation tools read. The window becomes a straight CRG road whose
  reference line runs along the earth x axis at y = 0: u = x - x[0], v = y (positive to the
  left, as in ISO 8855), elevation z; ``x_start`` keeps the window's x offset.

All files are written atomically (``wmds._io.atomic_path``).
"""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import ArrayLike

from wmds._errors import InputFileError, ParameterError
from wmds._io import atomic_path


def save_surface_npz(path: str | os.PathLike, x_m: ArrayLike, y_m: ArrayLike, z_m: ArrayLike) -> None:
    """Write a rectangular surface window to ``.npz`` atomically.

    Keys: ``x_m`` (nx,), ``y_m`` (ny,), ``z_m`` (ny, nx), all float64, m;
    ``z_m[i, j]`` is the height at ``(x_m[j], y_m[i])``.

    Raises
    ------
    ParameterError
        Wrong shapes, non-increasing or non-finite coordinates, non-finite heights.
    """
    x, y, z = _check_surface_arrays(x_m, y_m, z_m, ParameterError, "save_surface_npz")
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, x_m=x, y_m=y, z_m=z)


def load_surface_npz(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a surface window written by :func:`save_surface_npz`.

    Returns
    -------
    x_m : ndarray (nx,), m
    y_m : ndarray (ny,), m
    z_m : ndarray (ny, nx), m

    Raises
    ------
    InputFileError
        Missing file or keys, unreadable file, wrong shapes, NaNs or non-increasing axes.
    """
    p = os.fspath(path)
    if not os.path.exists(p):
        raise InputFileError(f"{p}: file not found; check the path.")
    try:
        with np.load(p, allow_pickle=False) as data:
            missing = [k for k in ("x_m", "y_m", "z_m") if k not in data.files]
            if missing:
                raise InputFileError(
                    f"{p}: missing key(s) {', '.join(missing)}; a surface file needs x_m (nx,), "
                    f"y_m (ny,) and z_m (ny, nx); found {', '.join(data.files) or 'none'}."
                )
            arrays = [np.asarray(data[k]) for k in ("x_m", "y_m", "z_m")]
    except InputFileError:
        raise
    except (OSError, ValueError, EOFError) as exc:
        raise InputFileError(f"{p}: cannot read as .npz ({exc}).") from None
    for name, a in zip(("x_m", "y_m", "z_m"), arrays):
        if not np.issubdtype(a.dtype, np.number):
            raise InputFileError(f"{p}: '{name}' holds {a.dtype} values; numbers (m) are needed.")
    return _check_surface_arrays(*arrays, InputFileError, p)


def _check_surface_arrays(x_m, y_m, z_m, error, source):
    x = np.asarray(x_m, dtype=float)
    y = np.asarray(y_m, dtype=float)
    z = np.asarray(z_m, dtype=float)
    if x.ndim != 1 or y.ndim != 1 or x.size < 2 or y.size < 2:
        raise error(
            f"{source}: x_m and y_m must be 1-D with at least 2 values (got shapes {x.shape}, {y.shape})."
        )
    if z.shape != (y.size, x.size):
        raise error(
            f"{source}: z_m has shape {z.shape}, expected (ny, nx) = ({y.size}, {x.size}) from y_m and x_m."
        )
    for name, a in (("x_m", x), ("y_m", y), ("z_m", z)):
        bad = np.count_nonzero(~np.isfinite(a))
        if bad:
            raise error(f"{source}: '{name}' has {bad} NaN or infinite value(s); fill or crop them.")
    for name, a in (("x_m", x), ("y_m", y)):
        if np.any(np.diff(a) <= 0.0):
            raise error(f"{source}: '{name}' must increase strictly.")
    return x, y, z


def save_surface_crg(path: str | os.PathLike, x_m: np.ndarray, y_m: np.ndarray, z_m: np.ndarray,
                     *, fmt: str = "KRBI") -> None:
    """Write a surface window as an OpenCRG file.

    Parameters
    ----------
    path : path-like
        Output ``.crg`` file (written atomically).
    x_m : ndarray, shape (nx,), m
        Uniformly spaced, increasing x positions (become the CRG u axis).
    y_m : ndarray, shape (ny,), m
        Increasing y positions (become the CRG v positions).
    z_m : ndarray, shape (ny, nx), m
        Heights.
    fmt : {"KRBI", "KDBI", "LRFI", "LDFI"}
        OpenCRG data format: binary float32 (default), binary float64, text single, text double.

    Raises
    ------
    ParameterError
        If pyopencrg is not installed or the arrays do not form a uniform grid.
    """
    try:
        import pyopencrg as crg
    except ImportError:
        raise ParameterError(
            "OpenCRG export needs the optional extra: python -m pip install 'wmds[opencrg]'"
        ) from None
    x_m, y_m, z_m = np.asarray(x_m, float), np.asarray(y_m, float), np.asarray(z_m, float)
    if z_m.shape != (y_m.size, x_m.size) or x_m.size < 2 or y_m.size < 2:
        raise ParameterError(
            f"z_m must have shape (ny, nx) = ({y_m.size}, {x_m.size}) with at least 2 x 2 points; "
            f"got {z_m.shape}"
        )
    dx = np.diff(x_m)
    if np.any(dx <= 0) or np.ptp(dx) > 1e-6 * dx[0]:
        raise ParameterError("x_m must be uniformly spaced and increasing for OpenCRG (u axis)")
    if np.any(np.diff(y_m) <= 0):
        raise ParameterError("y_m must be increasing for OpenCRG (v positions)")
    road = crg.CrgRoad(z_m.T, u_inc=float(dx[0]), v=y_m, x_start=float(x_m[0]),
                       comments=["wmds isotropic ISO 8608 surface window"])
    with atomic_path(path) as tmp:
        road.save(tmp, fmt=fmt)
