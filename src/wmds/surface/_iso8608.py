"""ISO 8608 displacement spectra, the conversion between the two conventions, and the classes.

Two ways of writing the same one-sided displacement PSD of a road or floor profile h(x):

* over the spatial circular frequency Omega (rad/m), as in the theses (Braun, Mitschke):
  ``Phi_h(Omega) = Phi_h(Omega0) * (Omega / Omega0) ** -w`` with ``Omega0 = 1 rad/m``;
* over the spatial frequency n = Omega / (2 pi) (cycles/m), as in ISO 8608:
  ``G_d(n) = G_d(n0) * (n / n0) ** -w`` with ``n0 = 0.1 cycles/m``.

Both integrate to the same variance, ``G_d(n) dn = Phi_h(Omega) dOmega`` with
``dOmega = 2 pi dn``, hence ``G_d(n) = 2 pi Phi_h(2 pi n)`` and

    G_d(n0) = 2 pi (2 pi n0 / Omega0) ** -w * Phi_h(Omega0).

For w = 2 the factor is ``2 pi / (0.2 pi) ** 2 = 50 / pi = 15.92``: the ISO class A mean
``G_d(n0) = 16e-6 m^3`` is ``Phi_h(Omega0) = 1.005e-6 m^3`` (about 1 cm^3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError

OMEGA0 = 1.0
"""Reference spatial circular frequency Omega0 of the roughness coefficient, rad/m."""

N0 = 0.1
"""Reference spatial frequency n0 of ISO 8608, cycles/m."""

PLATEAU_ALPHA_DEFAULT = 0.01
"""Default corner alpha of the low-frequency plateau form, rad/m [chosen] (01-surface.md)."""

ISO8608_BAND_CYCLES_PER_M = (0.011, 2.83)
"""Spatial-frequency band over which ISO 8608 evaluates a profile, cycles/m."""


@dataclass(frozen=True)
class Iso8608Class:
    """One ISO 8608 road class, limits of the ISO degree of roughness G_d(n0).

    Attributes
    ----------
    letter : str
        "A" ... "H".
    lower_gd0_m3 : float, m^3
        Lower limit of G_d(n0) (inclusive); 0 for class A.
    mean_gd0_m3 : float, m^3
        Geometric mean of the class, 16e-6 * 4**k.
    upper_gd0_m3 : float, m^3
        Upper limit of G_d(n0) (exclusive); ``inf`` for class H, which ISO 8608 leaves open.
    """

    letter: str
    lower_gd0_m3: float
    mean_gd0_m3: float
    upper_gd0_m3: float


def _make_classes() -> dict[str, Iso8608Class]:
    classes = {}
    for k, letter in enumerate("ABCDEFGH"):
        mean = 16e-6 * 4.0**k
        lower = 0.0 if k == 0 else 8e-6 * 4.0**k
        upper = math.inf if letter == "H" else 32e-6 * 4.0**k
        classes[letter] = Iso8608Class(letter, lower, mean, upper)
    return classes


ISO8608_CLASSES: dict[str, Iso8608Class] = _make_classes()
"""ISO 8608 classes A-H by letter: limits of G_d(n0) in m^3 (n0 = 0.1 cycles/m).

