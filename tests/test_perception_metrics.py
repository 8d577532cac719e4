"""Metrics on weighted signals: r.m.s., running r.m.s., MTVV, VDV, crest factor, total value."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wmds
from wmds.perception import (
    MULTIPLYING_FACTORS,
    crest_factor,
    mtvv,
    rms,
    running_rms,
    total_vibration_value,
    vdv,
)
from wmds.perception._kernels import running_mean_square_linear


def slow_running_ms(a: np.ndarray, n: int) -> np.ndarray:
    """Reference: mean of squares over the last n samples, zeros before the start (plain loop)."""
    out = np.empty(a.size)
    for i in range(a.size):
        window = a[max(0, i - n + 1): i + 1]
        out[i] = float(np.dot(window, window)) / n
    return out


def test_rms_of_sine_and_constant():
    t = np.arange(1000) / 1000.0
    assert rms(3.0 * np.sin(2 * np.pi * 5 * t)) == pytest.approx(3.0 / math.sqrt(2), rel=1e-12)
    assert rms(np.full(7, -2.5)) == pytest.approx(2.5, rel=1e-15)


@pytest.mark.parametrize("n", [1, 7, 100, 2500])
def test_linear_kernel_matches_slow_reference(n):
    rng = np.random.default_rng(n)
    a = rng.standard_normal(2000) * np.linspace(5.0, 0.01, 2000)  # loud start, quiet end
    np.testing.assert_allclose(running_mean_square_linear(a, n), slow_running_ms(a, n), rtol=1e-10, atol=0)


def test_linear_kernel_does_not_drift_on_long_records():
    # A loud random first second, then silence: the sliding sum must return to exactly zero
    # (a plain add/subtract update would leave rounding residue of order eps * sum).
    loud = 1e3 * np.random.default_rng(0).standard_normal(1000)
    a = np.concatenate([loud, np.zeros(200_000), 1e-3 * np.ones(1000)])
    ms = running_mean_square_linear(a, 1000)
    assert np.all(ms[2000:201_000] == 0.0)
    assert ms[-1] == pytest.approx(1e-6, rel=1e-9)


def test_running_rms_of_a_constant():
    fs, c = 100.0, 0.3
    x = np.full(1000, c)
    lin = running_rms(x, fs, 1.0, "linear")
    # zero before the start: the window fills linearly, sqrt((i+1)/N) c, then exactly c.
    np.testing.assert_allclose(lin[:100], c * np.sqrt(np.arange(1, 101) / 100.0), rtol=1e-12)
    np.testing.assert_allclose(lin[100:], c, rtol=1e-12)
    exp = running_rms(x, fs, 1.0, "exponential")
    # exact discrete first-order low-pass of a^2: c^2 (1 - alpha^(i+1))
    alpha = math.exp(-1.0 / fs)
    np.testing.assert_allclose(exp, c * np.sqrt(1 - alpha ** np.arange(1, 1001)), rtol=1e-12)


def test_running_rms_of_a_sine():
    fs, f, amplitude, tau = 1000.0, 2.0, 1.5, 1.0
    t = np.arange(int(20 * fs)) / fs
    x = amplitude * np.sin(2 * np.pi * f * t)
    # linear window of whole periods: exactly A/sqrt(2) once full
    lin = running_rms(x, fs, tau, "linear")
    np.testing.assert_allclose(lin[1000:], amplitude / math.sqrt(2), rtol=1e-9)
    # exponential: a^2 = A^2/2 (1 - cos 2wt) through 1/(1 + s tau): the mean square ripples by
    # (A^2/2)/sqrt(1 + (2 w tau)^2) about A^2/2. Discrete vs continuous low-pass differs by
    # O((w dt)^2) ~ 2e-4 here; tolerance 1e-3 of the ripple-free mean square.
    ms = running_rms(x, fs, tau, "exponential")[int(10 * fs):] ** 2
    ripple = (amplitude**2 / 2) / math.sqrt(1 + (2 * 2 * np.pi * f * tau) ** 2)
    assert ms.max() == pytest.approx(amplitude**2 / 2 + ripple, abs=1e-3 * amplitude**2 / 2)
    assert ms.min() == pytest.approx(amplitude**2 / 2 - ripple, abs=1e-3 * amplitude**2 / 2)


def test_running_rms_long_record_runs():
    # An hour at 1 kHz (3.6e6 samples) through both methods (speed is benchmarked elsewhere).
    x = np.sin(np.arange(3_600_000) * 0.01)
    for method in ("linear", "exponential"):
        out = running_rms(x, 1000.0, 1.0, method)
        assert out.shape == x.shape and np.all(np.isfinite(out))


def test_mtvv_is_at_least_rms_and_equals_it_for_a_stationary_sine():
    rng = np.random.default_rng(3)
    x = rng.standard_normal(20_000) * (1 + 3 * (np.arange(20_000) > 15_000))  # burst at the end
    for method in ("linear", "exponential"):
        assert mtvv(x, 500.0, 1.0, method) >= rms(x)
    t = np.arange(10_000) / 1000.0
    s = 0.2 * np.sin(2 * np.pi * 4 * t)
    assert mtvv(s, 1000.0) == pytest.approx(0.2 / math.sqrt(2), rel=1e-9)
    assert mtvv(s, 1000.0) == pytest.approx(rms(s), rel=1e-9)


def test_vdv_closed_forms():
    # sine, whole periods: int (A sin wt)^4 dt = 3 T A^4 / 8 (uniform samples, > 4 per period,
    # sum exactly); constant c over T: c T^(1/4).
    fs, f, amplitude, duration = 200.0, 2.0, 0.8, 30.0
    t = np.arange(int(duration * fs)) / fs
    x = amplitude * np.sin(2 * np.pi * f * t)
    assert vdv(x, fs) == pytest.approx((3 * duration / 8) ** 0.25 * amplitude, rel=1e-12)
    assert vdv(np.full(int(duration * fs), 0.5), fs) == pytest.approx(0.5 * duration**0.25, rel=1e-12)


def test_crest_factor():
    t = np.arange(1000) / 1000.0  # the peak at t = 0.25 s is sampled
    assert crest_factor(np.sin(2 * np.pi * t)) == pytest.approx(math.sqrt(2), rel=1e-9)
    assert crest_factor(np.sign(np.sin(2 * np.pi * t + 0.1))) == pytest.approx(1.0, rel=1e-12)
    assert math.isnan(crest_factor(np.zeros(5)))


def test_metric_argument_errors():
    with pytest.raises(wmds.ParameterError, match="method"):
        running_rms(np.ones(10), 10.0, 1.0, "gaussian")
    with pytest.raises(wmds.ParameterError, match="tau_s"):
        running_rms(np.ones(10), 10.0, 0.0)
    with pytest.raises(wmds.ParameterError, match="shorter than one sample"):
        running_rms(np.ones(10), 10.0, 0.01)
    with pytest.raises(wmds.ParameterError, match="empty"):
        rms([])
    with pytest.raises(wmds.ParameterError, match="finite"):
        vdv([1.0, np.inf], 10.0)


def test_multiplying_factors_are_iso2631_seat_comfort_values():
    assert dict(MULTIPLYING_FACTORS) == {"x": 1.0, "y": 1.0, "z": 1.0, "roll": 0.63, "pitch": 0.40, "yaw": 0.20}
    with pytest.raises(TypeError):
        MULTIPLYING_FACTORS["z"] = 2.0  # read-only


def test_total_vibration_value():
    a_v = total_vibration_value({"z": 0.03, "pitch": 0.05, "roll": 0.02})
    assert a_v == pytest.approx(math.sqrt(0.03**2 + (0.40 * 0.05) ** 2 + (0.63 * 0.02) ** 2), rel=1e-14)
    assert isinstance(a_v, float)
    # running values: element-wise
    z = np.array([0.0, 0.03, 0.04])
    x = np.array([0.0, 0.04, 0.03])
    np.testing.assert_allclose(total_vibration_value({"z": z, "x": x}), [0.0, 0.05, 0.05], rtol=1e-14)
    # overriding factors (e.g. ISO 2631-1 health: k_x = 1.4)
    assert total_vibration_value({"x": 1.0}, factors={"x": 1.4}) == pytest.approx(1.4)
    assert total_vibration_value({"backrest_x": 1.0}, factors={"backrest_x": 0.8}) == pytest.approx(0.8)


def test_total_vibration_value_errors():
    with pytest.raises(wmds.ParameterError, match="non-empty"):
        total_vibration_value({})
    with pytest.raises(wmds.ParameterError, match="no multiplying factor"):
        total_vibration_value({"heave": 1.0})
    with pytest.raises(wmds.ParameterError, match="shape"):
        total_vibration_value({"z": np.ones(3), "x": np.ones(4)})
    with pytest.raises(wmds.ParameterError, match=">= 0"):
        total_vibration_value({"z": 1.0}, factors={"z": -1.0})
