"""Transient horizontal-dynamic disturbances against the analytic ramp response of the pitch
mode, the closed-form moment balance, the hand calculation of docs/vertical.md, and the linear
simulation against scipy."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.signal

from wmds import ParameterError
from wmds._lti import simulate
from wmds.design import load_design
from wmds.studies import transient_disturbances, vertical_params
from wmds.studies._transient import STEP_DT_S, _Body, _unit_responses
from wmds.vertical import horizontal_state_space, modes

DESIGN = load_design("morpheus")


def _pitch_mode(vp):
    m = next(m for m in modes(vp) if m.name == "pitch")
    return 2 * math.pi * m.frequency_hz, m.damping_ratio


def test_static_tilt_is_the_moment_balance():
    """At rest under a_x the pitch moment of the floor-level forces, -m a_x h, is carried by the
    tyres' pitch stiffness k sum x_i^2: theta = -m a_x h / (k sum x_i^2) (nose up: squat), and
    a_y gives phi = m a_y h / (k sum y_i^2) (the body leans to the right in a left turn)."""
    vp = vertical_params(DESIGN, "solid").linearised()
    h = DESIGN.platform.cog_height_m
    a, b, c, d = horizontal_state_space(vp, h)
    x = -np.linalg.solve(a, b)  # states at rest per unit input
    w = np.asarray(vp.wheel_positions_m)
    k = vp.rolling_stiffness_npm
    assert x[1, 0] == pytest.approx(-vp.mass_kg * h / (k * np.sum(w[:, 0] ** 2)), rel=1e-12)
    assert x[2, 1] == pytest.approx(vp.mass_kg * h / (k * np.sum(w[:, 1] ** 2)), rel=1e-12)
    assert x[1, 0] < 0.0 < x[2, 1]
    assert abs(x[0, 0]) < 1e-15 and abs(x[2, 0]) < 1e-15 and abs(x[1, 1]) < 1e-15  # decoupled
    # and it is the static disturbance's tilt: the plane through the quasi-static deflections
    from wmds.platform import quasi_static_wheel_loads

    loads = quasi_static_wheel_loads(w, vp.mass_kg, h, 1.0, 0.0, g=vp.g)
    dz = -(loads - vp.static_load_n) / k
    tilt = np.linalg.solve(np.column_stack([np.ones(3), -w[:, 0], w[:, 1]]), dz)
    assert tilt[1] == pytest.approx(x[1, 0], rel=1e-9)


def test_ramp_response_is_the_analytic_second_order_one():
    """Pitch under a_x is exactly theta'' + 2 zeta w theta' + w^2 theta = w^2 theta_s r(t): for a
    linear ramp r of duration T, theta' = theta_s [S(t) - S(t - T)] / T and theta'' = theta_s
    [g(t) - g(t - T)] / T with the unit step response S and impulse response g. The simulation
    (exact discretisation, the ramp linear between samples) agrees to 1e-9 of the peak."""
    vp = vertical_params(DESIGN, "solid").linearised()
    body = _Body(DESIGN, vp)
    T = 0.05
    t, yx, _ = _unit_responses(body, T, 1.0)
    w, z = _pitch_mode(vp)
    wd = w * math.sqrt(1 - z * z)
    ths = body.static[0, 0]

    def S(tt):
        tt = np.maximum(tt, 0.0)
        return 1.0 - np.exp(-z * w * tt) * (np.cos(wd * tt) + z / math.sqrt(1 - z * z) * np.sin(wd * tt))

    def g(tt):
        return np.where(tt > 0, w / math.sqrt(1 - z * z) * np.exp(-z * w * np.maximum(tt, 0)) * np.sin(wd * np.maximum(tt, 0)), 0.0)

    rate = ths * (S(t) - S(t - T)) / T
    acc = ths * (g(t) - g(t - T)) / T
    assert np.max(np.abs(yx[:, 3] - rate)) < 1e-9 * np.max(np.abs(rate))
    assert np.max(np.abs(yx[:, 1] - acc)) < 1e-9 * np.max(np.abs(acc))


def test_morpheus_step_agrees_with_the_hand_calculation():
    """docs/vertical.md: 2 m/s^2 in 50 ms, theta_s = m a h / (k sum x^2) = 0.67 mrad, w = 63.0
    rad/s: the body's rotational acceleration during the ramp is about (theta_s / T) w, at most
    twice that with |sin(w T / 2)| after it (undamped): the computed peak lies in between and is
    about ten times the 6 deg/s^2 threshold, as the thesis's rough estimate says."""
    res = transient_disturbances(DESIGN, tyre="solid", acceleration_mps2=2.0, rise_time_s=0.05)
    vp = vertical_params(DESIGN, "solid").linearised()
    w, _ = _pitch_mode(vp)
    ths = 2.0 * abs(_Body(DESIGN, vp).static[0, 0])
    during, bound = ths / 0.05 * w, 2 * abs(math.sin(w * 0.05 / 2)) * ths / 0.05 * w
    p = res.step.peaks
    assert during < p.rotational_acceleration_max_radps2 < bound
    assert 8.0 < p.rotational_acceleration_ratio < 13.0
    assert p.limiting == "rotational acceleration" and not p.ok and not res.ok
    assert "exceeds the rotational acceleration threshold" in res.findings()[0]
    # linear: the largest acceptable step is the reference over the worst ratio
    worst = max(p.translational_ratio, p.rotational_velocity_ratio, p.rotational_acceleration_ratio)
    assert res.max_horizontal_accel_mps2 == pytest.approx(2.0 / worst, rel=1e-9)
    small = transient_disturbances(DESIGN, tyre="solid", acceleration_mps2=0.99 * res.max_horizontal_accel_mps2)
    assert small.step.peaks.ok and small.ok
    assert res.step.static_tilt_deg == pytest.approx(math.degrees(ths), rel=1e-9)


