"""The vertical characteristic of a tyre: static law, its inverse and tangent, the rolling law.

The one home of this physics (05-vertical.md): the static (shaker) characteristic of a solid tyre

    F(d) = c1 d^2 + c2 d        (d >= 0; continued by its tangent at zero, c2 d, below),

its inverse (the deflection that carries a load), its slope, and the rolling characteristic about
the static operating point (deflection d_s under the static load F_s), with the rolling factor
rho on the static stiffness and d = d_s + Delta:

    F_roll = F_s + rho [F(d) - F(d_s)]          for d >= d_s (loaded beyond the operating point),
    F_roll = a d^2 + b d                        for 0 < d < d_s (unloading),
    F_roll = 0                                  for d <= 0 (contact lost),

where the unloading quadratic passes through the origin with the rolling law's value F_s and slope
k_r = rho F'(d_s) at d_s: a = (k_r d_s - F_s) / d_s^2, b = 2 F_s / d_s - k_r. So the rolling
stiffness at the operating point is rho F'(d_s), contact ends where the geometric deflection ends,
the law is C^1 and monotone, and it is the static law itself for rho = 1 (plus damping
d dDelta/dt, never pulling). The vertical model's kernel evaluates it with
:func:`wmds.tyre.rolling_vertical_force` (numba); everything else uses
:class:`VerticalCharacteristic`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wmds._errors import ParameterError


def static_deflection(c1: float, c2: float, load_n: float) -> float:
    """Deflection d >= 0 with c1 d^2 + c2 d = load (the smaller non-negative root), m."""
    if c1 == 0.0:
        return load_n / c2
    disc = c2 * c2 + 4.0 * c1 * load_n
    if disc < 0.0:
        raise ParameterError(f"the characteristic F = {c1:g} d^2 + {c2:g} d never carries {load_n:g} N "
                             "(its maximum is below); check the coefficients")
    return (-c2 + math.sqrt(disc)) / (2.0 * c1)


@dataclass(frozen=True)
class VerticalCharacteristic:
    """Static characteristic F = c1 d^2 + c2 d of one tyre (or of a twin pair, summed) and the
    rolling law about a static load.

    Attributes
    ----------
    c1_npm2 : float, N/m^2
    c2_npm : float, N/m
    rolling_factor : float, -
        Factor rho on the static stiffness in rolling (1: as static).

    >>> ch = VerticalCharacteristic(1.0e8, 1.0e6)
    >>> d = ch.deflection_m(4000.0)
    >>> round(float(ch.force_n(d)), 9)
    4000.0
    """

    c1_npm2: float
    c2_npm: float
    rolling_factor: float = 1.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.c1_npm2):  # a fitted c1 may come out slightly negative
            raise ParameterError(f"c1_npm2 = {self.c1_npm2!r}: must be finite")
        if not (math.isfinite(self.c2_npm) and self.c2_npm > 0.0):
            raise ParameterError(f"c2_npm = {self.c2_npm!r}: must be finite and > 0")
        if not (math.isfinite(self.rolling_factor) and 0.0 < self.rolling_factor <= 1.0):
            raise ParameterError(f"rolling_factor = {self.rolling_factor!r}: must be in (0, 1]")

    @classmethod
    def of(cls, tyre, *, per_unit: bool = False) -> VerticalCharacteristic:
        """The characteristic of a design's tyre (``design.wheel_unit.tyre``); with
        ``per_unit`` the wheel unit's (twin wheels summed)."""
        n = tyre.wheels_per_unit if per_unit else 1
        return cls(n * tyre.static_c1_npm2, n * tyre.static_c2_npm, tyre.rolling_stiffness_factor)

    def force_n(self, deflection_m: ArrayLike) -> float | np.ndarray:
        """Static force F(d) for d >= 0 (zero at no deflection), N."""
        d = np.maximum(deflection_m, 0.0)
        return self.c1_npm2 * d * d + self.c2_npm * d

    def deflection_m(self, load_n: float) -> float:
        """Static deflection under ``load_n`` (the inverse of :meth:`force_n`), m."""
        if not load_n >= 0:
            raise ParameterError(f"load_n = {load_n!r}: must be >= 0")
        return static_deflection(self.c1_npm2, self.c2_npm, float(load_n))

    def stiffness_npm(self, load_n: float) -> float:
        """Slope dF/dd of the static characteristic at ``load_n``, N/m."""
        return 2.0 * self.c1_npm2 * self.deflection_m(load_n) + self.c2_npm

    def rolling_stiffness_npm(self, load_n: float) -> float:
        """Rolling stiffness rho dF/dd at ``load_n``, N/m."""
        return self.rolling_factor * self.stiffness_npm(load_n)

    def rolling_deflection_m(self, load_n: ArrayLike, static_load_n: float) -> np.ndarray:
        """Additional deflection Delta (from the static point of ``static_load_n``) at which the
        rolling law carries ``load_n`` (its inverse without damping), m. Loads at or below zero
        give the deflection where contact ends, -d_s.
        """
        ds = self.deflection_m(static_load_n)
        load = np.asarray(load_n, float)
        c1, c2, rho = self.c1_npm2, self.c2_npm, self.rolling_factor
        # loaded: F_s + rho [F(d) - F(d_s)] = load, the static law's inverse at the shifted target
        target = c1 * ds * ds + c2 * ds + (load - static_load_n) / rho
        if c1 > 0.0:
            up = 2.0 * target / (c2 + np.sqrt(np.maximum(c2 * c2 + 4.0 * c1 * target, 0.0)))
        else:
            up = target / c2
        # unloading: a d^2 + b d = load, the root in (0, d_s) (stable form; a may have either sign)
        k_r = rho * (2.0 * c1 * ds + c2)
        a, b = (k_r * ds - static_load_n) / (ds * ds), 2.0 * static_load_n / ds - k_r
        pos = np.maximum(load, 0.0)
        down = 2.0 * pos / (b + np.sqrt(np.maximum(b * b + 4.0 * a * pos, 0.0)))
        return np.where(load >= static_load_n, up, down) - ds

    def rolling_force_n(self, delta_m: ArrayLike, static_load_n: float) -> np.ndarray:
        """The rolling law (module docstring) without damping at the additional deflection
        ``delta_m`` from the static point of ``static_load_n``, N (zero without contact)."""
        from wmds.tyre._kernels import rolling_vertical_force

        ds = self.deflection_m(static_load_n)
        f = np.vectorize(lambda x: rolling_vertical_force(self.c1_npm2, self.c2_npm, self.rolling_factor,
                                                          float(static_load_n), ds, 0.0, 1.0, float(x), 0.0))
        return np.asarray(f(np.asarray(delta_m, float)), float)
