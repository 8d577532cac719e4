"""The horizontal chain: scenario -> MCA -> platform, and the `wmds simulate` command."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from wmds.cli import main
from wmds.cueing import IdealMcaParams
from wmds.design import load_design
from wmds.scenario import straight_acceleration
from wmds.studies import horizontal_run

KEYS = {"realtime_factor", "tracking_rms_mps2", "max_speed_mps", "max_distance_from_origin_m",
        "max_friction_utilisation", "left_driving_area", "threshold_violations"}


def test_straight_acceleration_is_cued_at_the_scaled_level():
    """A 2 m/s^2 run at s = 0.5 on the moving platform: during the constant-acceleration phase
    (after the tilt has settled) the driver feels s a = 1 m/s^2 along x up to the washout, which
    may take up to its limit away, and nothing sideways; the simulated platform reproduces the
    kinematic MCA's cue; it stays far below its friction limit (|a| / (mu g) ~ 1 / 7.8)."""
    motion = straight_acceleration(2.0, 12.0)
    run = horizontal_run(load_design("morpheus"), motion, scale=0.5)
    t = run.platform.t_s
    phase = (t > 1.0 + 3.5) & (t < 1.0 + 6.0)  # constant a from t = 1 s for 6 s
    washout = IdealMcaParams().washout_acceleration_max_mps2
    assert np.median(run.perceived_x_mps2[phase]) == pytest.approx(1.0, abs=washout + 0.02)
    mca_cue = run.mca["f_head_x_mps2"][np.flatnonzero(phase)]  # record_every = 1: same instants
    assert np.median(np.abs(run.perceived_x_mps2[phase] - mca_cue)) < 0.02
    assert np.abs(run.perceived_y_mps2[phase]).max() < 0.05
    assert run.demand_x_mps2[phase] == pytest.approx(1.0)
    assert KEYS <= set(run.summary.to_dict())
    assert 0.0 < run.summary.max_friction_utilisation < 0.5
    assert run.summary.realtime_factor > 0
    # the whole summary (`wmds simulate --json` before the typed results, less its own two keys)
    assert set(run.summary.to_dict()) == KEYS | {
        "design", "scale", "duration_s", "dt_s", "wall_time_s", "mca_tracking_rms_mps2", "beyond_friction_s",
        "lift_off_s", "max_position_error_m", "max_tilt_rad"}


def test_simulate_command_writes_platform_and_summary(tmp_path, capsys):
    out = tmp_path / "sim"
    code = main(["simulate", "--minutes", "0.5", "--seed", "3", "--out", str(out), "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 0 and KEYS <= set(summary)
    assert json.loads((out / "summary.json").read_text())["scale"] == 0.7
    frame = pd.read_parquet(out / "platform.parquet")
    for col in ("t_s", "x_m", "y_m", "psi_rad", "v_x_mps", "f_perceived_x_mps2", "fz1_n", "fx2_n", "kappa3",
                "delta1_rad", "omega2_radps", "torque3_nm"):
        assert col in frame.columns
    # 100 Hz output of 30 s; wheel loads always add up to the weight (quasi-static support)
    assert len(frame) == pytest.approx(3000, abs=2)
    total = frame[["fz1_n", "fz2_n", "fz3_n"]].sum(axis=1)
    d = load_design("morpheus")
    assert np.allclose(total, d.platform.mass_kg * 9.80665, rtol=1e-5)


@pytest.mark.parametrize("args, words", [
    (["simulate", "--scale", "0", "--out", "o"], ["--scale"]),
    (["simulate", "--scenario", "missing.csv", "--out", "o"], ["not found"]),
    (["simulate", "--design", "nope", "--out", "o"], ["neither a preset"]),
])
def test_simulate_bad_arguments(tmp_path, capsys, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    code = main(args)
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    for w in words:
        assert w in err