A: 0-32e-6 (mean 16e-6), B: 32e-6-128e-6 (mean 64e-6), ... each class a factor of 4 above the
previous one; class H (from 131072e-6) has no upper limit.
"""


def _check_waviness(waviness: float) -> float:
    w = float(waviness)
    if not math.isfinite(w) or w <= 0.0:
        raise ParameterError(
            f"waviness must be a finite number > 0 (2 for most roads and floors); got {waviness!r}."
        )
    return w


def _check_roughness(value: ArrayLike, name: str = "roughness_coefficient") -> NDArray[np.float64]:
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
        raise ParameterError(
            f"{name} must be finite and >= 0 (m^3; 1 cm^3 = 1e-6 m^3); got {value!r}."
        )
    return arr


def _scalar_or_array(arr: NDArray[np.float64]) -> float | NDArray[np.float64]:
    return float(arr) if arr.ndim == 0 else arr


def gd0_factor(waviness: float = 2.0) -> float:
    """Return G_d(n0) / Phi_h(Omega0) = 2 pi (2 pi n0 / Omega0)**-w, dimensionless.

    Parameters
    ----------
    waviness : float
        Waviness w (> 0).
    """
    w = _check_waviness(waviness)
    return 2.0 * math.pi * (2.0 * math.pi * N0 / OMEGA0) ** (-w)


def roughness_psd(
    omega: ArrayLike,
    roughness_coefficient: float,
    waviness: float = 2.0,
    *,
    plateau_alpha: float | None = None,
) -> float | NDArray[np.float64]:
    """One-sided displacement PSD Phi_h(Omega) of a profile.

    ``Phi_h(Omega) = Phi0 * (Omega / Omega0) ** -w`` (power law, Omega0 = 1 rad/m), or with
    ``plateau_alpha`` the plateau form ``Phi0 * Omega0**2 / (alpha**2 + Omega**2)`` (w = 2 above
    the corner alpha, finite at Omega = 0; an exponential autocorrelation).

    Parameters
    ----------
    omega : array_like, rad/m
        Spatial circular frequency, >= 0. The power law is infinite at 0.
    roughness_coefficient : float, m^3
        Phi0 = Phi_h(Omega0) (>= 0).
    waviness : float
        w (> 0); must be 2 with ``plateau_alpha``.
    plateau_alpha : float or None, rad/m
        Corner of the plateau form; None for the pure power law. The library default for the
        plateau, where one is wanted, is :data:`PLATEAU_ALPHA_DEFAULT` = 0.01 rad/m [chosen].

    Returns
    -------
    float or ndarray, m^3
        Phi_h(Omega), same shape as ``omega``.

    Raises
    ------
    ParameterError
        Negative frequency or roughness, waviness <= 0, or a plateau with w != 2.
    """
    phi0 = float(_check_roughness(roughness_coefficient))
    w = _check_waviness(waviness)
    om = np.asarray(omega, dtype=float)
    if np.any(~(om >= 0.0)):
        raise ParameterError(f"omega must be >= 0 rad/m and not NaN; got minimum {np.nanmin(om)!r}.")
    if plateau_alpha is not None:
        alpha = float(plateau_alpha)
        if not math.isfinite(alpha) or alpha <= 0.0:
            raise ParameterError(f"plateau_alpha must be > 0 rad/m (default 0.01); got {plateau_alpha!r}.")
        if w != 2.0:
            raise ParameterError(
                f"the plateau form exists only for waviness 2; got waviness {waviness!r}. "
                "Use plateau_alpha=None for other wavinesses."
            )
        out = phi0 * OMEGA0**2 / (alpha**2 + om**2)
    else:
        with np.errstate(divide="ignore"):
            out = phi0 * (om / OMEGA0) ** (-w)
    return _scalar_or_array(np.asarray(out, dtype=float))


def iso_psd(n: ArrayLike, gd0: float, waviness: float = 2.0) -> float | NDArray[np.float64]:
    """ISO 8608 displacement PSD G_d(n) = G_d(n0) (n / n0)**-w over the spatial frequency.

    Parameters
    ----------
    n : array_like, cycles/m
        Spatial frequency (>= 0).
    gd0 : float, m^3
        Degree of roughness G_d(n0) at n0 = 0.1 cycles/m (>= 0).
    waviness : float
        w (> 0).

    Returns
    -------
    float or ndarray, m^3
        G_d(n), same shape as ``n``.
    """
    g0 = float(_check_roughness(gd0, "gd0"))
    w = _check_waviness(waviness)
    nn = np.asarray(n, dtype=float)
    if np.any(~(nn >= 0.0)):
        raise ParameterError(f"n must be >= 0 cycles/m and not NaN; got minimum {np.nanmin(nn)!r}.")
    with np.errstate(divide="ignore"):
        out = g0 * (nn / N0) ** (-w)
    return _scalar_or_array(np.asarray(out, dtype=float))


def gd0_from_roughness(phi0: ArrayLike, waviness: float = 2.0) -> float | NDArray[np.float64]:
    """Convert the roughness coefficient Phi_h(Omega0) to the ISO degree of roughness G_d(n0).

    ``G_d(n0) = 2 pi (2 pi n0 / Omega0)**-w * Phi_h(Omega0)``; for w = 2 a factor 50/pi = 15.92.

    Parameters
    ----------
    phi0 : array_like, m^3
        Roughness coefficient (>= 0).
    waviness : float
        w (> 0).

    Returns
    -------
    float or ndarray, m^3
        G_d(n0).
    """
    return _scalar_or_array(_check_roughness(phi0, "phi0") * gd0_factor(waviness))


def roughness_from_gd0(gd0: ArrayLike, waviness: float = 2.0) -> float | NDArray[np.float64]:
    """Convert the ISO degree of roughness G_d(n0) to the roughness coefficient Phi_h(Omega0).

    Inverse of :func:`gd0_from_roughness`.

    Parameters
    ----------
    gd0 : array_like, m^3
        G_d(n0) (>= 0).
    waviness : float
        w (> 0).

    Returns
    -------
    float or ndarray, m^3
        Phi_h(Omega0).
    """
    return _scalar_or_array(_check_roughness(gd0, "gd0") / gd0_factor(waviness))


def iso8608_class(phi0: float, waviness: float = 2.0) -> str:
    """ISO 8608 class letter of a roughness coefficient.

    The class is decided by G_d(n0) (after :func:`gd0_from_roughness`); a value on a boundary
    belongs to the rougher class (lower limit inclusive).

    Parameters
    ----------
    phi0 : float, m^3
        Roughness coefficient Phi_h(Omega0) (>= 0).
    waviness : float
        w (> 0).

    Returns
    -------
    str
        "A" ... "H".
    """
    gd0 = float(gd0_from_roughness(float(_check_roughness(phi0, "phi0")), waviness))
    letter = "A"
    for cls in ISO8608_CLASSES.values():
        if gd0 >= cls.lower_gd0_m3:
            letter = cls.letter
    return letter


def class_roughness(letter: str, which: str = "mean", waviness: float = 2.0) -> float:
    """Roughness coefficient Phi_h(Omega0) of an ISO 8608 class limit or mean.

    Parameters
    ----------
    letter : str
        Class "A" ... "H" (case-insensitive).
    which : {"mean", "lower", "upper"}
        Geometric mean or limit of the class. The upper limit of class H is ``inf``.
    waviness : float
        w (> 0) used for the conversion from G_d(n0).

    Returns
    -------
    float, m^3
        Phi_h(Omega0); e.g. class A mean at w = 2: 16e-6 * pi / 50 = 1.005e-6.
    """
    key = str(letter).strip().upper()
    if key not in ISO8608_CLASSES:
        raise ParameterError(f"unknown ISO 8608 class {letter!r}; use one of A, B, C, D, E, F, G, H.")
    cls = ISO8608_CLASSES[key]
    values = {"mean": cls.mean_gd0_m3, "lower": cls.lower_gd0_m3, "upper": cls.upper_gd0_m3}
    if which not in values:
        raise ParameterError(f"which must be 'mean', 'lower' or 'upper'; got {which!r}.")
    return values[which] / gd0_factor(waviness)
