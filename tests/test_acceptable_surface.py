"""The acceptable-surface study: floor sampling along paths, a_v scaling, the search, disturbances."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from wmds.cli import main
from wmds.design import G, load_design
from wmds.studies import (
    AcceptableSurfaceParams,
    exceedance_level,
    floor_excitation,
    head_vibration,
    indirect_disturbances,
    search_roughness,
    static_disturbances,
)
from wmds.surface import SurfaceField, path_track_heights, wheel_track_heights
from wmds.tyre import MagicFormula, constant_torque_response
from wmds.vertical import VerticalParams, floor_state, simulate_vertical

DESIGN = load_design("morpheus-vd2019")


def _straight(seconds: float = 20.0, speed: float = 2.0, fs: float = 1000.0):
    t = np.arange(int(seconds * fs)) / fs
    return t, speed * t, np.zeros_like(t), np.zeros_like(t)


@pytest.fixture(scope="module")
def excitation():
    t, x, y, psi = _straight()
    return floor_excitation(DESIGN, t, t, x, y, psi, seed=5)


# ------------------------------------------------------------------------------ floor sampling


def test_path_sampling_matches_pointwise_sampling():
    # a drive with a curve, a stop, a turn on the spot and reversing: the path sampler must give the
    # heights and rates of evaluating the field at every time sample
    fs = 1000.0
    t = np.arange(int(12 * fs)) / fs
    v = np.interp(t, [0, 3, 5, 6, 8, 9, 12], [1.5, 1.5, 0.0, 0.0, 0.0, -0.8, -0.8])
    r = np.interp(t, [0, 2, 3, 6, 6.5, 7.5, 8, 12], [0, 0, 0.5, 0, 1.0, 1.0, 0, 0])
    psi = np.cumsum(r) / fs
    x = np.cumsum(v * np.cos(psi)) / fs
    y = np.cumsum(v * np.sin(psi)) / fs
    field = SurfaceField(1e-6, seed=2)
    wheels = DESIGN.platform.wheel_positions_m()
    h0, dh0 = wheel_track_heights(field, t, x, y, psi, wheels)
    h1, dh1 = path_track_heights(field, t, x, y, psi, wheels)
    # cubic Hermite at 5 mm on a floor whose shortest wave is 2 cm: < 2 % of that wave's amplitude,
    # and the short waves carry a small part of the height variance
    assert np.sqrt(np.mean((h1 - h0) ** 2)) < 1e-3 * h0.std()
    assert np.sqrt(np.mean((dh1 - dh0) ** 2)) < 0.03 * dh0.std()


def test_standing_still_gives_constant_height():
    t = np.arange(100) / 1000.0
    z = np.zeros_like(t)
    h, dh = path_track_heights(SurfaceField(1e-6, seed=1), t, z + 3.0, z, z, [[1.0, 0.0]])
    assert np.ptp(h) == 0.0 and not dh.any()


# ------------------------------------------------------------------------------ a_v and the model


def test_linear_tyre_av_scales_with_sqrt_phi(excitation):
    vp = VerticalParams.from_design(DESIGN).linearised()
    a1, _ = head_vibration(vp, excitation, 1e-8)
    a4, _ = head_vibration(vp, excitation, 4e-8)
    # exactly linear model (no contact loss, c1 = 0): a_v doubles when Phi quadruples
    np.testing.assert_allclose(a4, 2.0 * a1, rtol=1e-9, atol=1e-15)
    assert a1.max() > 0.0


def test_linearised_params_keep_stiffness_and_modes():
    from wmds.vertical import modes

    vp = VerticalParams.from_design(DESIGN)
    lin = vp.linearised()
    assert lin.rolling_stiffness_npm == pytest.approx(vp.rolling_stiffness_npm, rel=1e-12)
    for a, b in zip(modes(vp), modes(lin)):
        assert b.frequency_hz == pytest.approx(a.frequency_hz, rel=1e-12)
        assert b.damping_ratio == pytest.approx(a.damping_ratio, rel=1e-12)
    assert lin.contact_loss is False and lin.c1_npm2 == 0.0


def test_floor_state_rests_body_on_a_tilted_plane():
    vp = VerticalParams.from_design(DESIGN)
    w = np.asarray(vp.wheel_positions_m)
    plane = 0.004 + 0.002 * w[:, 0] - 0.003 * w[:, 1]  # a tilted flat floor
    t = np.arange(2000) / 1000.0
    h = np.tile(plane, (t.size, 1))
    res = simulate_vertical(vp, t, h, np.zeros_like(h), initial_state=floor_state(vp, plane))
    assert np.abs(res["z_acc_mps2"]).max() < 1e-9
    # without it the body drops onto the plane and rings
    res0 = simulate_vertical(vp, t, h, np.zeros_like(h))
    assert np.abs(res0["z_acc_mps2"]).max() > 1.0
    # pitch positive nose down: the plane rises towards +x, so the body pitches nose up (theta < 0)
    assert res["pitch_rad"][0] == pytest.approx(-0.002, rel=1e-9)


# ------------------------------------------------------------------------------ the search


def test_exceedance_level_is_the_k_plus_first_largest():
    a = np.arange(1.0, 101.0)  # 1 ... 100
    assert exceedance_level(a, 0.0) == 100.0
    assert exceedance_level(a, 0.1) == 90.0  # 10 samples above 90: share 0.10 <= 0.10
    assert np.mean(a > exceedance_level(a, 0.1)) <= 0.1
    assert np.mean(a > exceedance_level(a, 0.1) - 1e-9) > 0.1


def test_search_finds_the_root_of_a_known_nonlinear_level():
    # L(Phi) = c Phi^0.6 (a stiffening response): the acceptable roughness is (thr / c)^(1 / 0.6)
    c, thr = 30.0, 0.015
    calls = []

    def level(phi):
        calls.append(phi)
        return {0.0: c * phi ** 0.6, 0.5: 0.5 * c * phi ** 0.6}

    res = search_roughness(level, [0.0, 0.5], thr, linear=False, rtol=1e-3)
    for e, f in ((0.0, 1.0), (0.5, 0.5)):
        exact = (thr / (f * c)) ** (1 / 0.6)
        r = res[e]
        assert r.roughness_coefficient_m3 <= exact * (1 + 1e-12) and exact <= r.upper_m3 * (1 + 1e-12)
        assert r.upper_m3 / r.roughness_coefficient_m3 <= 1.001
    assert len(calls) == len(set(calls))  # memoised
    lin = search_roughness(lambda phi: {0.0: c * phi ** 0.5}, [0.0], thr, linear=True)
    assert lin[0.0].roughness_coefficient_m3 == pytest.approx((thr / c) ** 2, rel=1e-8)
    assert lin[0.0].evaluations == 1


@pytest.mark.parametrize("tyre", ["linear", "solid"])
def test_found_floor_is_where_the_criterion_just_holds(excitation, tyre):
    vp = VerticalParams.from_design(DESIGN)
    vp = vp.linearised() if tyre == "linear" else vp
    thr = DESIGN.perception.vibration_total_mps2
    e = 0.1

    def level(phi):
        a, _ = head_vibration(vp, excitation, phi)
        return {e: exceedance_level(a, e)}

    rtol = 0.01
    r = search_roughness(level, [e], thr, linear=tyre == "linear", rtol=rtol)[e]
    phi = r.roughness_coefficient_m3
    at, _ = head_vibration(vp, excitation, phi)
    above, _ = head_vibration(vp, excitation, phi * (1 + 2 * rtol))
    assert np.mean(at > thr) <= e
    assert np.mean(above > thr) > e


# ------------------------------------------------------------------------------ disturbances


def test_static_tilt_of_the_linear_tyre_matches_the_closed_form():
    # linear springs k at a triangle of side a: sum F_i x_i = -m a_x h and sum x_i^2 = a^2 / 2 give
    # theta = -2 m a_x h / (k a^2); the same magnitude in every direction for the equilateral triangle
    vp = VerticalParams.from_design(DESIGN).linearised()
    m, h, side = vp.mass_kg, DESIGN.platform.cog_height_m, DESIGN.platform.triangle_side_m
    k = vp.rolling_stiffness_npm
    acc = 3.0
    res = static_disturbances(DESIGN, [acc], directions=24, tyre="linear")
    tilt = 2 * m * acc * h / (k * side ** 2)
    assert res.tilt_deg_max == pytest.approx(math.degrees(tilt), rel=1e-9)
    # nose up under forward acceleration: the felt force grows by g * tilt, in the same direction
    # (a sign error in theta, phi or the gravity terms would make it shrink: excess -g tilt)
    row = res.by_acceleration[0]
    assert row.felt_excess_mps2_min == pytest.approx(G * tilt, rel=1e-4)
    assert row.felt_excess_mps2_max == pytest.approx(G * tilt, rel=1e-4)
    assert res.direction_deviation_deg_max < 1e-9
    jnd = DESIGN.perception.weber_coefficient * acc + DESIGN.perception.translational_acceleration_mps2
    assert res.weber_ratio_max == pytest.approx(G * tilt / jnd, rel=1e-6)


def test_static_lift_off_starts_at_the_tipping_acceleration():
    # quasi-static tipping of the three-point support: a / g = r / h towards a side (r: inradius)
    a_tip = DESIGN.platform.tipping_acceleration_mps2()
    below = static_disturbances(DESIGN, [0.98 * a_tip], directions=72)
    above = static_disturbances(DESIGN, [0.5, 1.02 * a_tip], directions=72)
    assert below.lift_off_mps2 == ()
    assert above.lift_off_mps2 == (pytest.approx(1.02 * a_tip),)


def test_nonlinear_static_tilt_tends_to_the_linear_one_at_small_acceleration():
    # the solid tyre's characteristic is smooth: at small load changes its tangent (the linear
    # tyre) describes it, the difference being of second order in the load change
    lin = static_disturbances(DESIGN, [0.5], directions=12, tyre="linear").tilt_deg_max
    non = static_disturbances(DESIGN, [0.5], directions=12, tyre="solid").tilt_deg_max
    assert non == pytest.approx(lin, rel=0.05)


def test_constant_torque_rig_force_balance_and_friction_limit():
    tyre = MagicFormula.morpheus_solid()
    fz = 3300.0
    re = float(tyre.forces(fz, 0.0, 0.0, 0.0, 1.0).Re)
    torque = 800.0 * re
    fx = constant_torque_response(tyre, 1e-3, np.full(3000, fz), torque, 1.0, wheel_inertia_kgm2=1.2)
    assert fx[-1] == pytest.approx(800.0, rel=1e-6)  # steady state: Fx Re = T
    # torque beyond friction: the wheel spins up and the force stays at the friction limit
    big = constant_torque_response(tyre, 1e-3, np.full(3000, fz), 2.0 * 0.8 * fz * re, 1.0,
                                   wheel_inertia_kgm2=1.2)
    peak = max(abs(float(tyre.forces(fz, k, 0.0, 0.0, 1.0).Fx)) for k in np.linspace(0.0, 1.0, 201))
    assert big.max() <= peak * 1.001
    assert big[-1] < 0.9 * 2.0 * 0.8 * fz


def test_indirect_disturbances_vanish_without_load_variation():
    # constant loads: with load transfer and load-proportional drive forces every wheel settles at
    # F_qs,i a / g, the sum is m a, and the felt acceleration equals the reference
    fs = DESIGN.platform.mass_kg * G / 3.0
    const = np.full((2000, 3), fs)
    res = indirect_disturbances(DESIGN, 1e-3, const, [1.0, 3.0])
    assert res.weber_ratio_max < 1e-5
    assert {r.direction_deg for r in res.by_acceleration} == {0.0, 180.0}
    vary = const * (1.0 + 0.05 * np.sin(2 * np.pi * 7.0 * np.arange(2000) / 1000.0))[:, None]
    assert indirect_disturbances(DESIGN, 1e-3, vary, [1.0, 3.0]).weber_ratio_max > 1e-3
    # beyond the friction margin the acceleration is skipped, not evaluated with spinning wheels
    assert indirect_disturbances(DESIGN, 1e-3, const, [1.0, 7.9]).skipped_mps2 == (7.9,)


def test_constant_torque_rig_follows_slow_load_changes_quasi_statically():
    # slow load change (0.2 Hz): the wheel stays in equilibrium, Fx(t) = T / Re(Fz(t)); Re is
    # taken at zero slip here, the rig's at its operating slip (~1 %), which shifts Re by ~1e-4 of
    # itself: 0.1 N of the 1.3 N load-induced swing, hence 15 %
    tyre = MagicFormula.morpheus_solid()
    fz = 3300.0 * (1.0 + 0.1 * np.sin(2 * np.pi * 0.2 * np.arange(10000) / 1000.0))
    torque = 900.0 * float(tyre.forces(3300.0, 0.0, 0.0, 0.0, 1.0).Re)
    fx = constant_torque_response(tyre, 1e-3, fz, torque, 1.0, wheel_inertia_kgm2=1.2)
    quasi = torque / np.asarray(tyre.forces(fz, 0.0, 0.0, 0.0, 1.0).Re)
    dev = np.ptp(quasi)
    assert dev > 0.0
    assert np.max(np.abs(fx - quasi)[2000:]) < 0.15 * dev


def test_constant_torque_rig_converges_at_the_wheel_slip_mode():
    # 5 % load oscillation at the wheel-slip mode (~26 Hz): 8 sub-steps per 1 ms sample agree with
    # 64 within 8 % of the force deviation (first-order scheme: error ~ 1/substeps, about 6 % at 8),
    # while a single step per sample is 40 % off
    tyre = MagicFormula.morpheus_solid()
    t = np.arange(3000) / 1000.0
    fz = 3300.0 * (1.0 + 0.05 * np.sin(2 * np.pi * 26.0 * t))
    re = float(tyre.forces(3300.0, 0.0, 0.0, 0.0, 1.0).Re)
    torque = 0.3 * 3300.0 * re
    dev = {n: np.abs(constant_torque_response(tyre, 1e-3, fz, torque, 1.0, wheel_inertia_kgm2=1.2, substeps=n)[1500:]
                     - torque / re).max() for n in (1, 8, 64)}
    assert dev[8] == pytest.approx(dev[64], rel=0.08)
    assert dev[1] < 0.7 * dev[64]


# ------------------------------------------------------------------------------ CLI


@pytest.mark.slow
def test_cli_json_keys_and_grid_resume(tmp_path, capsys):
    assert main(["acceptable-surface", "--minutes", "0.5", "--seeds", "2", "--exceed", "0.1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("roughness_coefficient_m3", "roughness_coefficient_m3_range", "depth_gauge_4m_m", "iso8608_class",
                "exceedance_share", "weber_ratio_max", "tilt_deg_max", "direction_deviation_deg_max"):
        assert key in out
    lo, hi = out["roughness_coefficient_m3_range"]
    assert lo <= out["roughness_coefficient_m3"] <= hi
    assert out["exceedance_share"] <= 0.1
    args = ["acceptable-surface", "--minutes", "0.5", "--seeds", "1", "--grid", "--scales", "0.5,1.0",
            "--tyre", "linear", "--out", str(tmp_path), "--json"]
    assert main(args) == 0
    first = json.loads(capsys.readouterr().out)
    assert first["points_reused"] == 0 and len(first["rows"]) == 6
    (tmp_path / "points" / "scale1_seed1.json").unlink()  # as if interrupted before this point
    assert main(args) == 0
    second = json.loads(capsys.readouterr().out)
    assert second["points_reused"] == 1
    assert [r["roughness_coefficient_m3"] for r in second["rows"]] == pytest.approx(
        [r["roughness_coefficient_m3"] for r in first["rows"]], rel=1e-12)
    assert (tmp_path / "acceptable_surface.png").stat().st_size > 0


def test_cli_rejects_bad_arguments(capsys):
    assert main(["acceptable-surface", "--exceed", "1.5", "--minutes", "0.5"]) == 1
    assert "exceedance" in capsys.readouterr().err
    assert main(["acceptable-surface", "--tire", "air", "--minutes", "0.5"]) == 1  # the old spelling still works
    assert main(["acceptable-surface", "--tyre", "air", "--minutes", "0.5"]) == 1
    assert main(["acceptable-surface", "--grid", "--scales", "a,b", "--minutes", "0.5"]) == 1
    assert main(["acceptable-surface", "--grid", "--seeds", "0", "--scales", "0.5", "--minutes", "0.5"]) == 1
    assert main(["acceptable-surface", "--grid", "--scales", "0.5", "--minutes", "0.5", "--seeds", "1",
                 "--out", "/etc/passwd"]) == 1
    assert "folder" in capsys.readouterr().err


def test_params_validation():
    with pytest.raises(Exception, match="tyre"):
        AcceptableSurfaceParams(tyre="rubber")
    with pytest.raises(Exception, match="not found"):
        AcceptableSurfaceParams(tyre="no-such-file.tir")


# ------------------------------------------------------------------------------ typed results
# The JSON keys of `wmds acceptable-surface --json` (and --grid) as they were before the results
# became dataclasses: a renamed field must show up here.

SURFACE_KEYS = {"exceedance", "roughness_coefficient_m3", "roughness_coefficient_m3_range",
                "roughness_coefficient_m3_per_seed", "depth_gauge_4m_m", "iso8608_class", "exceedance_share",
                "design", "tire", "control", "scale", "minutes", "seeds", "threshold_mps2", "by_exceedance", "asphalt",
                "horizontal", "weber_ratio_max", "tilt_deg_max", "direction_deviation_deg_max", "disturbances",
                "transient_ok", "transient_max_horizontal_accel_mps2", "transient", "elapsed_s"}
GRID_KEYS = {"design", "tire", "control", "waviness", "minutes", "seeds", "scales", "exceedances", "rows", "points_reused",
             "asphalt_roughness_coefficient_m3"}


def test_disturbance_results_have_the_json_keys():
    static = static_disturbances(DESIGN, [0.5, 2.0], directions=12, tyre="linear").to_dict()
    assert set(static) == {"tilt_deg_max", "direction_deviation_deg_max", "weber_ratio_max", "direction_jnd_deg",
                           "by_acceleration", "lift_off_mps2"}
    assert set(static["by_acceleration"][0]) == {"acceleration_mps2", "tilt_deg_max", "direction_deviation_deg_max",
                                                 "weber_ratio_max", "felt_excess_mps2_max", "felt_excess_mps2_min"}
    const = np.full((500, 3), DESIGN.platform.mass_kg * G / 3.0)
    indirect = indirect_disturbances(DESIGN, 1e-3, const, [1.0]).to_dict()
    assert set(indirect) == {"weber_ratio_max", "weber_ratio_q95_max", "speed_mps", "by_acceleration", "skipped_mps2"}
    assert set(indirect["by_acceleration"][0]) == {"acceleration_mps2", "direction_deg", "weber_ratio_q50",
                                                   "weber_ratio_q95", "weber_ratio_max"}
    json.dumps([static, indirect], allow_nan=False)


def test_acceptable_surface_result_has_the_json_keys():
    from wmds.scenario import straight_acceleration
    from wmds.studies import AcceptableSurfaceParams, SeedPoint, acceptable_surface

    params = AcceptableSurfaceParams(tyre="linear", disturbance_minutes=0.05, static_directions=12)
    res = acceptable_surface(DESIGN, motion=straight_acceleration(2.0, 6.0), seeds=1, params=params)
    out = res.to_dict()
    assert set(out) == SURFACE_KEYS
    assert out["tire"] == res.tyre == "linear"
    assert set(out["disturbances"]) == {"indirect", "static", "roughness_coefficient_m3", "record_s"}
    assert set(out["asphalt"]) == {"depth_gauge_4m_m", "roughness_coefficient_m3", "acceptable"}
    assert set(out["horizontal"]) == {"tracking_rms_mps2", "max_speed_mps", "max_distance_from_origin_m"}
    assert set(out["seeds"][0]) == {"seed", "by_exceedance", "elapsed_s"}
    assert set(out["seeds"][0]["by_exceedance"]["0"]) == {"roughness_coefficient_m3", "upper_m3", "exceedance_share",
                                                         "evaluations", "a_v_max_mps2"}
    assert out["by_exceedance"][0] == {k: out[k] for k in out["by_exceedance"][0]}  # the first is at top level
    json.dumps(out, allow_nan=False)
    # a seed point read back from its stored JSON form (what the grid resumes from) is the same point
    point = res.seeds[0]
    assert SeedPoint.from_dict(json.loads(json.dumps(point.to_dict()))) == point
    assert out["transient_ok"] is res.transient.ok
    assert out["transient_max_horizontal_accel_mps2"] == res.transient.max_horizontal_accel_mps2 > 0.0
    # without the disturbances their keys are left out, not null
    bare = acceptable_surface(DESIGN, motion=straight_acceleration(2.0, 6.0), seeds=1, params=params,
                              disturbances=False).to_dict()
    assert set(bare) == SURFACE_KEYS - {"weber_ratio_max", "tilt_deg_max", "direction_deviation_deg_max",
                                        "disturbances", "transient_ok", "transient_max_horizontal_accel_mps2",
                                        "transient"}


def test_grid_result_has_the_json_keys_and_resumes_from_stored_points(tmp_path):
    from wmds.studies import AcceptableSurfaceParams, acceptable_surface_grid

    kw = dict(scales=(0.7,), exceedances=(0.0, 0.5), minutes=0.5, seeds=1, params=AcceptableSurfaceParams(tyre="linear"),
              out_dir=tmp_path)
    first = acceptable_surface_grid(DESIGN, **kw)
    out = first.to_dict()
    assert set(out) == GRID_KEYS
    assert set(out["rows"][0]) == {"scale", "exceedance", "roughness_coefficient_m3", "roughness_coefficient_m3_range",
                                   "roughness_coefficient_m3_per_seed", "depth_gauge_4m_m", "iso8608_class",
                                   "exceedance_share"}
    # the stored point keeps the on-disk format (settings spelled "tire") and names the revision of
    # the vertical physics it was computed with
    stored = json.loads((tmp_path / "points" / "scale0.7_seed1.json").read_text())
    from wmds.studies._acceptable import MODEL_REVISION

    assert stored["settings"]["model_revision"] == MODEL_REVISION
    assert set(stored) == {"settings", "point"} and stored["settings"]["tire"] == "linear"
    assert stored["settings"]["params"].startswith("AcceptableSurfaceParams(tire='linear', ")
    assert set(stored["point"]) == {"seed", "by_exceedance", "elapsed_s"}
    for row in out["rows"]:
        saved = stored["point"]["by_exceedance"][f"{row['exceedance']:g}"]
        assert saved["roughness_coefficient_m3"] == row["roughness_coefficient_m3_per_seed"][0]
    again = acceptable_surface_grid(DESIGN, **kw)
    assert again.points_reused == 1 and again.rows == first.rows
    # a point of an older physics revision is computed again, never reused
    stored["settings"]["model_revision"] = MODEL_REVISION - 1
    (tmp_path / "points" / "scale0.7_seed1.json").write_text(json.dumps(stored))
    assert acceptable_surface_grid(DESIGN, **kw).points_reused == 0
