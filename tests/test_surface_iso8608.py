"""ISO 8608 spectra, conversions and classes against the standard's definitions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from wmds import ParameterError
from wmds.surface import (
    ISO8608_CLASSES,
    PLATEAU_ALPHA_DEFAULT,
    class_roughness,
    gd0_from_roughness,
    iso8608_class,
    iso_psd,
    roughness_from_gd0,
    roughness_psd,
)

LETTERS = "ABCDEFGH"


def test_class_a_mean_is_16e6_gd_and_about_1_cm3():
    # G_d(n) = 2 pi Phi(2 pi n), n0 = 0.1 cycles/m, Omega0 = 1 rad/m, w = 2:
    # G_d(n0) = 2 pi Phi0 (0.2 pi)^-2 = Phi0 * 50 / pi
    phi0 = class_roughness("A")
    assert phi0 == pytest.approx(16e-6 * math.pi / 50.0, rel=1e-12)
    assert phi0 == pytest.approx(1.005e-6, rel=1e-3)
    assert gd0_from_roughness(phi0) == pytest.approx(16e-6, rel=1e-12)


def test_gd_equals_2pi_phi_pointwise_for_several_wavinesses():
    n = np.geomspace(0.011, 2.83, 25)
    for w in (1.5, 2.0, 2.5, 3.0):
        phi0 = 3.7e-6
        gd0 = gd0_from_roughness(phi0, w)
        assert np.allclose(iso_psd(n, gd0, w), 2 * math.pi * roughness_psd(2 * math.pi * n, phi0, w), rtol=1e-12)


def test_conversion_preserves_variance_over_a_band():
    # a wrong 2 pi factor would change the variance: int G_d dn must equal int Phi dOmega
    for w in (2.0, 2.7):
        phi0 = 2.5e-6
        gd0 = gd0_from_roughness(phi0, w)
        var_n, _ = integrate.quad(lambda n: iso_psd(n, gd0, w), 0.05, 3.0, epsabs=0)
        var_om, _ = integrate.quad(lambda om: roughness_psd(om, phi0, w), 2 * math.pi * 0.05, 2 * math.pi * 3.0, epsabs=0)
        assert var_n == pytest.approx(var_om, rel=1e-9)


def test_round_trip_gd0_roughness():
    phi = np.array([0.0, 1e-7, 3e-6, 2e-4])
    for w in (1.8, 2.0, 2.3):
        assert np.allclose(roughness_from_gd0(gd0_from_roughness(phi, w), w), phi, rtol=1e-14)


def test_class_table_is_the_iso_table():
    # ISO 8608: means 16e-6 * 4^k, limits 8e-6 * 4^k and 32e-6 * 4^k; A from 0, H open upwards
    for k, letter in enumerate(LETTERS):
        cls = ISO8608_CLASSES[letter]
        assert cls.mean_gd0_m3 == pytest.approx(16e-6 * 4**k, rel=1e-15)
        if k > 0:
            assert cls.lower_gd0_m3 == pytest.approx(32e-6 * 4 ** (k - 1), rel=1e-15)
            # geometric mean of the limits
            if letter != "H":
                assert math.sqrt(cls.lower_gd0_m3 * cls.upper_gd0_m3) == pytest.approx(cls.mean_gd0_m3)
            # contiguous classes
            assert cls.lower_gd0_m3 == ISO8608_CLASSES[LETTERS[k - 1]].upper_gd0_m3
    assert ISO8608_CLASSES["A"].lower_gd0_m3 == 0.0
    assert ISO8608_CLASSES["A"].upper_gd0_m3 == pytest.approx(32e-6)
    assert ISO8608_CLASSES["B"].upper_gd0_m3 == pytest.approx(128e-6)
    assert math.isinf(ISO8608_CLASSES["H"].upper_gd0_m3)


def test_spec_table_in_cm3_matches_within_rounding():
    # 01-surface.md quotes Phi0 in cm^3 rounded (1, 4, 16, ... for the means; 2, 8, ... limits);
    # the exact values are pi/50 * 16 * 4^k = 1.0053 * 4^k, i.e. 0.53 % above the rounded ones
    for k, letter in enumerate("ABCDE"):
        assert class_roughness(letter, "mean") / 1e-6 == pytest.approx(4**k, rel=0.006)
        assert class_roughness(letter, "upper") / 1e-6 == pytest.approx(2 * 4**k, rel=0.006)


def test_boundaries_a_factor_4_apart_and_classification():
    for k in range(1, len(LETTERS)):
        lo = class_roughness(LETTERS[k], "lower")
        assert lo == pytest.approx(class_roughness(LETTERS[k - 1], "upper"), rel=1e-15)
        if k > 1:
            assert lo / class_roughness(LETTERS[k - 1], "lower") == pytest.approx(4.0, rel=1e-14)
        assert class_roughness(LETTERS[k]) / class_roughness(LETTERS[k - 1]) == pytest.approx(4.0, rel=1e-14)
        assert iso8608_class(lo) == LETTERS[k]  # lower bound inclusive
        assert iso8608_class(lo * (1 - 1e-9)) == LETTERS[k - 1]
        assert iso8608_class(class_roughness(LETTERS[k])) == LETTERS[k]
    assert iso8608_class(0.0) == "A"
    assert iso8608_class(1.0) == "H"
    assert math.isinf(class_roughness("H", "upper"))


def test_classification_uses_gd_n0_for_other_wavinesses():
    # at w = 3, G_d(n0) = 2 pi (0.2 pi)^-3 Phi0
    phi0 = 100e-6 / (2 * math.pi * (0.2 * math.pi) ** -3)  # G_d(n0) = 100e-6 -> class B
    assert iso8608_class(phi0, waviness=3.0) == "B"
    assert class_roughness("b", "mean", waviness=3.0) == pytest.approx(64e-6 / (2 * math.pi * (0.2 * math.pi) ** -3))


def test_roughness_psd_power_law_and_plateau():
    om = np.array([0.1, 1.0, 10.0])
    assert np.allclose(roughness_psd(om, 2e-6), 2e-6 * om**-2)
    assert np.allclose(roughness_psd(om, 2e-6, 2.5), 2e-6 * om**-2.5)
    assert roughness_psd(1.0, 2e-6) == pytest.approx(2e-6)
    a = PLATEAU_ALPHA_DEFAULT
    assert a == 0.01
    # plateau: finite at 0, half of the plateau value at the corner, the power law far above it
    assert roughness_psd(0.0, 1e-6, plateau_alpha=a) == pytest.approx(1e-6 / a**2)
    assert roughness_psd(a, 1e-6, plateau_alpha=a) == pytest.approx(0.5e-6 / a**2)
    assert roughness_psd(10.0, 1e-6, plateau_alpha=a) == pytest.approx(1e-8, rel=1e-5)


def test_plateau_is_an_exponential_autocorrelation():
    # R(s) = int_0^inf Phi cos(Omega s) dOmega = Phi0 pi / (2 alpha) exp(-alpha s)
    phi0, alpha = 1.0, 0.5  # unit level: quad's absolute tolerance then means relative
    for s in (0.5, 2.0, 5.0):
        val, _ = integrate.quad(lambda om: roughness_psd(om, phi0, plateau_alpha=alpha), 0, np.inf, weight="cos", wvar=s)
        assert val == pytest.approx(phi0 * math.pi / (2 * alpha) * math.exp(-alpha * s), rel=1e-6)
    var, _ = integrate.quad(lambda om: roughness_psd(om, phi0, plateau_alpha=alpha), 0, np.inf)
    assert var == pytest.approx(phi0 * math.pi / (2 * alpha), rel=1e-8)


@pytest.mark.parametrize(
    ("call", "fragment"),
    [
        (lambda: roughness_psd(1.0, -1e-6), ">= 0"),
        (lambda: roughness_psd(1.0, 1e-6, 0.0), "> 0"),
        (lambda: roughness_psd(1.0, 1e-6, -2.0), "> 0"),
        (lambda: roughness_psd(-1.0, 1e-6), ">= 0"),
        (lambda: roughness_psd(1.0, 1e-6, 2.5, plateau_alpha=0.01), "waviness 2"),
        (lambda: roughness_psd(1.0, 1e-6, plateau_alpha=0.0), "> 0"),
        (lambda: class_roughness("Z"), "A, B, C, D, E, F, G, H"),
        (lambda: class_roughness("A", "median"), "'mean', 'lower' or 'upper'"),
        (lambda: iso8608_class(-1e-6), ">= 0"),
        (lambda: iso8608_class(1e-6, waviness=0.0), "> 0"),
        (lambda: gd0_from_roughness(float("nan")), "finite"),
        (lambda: iso_psd(0.1, -1.0), ">= 0"),
    ],
)
def test_invalid_inputs_raise_parameter_error_with_allowed_values(call, fragment):
    with pytest.raises(ParameterError) as info:
        call()
    assert fragment in str(info.value)
