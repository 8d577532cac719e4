"""The command line: outputs, JSON keys, and one-line errors with non-zero exit codes."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from wmds.cli import main


def run_cli(capsys, *args):
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def assert_user_error(code, out, err, *words):
    assert code == 1, (code, out, err)
    assert "Traceback" not in err and "Traceback" not in out
    assert err.strip().startswith("error:")
    for w in words:
        assert w in err, err


# ---- design ---------------------------------------------------------------------------------


def test_design_list_and_show(capsys):
    code, out, _ = run_cli(capsys, "design", "list", "--json")
    assert code == 0 and "morpheus" in json.loads(out)["presets"]
    code, out, _ = run_cli(capsys, "design", "show", "full-scale")
    assert code == 0 and "mass_kg = 2604.0" in out and "[F]" in out


def test_design_check_good_and_bad(capsys, tmp_path):
    good = tmp_path / "good.toml"
    good.write_text('extends = "morpheus"\nname = "x"\n')
    code, out, _ = run_cli(capsys, "design", "check", str(good), "--json")
    assert code == 0 and json.loads(out)["valid"] is True
    bad = tmp_path / "bad.toml"
    bad.write_text('extends = "morpheus"\n[platform]\ntriangle_side_m = -1.0\n')
    code, out, err = run_cli(capsys, "design", "check", str(bad))
    assert_user_error(code, out, err, "platform.triangle_side_m", "-1.0", "0.3")


def test_usage_error_exits_2(capsys):
    code, _, _ = run_cli(capsys, "design", "frobnicate")
    assert code == 2


def test_console_script_runs_without_traceback(tmp_path):
    """The installed entry point (python -m wmds) prints user errors on one line."""
    proc = subprocess.run([sys.executable, "-m", "wmds", "design", "check", str(tmp_path / "no.toml")],
                          capture_output=True, text=True)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr and "neither a preset" in proc.stderr


# ---- surface --------------------------------------------------------------------------------


def test_surface_generate_analyze_depth_gauge_round_trip(capsys, tmp_path):
    """A generated class-B profile is analysed back to its roughness and class (physics within
    the Welch estimate's spread, ~4 % 1-sigma for this record: 6-sigma bound used)."""
    f = tmp_path / "p.csv"
    code, out, _ = run_cli(capsys, "surface", "generate", "--class", "B", "--length", "2000", "--dx", "0.02",
                           "--seed", "3", "--out", str(f), "--json")
    assert code == 0, out
    gen = json.loads(out)
    assert gen["iso8608_class"] == "B" and f.exists()
    code, out, _ = run_cli(capsys, "surface", "analyze", str(f), "--json")
    assert code == 0
    res = json.loads(out)
    assert set(res) >= {"roughness_coefficient_m3", "waviness", "iso8608_class", "rms_m", "fit"}
    assert res["roughness_coefficient_m3"] == pytest.approx(gen["roughness_coefficient_m3"], rel=0.25)
    assert res["waviness"] == pytest.approx(2.0, abs=0.2)
    assert res["iso8608_class"] == "B"
    code, out, _ = run_cli(capsys, "surface", "depth-gauge", str(f), "--length", "4", "--json")
    dg = json.loads(out)
    assert code == 0 and dg["method"] == "chord"
    assert dg["depth_gauge_mean_m"] <= dg["depth_gauge_p95_m"] <= dg["depth_gauge_max_m"]
    # mean depth gauge of a w=2 profile scales with sqrt(Phi): about 2.1 mm * sqrt(Phi / 1 cm^3)
    # at 1 cm sampling (Brownian-bridge limit pi*sqrt(L/8) = 2.22 m^-1/2 for dx -> 0); at 2 cm
    # spacing and for one profile allow 20 %.
    expected = 2.1 * math.sqrt(gen["roughness_coefficient_m3"])
    assert dg["depth_gauge_mean_m"] == pytest.approx(expected, rel=0.2)


def test_surface_generate_2d_window(capsys, tmp_path):
    f = tmp_path / "s.npz"
    code, out, _ = run_cli(capsys, "surface", "generate", "--roughness", "4e-6", "--size", "6x4", "--dx", "0.05",
                           "--seed", "1", "--out", str(f), "--json")
    assert code == 0, out
    with np.load(f) as data:
        assert data["z_m"].shape == (data["y_m"].size, data["x_m"].size) == (80, 120)
        assert np.all(np.isfinite(data["z_m"]))
    code, out, _ = run_cli(capsys, "surface", "depth-gauge", str(f), "--length", "2", "--json")
    assert code == 0 and json.loads(out)["depth_gauge_max_m"] > 0


def test_surface_relation_json(capsys):
    code, out, _ = run_cli(capsys, "surface", "relation", "--json")
    rel = json.loads(out)
    assert code == 0
    assert rel["exponent"] == pytest.approx(0.5)
    lo, hi = rel["coefficient_ci95"]
    assert lo <= rel["coefficient"] <= hi
    # Brownian-bridge bound (continuous limit) from above, sampling reduces it by a few %
    assert 0.85 * math.pi * math.sqrt(4 / 8) < rel["coefficient"] < math.pi * math.sqrt(4 / 8)


@pytest.mark.parametrize(
    "args, words",
    [
        (["surface", "generate", "--roughness", "-1e-6", "--length", "10", "--seed", "1", "--out", "x.csv"],
         ["--roughness", "non-negative"]),
        (["surface", "generate", "--class", "Q", "--length", "10", "--seed", "1", "--out", "x.csv"], ["Q"]),
        (["surface", "generate", "--class", "A", "--seed", "1", "--out", "x.csv"], ["--length"]),
        (["surface", "generate", "--class", "A", "--size", "3by4", "--seed", "1", "--out", "x.npz"], ["LXxLY"]),
        (["surface", "depth-gauge", "missing.csv"], ["not found"]),
    ],
)
def test_surface_bad_arguments(capsys, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, *args)
    assert_user_error(code, out, err, *words)


def test_surface_analyze_bad_files(capsys, tmp_path):
    ragged = tmp_path / "r.csv"
    ragged.write_text("x_m,z_m\n0,0\n0.1,0.2,7\n")
    code, out, err = run_cli(capsys, "surface", "analyze", str(ragged))
    assert_user_error(code, out, err, "r.csv")
    nocol = tmp_path / "c.csv"
    nocol.write_text("x,z\n0,0\n1,1\n")
    code, out, err = run_cli(capsys, "surface", "analyze", str(nocol))
    assert_user_error(code, out, err, "x_m")
    short = tmp_path / "s.csv"
    short.write_text("x_m,z_m\n" + "".join(f"{i * 0.1},{0.001 * (i % 3)}\n" for i in range(30)))
    code, out, err = run_cli(capsys, "surface", "analyze", str(short))
    assert_user_error(code, out, err)


# ---- vibration ------------------------------------------------------------------------------


def test_vibration_evaluate_sine(capsys, tmp_path):
    """A 4 Hz vertical sine of 0.1 m/s^2 amplitude: weighted r.m.s. = |Wk(4 Hz)| 0.1/sqrt(2)."""
    from wmds.perception import weighting_factor

    t = np.arange(0.0, 30.0, 0.001)
    f = tmp_path / "v.csv"
    f.write_text("t_s,a_z_mps2\n" + "".join(f"{a:.6f},{b:.9f}\n" for a, b in zip(t, 0.1 * np.sin(2 * np.pi * 4 * t))))
    code, out, _ = run_cli(capsys, "vibration", "evaluate", str(f), "--json")
    assert code == 0
    res = json.loads(out)
    expected = float(weighting_factor("Wk", 4.0)) * 0.1 / math.sqrt(2)
    assert res["weighted_rms_mps2"]["z"] == pytest.approx(expected, rel=0.02)  # filter start-up
    assert res["share_above_threshold"] > 0.9
    assert set(res) >= {"weighted_rms_mps2", "total_vibration_value_max_mps2", "share_above_threshold"}


def test_vibration_bad_file(capsys, tmp_path):
    f = tmp_path / "v.csv"
    f.write_text("t_s,a_z_mps2\n0,1\n0.001,nan\n0.002,1\n")
    code, out, err = run_cli(capsys, "vibration", "evaluate", str(f))
    assert_user_error(code, out, err, "a_z_mps2")


# ---- main job -------------------------------------------------------------------------------


@pytest.mark.slow
def test_run_writes_report_and_summary(capsys, tmp_path):
    out_dir = tmp_path / "out"
    code, out, _ = run_cli(capsys, "run", "--out", str(out_dir), "--json")
    assert code == 0
    summary = json.loads(out)
    assert json.loads((out_dir / "summary.json").read_text())["design"] == "morpheus"
    html = (out_dir / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= 5 and "<script src" not in html
    floor = summary["floor"]
    # the generated default floor is recognised as what it was built to be (class A, w = 2)
    assert floor["estimated_iso8608_class"] == floor["iso8608_class"] == "A"
    assert floor["estimated_roughness_coefficient_m3"] == pytest.approx(floor["roughness_coefficient_m3"], rel=0.2)
    assert floor["depth_gauge_4m_mean_m"] == pytest.approx(floor["depth_gauge_4m_predicted_mean_m"], rel=0.15)
    assert not list(out_dir.glob(".*part*"))  # no temporary files left behind
    hor = summary["horizontal"]
    assert hor["scale"] == 0.7 and hor["tracking_rms_mps2"] >= 0 and "left_driving_area" in hor
    ver = summary["vertical"]
    acc = ver["acceptable"]
    # the first floor seed of the search is the default floor's: a_v ~ sqrt(Phi), so the floor at
    # which its maximum just reaches the threshold is Phi_default (thr / a_v,max)^2; the nonlinear
    # tyre at the default floor's amplitude (tenths of its static deflection) bends that by < 15 %
    first = acc["by_exceedance"][0]["roughness_coefficient_m3_per_seed"][0]
    expected = ver["default_floor_roughness_coefficient_m3"] * (ver["threshold_mps2"] / ver["a_v_max_mps2"]) ** 2
    assert first == pytest.approx(expected, rel=0.15)
    en = summary["energy"]
    # full to empty at the drive's mean power: the 5.33 kWh pack over P_mean, less the pack's own
    # R I^2 and the open-circuit-voltage curve (a few per cent)
    assert en["run_time_h"] == pytest.approx(5328.0 / en["mean_power_w"], rel=0.1)
    assert en["peak_power_w"] >= en["mean_power_w"] > 0
    lat = summary["latency"]
    assert lat["worst_case"] in ("1.1.1", "1.1.2", "1.2", "2.1.1", "2.1.2", "2.2.1", "2.2.2")
    assert lat["verdict"]["pass"] == (lat["worst_iacl50_s"] <= lat["verdict"]["iacl50_limit_s"]
                                      and lat["worst_iaclgain_s"] <= lat["verdict"]["iaclgain_limit_s"])
    # the typed summary's to_dict() (what --json prints) keeps the keys of summary.json before it
    assert set(summary) == {"wmds_version", "design", "floor", "depth_gauge_relation", "horizontal", "vertical", "hexapod",
                            "tyres", "energy", "latency", "perception", "verdicts", "elapsed_s"}
    v = summary["verdicts"]
    crit = ("floor", "tracking", "friction", "vertical", "vertical_with_control", "transient", "steering", "energy",
            "latency_upper", "latency_lower")
    assert [d["criterion"] for d in v["details"]] == list(crit)
    assert all(v[c] is d["passed"] for c, d in zip(crit, v["details"]))
    assert v["all_passed"] == all(v[c] for c in crit)
    # each verdict is the section's own: the same numbers decide it
    assert v["floor"] == (ver["share_above_threshold"] == 0.0)
    assert v["vertical"] == acc["asphalt"]["acceptable"] and v["transient"] == acc["transient_ok"]
    assert v["energy"] == (en["run_time_h"] is None or en["run_time_h"] >= en["session_h"])
    assert v["latency_upper"] == lat["verdict"]["pass"] and v["latency_lower"] == lat["verdict"]["lower_limit"]["pass"]
    assert v["friction"] == (hor["beyond_friction_s"] == 0.0 and hor["lift_off_s"] == 0.0)
    assert "Verdicts" in html and html.index("Verdicts") < html.index("Driving surface")
    ty = summary["tyres"]
    solid, pneumatic = ty["tyres"]
    assert (solid["tyre"], pneumatic["tyre"]) == ("solid", "pneumatic")
    # the report's tyre section searches the vertical section's first floor seed on the same drive
    assert solid["acceptable_roughness_m3"] == pytest.approx(first, rel=1e-9)
    assert ty["roughness_ratio"] == pytest.approx(pneumatic["acceptable_roughness_m3"] / solid["acceptable_roughness_m3"])
    assert pneumatic["heave_frequency_hz"] < solid["heave_frequency_hz"]
    assert pneumatic["tilt_deg_max"] > solid["tilt_deg_max"]  # the softer tyre tilts more
    for t in ty["tyres"]:
        assert t["acceptable_roughness_with_control_m3"] > t["acceptable_roughness_m3"]
    assert "Tyres: solid against pneumatic" in html
    assert set(hor) == {"scale", "duration_s", "dt_s", "wall_time_s", "realtime_factor", "tracking_rms_mps2",
                        "mca_tracking_rms_mps2", "max_speed_mps", "max_distance_from_origin_m",
                        "max_friction_utilisation", "left_driving_area", "beyond_friction_s", "lift_off_s",
                        "max_position_error_m", "max_tilt_rad", "threshold_violations", "minutes", "seed"}
    assert set(ver) == {"default_floor_roughness_coefficient_m3", "a_v_max_mps2", "share_above_threshold",
                        "threshold_mps2", "acceptable"}
    assert set(acc) == {"roughness_coefficient_m3", "roughness_coefficient_m3_range", "depth_gauge_4m_m",
                        "iso8608_class", "exceedance_share", "weber_ratio_max", "tilt_deg_max",
                        "direction_deviation_deg_max", "by_exceedance", "asphalt", "scale", "minutes", "transient_ok",
                        "transient_max_horizontal_accel_mps2"}
    assert set(en) == {"energy_kwh", "energy_per_hour_kwh", "mean_power_w", "peak_power_w", "min_soc", "run_time_h",
                       "energy_by_consumer_kwh", "recuperated_kwh", "losses_kwh", "session_h", "scale", "minutes"}
    assert set(lat) == {"worst_case", "worst_iacl50_s", "worst_iaclgain_s", "steer_90deg_step_s", "verdict"}
    assert {"asphalt_depth_gauge_m", "asphalt_roughness_coefficient_m3", "coefficient", "exponent"} <= set(
        summary["depth_gauge_relation"])
    assert set(summary["perception"]) >= {"vibration_total_mps2", "weber_coefficient", "weightings"}


def test_surface_generate_opencrg_matches_npz(capsys, tmp_path):
    crg = pytest.importorskip("pyopencrg")
    args = ["surface", "generate", "--class", "C", "--size", "3x2", "--dx", "0.05", "--seed", "4"]
    assert run_cli(capsys, *args, "--out", str(tmp_path / "s.npz"))[0] == 0
    assert run_cli(capsys, *args, "--out", str(tmp_path / "s.crg"))[0] == 0
    with np.load(tmp_path / "s.npz") as data:
        x, y, z = data["x_m"], data["y_m"], data["z_m"]
    road = crg.read(tmp_path / "s.crg")
    # the CRG road's heights at the grid points are the window's heights (float32 file format)
    zz = road.xy_to_z(x[None, 7:50], y[5:30, None] + 0 * x[None, 7:50])
    assert np.allclose(zz, z[5:30, 7:50], atol=1e-6 * np.abs(z).max() + 1e-9)


# ---- scenario -------------------------------------------------------------------------------


def test_scenario_urban_and_stats(capsys, tmp_path):
    f = tmp_path / "u.parquet"
    code, out, _ = run_cli(capsys, "scenario", "urban", "--minutes", "3", "--seed", "2", "--out", str(f), "--json")
    assert code == 0
    gen = json.loads(out)
    assert gen["duration_s"] == pytest.approx(180.0)
    code, out, _ = run_cli(capsys, "scenario", "stats", str(f), "--json")
    stats = json.loads(out)
    assert code == 0 and stats["distance_m"] == pytest.approx(gen["distance_m"], rel=1e-6)
    # urban speed limits hold: never above 50 km/h
    assert stats["max_speed_mps"] <= 50 / 3.6 + 1e-9


def test_scenario_manoeuvre_turn_90_physics(capsys, tmp_path):
    """A 90 deg turn of radius R at v: a_y = v^2/R on the arc and the heading turns by pi/2."""
    import pandas as pd

    f = tmp_path / "t.csv"
    code, _, _ = run_cli(capsys, "scenario", "manoeuvre", "turn-90", "--radius", "12", "--target-speed", "6",
                         "--out", str(f))
    assert code == 0
    d = pd.read_csv(f)
    assert d["a_y_mps2"].abs().max() == pytest.approx(6.0**2 / 12.0, rel=1e-3)
    dt = d["t_s"].iloc[1] - d["t_s"].iloc[0]
    assert d["yaw_rate_radps"].sum() * dt == pytest.approx(math.pi / 2, abs=2e-3)


@pytest.mark.parametrize(
    "args, words",
    [
        (["scenario", "manoeuvre", "turn-90", "--speed", "3", "--out", "t.csv"], ["--speed", "--radius"]),
        (["scenario", "manoeuvre", "wheelie", "--out", "t.csv"], ["wheelie", "turn-90"]),
        (["scenario", "urban", "--minutes", "-1", "--out", "u.csv"], ["--minutes"]),
        (["scenario", "urban", "--minutes", "1", "--out", "u.txt"], [".csv", ".parquet"]),
        (["scenario", "stats", "missing.csv"], ["not found"]),
    ],
)
def test_scenario_bad_arguments(capsys, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, *args)
    assert_user_error(code, out, err, *words)
