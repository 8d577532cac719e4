"""Rigid-body and contact geometry of the three-point support, written once.

Frames (ISO 8855): platform frame P with x forward, y left, z up, origin at the centroid of the
wheel triangle below the centre of gravity; pitch theta positive nose down (about +y), roll phi
positive right side down (about +x). Wheel i touches the floor at (x_i, y_i) in P.

- A body point above (x_i, y_i) moves vertically by z_i = z - x_i theta + y_i phi: the
  :func:`support_map` T with rows (1, -x_i, y_i); the plane through three contact heights is
  ``solve(T, h)`` (:func:`plane_through`).
- The quasi-static loads of the statically determinate support solve sum F_i = m g,
  sum F_i x_i = -m a_x h, sum F_i y_i = -m a_y h: the inverse of :func:`load_balance_matrix`.
- A contact point moves with the planar body velocity as v + r e_z x r_i:
  :func:`contact_point_velocity` (scalar; the numba kernels inline the same two lines from
  :func:`contact_point_velocity_kernel`).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray


def _wheels(wheel_positions_m: ArrayLike) -> NDArray[np.float64]:
    w = np.asarray(wheel_positions_m, dtype=float)
    if w.shape != (3, 2):
        raise ValueError(f"wheel_positions_m must have shape (3, 2), got {w.shape}")
    return w


def support_map(wheel_positions_m: ArrayLike) -> NDArray[np.float64]:
    """T (3, 3): rows (1, -x_i, y_i), so that (z_1, z_2, z_3) = T (z, theta, phi)."""
    w = _wheels(wheel_positions_m)
    return np.column_stack([np.ones(3), -w[:, 0], w[:, 1]])


def plane_through(wheel_positions_m: ArrayLike, heights_m: ArrayLike) -> NDArray[np.float64]:
    """(z, theta, phi) of the body plane through the heights under the three contact points (m, rad);
    heights of shape (..., 3) give (..., 3)."""
    t = support_map(wheel_positions_m)
    h = np.asarray(heights_m, dtype=float)
    return np.linalg.solve(t, h[..., None])[..., 0] if h.ndim > 1 else np.linalg.solve(t, h)


def load_balance_matrix(wheel_positions_m: ArrayLike) -> NDArray[np.float64]:
    """A (3, 3) with rows (1, 1, 1), (x_i), (y_i): A F = (sum F, sum F x, sum F y)."""
    w = _wheels(wheel_positions_m)
    return np.vstack([np.ones(3), w[:, 0], w[:, 1]])


def contact_point_velocity(v_x_mps: ArrayLike, v_y_mps: ArrayLike, yaw_rate_radps: ArrayLike, x_m: float,
                           y_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Velocity of the body point (x, y) in P from the planar body velocity (v_x, v_y) in P and the
    yaw rate: (v_x - r y, v_y + r x), m/s."""
    r = np.asarray(yaw_rate_radps, float)
    return np.asarray(v_x_mps, float) - r * y_m, np.asarray(v_y_mps, float) + r * x_m


@njit(cache=True)
def contact_point_velocity_kernel(vx, vy, r, x, y):  # pragma: no cover - jitted
    """:func:`contact_point_velocity` for scalars, in numba kernels."""
    return vx - r * y, vy + r * x
