"""Closed forms of the isotropic 2-D surface model (01-surface.md, "Generation (2-D)").

Conventions (derivation in docs/surface-2d.md)
-----------------------------------------------
* 1-D one-sided displacement PSD of a straight cut, ISO 8608 / Braun form::

      Phi_h(Omega) = Phi0 * (Omega / Omega0)**(-w),          Omega0 = 1 rad/m
      Phi_h(Omega) = Phi0 * Omega0**2 / (alpha**2 + Omega**2)  (plateau form, w = 2)

  with ``sigma_h**2 = int_0^inf Phi_h dOmega``; its two-sided form is ``S_1 = Phi_h / 2``.
* 2-D two-sided PSD ``S_2(k)`` of the isotropic surface over the wavenumber vector
  ``(Omega_x, Omega_y)``, ``k = |(Omega_x, Omega_y)|``, normalised so that the covariance is
  ``R(r) = integral S_2(|k|) exp(i k.r) d^2k`` (integral over the whole plane) and
  ``sigma_h**2 = R(0)``.
* A straight cut has the Abel projection ``S_1(Omega) = integral S_2(sqrt(Omega^2 + u^2)) du``
  (u over the real line); two parallel cuts a distance B apart have the (real) cross-spectrum
  ``S_12(Omega) = integral S_2(sqrt(Omega^2 + u^2)) cos(u B) du``.

Solving ``S_1 = Phi_h / 2`` for a power law ``S_2 = C k^-(w+1)`` with
``integral (1 + t^2)^(-(w+1)/2) dt = sqrt(pi) Gamma(w/2) / Gamma((w+1)/2)`` gives::

    S_2(k) = Phi0 Omega0^w Gamma((w+1)/2) / (2 sqrt(pi) Gamma(w/2)) * k^-(w+1)    (w=2: Phi0/(4 k^3))

and, for the plateau form, ``S_2(k) = Phi0 Omega0^2 / (4 (alpha^2 + k^2)^(3/2))``. The cross
spectrum follows from Basset's integral
``int_0^inf cos(bu) (u^2 + a^2)^-(nu+1/2) du = sqrt(pi)/Gamma(nu+1/2) (b/(2a))^nu K_nu(ab)``::

    gamma(Omega) = S_12 / S_1 = 2^(1-nu) / Gamma(nu) * x^nu K_nu(x),   nu = w/2,  x = Omega B

(w = 2: ``x K_1(x)``; plateau: ``x = sqrt(alpha^2 + Omega^2) B``), a Matern correlation in x.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy import special

from wmds._errors import ParameterError
from wmds.surface._iso8608 import OMEGA0


def _check_shape_parameters(
    roughness_coefficient: float | None, waviness: float, plateau_alpha: float | None
) -> None:
    if roughness_coefficient is not None:
        if not np.isfinite(roughness_coefficient) or roughness_coefficient < 0.0:
            raise ParameterError(
                f"roughness_coefficient = {roughness_coefficient!r} m^3: must be finite and >= 0 "
                "(Phi_h(Omega0) in m^3; 1 cm^3 = 1e-6 m^3)."
            )
    if not np.isfinite(waviness) or waviness <= 0.0:
        raise ParameterError(f"waviness = {waviness!r}: must be finite and > 0 (2 for most floors).")
    if plateau_alpha is not None:
        if not np.isfinite(plateau_alpha) or plateau_alpha <= 0.0:
            raise ParameterError(
                f"plateau_alpha = {plateau_alpha!r} rad/m: must be finite and > 0, or None for the "
                "pure power law."
            )
        if waviness != 2.0:
            raise ParameterError(
                f"plateau_alpha is defined for waviness = 2 only (got waviness = {waviness!r}); "
                "use plateau_alpha=None for other wavinesses."
            )


def power_law_constant(waviness: float) -> float:
    """Return c(w) with ``S_2(k) = c(w) * Phi0 * Omega0^w * k^-(w+1)``.

    ``c(w) = Gamma((w+1)/2) / (2 sqrt(pi) Gamma(w/2))``; ``c(2) = 1/4``.
    """
    w = float(waviness)
    return math.exp(math.lgamma((w + 1.0) / 2.0) - math.lgamma(w / 2.0)) / (2.0 * math.sqrt(math.pi))


def isotropic_psd_2d(
    k: ArrayLike,
    roughness_coefficient: float,
    waviness: float = 2.0,
    *,
    plateau_alpha: float | None = None,
) -> np.ndarray:
    """Two-sided 2-D PSD S_2(k) of the isotropic surface whose every straight cut has Phi_h.

    Power law: ``S_2(k) = Phi0 Omega0^w Gamma((w+1)/2) / (2 sqrt(pi) Gamma(w/2)) k^-(w+1)``
    (``Phi0 / (4 k^3)`` for w = 2); plateau form:
    ``S_2(k) = Phi0 Omega0^2 / (4 (alpha^2 + k^2)^(3/2))``. Normalisation: the height variance
    is ``integral S_2 d^2k`` over the wavenumber plane, and the Abel projection
    ``integral S_2(sqrt(Omega^2 + u^2)) du`` equals ``Phi_h(Omega) / 2`` (derivation in
    docs/surface-2d.md).

    Parameters
    ----------
    k : array_like, rad/m
        Magnitude of the wavenumber vector, >= 0 (the power law is infinite at k = 0).
    roughness_coefficient : float, m^3
        Phi_h(Omega0), Omega0 = 1 rad/m (1 cm^3 = 1e-6 m^3; ISO 8608 class A mean: 1e-6).
    waviness : float
        w of the 1-D power law (2 for most floors).
    plateau_alpha : float or None, rad/m
        Corner wavenumber of the low-frequency plateau (w = 2 only); None: pure power law.
        The 1-D work's default for the plateau form is 0.01 rad/m [chosen].

    Returns
    -------
    ndarray, m^4
        S_2(k), same shape as ``k`` (m^3 per (rad/m) per (rad/m) of the 2-D wavenumber, i.e.
        m^4 / rad^2).

    Raises
    ------
    ParameterError
        Negative or non-finite k or roughness, waviness <= 0, plateau with w != 2.
    """
    _check_shape_parameters(roughness_coefficient, waviness, plateau_alpha)
    kk = np.asarray(k, dtype=float)
    if not np.all(np.isfinite(kk)) or np.any(kk < 0.0):
        raise ParameterError("k must be finite and >= 0 rad/m.")
    with np.errstate(divide="ignore"):
        if plateau_alpha is None:
            c = power_law_constant(waviness) * OMEGA0**waviness
            return roughness_coefficient * c * kk ** (-(waviness + 1.0))
        return roughness_coefficient * OMEGA0**2 / (4.0 * (plateau_alpha**2 + kk**2) ** 1.5)


def matern_correlation(x: np.ndarray, nu: float) -> np.ndarray:
    """``2^(1-nu) / Gamma(nu) x^nu K_nu(x)`` for x >= 0, equal to 1 at x = 0."""
    x = np.asarray(x, dtype=float)
    out = np.ones_like(x)
    pos = x > 1e-12
    xp = x[pos]
    # kve(nu, x) = K_nu(x) exp(x): stable for large x; log form avoids overflow of x^nu.
    with np.errstate(divide="ignore", over="ignore", under="ignore", invalid="ignore"):
        logv = (
            (1.0 - nu) * math.log(2.0)
            - math.lgamma(nu)
            + nu * np.log(xp)
            + np.log(special.kve(nu, xp))
            - xp
        )
        val = np.exp(logv)
    val = np.where(np.isfinite(val), val, 0.0)
    # Small x: x^nu K_nu(x) -> 2^(nu-1) Gamma(nu); clip round-off above 1.
    out[pos] = np.minimum(val, 1.0)
    return out


def track_coherence(
    omega: ArrayLike,
    distance_m: float | ArrayLike,
    waviness: float = 2.0,
    *,
    plateau_alpha: float | None = None,
) -> np.ndarray:
    """Coherence function gamma(Omega) between two parallel straight tracks of an isotropic surface.

    ``gamma = S_12 / S_1`` is the cross-spectrum of the two tracks normalised by their (equal)
    auto-spectrum; for an isotropic surface the cross-spectrum is real and >= 0, so gamma is
    real, in [0, 1], **not squared**. The magnitude-squared coherence that Welch estimators
    (``scipy.signal.coherence``) return is ``gamma**2``.

    ``gamma = 2^(1-nu) / Gamma(nu) x^nu K_nu(x)`` with ``nu = w/2`` and ``x = Omega B``; for
    w = 2 this is ``Omega B K_1(Omega B)``; the plateau form (w = 2) uses
    ``x = sqrt(alpha^2 + Omega^2) B``. The roughness coefficient cancels.

    Parameters
    ----------
    omega : array_like, rad/m
        Spatial circular frequency along the tracks, >= 0.
    distance_m : float or array_like, m
        Lateral distance B between the tracks, >= 0 (broadcast against ``omega``).
    waviness : float
        w of the 1-D PSD.
    plateau_alpha : float or None, rad/m
        Corner of the plateau form (w = 2 only).

    Returns
    -------
    ndarray
        gamma, dimensionless, broadcast shape of ``omega`` and ``distance_m``.
    """
    _check_shape_parameters(None, waviness, plateau_alpha)
    om = np.asarray(omega, dtype=float)
    b = np.asarray(distance_m, dtype=float)
    if not np.all(np.isfinite(om)) or np.any(om < 0.0):
        raise ParameterError("omega must be finite and >= 0 rad/m.")
    if not np.all(np.isfinite(b)) or np.any(b < 0.0):
        raise ParameterError("distance_m must be finite and >= 0 m.")
    beta = om if plateau_alpha is None else np.sqrt(plateau_alpha**2 + om**2)
    x = np.broadcast_to(beta * b, np.broadcast_shapes(om.shape, b.shape))
    return matern_correlation(np.array(x), waviness / 2.0)
