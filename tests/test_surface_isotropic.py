"""Closed forms of the isotropic surface model against numerical quadrature (01-surface.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, special

from wmds import ParameterError
from wmds.surface import isotropic_psd_2d, track_coherence


def phi_h(omega, phi0, w=2.0, alpha=None):
    """1-D one-sided PSD written out independently of the package."""
    if alpha is None:
        return phi0 * omega ** (-w)
    return phi0 / (alpha**2 + omega**2)


def abel_cut(s2, omega, distance=0.0):
    """Integral over the real line of S_2(sqrt(omega^2 + u^2)) cos(u B) du.

    B = 0: substitution u = omega tan(t) makes the range finite and the integrand smooth;
    B > 0: QAWF (Fourier integral over [0, inf) with weight cos(B u)).
    """
    if distance == 0.0:

        def integrand(t):
            return s2(omega / math.cos(t)) * omega / math.cos(t) ** 2

        val, _ = integrate.quad(integrand, 0.0, 0.5 * math.pi, limit=400, epsabs=0.0, epsrel=1e-11)
    else:
        val, _ = integrate.quad(
            lambda u: s2(math.hypot(omega, u)), 0.0, np.inf, weight="cos", wvar=distance, limlst=200
        )
    return 2.0 * val


@pytest.mark.parametrize("w", [1.5, 2.0, 2.5, 3.0])
@pytest.mark.parametrize("omega", [0.02, 1.0, 30.0])
def test_power_law_abel_projection_gives_phi_h(w, omega):
    phi0 = 4e-6
    s1 = abel_cut(lambda k: float(isotropic_psd_2d(k, phi0, w)), omega)
    # two-sided 1-D PSD of a cut = Phi_h / 2; quadrature converges to 1e-9 relative
    assert s1 == pytest.approx(0.5 * phi_h(omega, phi0, w), rel=1e-7)


@pytest.mark.parametrize("omega", [0.0, 0.003, 0.01, 0.5, 12.0])
@pytest.mark.parametrize("alpha", [0.01, 0.2])
def test_plateau_abel_projection_gives_phi_h(omega, alpha):
    phi0 = 1e-6
    s2 = lambda k: float(isotropic_psd_2d(k, phi0, plateau_alpha=alpha))  # noqa: E731
    if omega == 0.0:
        val, _ = integrate.quad(s2, 0.0, np.inf, epsrel=1e-11, limit=400)
        s1 = 2.0 * val
    else:
        s1 = abel_cut(s2, omega)
    assert s1 == pytest.approx(0.5 * phi_h(omega, phi0, alpha=alpha), rel=1e-7)


def test_w2_closed_forms_are_the_expected_expressions():
    k = np.geomspace(1e-3, 1e3, 13)
    np.testing.assert_allclose(isotropic_psd_2d(k, 3e-6), 3e-6 / (4.0 * k**3), rtol=1e-14)
    np.testing.assert_allclose(
        isotropic_psd_2d(k, 3e-6, plateau_alpha=0.05), 3e-6 / (4.0 * (0.05**2 + k**2) ** 1.5), rtol=1e-14
    )
    # general w: Gamma((w+1)/2) / (2 sqrt(pi) Gamma(w/2))
    c = special.gamma(2.0) / (2.0 * math.sqrt(math.pi) * special.gamma(1.5))
    np.testing.assert_allclose(isotropic_psd_2d(k, 1.0, 3.0), c * k**-4.0, rtol=1e-13)


def test_variance_is_the_2d_integral():
    # sigma^2 = int S_2 d^2k = 2 pi int S_2 k dk = int_0^inf Phi_h for the plateau form (finite)
    alpha = 0.2
    val, _ = integrate.quad(lambda k: 2 * math.pi * k * isotropic_psd_2d(k, 1e-6, plateau_alpha=alpha), 0, np.inf)
    assert val == pytest.approx(1e-6 * math.pi / (2 * alpha), rel=1e-8)


@pytest.mark.parametrize("w", [1.5, 2.0, 3.0])
@pytest.mark.parametrize("omega,distance", [(0.05, 2.3), (1.0, 0.5), (2.0, 1.2), (8.0, 0.4)])
def test_coherence_matches_cross_spectrum_quadrature(w, omega, distance):
    s2 = lambda k: float(isotropic_psd_2d(k, 1.0, w))  # noqa: E731
    gamma_num = abel_cut(s2, omega, distance) / abel_cut(s2, omega)
    assert float(track_coherence(omega, distance, w)) == pytest.approx(gamma_num, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("omega,distance", [(0.0, 2.0), (0.3, 2.3), (2.0, 1.5)])
def test_plateau_coherence_matches_quadrature(omega, distance):
    alpha = 0.3
    s2 = lambda k: float(isotropic_psd_2d(k, 1.0, plateau_alpha=alpha))  # noqa: E731
    if omega == 0.0:
        num = 2 * integrate.quad(s2, 0, np.inf, weight="cos", wvar=distance)[0]
        den = 2 * integrate.quad(s2, 0, np.inf)[0]
        gamma_num = num / den
    else:
        gamma_num = abel_cut(s2, omega, distance) / abel_cut(s2, omega)
    beta = math.hypot(alpha, omega)
    assert gamma_num == pytest.approx(beta * distance * special.k1(beta * distance), rel=1e-6)
    assert float(track_coherence(omega, distance, plateau_alpha=alpha)) == pytest.approx(gamma_num, rel=1e-6)


def test_w2_coherence_is_x_k1_and_has_the_right_limits():
    om = np.geomspace(1e-4, 100.0, 50)
    x = om * 2.3
    np.testing.assert_allclose(track_coherence(om, 2.3), x * special.k1(x), rtol=1e-12, atol=1e-300)
    assert track_coherence(0.0, 2.3) == 1.0
    assert np.all(track_coherence(om, 0.0) == 1.0)
    g = track_coherence(om, 1.0)
    assert np.all(np.diff(g) <= 0.0) and g[-1] < 1e-30
    # broadcasting: omega (n, 1) against distances (m,)
    assert track_coherence(om[:, None], np.array([0.5, 1.0])).shape == (50, 2)


def test_bad_arguments_raise_parameter_error():
    with pytest.raises(ParameterError):
        isotropic_psd_2d(1.0, -1e-6)
    with pytest.raises(ParameterError):
        isotropic_psd_2d(-1.0, 1e-6)
    with pytest.raises(ParameterError):
        isotropic_psd_2d(1.0, 1e-6, 0.0)
    with pytest.raises(ParameterError):
        isotropic_psd_2d(1.0, 1e-6, 2.5, plateau_alpha=0.01)
    with pytest.raises(ParameterError):
        track_coherence(1.0, -1.0)
    with pytest.raises(ParameterError):
        track_coherence(np.nan, 1.0)
