"""Curvature-continuous paths: curvature piecewise linear in arc length (clothoids and arcs).

A path is a list of knots ``(s_j, kappa_j)``; between knots the curvature is linear in arc
length (a clothoid; an arc where both ends are equal, a straight where both are zero). Heading
is then piecewise quadratic and computed exactly; the position is integrated with Simpson's
rule on a fine grid.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from wmds._errors import ParameterError


class PathBuilder:
    """Append straights, clothoids and arcs; read back knots.

    Parameters
    ----------
    kappa0 : float, 1/m
        Curvature at the start.
    """

    def __init__(self, kappa0: float = 0.0) -> None:
        self.s: list[float] = [0.0]
        self.k: list[float] = [float(kappa0)]

    @property
    def length(self) -> float:
        return self.s[-1]

    @property
    def kappa(self) -> float:
        return self.k[-1]

    def ramp(self, length_m: float, kappa_end: float) -> PathBuilder:
        """Clothoid: curvature linear from the current value to ``kappa_end`` over ``length_m``."""
        if length_m < 0:
            raise ParameterError(f"segment length {length_m!r} m must not be negative.")
        if length_m == 0:
            if kappa_end != self.k[-1]:
                # a curvature step (documented exception: infinite lateral jerk)
                self.s.append(self.s[-1])
                self.k.append(float(kappa_end))
            return self
        self.s.append(self.s[-1] + float(length_m))
        self.k.append(float(kappa_end))
        return self

    def hold(self, length_m: float) -> PathBuilder:
        """Keep the current curvature (straight or arc) over ``length_m``."""
        return self.ramp(length_m, self.k[-1])

    def turn(self, angle_rad: float, radius_m: float, clothoid_m: float) -> PathBuilder:
        """Turn by ``angle_rad`` (positive left) on an arc of ``radius_m`` with clothoid entry and
        exit of ``clothoid_m`` each, starting and ending at the current (zero) curvature.

        Heading change: ``kappa * (clothoid + arc)`` with ``kappa = sign / radius``; the arc
        length is ``|angle| * radius - clothoid``.
        """
        if radius_m <= 0:
            raise ParameterError(f"radius_m = {radius_m!r} must be positive.")
        kap = math.copysign(1.0 / radius_m, angle_rad)
        arc = abs(angle_rad) * radius_m - clothoid_m
        if arc < -1e-12:
            raise ParameterError(
                f"clothoid length {clothoid_m:g} m is too long for a {math.degrees(abs(angle_rad)):g} deg "
                f"turn of radius {radius_m:g} m (at most {abs(angle_rad) * radius_m:g} m)."
            )
        base = self.k[-1]
        self.ramp(clothoid_m, base + kap)
        self.hold(max(arc, 0.0))
        self.ramp(clothoid_m, base)
        return self

    def knots(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return np.asarray(self.s, float), np.asarray(self.k, float)


class Path:
    """Evaluate a knot path: curvature, heading and earth-frame position at arc lengths.

    Parameters
    ----------
    s_knots, k_knots : ndarray
        Knots (m, 1/m), ``s`` non-decreasing (equal neighbours mark a curvature step).
    ds_m : float, m
        Grid step for the position integral.
    psi0_rad, x0_m, y0_m : float
        Initial heading and position.
    """

    def __init__(self, s_knots, k_knots, *, ds_m: float = 0.05, psi0_rad: float = 0.0,
                 x0_m: float = 0.0, y0_m: float = 0.0) -> None:
        self.s_knots = np.asarray(s_knots, float)
        self.k_knots = np.asarray(k_knots, float)
        L = np.diff(self.s_knots)
        # heading at knots: psi_{j+1} = psi_j + (k_j + k_{j+1}) L_j / 2
        self.psi_knots = psi0_rad + np.concatenate(
            [[0.0], np.cumsum(0.5 * (self.k_knots[:-1] + self.k_knots[1:]) * L)]
        )
        self.length = float(self.s_knots[-1])
        n = max(int(math.ceil(self.length / ds_m)), 1)
        self.ds = self.length / n if self.length > 0 else ds_m
        self.s_grid = np.arange(n + 1) * self.ds
        psi_n = self.heading(self.s_grid)
        psi_m = self.heading(self.s_grid[:-1] + 0.5 * self.ds)
        dx = self.ds / 6.0 * (np.cos(psi_n[:-1]) + 4.0 * np.cos(psi_m) + np.cos(psi_n[1:]))
        dy = self.ds / 6.0 * (np.sin(psi_n[:-1]) + 4.0 * np.sin(psi_m) + np.sin(psi_n[1:]))
        self.x_grid = x0_m + np.concatenate([[0.0], np.cumsum(dx)])
        self.y_grid = y0_m + np.concatenate([[0.0], np.cumsum(dy)])

    def _segment(self, s):
        s = np.clip(np.asarray(s, float), 0.0, self.length)
        j = np.searchsorted(self.s_knots, s, side="right") - 1
        j = np.clip(j, 0, self.s_knots.size - 2)
        return s, j

    def curvature(self, s) -> NDArray[np.float64]:
        """Curvature (1/m) at arc length ``s`` (right-continuous at curvature steps)."""
        s, j = self._segment(s)
        L = self.s_knots[j + 1] - self.s_knots[j]
        u = s - self.s_knots[j]
        with np.errstate(invalid="ignore", divide="ignore"):
            frac = np.where(L > 0, u / np.where(L > 0, L, 1.0), 1.0)
        return self.k_knots[j] + (self.k_knots[j + 1] - self.k_knots[j]) * frac

    def curvature_slope(self, s) -> NDArray[np.float64]:
        """d kappa / d s (1/m^2) at ``s`` (zero on straights and arcs)."""
        s, j = self._segment(s)
        L = self.s_knots[j + 1] - self.s_knots[j]
        dk = self.k_knots[j + 1] - self.k_knots[j]
        return np.where(L > 0, dk / np.where(L > 0, L, 1.0), 0.0)

    def heading(self, s) -> NDArray[np.float64]:
        """Heading (rad, continuous) at ``s``: exact integral of the piecewise-linear curvature."""
        s, j = self._segment(s)
        L = self.s_knots[j + 1] - self.s_knots[j]
        u = s - self.s_knots[j]
        dk = self.k_knots[j + 1] - self.k_knots[j]
        quad = np.where(L > 0, dk * u * u / (2.0 * np.where(L > 0, L, 1.0)), 0.0)
        return self.psi_knots[j] + self.k_knots[j] * u + quad

    def position(self, s) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Earth-frame position (m) at ``s`` (linear between grid points, error below ds^2 kappa / 8)."""
        s = np.clip(np.asarray(s, float), 0.0, self.length)
        return np.interp(s, self.s_grid, self.x_grid), np.interp(s, self.s_grid, self.y_grid)


def motion_channels(path: Path, s_m, v_mps, a_mps2) -> dict[str, NDArray[np.float64]]:
    """Point-mass channels along ``path``: ``a_y = v^2 kappa``, ``r = v kappa``, ``a_x = dv/dt``.

    The heading follows the path (no side slip). Returns ``v_mps, a_x_mps2, a_y_mps2,
    yaw_rate_radps, x_m, y_m, psi_rad``.
    """
    kap = path.curvature(s_m)
    r = v_mps * kap
    x, y = path.position(s_m)
    return {
        "v_mps": v_mps,
        "a_x_mps2": a_mps2,
        "a_y_mps2": v_mps * r,
        "yaw_rate_radps": r,
        "x_m": x,
        "y_m": y,
        "psi_rad": path.heading(s_m),
    }
