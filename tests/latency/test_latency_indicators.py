"""Latency indicators and the measurement model on signals with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from wmds._errors import ParameterError
from wmds.latency import filter_group_delay_s, indicator_times, measurement_filter, measurement_noise

DT = 1e-3
T = np.arange(0.0, 1.0, DT)
T0 = 0.2


def lag(amplitude, tau):
    """First-order lag response to a step of ``amplitude`` at T0."""
    return np.where(T >= T0, amplitude * (1.0 - np.exp(-(T - T0) / tau)), 0.0)


@pytest.mark.parametrize("tau", [0.02, 0.05, 0.1])
def test_first_order_lag_crosses_half_at_tau_ln2(tau):
    ind = indicator_times(T, lag(2.0, tau), T0, target_mps2=2.0, gain_threshold_mps2=0.2)
    # linear interpolation of an exponential over 1 ms: error < dt^2 / (8 tau) < 1e-5 s
    assert ind.iacl50_s == pytest.approx(tau * math.log(2.0), abs=1e-5)
    # A (1 - exp(-t/tau)) = 0.2  ->  t = -tau ln(1 - 0.2/A)
    assert ind.iaclgain_s == pytest.approx(-tau * math.log(1.0 - 0.2 / 2.0), abs=1e-5)
    assert ind.level50_mps2 == 1.0


def test_ramp_crosses_thresholds_at_known_times():
    k = 5.0  # m/s^3
    a = np.where(T >= T0, np.minimum(k * (T - T0), 3.0), 0.0)
    ind = indicator_times(T, a, T0, target_mps2=3.0, gain_threshold_mps2=0.2)
    # a linear signal is interpolated exactly
    assert ind.iaclgain_s == pytest.approx(0.2 / k, abs=1e-12)
    assert ind.iacl50_s == pytest.approx(1.5 / k, abs=1e-12)
    ind = indicator_times(T, a, T0, target_mps2=3.0, gain_threshold_mps2=0.5)
    assert ind.iaclgain_s == pytest.approx(0.5 / k, abs=1e-12)


def test_negative_step_is_read_in_its_own_sense():
    a = lag(-3.0, 0.05)
    ind = indicator_times(T, a, T0, target_mps2=-3.0)
    assert ind.iacl50_s == pytest.approx(0.05 * math.log(2.0), abs=1e-5)
    assert ind.iaclgain_s == pytest.approx(-0.05 * math.log(1.0 - 0.2 / 3.0), abs=1e-5)
    # read against a positive target, a braking response never "reaches" it
    wrong = indicator_times(T, a, T0, target_mps2=3.0)
    assert math.isnan(wrong.iacl50_s) and math.isnan(wrong.iaclgain_s)


def test_steering_mode_uses_half_of_the_peak_reached():
    # rises as 1 - exp, then decays: peak P; the 50 % level is P/2 (conservative), not a target
    tau = 0.04
    a = np.where(T >= T0, 1.2 * (1 - np.exp(-(T - T0) / tau)) * np.exp(-(T - T0) / 0.5), 0.0)
    ind = indicator_times(T, a, T0, target_mps2=None)
    peak = a.max()
    assert ind.peak_mps2 == pytest.approx(peak)
    assert ind.level50_mps2 == pytest.approx(peak / 2)
    t_exact = brentq(lambda t: 1.2 * (1 - math.exp(-t / tau)) * math.exp(-t / 0.5) - peak / 2, 0.0, 0.2)
    assert ind.iacl50_s == pytest.approx(t_exact, abs=2e-5)  # interpolation error over 1 ms
    # a right-hand (negative) response is read in its own sense
    neg = indicator_times(T, -a, T0, target_mps2=None)
    assert neg.iacl50_s == pytest.approx(ind.iacl50_s) and neg.peak_mps2 == pytest.approx(peak)


def test_offset_before_the_step_is_removed_and_crossings_never_precede_the_step():
    a = lag(2.0, 0.05) + 0.15  # a sensor offset of 0.15 m/s^2
    raw = indicator_times(T, a, T0, target_mps2=2.0)
    fixed = indicator_times(T, a, T0, target_mps2=2.0, baseline_s=0.1)
    assert fixed.iacl50_s == pytest.approx(0.05 * math.log(2.0), abs=1e-5)
    assert raw.iaclgain_s < fixed.iaclgain_s  # the offset fakes an early onset
    # an ideal step crosses at the step itself, not half a sample before it
    step = np.where(T >= T0, 2.0, 0.0)
    ind = indicator_times(T, step, T0, target_mps2=2.0)
    assert ind.iacl50_s == 0.0 and ind.iaclgain_s == 0.0


def test_indicator_input_errors():
    with pytest.raises(ParameterError):
        indicator_times(T, T[:-1], T0, target_mps2=1.0)
    with pytest.raises(ParameterError):
        indicator_times(T, T, 5.0, target_mps2=1.0)
    with pytest.raises(ParameterError):
        indicator_times(T, T, T0, target_mps2=0.0)


# ---- measurement filter and noise -------------------------------------------------------------


def test_filter_gain_at_dc_and_cutoff():
    fc = 30.0
    assert np.allclose(measurement_filter(np.full(500, 1.7), DT, fc), 1.7)  # DC gain 1, steady start
    t = np.arange(0.0, 2.0, DT)
    y = measurement_filter(np.sin(2 * math.pi * fc * t), DT, fc)
    # Butterworth: -3 dB at the cut-off (pre-warped bilinear design keeps it exact)
    assert np.abs(y[1000:]).max() == pytest.approx(1 / math.sqrt(2), rel=1e-3)
    y = measurement_filter(np.sin(2 * math.pi * 3 * fc * t), DT, fc)
    # |H| = 1/sqrt(1 + (f/fc)^4) = 0.110 at 3 fc (analogue; the bilinear map only lowers it)
    assert np.abs(y[1000:]).max() < 0.111


@pytest.mark.parametrize("order", [1, 2, 4])
def test_filter_delay_on_a_ramp_is_the_butterworth_group_delay(order):
    fc = 30.0
    t = np.arange(0.0, 2.0, DT)
    lag_s = float(np.mean((t - measurement_filter(t, DT, fc, order))[-200:]))
    # analogue: 1 / (omega_c sin(pi / 2n)). (omega_c dt)^2 = 3.5 %, but it enters with a small
    # coefficient: the bilinear map keeps the DC delay, and pre-warping raises the prototype's
    # cut-off by tan(omega_c dt / 2) / (omega_c dt / 2) = 1 + (omega_c dt)^2 / 12, so the lag is
    # 0.30 % shorter for every order; 1 % holds it
    assert lag_s == pytest.approx(filter_group_delay_s(fc, order), rel=0.01)
    assert filter_group_delay_s(fc, 2) == pytest.approx(math.sqrt(2) / (2 * math.pi * fc))


def test_filter_delays_a_step_like_the_analogue_butterworth():
    fc = 30.0
    w = 2 * math.pi * fc
    z = 1 / math.sqrt(2)
    wd = w * math.sqrt(1 - z * z)

    def s(t):  # analogue second-order Butterworth step response
        return 1 - math.exp(-z * w * t) * (math.cos(wd * t) + z / math.sqrt(1 - z * z) * math.sin(wd * t))

    t50 = brentq(lambda t: s(t) - 0.5, 1e-6, 0.05)
    for dt in (1e-3, 1e-4):
        t = np.arange(0.0, 0.4, dt)
        y = measurement_filter(np.where(t >= 0.2, 1.0, 0.0), dt, fc)
        ind = indicator_times(t, y, 0.2, target_mps2=1.0)
        # the bilinear transform has a direct feed-through: about half a sample earlier
        assert abs(ind.iacl50_s - t50) <= 0.6 * dt


def test_filter_errors():
    with pytest.raises(ParameterError):
        measurement_filter(np.zeros(10), DT, 600.0)
    with pytest.raises(ParameterError):
        measurement_filter(np.zeros(10), DT, 30.0, order=0)


def test_filtered_noise_rms_follows_the_noise_bandwidth():
    rng = np.random.default_rng(1)
    x = measurement_noise(400_000, 0.05, rng)
    assert x.std() == pytest.approx(0.05, rel=0.01)  # 4e5 samples: 0.1 % statistical error
    y = measurement_filter(x, DT, 30.0, 2)
    enbw = 30.0 * (math.pi / 4) / math.sin(math.pi / 4)  # noise bandwidth of a 2nd-order Butterworth, Hz
    # about 25 correlated samples per independent one: a few 0.1 % statistical error
    assert y.std() == pytest.approx(0.05 * math.sqrt(enbw / 500.0), rel=0.03)
    assert np.all(measurement_noise(5, 0.0, rng) == 0.0)
