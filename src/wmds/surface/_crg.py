"""OpenCRG export of a rectangular surface window (optional extra ``wmds[opencrg]``).

OpenCRG is what driving-simulator and tyre-simulation tools read. The window becomes a straight
CRG road whose reference line runs along the earth x axis at y = 0: u = x - x[0], v = y (positive
to the left, as in ISO 8855), elevation z; ``x_start`` keeps the window's x offset.
"""

from __future__ import annotations

import os

import numpy as np

from wmds._errors import ParameterError
from wmds._io import atomic_path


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
