"""ISO 2631-1 / ISO 8041-1 frequency weightings: analog definition, digital filters, application.

References used (never the implementation's own output):
- closed-form magnitudes derived by hand from the factor definitions in 02-perception.md,
- ISO 8041-1:2017 Table 1 weighting factors at the reference frequencies (100 rad/s, 2.5 rad/s),
- ISO 2631-1:1997 Table 3 (x1000, at nominal one-third-octave frequencies),
- ISO 8041-1:2017 Tables 4/5 tolerance rule: transition frequencies ft_i = 10**(k_i/10) Hz with
  k = (-6, -2, 18, 22) for whole-body weightings and (-13, -9, -4, 0) for Wf; +12 %/-11 % for
  ft2 <= f <= ft3, +26 %/-21 % in ft1 < f < ft2 and ft3 < f < ft4, +26 %/no lower limit outside.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

import wmds
from wmds.perception import (
    WEIGHTINGS,
    WeightingFilter,
    iso8041_tolerance,
    rms,
    weight,
    weighting_band,
    weighting_factor,
    weighting_parameters,
    weighting_response,
    weighting_sos,
)

# Parameters typed in again from the table of 02-perception.md (independent of the module).
# name: (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6); None = factor absent.
SPEC = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None),
    "We": (0.4, 100.0, 1.0, 1.0, 0.63, None, None, None, None),
    "Wc": (0.4, 100.0, 8.0, 8.0, 0.63, None, None, None, None),
    "Wj": (0.4, 100.0, None, None, None, 3.75, 0.91, 5.32, 0.91),
    "Wf": (0.08, 0.63, None, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80),
}


def factors(name: str, f) -> dict[str, np.ndarray]:
    """Moduli of the four factors, hand-derived as real functions of frequency ratios (Hz)."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6 = SPEC[name]
    f = np.asarray(f, dtype=float)
    out = {
        "high": (f / f1) ** 2 / np.sqrt(1.0 + (f / f1) ** 4),  # |s^2 / (s^2 + sqrt2 w1 s + w1^2)|
        "low": 1.0 / np.sqrt(1.0 + (f / f2) ** 4),
        "transition": np.ones_like(f),
        "step": np.ones_like(f),
    }
    if f4 is not None:
        num = 1.0 if f3 is None else np.sqrt(1.0 + (f / f3) ** 2)
        out["transition"] = num / np.hypot(1.0 - (f / f4) ** 2, f / (q4 * f4))
    if f5 is not None:
        out["step"] = (f5 / f6) ** 2 * np.hypot(1.0 - (f / f5) ** 2, f / (q5 * f5)) / np.hypot(
            1.0 - (f / f6) ** 2, f / (q6 * f6)
        )
    return out


def closed_form(name: str, f) -> np.ndarray:
    """|W(f)| as the product of the hand-derived factor moduli (no complex arithmetic)."""
    m = factors(name, f)
    return m["high"] * m["low"] * m["transition"] * m["step"]


