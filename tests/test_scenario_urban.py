"""Synthetic urban parcours: kinematic consistency, driver limits, stops, reproducibility."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wmds
from wmds.scenario import UrbanParams, scenario_stats, urban_parcours


def cumtrapz(y, dt):
    return np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * dt)])


@pytest.fixture(scope="module")
def drive():
    return urban_parcours(6.0, seed=1)


def test_duration_and_rate(drive):
    assert drive.duration_s == pytest.approx(360.0, abs=1e-9)
    assert drive.t_s.size == 360_001
    assert drive.dt_s == pytest.approx(1e-3, rel=1e-12)
    # starts and ends at standstill
    assert drive.v_mps[0] == 0.0 and drive.v_mps[-1] == 0.0


def test_integrated_acceleration_is_speed(drive):
    # a_x is the second-order central difference of v; the trapezoid integral telescopes, so the
    # error is O(dt^2 * jerk) per step: far below 1 mm/s over the drive.
    v = cumtrapz(drive.a_x_mps2, drive.dt_s)
    assert np.max(np.abs(v - drive.v_mps)) < 1e-3


def test_point_mass_identities(drive):
    np.testing.assert_allclose(drive.a_y_mps2, drive.v_mps * drive.yaw_rate_radps, rtol=1e-12, atol=0)
    # heading rate integrates to the heading; speed along the heading to the position.
    # Trapezoid error (dt = 1 ms) and the 0.1 m path grid (interpolation error < ds^2 kappa / 8
    # = 2e-4 m) keep both below 1e-3 rad / 1 cm.
    dt = drive.dt_s
    psi = cumtrapz(drive.yaw_rate_radps, dt) + drive.psi_rad[0]
    assert np.max(np.abs(psi - drive.psi_rad)) < 1e-3
    x = cumtrapz(drive.v_mps * np.cos(drive.psi_rad), dt) + drive.x_m[0]
    y = cumtrapz(drive.v_mps * np.sin(drive.psi_rad), dt) + drive.y_m[0]
    assert np.max(np.hypot(x - drive.x_m, y - drive.y_m)) < 1e-2


def test_driver_limits(drive):
    p = UrbanParams()
    a, dt = drive.a_x_mps2, drive.dt_s
    assert a.max() <= p.accel_mps2[1] + 1e-9
    assert a.min() >= -max(p.decel_mps2[1], p.hard_brake_mps2) - 1e-9
    assert np.abs(drive.a_y_mps2).max() <= p.lateral_accel_max_mps2 * (1 + 1e-9)
    # longitudinal jerk: bounded by (a_max + d_max) / T = jerk_max by construction
    jerk = np.gradient(a, dt)
    assert np.abs(jerk).max() <= p.jerk_max_mps3 * (1 + 1e-6)
    # lateral jerk = 2 v a_x kappa + v^3 dkappa/ds: the path term is capped, the first is the
    # documented exception, bounded by 2 |a_x| |r|. 2 % + 0.02 m/s^3 cover the central
    # difference at curvature kinks (it averages the one-sided slopes).
    jy = np.gradient(drive.a_y_mps2, dt)
    bound = p.lateral_jerk_max_mps3 + 2.0 * np.abs(a) * np.abs(drive.yaw_rate_radps)
    assert np.all(np.abs(jy) <= bound * 1.02 + 0.02)
    assert np.isfinite(jy).all()


def test_speed_limit_in_force(drive):
    zones = [e for e in drive.events if e.kind == "speed-limit"]
    assert zones and {round(e.value * 3.6) for e in zones} <= {30, 50}
    t, v = drive.t_s, drive.v_mps
    for e in zones:
        m = (t >= e.t_start_s) & (t <= e.t_end_s)
        assert v[m].max() <= e.value * (1 + 1e-9), e


def test_stops_stand_still_for_their_dwell(drive):
    stops = [e for e in drive.events if e.kind == "stop" and e.detail != "end"]
    assert len(stops) >= 2
    t, v = drive.t_s, drive.v_mps
    for e in stops:
        m = (t >= e.t_start_s) & (t <= e.t_end_s)
        assert np.all(v[m] == 0.0)
        assert e.t_end_s - e.t_start_s == pytest.approx(e.value, abs=3 * drive.dt_s)
        # the vehicle moves just before and after
        i0, i1 = np.flatnonzero(m)[[0, -1]]
        assert v[i0 - 1] > 0 and v[i1 + 1] > 0


def test_manoeuvre_mix(drive):
    kinds = {e.kind for e in drive.events}
    assert "roundabout" in kinds  # the third block is always one
    for e in drive.events:
        if e.kind in ("turn-left", "turn-right"):
            assert 6.0 <= e.value <= 20.0
            m = (drive.t_s >= e.t_start_s) & (drive.t_s <= e.t_end_s)
            turned = np.trapezoid(drive.yaw_rate_radps[m], drive.t_s[m]) if hasattr(np, "trapezoid") else np.trapz(drive.yaw_rate_radps[m], drive.t_s[m])
            assert abs(turned) == pytest.approx(math.pi / 2, abs=0.02)


def test_seed_reproducible():
    a = urban_parcours(1.0, seed=7, sample_rate_hz=100.0)
    b = urban_parcours(1.0, seed=7, sample_rate_hz=100.0)
    c = urban_parcours(1.0, seed=8, sample_rate_hz=100.0)
    np.testing.assert_array_equal(a.v_mps, b.v_mps)
    np.testing.assert_array_equal(a.x_m, b.x_m)
    assert a.events == b.events
    assert not np.array_equal(a.v_mps, c.v_mps)
    assert c.duration_s == pytest.approx(60.0, abs=1e-9)


def test_stats_of_parcours(drive):
    s = scenario_stats(drive)
    assert s["duration_s"] == pytest.approx(360.0)
    assert s["max_speed_mps"] <= 50 / 3.6 + 1e-9
    assert 0.0 < s["standstill_share"] < 1.0
    assert s["counts"]["stop"] >= 2
    # distance = integral of speed = length of the earth-frame path (chord sum, 1 ms steps)
    chords = np.sum(np.hypot(np.diff(drive.x_m), np.diff(drive.y_m)))
    assert s["distance_m"] == pytest.approx(chords, rel=1e-4)


def test_bad_arguments():
    with pytest.raises(wmds.ParameterError, match="minutes"):
        urban_parcours(0.1, seed=0)
    with pytest.raises(wmds.ParameterError, match="lateral_accel_max_mps2"):
        UrbanParams(lateral_accel_max_mps2=-1.0)
    with pytest.raises(wmds.ParameterError, match="desired_speed_factor"):
        UrbanParams(desired_speed_factor=(0.9, 1.1))
