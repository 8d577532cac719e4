"""Synthetic manoeuvres against analytic solutions."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wmds
from wmds.scenario import (
    MANOEUVRES,
    TABLE_6_1,
    SingleTrackParams,
    coasting,
    figure_eight,
    lateral_step,
    steering_step,
    straight_acceleration,
    turn_90,
)


def cumtrapz(y, dt):
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * dt)])


def test_table_6_1_is_the_thesis_matrix():
    assert [a for a, _ in TABLE_6_1] == [0.2, 0.6, 1.2, 2, 3, 4.2, 5.6, 7.2]
    assert [v for _, v in TABLE_6_1] == [6, 8, 10, 12, 12, 12, 12, 12]


@pytest.mark.parametrize("a, vt", TABLE_6_1)
def test_straight_acceleration_reaches_target(a, vt):
    m = straight_acceleration(a, vt, lead_s=1.0, hold_s=2.0)
    acc = next(e for e in m.events if e.kind == "accelerate")
    assert acc.t_end_s - acc.t_start_s == pytest.approx(vt / a, rel=1e-12)
    inside = (m.t_s > acc.t_start_s) & (m.t_s < acc.t_end_s)
    np.testing.assert_array_equal(m.a_x_mps2[inside], a)
    assert m.v_mps.max() == pytest.approx(vt, abs=1e-9)
    hold = next(e for e in m.events if e.kind == "hold")
    h = (m.t_s > hold.t_start_s) & (m.t_s < hold.t_end_s)
    np.testing.assert_allclose(m.v_mps[h], vt, atol=1e-9)
    # the trapezoid integral of a step is off by at most a dt / 2 per switch (4 switches)
    assert np.max(np.abs(cumtrapz(m.a_x_mps2, m.dt_s) - m.v_mps)) <= 2 * a * m.dt_s + 1e-9
    assert m.v_mps[-1] == 0.0


@pytest.mark.parametrize("v", [5.0, 10.0, 20.0])
def test_steering_step_steady_state_equals_single_track_gain(v):
    p = SingleTrackParams()
    m = steering_step(v, math.pi / 2, duration_s=8.0)
    delta = (math.pi / 2) / p.steering_ratio
    l = p.l_f_m + p.l_r_m
    K = p.mass_kg / l * (p.l_r_m / p.c_f_npr - p.l_f_m / p.c_r_npr)  # understeer gradient
    r_ss = delta * v / (l + K * v * v)  # textbook steady-state yaw gain of the linear model
    assert m.yaw_rate_radps[-1] == pytest.approx(r_ss, rel=1e-6)
    assert m.a_y_mps2[-1] == pytest.approx(v * r_ss, rel=1e-6)  # steady state: beta' = 0
    # understeer gradient from the simulated steady state: delta = l / R + K a_y, R = v / r
    K_sim = (delta - l * m.yaw_rate_radps[-1] / v) / m.a_y_mps2[-1]
    assert K_sim == pytest.approx(K, rel=1e-5)
    assert K > 0  # the chosen compact car understeers
    assert np.all(m.yaw_rate_radps[m.t_s < 1.0] == 0.0)


def test_lateral_step_fixed_and_path():
    m = lateral_step(2.0, 10.0, step_time_s=1.0, duration_s=4.0)
    tau = np.clip(m.t_s - 1.0, 0, None)
    np.testing.assert_allclose(m.y_m, 0.5 * 2.0 * tau**2, atol=1e-12)
    np.testing.assert_allclose(m.v_mps, np.hypot(10.0, 2.0 * tau), rtol=1e-12)
    assert np.all(m.yaw_rate_radps == 0)
    p = lateral_step(2.0, 10.0, heading="path", step_time_s=1.0, duration_s=4.0)
    after = p.t_s > 1.0 + 2 * p.dt_s
    np.testing.assert_allclose(p.yaw_rate_radps[after], 0.2, rtol=1e-9)  # r = a_y / v
    np.testing.assert_allclose(p.a_y_mps2[after], 2.0, rtol=1e-9)
    with pytest.raises(wmds.ParameterError, match="heading"):
        lateral_step(2.0, 10.0, heading="sideways")


@pytest.mark.parametrize("direction, sign", [("left", 1), ("right", -1)])
@pytest.mark.parametrize("R", [6.0, 15.0])
def test_turn_90(direction, sign, R):
    v = 5.0
    m = turn_90(v, R, direction=direction)
    turn = next(e for e in m.events if e.kind.startswith("turn-"))
    lc = math.pi * R / 4
    # arc part: between the clothoids
    t0, t1 = turn.t_start_s + lc / v, turn.t_end_s - lc / v
    arc = (m.t_s > t0 + m.dt_s) & (m.t_s < t1 - m.dt_s)
    assert arc.sum() > 10
    np.testing.assert_allclose(m.a_y_mps2[arc], sign * v * v / R, rtol=1e-9)
    # integrated yaw rate: trapezoid over a piecewise-linear-in-time r, error << 1e-4 rad
    turned = cumtrapz(m.yaw_rate_radps, m.dt_s)[-1]
    assert turned == pytest.approx(sign * math.pi / 2, abs=1e-4)
    assert m.psi_rad[-1] == pytest.approx(sign * math.pi / 2, abs=1e-9)
    assert m.v_mps[-1] == 0.0
    # kinematic consistency
    assert np.max(np.abs(cumtrapz(m.a_x_mps2, m.dt_s) - m.v_mps)) <= 2 * 2.0 * m.dt_s


def test_figure_eight_returns_to_start_heading():
    m = figure_eight(15.0, 6.0)
    psi = cumtrapz(m.yaw_rate_radps, m.dt_s)
    assert psi[-1] == pytest.approx(0.0, abs=1e-4)
    assert psi.max() == pytest.approx(2 * math.pi, abs=1e-3)
    # with touching circles (no clothoid) the path closes; the last sample may fall up to one
    # step (v dt = 6 mm) before the end of the path
    c = figure_eight(15.0, 6.0, clothoid_m=0.0)
    assert math.hypot(c.x_m[-1] - c.x_m[0], c.y_m[-1] - c.y_m[0]) < 6.0 * c.dt_s + 1e-4
    np.testing.assert_allclose(np.abs(c.a_y_mps2), 36.0 / 15.0, rtol=1e-9)


def test_coasting_follows_resistance_model():
    k0, k1, v0 = 0.15, 0.01, 10.0
    m = coasting(v0, k0_mps2=k0, k1_per_s=k1, lead_s=1.0)
    coast = next(e for e in m.events if e.kind == "coast")
    assert coast.t_end_s - coast.t_start_s == pytest.approx(math.log(1 + k1 * v0 / k0) / k1, rel=1e-12)
    on = (m.t_s > coast.t_start_s) & (m.t_s < coast.t_end_s)
    np.testing.assert_allclose(m.a_x_mps2[on], -(k0 + k1 * m.v_mps[on]), rtol=1e-12)
    # v solves dv/dt = -(k0 + k1 v): central differences agree to O(dt^2)
    dv = np.gradient(m.v_mps, m.dt_s)
    inner = on & np.roll(on, 1) & np.roll(on, -1)
    np.testing.assert_allclose(dv[inner], m.a_x_mps2[inner], atol=1e-6)
    assert m.v_mps[-1] == 0.0


def test_registry_and_keyword_options():
    assert set(MANOEUVRES) == {"straight-acceleration", "steering-step", "lateral-step", "turn-90",
                               "figure-eight", "coasting"}
    m = MANOEUVRES["turn-90"](target_speed_mps=4.0, radius_m=8.0, sample_rate_hz=200.0)
    assert m.sample_rate_hz == pytest.approx(200.0)
    with pytest.raises(TypeError):
        MANOEUVRES["coasting"](speed_mps=5.0, unknown=1)
    with pytest.raises(wmds.ParameterError, match="radius_m"):
        turn_90(5.0, -1.0)