def iso_tolerance(name: str, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ISO 8041-1 Table 5 band (ratio to design goal), from Table 4 transition frequencies."""
    k = (-13, -9, -4, 0) if name == "Wf" else (-6, -2, 18, 22)
    ft1, ft2, ft3, ft4 = (10.0 ** (ki / 10.0) for ki in k)
    lower = np.where((f >= ft2) & (f <= ft3), 0.89, np.where((f > ft1) & (f < ft4), 0.79, 0.0))
    upper = np.where((f >= ft2) & (f <= ft3), 1.12, 1.26)
    return lower, upper


# ---------------------------------------------------------------------------------- analog


def test_weightings_tuple_and_case_insensitive_names():
    assert set(WEIGHTINGS) == {"Wk", "Wd", "We", "Wc", "Wj", "Wf"}
    f = np.array([0.5, 3.0, 20.0])
    for name in WEIGHTINGS:
        np.testing.assert_array_equal(weighting_factor(name.lower(), f), weighting_factor(name.upper(), f))
    assert weighting_parameters("wk").name == "Wk"


def test_unknown_weighting_lists_valid_names():
    with pytest.raises(wmds.ParameterError) as info:
        weighting_factor("Wz", 1.0)
    for name in WEIGHTINGS:
        assert name in str(info.value)
    with pytest.raises(wmds.ParameterError):
        weighting_sos("Wb", 1000.0)


@pytest.mark.parametrize("name", list(SPEC))
def test_magnitude_matches_hand_derived_closed_form(name):
    # Two independent evaluations of the same definition; only rounding differs.
    f = np.geomspace(0.01, 1000.0, 400)
    np.testing.assert_allclose(weighting_factor(name, f), closed_form(name, f), rtol=1e-12)
    np.testing.assert_allclose(np.abs(weighting_response(name, f)), closed_form(name, f), rtol=1e-12)


def test_response_is_conjugate_symmetric_and_zero_at_dc():
    for name in WEIGHTINGS:
        h = weighting_response(name, [-3.0, 3.0, 0.0])
        assert h[0] == pytest.approx(np.conj(h[1]), rel=1e-14)
        assert h[2] == 0.0  # the band-limiting high-pass blocks DC


@pytest.mark.parametrize(
    ("name", "f_hz", "factor"),
    [
        # ISO 8041-1:2017 Table 1: factor at 100 rad/s (2.5 rad/s for Wf), 4 significant digits.
        ("Wk", 100.0 / (2 * math.pi), 0.7718),
        ("Wd", 100.0 / (2 * math.pi), 0.1261),
        ("We", 100.0 / (2 * math.pi), 0.06287),
        ("Wc", 100.0 / (2 * math.pi), 0.5145),
        ("Wj", 100.0 / (2 * math.pi), 1.019),
        ("Wf", 2.5 / (2 * math.pi), 0.3888),
    ],
)
def test_iso8041_table1_reference_factors(name, f_hz, factor):
    # rtol 1e-3 covers rounding to 4 significant digits (at most 5e-4 relative).
    assert float(weighting_factor(name, f_hz)) == pytest.approx(factor, rel=1e-3)


# ISO 2631-1:1997 Table 3 (factor x 1000) at nominal frequencies (Hz).
ISO2631_TABLE3 = {
    "Wk": {0.5: 418, 1.0: 482, 2.0: 531, 4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988,
           16.0: 768, 31.5: 405, 63.0: 186, 80.0: 132},
    "Wd": {0.5: 853, 1.0: 1011, 2.0: 890, 4.0: 512, 8.0: 253, 16.0: 125, 31.5: 63.2, 80.0: 21.1},
    "Wf": {0.1: 695, 0.16: 1006, 0.2: 992},
}


@pytest.mark.parametrize("name", list(ISO2631_TABLE3))
def test_iso2631_table3_values(name):
    for f_hz, printed in ISO2631_TABLE3[name].items():
        # Printed with 3 significant digits, not always rounded to nearest (Wk at 16 Hz is
        # 768.7 by the definition, printed 768): allow one unit of the last printed digit.
        unit = 10.0 ** (math.floor(math.log10(printed)) - 2)
        assert 1000.0 * float(weighting_factor(name, f_hz)) == pytest.approx(printed, abs=unit), f_hz


@pytest.mark.parametrize("name", list(SPEC))
def test_band_limits_are_minus_3db(name):
    # Divide the implementation's |W| by the hand-derived moduli of every other factor: what is
    # left at f1 (f2) is the Butterworth high-pass (low-pass) alone, 1/sqrt(2) at its corner.
    f1, f2 = SPEC[name][:2]
    m = factors(name, [f1, f2])
    w = weighting_factor(name, [f1, f2])
    high_pass_at_f1 = w[0] / (m["low"] * m["transition"] * m["step"])[0]
    low_pass_at_f2 = w[1] / (m["high"] * m["transition"] * m["step"])[1]
    assert high_pass_at_f1 == pytest.approx(1 / math.sqrt(2), rel=1e-12)
    assert low_pass_at_f2 == pytest.approx(1 / math.sqrt(2), rel=1e-12)


@pytest.mark.parametrize(
    ("name", "low", "high_slope", "high"),
    [
        # low-f asymptote (f/f1)^2 * step plateau; high-f asymptote with its log-log slope.
        ("Wk", lambda f: (f / 0.4) ** 2 * (2.37 / 3.35) ** 2, -3, lambda f: (100 / f) ** 2 * 12.5 / f),
        ("Wd", lambda f: (f / 0.4) ** 2, -3, lambda f: (100 / f) ** 2 * 2.0 / f),
        ("We", lambda f: (f / 0.4) ** 2, -3, lambda f: (100 / f) ** 2 * 1.0 / f),
        ("Wc", lambda f: (f / 0.4) ** 2, -3, lambda f: (100 / f) ** 2 * 8.0 / f),
        ("Wj", lambda f: (f / 0.4) ** 2 * (3.75 / 5.32) ** 2, -2, lambda f: (100 / f) ** 2),
        ("Wf", lambda f: (f / 0.08) ** 2 * (0.0625 / 0.10) ** 2, -4, lambda f: (0.63 / f) ** 2 * (0.25 / f) ** 2),
    ],
)
def test_asymptotes_fail_if_2pi_is_missing(name, low, high_slope, high):
    # Far outside the band every factor is at its asymptote; a frequency used where an angular
    # frequency belongs would shift these levels by powers of 2 pi (factor >= 6).
    f_lo = SPEC[name][0] * 1e-4
    f_hi = SPEC[name][1] * 1e4
    assert float(weighting_factor(name, f_lo)) == pytest.approx(low(f_lo), rel=1e-6)
    assert float(weighting_factor(name, f_hi)) == pytest.approx(high(f_hi), rel=1e-6)
    slope_lo = np.log10(weighting_factor(name, 10 * f_lo) / weighting_factor(name, f_lo))
    slope_hi = np.log10(weighting_factor(name, 10 * f_hi) / weighting_factor(name, f_hi))
    assert float(slope_lo) == pytest.approx(2.0, abs=1e-4)
    assert float(slope_hi) == pytest.approx(high_slope, abs=1e-4)


def test_in_band_physics_acceleration_to_velocity_transition():
    # Above f4 (and well below f2) We and Wd weight like 1/omega: a_w proportional to velocity,
    # W(f) ~ f4^2 / (f3 f): We(10 Hz) = 0.1, Wd(20 Hz) = 0.1 within the 1 % of the next-order terms.
    assert float(weighting_factor("We", 10.0)) == pytest.approx(0.1, rel=0.01)
    assert float(weighting_factor("Wd", 20.0)) == pytest.approx(0.1, rel=0.01)
    # Wj: the upward step reaches its unit high-frequency plateau between the step and f2.
    assert float(weighting_factor("Wj", 30.0)) == pytest.approx(1.0, rel=0.01)


def test_iso8041_tolerance_function_matches_the_printed_rule():
    for name in WEIGHTINGS:
        f = np.geomspace(0.01, 500.0, 300)
        lower, upper = iso8041_tolerance(name, f)
        ref_lower, ref_upper = iso_tolerance(name, f)
        np.testing.assert_array_equal(lower, ref_lower)
        np.testing.assert_array_equal(upper, ref_upper)


# --------------------------------------------------------------------------------- digital

SAMPLE_RATES = {name: (60.0, 100.0, 200.0, 300.0, 500.0, 1000.0, 4000.0) for name in SPEC}
SAMPLE_RATES["Wf"] = (2.0, 5.0, 20.0, 100.0, 1000.0)


@pytest.mark.parametrize("name", list(SPEC))
def test_digital_response_inside_iso8041_tolerance(name):
    for fs in SAMPLE_RATES[name]:
        lo, hi = weighting_band(name, fs)
        assert hi == pytest.approx(min(fs / 10.0, weighting_parameters(name).nominal_band_hz[1]))
        f = np.geomspace(lo, hi, 400)
        _, h = signal.sosfreqz(weighting_sos(name, fs), worN=f, fs=fs)
        ratio = np.abs(h) / closed_form(name, f)
        lower, upper = iso_tolerance(name, f)
        assert np.all(ratio >= lower) and np.all(ratio <= upper), (name, fs)
        # Design margin: the bilinear warp tan(x)/x - 1 at x = pi/10 is 3.4 %; allow 5 %.
        assert np.max(np.abs(ratio - 1.0)) < 0.05, (name, fs)


def test_digital_covers_whole_nominal_band_at_1khz():
    fs = 1000.0
    for name in ("Wk", "Wd", "We", "Wc", "Wj"):
        f = np.geomspace(0.5, 80.0, 300)
        _, h = signal.sosfreqz(weighting_sos(name, fs), worN=f, fs=fs)
        ratio = np.abs(h) / closed_form(name, f)
        lower, upper = iso_tolerance(name, f)
        assert np.all((ratio >= lower) & (ratio <= upper)), name


def test_prewarping_puts_corners_exactly():
    # With pre-warping the digital high-pass corner of Wd is exactly where the analog one is:
    # the ratio digital/analog is 1 to within the (tiny) warp of the other sections at f1.
    fs = 100.0
    _, h = signal.sosfreqz(weighting_sos("Wd", fs), worN=[0.4], fs=fs)
    assert abs(h[0]) / closed_form("Wd", 0.4) == pytest.approx(1.0, abs=2e-4)


def test_sample_rate_checks():
    with pytest.raises(wmds.ParameterError, match="too low"):
        weighting_sos("Wk", 20.0)  # f4 = 12.5 Hz cannot be pre-warped below fs/2
    for bad in (0.0, -1.0, float("nan"), "fast"):
        with pytest.raises(wmds.ParameterError, match="fs_hz"):
            weighting_sos("Wd", bad)
    # f2 = 100 Hz at or above fs/4 is left out: one section fewer.
    assert weighting_sos("Wd", 1000.0).shape == (3, 6)
    assert weighting_sos("Wd", 300.0).shape == (2, 6)
    assert weighting_sos("Wk", 1000.0).shape == (4, 6)


@pytest.mark.parametrize("method", ["iir", "fft"])
@pytest.mark.parametrize(
    ("name", "f_hz", "fs", "duration_s", "settle_s"),
    [
        ("Wk", 1.0, 1000.0, 20.0, 10.0),
        ("Wk", 6.0, 1000.0, 20.0, 10.0),
        ("Wk", 16.0, 1000.0, 20.0, 10.0),
        ("Wd", 2.0, 500.0, 20.0, 10.0),
        ("We", 1.0, 200.0, 20.0, 10.0),
        ("Wc", 8.0, 500.0, 20.0, 10.0),
        ("Wj", 5.0, 500.0, 20.0, 10.0),
        ("Wf", 0.2, 20.0, 200.0, 100.0),
    ],
)
def test_weighted_rms_of_a_sine(method, name, f_hz, fs, duration_s, settle_s):
    # a_w,rms = |W(f)| A / sqrt(2). Whole periods in the record. The slowest pole decays at
    # >= 0.35 1/s, so after settle_s the transient is below 1e-14 relative. FFT: exact for a
    # periodic record (1e-9). IIR: bilinear warp error (pi f / fs)^2 / 3 < 1e-3 here.
    amplitude = 0.7
    t = np.arange(int(round(duration_s * fs))) / fs
    x = amplitude * np.sin(2 * np.pi * f_hz * t)
    y = weight(x, fs, name, method=method)
    expected = closed_form(name, f_hz) * amplitude / math.sqrt(2)
    tail = y[int(round(settle_s * fs)):]
    assert rms(tail) == pytest.approx(expected, rel=1e-9 if method == "fft" else 1e-3)


def test_fft_method_is_the_analog_response_for_periodic_signals():
    # Sum of three bin-centred sines: each comes out scaled by |H| and shifted by arg H.
    fs, n = 256.0, 4096
    t = np.arange(n) / fs
    freqs = (0.75, 3.0, 12.5)
    x = sum(np.cos(2 * np.pi * f * t) for f in freqs)
    h = weighting_response("Wk", freqs)
    expected = sum(abs(hk) * np.cos(2 * np.pi * f * t + np.angle(hk)) for f, hk in zip(freqs, h))
    np.testing.assert_allclose(weight(x, fs, "wk", method="fft"), expected, atol=1e-12)


def test_weight_rejects_bad_input():
    with pytest.raises(wmds.ParameterError, match="method"):
        weight(np.zeros(10), 100.0, "Wd", method="fir")
    with pytest.raises(wmds.ParameterError, match="finite"):
        weight(np.array([0.0, np.nan, 1.0]), 100.0, "Wd")
    with pytest.raises(wmds.ParameterError, match="1-D"):
        weight(np.zeros((3, 3)), 100.0, "Wd")


def test_filter_chunked_stepping_equals_one_pass():
    rng = np.random.default_rng(1)
    x = rng.standard_normal(5000)
    filt = WeightingFilter("wk", 1000.0)
    assert filt.name == "Wk"
    whole = filt.simulate(x)
    edges = np.sort(rng.choice(np.arange(1, x.size), size=12, replace=False))
    pieces = [filt.step(c) for c in np.split(x, edges)]
    pieces.insert(3, filt.step(np.array([])))  # empty chunks are allowed
    np.testing.assert_allclose(np.concatenate(pieces), whole, rtol=0, atol=1e-12)
    np.testing.assert_allclose(whole, weight(x, 1000.0, "Wk"), rtol=0, atol=1e-12)
    # simulate() neither uses nor changes the stored memory; reset() clears it.
    filt.reset()
    np.testing.assert_allclose(filt.step(x[:100]), whole[:100], atol=1e-12)


def test_filter_reset_to_constant_has_no_transient():
    # Steady state of a constant offset (gravity): the high-pass output stays at zero.
    filt = WeightingFilter("Wk", 500.0)
    filt.reset(9.81)
    y = filt.step(np.full(2000, 9.81))
    assert np.max(np.abs(y)) < 1e-9
