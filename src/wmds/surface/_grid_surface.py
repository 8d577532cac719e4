"""A measured (or generated) floor given on a grid, sampled like a :class:`SurfaceField`."""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import RectBivariateSpline

from wmds._errors import ParameterError
from wmds.surface._surface_io import load_surface_npz


class GridSurface:
    """Heights z(x, y) on a rectangular grid, interpolated bicubically (scipy's
    ``RectBivariateSpline``, interpolating: s = 0), with exact slopes of the interpolant.

    Parameters
    ----------
    x_m : array (nx,), m; y_m : array (ny,), m
        Strictly increasing axes in the earth frame E (at least 4 points each).
    z_m : array (ny, nx), m
        Heights, rows along y (the layout of :func:`save_surface_npz`).

    ``sample(x, y)`` returns ``(z, dz_dx, dz_dy)`` like :meth:`SurfaceField.sample`, so
    :func:`wheel_track_heights` and :func:`path_track_heights` take it; points outside the grid
    raise a ParameterError (no silent extrapolation).
    """

    def __init__(self, x_m: ArrayLike, y_m: ArrayLike, z_m: ArrayLike) -> None:
        x, y, z = (np.asarray(a, float) for a in (x_m, y_m, z_m))
        if x.ndim != 1 or y.ndim != 1 or x.size < 4 or y.size < 4:
            raise ParameterError("x_m and y_m must be 1-D with at least 4 points each")
        if z.shape != (y.size, x.size):
            raise ParameterError(f"z_m has shape {z.shape}; expected (ny, nx) = ({y.size}, {x.size})")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
            raise ParameterError("the grid has NaN or infinite values")
        if np.any(np.diff(x) <= 0) or np.any(np.diff(y) <= 0):
            raise ParameterError("x_m and y_m must increase strictly")
        self.x_m, self.y_m = x, y
        self._spline = RectBivariateSpline(x, y, z.T, kx=3, ky=3, s=0)

    @classmethod
    def from_npz(cls, path: str | os.PathLike) -> GridSurface:
        """Read a window written by :func:`save_surface_npz` (keys x_m, y_m, z_m)."""
        return cls(*load_surface_npz(path))

    def sample(self, x_m: ArrayLike, y_m: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x, y = np.broadcast_arrays(np.asarray(x_m, float), np.asarray(y_m, float))
        if x.size and (x.min() < self.x_m[0] or x.max() > self.x_m[-1] or y.min() < self.y_m[0]
                       or y.max() > self.y_m[-1]):
            raise ParameterError(
                f"points outside the floor grid (x {self.x_m[0]:g} ... {self.x_m[-1]:g} m, y {self.y_m[0]:g} ... "
                f"{self.y_m[-1]:g} m): shorten the run or move its start")
        xf, yf = x.ravel(), y.ravel()
        z = self._spline.ev(xf, yf).reshape(x.shape)
        zx = self._spline.ev(xf, yf, dx=1).reshape(x.shape)
        zy = self._spline.ev(xf, yf, dy=1).reshape(x.shape)
        return z, zx, zy
