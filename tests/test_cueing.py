"""Motion cueing: rate limits, steady-state cue, washout, signs, frequency gap."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds import ParameterError
from wmds.cueing import (
    ClassicalMcaParams,
    IdealMcaParams,
    classical_mca,
    frequency_gap,
    head_specific_force,
    ideal_mca,
    tilt_time_constants,
)
from wmds.cueing._kernels import OUT, PAR, STATE, ideal_mca_kernel, ideal_mca_reference, rate_limited_step
from wmds.design import G, DrivingArea, PerceptionThresholds

DT = 0.001
TH = PerceptionThresholds()
NO_WASHOUT = IdealMcaParams(washout_acceleration_max_mps2=1e-12, washout_jerk_max_mps3=1e-12)


def step_demand(t_end=30.0, t_on=1.0, ax=2.0, ay=0.0):
    t = np.arange(0.0, t_end, DT)
    on = (t >= t_on).astype(float)
    return t, ax * on, ay * on, np.zeros_like(t)


def test_kernel_equals_plain_python_reference():
    rng = np.random.default_rng(0)
    n = 3000
    ax = np.cumsum(rng.normal(0, 0.2, n))
    ay = np.cumsum(rng.normal(0, 0.2, n))
    r = np.cumsum(rng.normal(0, 0.01, n))
    par = PAR.pack(scale=0.7, yaw_scale=1.0, alpha_x=0.01, alpha_y=0.008, g_mps2=G, tilt_max_rad=0.26,
                   tilt_rate_max_radps=0.1047, tilt_acc_max_radps2=0.1047, washout_acc_max_mps2=0.1,
                   washout_jerk_max_mps3=0.1, washout_kp_1ps2=0.0025, washout_kd_1ps=0.1)
    st0 = STATE.pack({name: 0.0 for name in STATE.names} | {"lp_x_mps2": 0.7 * ax[0], "lp_y_mps2": 0.7 * ay[0]})
    st1, st2 = st0.copy(), st0.copy()
    out = ideal_mca_kernel(par, st1, ax, ay, r, DT, np.empty((n, OUT.size)))
    ref = ideal_mca_reference(par, st2, ax, ay, r, DT)
    assert np.allclose(out, ref, rtol=1e-10, atol=1e-12)
    assert np.allclose(st1, st2, rtol=1e-10, atol=1e-12)


def test_rate_limiter_reaches_a_step_in_minimum_time_without_overshoot():
    """Bang-bang with a rate limit: for a distance e > w^2/a the minimum time is w/a + e/w."""
    e, w, a = 0.2, 0.1, 0.1
    x, xd, t = 0.0, 0.0, 0.0
    xs = []
    while t < 10.0:
        x, xd = rate_limited_step(e, x, xd, w, a, DT)
        xs.append(x)
        t += DT
    xs = np.array(xs)
    assert xs.max() <= e + 1e-12  # no overshoot
    t_reach = (np.argmax(xs >= e - 1e-9) + 1) * DT
    assert t_reach == pytest.approx(w / a + e / w, abs=0.02)


def test_tilt_rate_and_acceleration_never_exceed_thresholds():
    t, ax, ay, r = step_demand(ax=4.0, ay=-3.0)
    ax = ax * np.sign(np.sin(2 * np.pi * t / 7.0))  # hard reversals
    res = ideal_mca(t, ax, ay, r, params=IdealMcaParams(scale=1.0))
    for axis in "xy":
        assert np.abs(res[f"tilt_rate_{axis}_radps"]).max() <= TH.tilt_rate_radps * (1 + 1e-9)
        assert np.abs(res[f"tilt_acc_{axis}_radps2"]).max() <= TH.tilt_acceleration_radps2 * (1 + 1e-6)
        # the discrete limiter may pass a moving target by far less than 1e-6 of it
        assert np.abs(res[f"tilt_{axis}_rad"]).max() <= TH.tilt_max_rad * (1 + 1e-6)
    v = res.summary["threshold_violations"]
    assert v["tilt_rate"]["count"] == 0 and v["tilt_acceleration"]["count"] == 0


def test_steady_state_cue_equals_scaled_demand():
    """Constant demand: the tilt settles at asin(s a / g), the translational command decays to
    zero, and the specific force at the head equals s a (exactly without washout; within the
    washout's limit with it)."""
    s, a = 0.7, 2.0
    t, ax, ay, r = step_demand(t_end=40.0, ax=a, ay=-1.0)
    res = ideal_mca(t, ax, ay, r, params=NO_WASHOUT)
    end = slice(-1000, None)
    assert res["tilt_x_rad"][end] == pytest.approx(math.asin(s * a / G), rel=1e-6)
    roll = math.asin(-s * 1.0 / (G * math.cos(math.asin(s * a / G))))  # roll after pitch
    assert res["tilt_y_rad"][end] == pytest.approx(roll, rel=1e-6)
    assert np.abs(res["a_cmd_x_mps2"][end]).max() < 1e-6 and np.abs(res["a_cmd_y_mps2"][end]).max() < 1e-6
    # without washout the cue equals the demand at every instant, transients included
    assert np.abs(res["f_error_x_mps2"]).max() < 1e-9 and np.abs(res["f_error_y_mps2"]).max() < 1e-9
    with_wo = ideal_mca(t, ax, ay, r, params=IdealMcaParams(scale=s))
    err = np.hypot(with_wo["f_error_x_mps2"][end], with_wo["f_error_y_mps2"][end])
    assert err.max() <= with_wo.summary["max_washout_mps2"] + 1e-3


def test_tilt_is_clipped_and_translation_takes_the_rest():
    t, ax, ay, r = step_demand(t_end=30.0, ax=6.0)
    res = ideal_mca(t, ax, ay, r, params=IdealMcaParams(scale=1.0, washout_acceleration_max_mps2=1e-12,
                                                          washout_jerk_max_mps3=1e-12))
    assert res["tilt_x_rad"][-1] == pytest.approx(TH.tilt_max_rad, rel=1e-9)
    tilt = TH.tilt_max_rad
    assert res["a_cmd_x_mps2"][-1] == pytest.approx((6.0 - G * math.sin(tilt)) / math.cos(tilt), rel=1e-9)


def test_signs_of_tilt_and_specific_force():
    """Accelerating forward tilts the cockpit nose up (tilt_x > 0 is pitch < 0, ISO 8855) so
    gravity pushes the driver back into the seat: positive specific force along x."""
    fx, fy = head_specific_force(0.0, 0.0, 0.0, 0.0, 0.0, math.asin(0.1), 0.0)
    assert fx == pytest.approx(0.1 * G) and fy == pytest.approx(0.0)
    fx, fy = head_specific_force(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, math.asin(-0.2))
    assert fy == pytest.approx(-0.2 * G) and fx == pytest.approx(0.0)
    # washout along earth +y seen by a platform yawed by +90 deg acts along its own +x
    fx, fy = head_specific_force(0.0, 0.0, 0.0, 0.1, math.pi / 2, 0.0, 0.0)
    assert fx == pytest.approx(0.1) and abs(fy) < 1e-12


def test_washout_stays_below_threshold_and_recentres():
    t = np.arange(0.0, 600.0, DT)
    ax = np.where((t > 1) & (t < 4), 2.0, 0.0)  # a pulse leaves the platform moving
    res = ideal_mca(t, ax, 0 * t, 0 * t, params=IdealMcaParams(scale=1.0))
    wo = np.hypot(res["a_washout_x_mps2"], res["a_washout_y_mps2"])
    assert wo.max() <= IdealMcaParams().washout_acceleration_max_mps2 + 1e-12 < TH.translational_acceleration_mps2
    jerk = np.abs(np.diff(res["a_washout_x_mps2"])) / DT
    assert jerk.max() <= 0.1 * (1 + 1e-9)
    dist = np.hypot(res["x_m"], res["y_m"])
    assert dist[-1] < 0.05 * dist.max()
    assert res.summary["threshold_violations"]["washout_acceleration"]["count"] == 0


def test_yaw_and_driving_area():
    t = np.arange(0.0, 60.0, DT)
    res = ideal_mca(t, 0 * t + 3.0, 0 * t, 0 * t + 0.2, params=NO_WASHOUT,
                    driving_area=DrivingArea(shape="circle", radius_m=20.0))
    assert res["psi_rad"][-1] == pytest.approx(0.2 * t[-1], rel=1e-3)
    assert res.summary["left_driving_area"] is True


def test_tilt_time_constants_follow_the_theses_table():
    assert tilt_time_constants(0.7) == pytest.approx(((1.07 + 1.18) / 2, (1.22 + 1.34) / 2))
    tx_lo, _ = tilt_time_constants(0.5)
    tx_hi, _ = tilt_time_constants(1.0)
    assert tx_lo < tilt_time_constants(0.6)[0] < tilt_time_constants(0.7)[0] < tx_hi


def test_bad_inputs():
    t = np.arange(0, 1, DT)
    with pytest.raises(ParameterError, match="scale"):
        IdealMcaParams(scale=-1.0)
    with pytest.raises(ParameterError, match="a_x_mps2"):
        ideal_mca(t, t[:-1], t, t)
    with pytest.raises(ParameterError, match="NaN"):
        ideal_mca(t, t * np.nan, t, t)
    with pytest.raises(ParameterError, match="uniformly"):
        ideal_mca(t ** 2, t, t, t)


def test_classical_mca_step_excursion_is_a_over_omega_squared():
    """Second-order high-pass then double integration: a step of amplitude A leaves the
    motion base at A / w^2 (final-value theorem) and at rest."""
    p = ClassicalMcaParams(scale=0.5, highpass_natural_frequency_radps=1.5)
    t, ax, ay, r = step_demand(t_end=40.0, ax=1.0)
    res = classical_mca(t, ax, ay, r, params=p)
    assert res["x_m"][-1] == pytest.approx(0.5 / 1.5**2, rel=2e-3)
    assert abs(res["v_x_mps"][-1]) < 1e-4
    # tilt coordination provides the sustained cue
    assert res["f_head_x_mps2"][-1] == pytest.approx(0.5, rel=1e-3)


def test_frequency_gap():
    rate = math.radians(6.0)
    gap = frequency_gap(1.0, 0.5, rate)
    assert gap["f_upper_hz"] == pytest.approx(G * rate / (2 * math.pi))
    assert gap["f_lower_hz"] == pytest.approx(math.sqrt(2.0) / (2 * math.pi))
    need = gap["workspace_needed_m"]
    closed = frequency_gap(1.0, need, rate)
    assert closed["f_lower_hz"] == pytest.approx(closed["f_upper_hz"], rel=1e-12)
    assert closed["closed"]
    # 1 m/s^2 at 6 deg/s needs 1 / (g * rate)^2 = 0.948 m: 0.5 m leaves a gap
    assert need == pytest.approx(1.0 / (G * rate) ** 2) and need > 0.5 and not gap["closed"]
    with pytest.raises(ParameterError):
        frequency_gap(-1.0, 1.0)
