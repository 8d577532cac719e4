"""Floor heights under the wheels by sampling along each contact point's path (hour-long runs).

:func:`wheel_track_heights` evaluates the surface at every time sample. At 1 kHz a platform moving
at 1 m/s advances 1 mm per sample, far finer than the surface's shortest wavelength, so most of
those evaluations are redundant. :func:`path_track_heights` samples the surface once per
``spacing_m`` of travelled path of each contact point (nothing while it stands still) and
interpolates heights to the time samples with a cubic Hermite spline in arc length that uses the
exact slope along the path. For the default floor (shortest wavelength 2 cm) and spacing (5 mm)
the interpolation error of the shortest wave is below 2 % of its amplitude (cubic Hermite:
about (k h)^4 / 384 at k h = pi / 2) and far smaller for the longer waves that carry the energy.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicHermiteSpline

from wmds._errors import ParameterError

DEFAULT_PATH_SPACING_M = 0.005
"""[chosen] Arc-length step of :func:`path_track_heights`: a quarter of the default surface's
shortest wavelength (2 cm)."""

_CHUNK = 200_000


def path_track_heights(
    field,
    t_s: ArrayLike,
    x_m: ArrayLike,
    y_m: ArrayLike,
    psi_rad: ArrayLike,
    wheel_positions_m: ArrayLike,
    *,
    spacing_m: float = DEFAULT_PATH_SPACING_M,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Heights h_i(t) under the wheels and their rates, sampled along the contact paths.

    Same frames and result as :func:`wheel_track_heights` (point contact): the contact point of
    wheel i is ``p_i = (x, y) + R(psi) r_i`` in E. Its path (polyline through the time samples)
    is sampled every ``spacing_m`` of arc length; there ``z`` and the slope along the path
    ``dz/ds = grad z . e_t`` are evaluated; ``h_i(t) = H(s_i(t))`` with H the cubic Hermite
    spline through them, and ``dh_i/dt = H'(s_i(t)) |dp_i/dt|``.

    Parameters
    ----------
    field : SurfaceField or any object with ``sample(x, y) -> (z, dz_dx, dz_dy)``
    t_s : array_like (n,), s
        Strictly increasing time.
    x_m, y_m, psi_rad : array_like (n,)
        Pose of the platform reference point in E (m, m, rad).
    wheel_positions_m : array_like (n_wheels, 2), m
        Contact points in the platform frame P.
    spacing_m : float, m
        Arc-length step (see :data:`DEFAULT_PATH_SPACING_M`).
    progress : callable(done, total), optional
        Called after each block of surface evaluations (counts of path samples).

    Returns
    -------
    h : ndarray (n, n_wheels), m
    dh_dt : ndarray (n, n_wheels), m/s
    """
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0):
        raise ParameterError("t_s must be finite, 1-D, strictly increasing, with at least two samples.")
    pose = []
    for name, a in (("x_m", x_m), ("y_m", y_m), ("psi_rad", psi_rad)):
        arr = np.asarray(a, dtype=float)
        if arr.shape != t.shape or not np.all(np.isfinite(arr)):
            raise ParameterError(f"{name} must be finite and shaped like t_s {t.shape}.")
        pose.append(arr)
    px, py, psi = pose
    wheels = np.asarray(wheel_positions_m, dtype=float)
    if wheels.ndim != 2 or wheels.shape[1] != 2 or wheels.shape[0] < 1 or not np.all(np.isfinite(wheels)):
        raise ParameterError(f"wheel_positions_m has shape {wheels.shape}; expected finite (n_wheels, 2) in P.")
    if not (math.isfinite(spacing_m) and spacing_m > 0.0):
        raise ParameterError(f"spacing_m = {spacing_m!r}: must be a positive length in m.")

    c, s = np.cos(psi), np.sin(psi)
    n, nw = t.size, wheels.shape[0]
    h = np.empty((n, nw))
    dh = np.empty((n, nw))
    paths = []
    total = 0
    for i in range(nw):
        cx = px + c * wheels[i, 0] - s * wheels[i, 1]
        cy = py + s * wheels[i, 0] + c * wheels[i, 1]
        step = np.hypot(np.diff(cx), np.diff(cy))
        arc = np.concatenate([[0.0], np.cumsum(step)])
        m = max(2, math.ceil(arc[-1] / spacing_m) + 1)
        paths.append((cx, cy, step, arc, m))
        total += m
    done = 0
    for i, (cx, cy, step, arc, m) in enumerate(paths):
        if arc[-1] <= 0.0:  # this contact point never moves
            z, _, _ = field.sample(cx[:1], cy[:1])
            h[:, i] = float(np.asarray(z)[0])
            dh[:, i] = 0.0
            done += m
            continue
        keep = np.concatenate([[True], step > 0.0])  # strictly increasing arc length
        s_nodes = np.linspace(0.0, arc[-1], m)
        nx = np.interp(s_nodes, arc[keep], cx[keep])
        ny = np.interp(s_nodes, arc[keep], cy[keep])
        tx = np.gradient(nx, s_nodes)
        ty = np.gradient(ny, s_nodes)
        norm = np.hypot(tx, ty)
        norm[norm == 0.0] = 1.0
        tx /= norm
        ty /= norm
        z = np.empty(m)
        dzds = np.empty(m)
        for a in range(0, m, _CHUNK):
            b = min(m, a + _CHUNK)
            zz, zx, zy = field.sample(nx[a:b], ny[a:b])
            z[a:b] = zz
            dzds[a:b] = np.asarray(zx) * tx[a:b] + np.asarray(zy) * ty[a:b]
            done += b - a
            if progress is not None:
                progress(done, total)
        spline = CubicHermiteSpline(s_nodes, z, dzds, extrapolate=True)
        h[:, i] = spline(arc)
        speed = np.hypot(np.gradient(cx, t), np.gradient(cy, t))
        dh[:, i] = spline(arc, 1) * speed
    return h, dh