def test_slower_rise_and_softer_tyres():
    """A slower rise excites less; the softer, less damped pneumatic tyre tilts more and further
    exceeds the thresholds."""
    fast = transient_disturbances(DESIGN, tyre="solid", rise_time_s=0.05)
    slow = transient_disturbances(DESIGN, tyre="solid", rise_time_s=0.5)
    assert slow.step.peaks.rotational_acceleration_max_radps2 < 0.3 * fast.step.peaks.rotational_acceleration_max_radps2
    pn = transient_disturbances(DESIGN, tyre="pneumatic")
    assert pn.step.static_tilt_deg > fast.step.static_tilt_deg
    assert pn.max_horizontal_accel_mps2 < fast.max_horizontal_accel_mps2


def test_simulation_matches_scipy_lsim():
    """The numba loop on the exact discretisation equals scipy.signal.lsim (first-order hold) on
    the rigid-ring model (12 states) with an irregular input."""
    vp = vertical_params(DESIGN, "pneumatic").linearised()
    system = horizontal_state_space(vp, DESIGN.platform.cog_height_m)
    n = 4000
    t = np.arange(n) * STEP_DT_S
    rng = np.random.default_rng(3)
    u = np.column_stack([np.cumsum(rng.normal(size=n)) * 0.01, np.sin(2 * np.pi * 7 * t)])
    u[0] = 0.0
    ours = simulate(system, STEP_DT_S, u)
    _, ref, _ = scipy.signal.lsim(scipy.signal.StateSpace(*system), u, t)
    assert np.max(np.abs(ours - ref)) < 1e-8 * np.max(np.abs(ref))


def test_drive_evaluation_and_bad_input():
    from wmds.scenario import urban_parcours
    from wmds.studies import horizontal_run

    motion = urban_parcours(1.0, seed=0)
    run = horizontal_run(DESIGN, motion, scale=0.7, record_every=10)
    res = transient_disturbances(DESIGN, tyre="solid", drive=run.platform)
    d = res.drive
    assert 0.0 <= d.share_below_threshold <= 1.0
    assert d.duration_s == pytest.approx(float(run.platform.t_s[-1] - run.platform.t_s[0]), abs=1e-3)
    assert d.horizontal_acceleration_max_mps2 > 0.0
    assert res.to_dict()["drive"]["peaks"]["limiting"] in ("translational acceleration", "rotational velocity",
                                                           "rotational acceleration")


def test_a_drive_that_is_a_step_gives_the_step():
    """A recorded drive (100 Hz) that ramps a_x to 2 m/s^2 in 50 ms gives the peaks of the 2 m/s^2
    step straight ahead (the drive's record is interpolated linearly, exact for the ramp)."""

    class Record:
        def __init__(self, t, ax):
            self.t_s, self._ch = t, {"a_x_mps2": ax, "a_y_mps2": np.zeros_like(t)}

        def __getitem__(self, name):
            return self._ch[name]

    t = np.arange(0.0, 3.0, 0.01)
    ax = np.clip((t - 0.5) / 0.05, 0.0, 1.0) * 2.0
    res = transient_disturbances(DESIGN, tyre="solid", directions=1, drive=Record(t, ax))
    assert res.step.direction_deg == 0.0
    for key in ("translational_acceleration_max_mps2", "rotational_velocity_max_radps",
                "rotational_acceleration_max_radps2"):
        assert getattr(res.drive.peaks, key) == pytest.approx(getattr(res.step.peaks, key), rel=2e-3)
    assert res.drive.horizontal_acceleration_max_mps2 == pytest.approx(2.0)


def test_bad_input():
    for kwargs in ({"acceleration_mps2": -1.0}, {"rise_time_s": -0.1}, {"directions": 0}, {"tyre": "wooden"}):
        with pytest.raises(ParameterError):
            transient_disturbances(DESIGN, **kwargs)


def test_cli(capsys):
    import json

    from wmds.cli import main

    assert main(["vertical", "transient", "--design", "morpheus", "--tire", "solid", "--minutes", "0", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["step"]["peaks"]["rotational_acceleration_ratio"] > 1.0 and d["ok"] is False and "drive" not in d
    assert d["max_horizontal_accel_mps2"] > 0.0
    for args in (["--accel", "0"], ["--rise-time", "-1"], ["--minutes", "-1"], ["--tire", "wooden"]):
        assert main(["vertical", "transient", *args]) == 1
        assert "error" in capsys.readouterr().err
