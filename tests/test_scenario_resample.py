"""Measured drives with irregular time steps (CAN and phone logs): refused by default with a
message naming the option, resampled onto a uniform grid on request (the function the MDF reader
uses), a gap check, and uniform logs read exactly as before."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

import wmds
from wmds.cli import main
from wmds.scenario import MAX_GAP_S, VehicleMotion
from wmds.scenario import _filters

# A constant-radius LEFT turn (counter-clockwise seen from above, ISO 8855), with the speed
# varying so that linear interpolation has something to be wrong about:
#   v = V0 + A sin(w t),  a_x = dv/dt,  a_y = v^2 / R > 0 (to the left),  r = v / R > 0,
#   psi = integral of r,  x = R sin(psi),  y = R (1 - cos(psi)) (earth frame, start heading +x).
V0, A, W, R = 8.0, 2.0, 2 * np.pi * 0.2, 20.0


def analytic(t):
    v = V0 + A * np.sin(W * t)
    psi = (V0 * t - A / W * np.cos(W * t) + A / W) / R
    return {"v_mps": v, "a_x_mps2": A * W * np.cos(W * t), "a_y_mps2": v**2 / R, "yaw_rate_radps": v / R,
            "x_m": R * np.sin(psi), "y_m": R * (1 - np.cos(psi)), "psi_rad": psi}


# max |x''| of each channel over the drive (bounds from the formulas above)
VMAX = V0 + A
CURVATURE_BOUND = {
    "v_mps": A * W**2,
    "a_x_mps2": A * W**3,
    "a_y_mps2": 2 * (A**2 * W**2 + VMAX * A * W**2) / R,
    "yaw_rate_radps": A * W**2 / R,
    "psi_rad": A * W / R,
    "x_m": A * W + VMAX**2 / R,  # x'' = v' cos(psi) - v^2/R sin(psi)
    "y_m": A * W + VMAX**2 / R,
}


def irregular_times(seed=7, n=400, t0=3.0, lo=0.010, hi=0.100):
    """Random steps of 10-100 ms (CAN and phone logs), starting at t0 (not zero: the reader shifts)."""
    rng = np.random.default_rng(seed)
    return t0 + np.concatenate([[0.0], np.cumsum(rng.uniform(lo, hi, n))])


def write_log(path, t):
    frame = pd.DataFrame({"t_s": t, **analytic(t)})
    if path.suffix == ".csv":
        frame.to_csv(path, index=False, float_format="%.17g")  # round-trips float64 exactly
    else:
        frame.to_parquet(path, index=False)
    return path


def run_cli(capsys, *args):
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


# ---- the analytic drive itself: sign conventions -------------------------------------------


def test_left_turn_signs_iso8855():
    t = np.linspace(0.0, 5.0, 6)
    d = analytic(t)
    assert np.all(d["a_y_mps2"] > 0) and np.all(d["yaw_rate_radps"] > 0)  # left: positive
    assert np.all(np.diff(d["psi_rad"]) > 0) and np.all(d["y_m"][1:] > 0)  # turning towards +y
    np.testing.assert_allclose(d["a_y_mps2"], d["v_mps"] * d["yaw_rate_radps"])  # a_y = v r on a circle


# ---- default: refuse, naming the option ----------------------------------------------------


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_irregular_log_refused_by_default(tmp_path, suffix):
    path = write_log(tmp_path / f"can{suffix}", irregular_times())
    with pytest.raises(wmds.InputFileError) as info:
        VehicleMotion.read(path)
    msg = str(info.value)
    assert "\n" not in msg
    for word in (str(path), "column t_s", "irregular", "resample_irregular=True", "--resample-irregular",
                 f"max_gap_s = {MAX_GAP_S:g} s"):
        assert word in msg, msg


# ---- resampling: the analytic values on the uniform grid -----------------------------------


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_irregular_log_resampled_matches_analytic(tmp_path, suffix):
    t_log = irregular_times()
    path = write_log(tmp_path / f"can{suffix}", t_log)
    h_max = float(np.diff(t_log).max())
    h_med = float(np.median(np.diff(t_log)))

    m = VehicleMotion.read(path, sample_rate_hz=None, resample_irregular=True)
    # the grid: uniform at the median step, from the first sample (shifted to zero) to the last
    assert m.t_s[0] == 0.0 and m.dt_s == pytest.approx(h_med, rel=1e-12)
    np.testing.assert_allclose(np.diff(m.t_s), h_med, rtol=1e-9)
    assert t_log[-1] - t_log[0] - h_med < m.t_s[-1] <= t_log[-1] - t_log[0]
    assert set(m.channel_names) == set(CURVATURE_BOUND)

    truth = analytic(m.t_s + t_log[0])
    for name, curv in CURVATURE_BOUND.items():
        # Linear interpolation between samples h apart is off by at most h^2/8 max|x''|; every
        # step is <= h_max (< 0.1 s). Bounds: v 3.9e-3 m/s, a_x 4.9e-3 m/s^2, a_y 4.7e-3 m/s^2,
        # r 2.0e-4 rad/s, psi 1.6e-4 rad, x, y 9.3e-3 m; observed 55-95 % of that (seeds 3, 7,
        # 11), so the bound is tight and the 1e-9 margin only covers rounding.
        bound = h_max**2 / 8 * curv
        err = np.abs(m[name] - truth[name]).max()
        assert err <= bound * (1 + 1e-9) + 1e-12, (name, err, bound)
        assert err > 0.05 * bound, (name, err, bound)  # really interpolated, not read off a formula
        # and it is exactly numpy's linear interpolation of the log onto the grid
        np.testing.assert_allclose(m[name], np.interp(m.t_s + t_log[0], t_log, analytic(t_log)[name]),
                                   rtol=0, atol=1e-12)

    # at the simulators' 1 kHz: the cubic spline up-sampling of that grid adds its own error,
    # (5/384) h_med^4 max|x''''| < 1e-6, and may amplify the linear one by its Lebesgue
    # constant (about 1.5 for cubic splines); 2 x the linear bound holds both.
    fast = VehicleMotion.read(path, sample_rate_hz=1000.0, resample_irregular=True)
    assert fast.sample_rate_hz == pytest.approx(1000.0)
    truth = analytic(fast.t_s + t_log[0])
    for name, curv in CURVATURE_BOUND.items():
        err = np.abs(fast[name] - truth[name]).max()
        assert err <= 2 * h_max**2 / 8 * curv, (name, err)


def test_csv_and_parquet_resample_alike(tmp_path):
    t_log = irregular_times(seed=3)
    a = VehicleMotion.read(write_log(tmp_path / "a.csv", t_log), sample_rate_hz=None, resample_irregular=True)
    b = VehicleMotion.read(write_log(tmp_path / "a.parquet", t_log), sample_rate_hz=None, resample_irregular=True)
    np.testing.assert_array_equal(a.t_s, b.t_s)
    for name in a.channel_names:
        np.testing.assert_array_equal(a[name], b[name])


def test_heading_unwrapped_before_interpolating(tmp_path):
    """A heading logged wrapped to (-pi, pi] must not be interpolated across the jump."""
    t_log = irregular_times(n=1500)  # about 83 s: 3.3 rad of heading, one wrap
    d = analytic(t_log)
    frame = pd.DataFrame({"t_s": t_log, **d})
    frame["psi_rad"] = np.angle(np.exp(1j * d["psi_rad"]))
    assert np.abs(np.diff(frame["psi_rad"])).max() > 6  # the file really wraps
    frame.to_parquet(tmp_path / "wrapped.parquet", index=False)
    m = VehicleMotion.read(tmp_path / "wrapped.parquet", sample_rate_hz=None, resample_irregular=True)
    truth = analytic(m.t_s + t_log[0])["psi_rad"]
    assert np.abs(m.psi_rad - truth).max() <= np.diff(t_log).max() ** 2 / 8 * CURVATURE_BOUND["psi_rad"] + 1e-12


# ---- the gap check -------------------------------------------------------------------------


def gappy_times(gap_s=0.5, at_index=150):
    t = irregular_times()
    t[at_index + 1:] += gap_s  # one step of (its own 10-100 ms +) gap_s
    return t


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_gap_above_the_limit_refused(tmp_path, suffix):
    t = gappy_times()
    path = write_log(tmp_path / f"gappy{suffix}", t)
    step = t[151] - t[150]
    with pytest.raises(wmds.InputFileError) as info:
        VehicleMotion.read(path, resample_irregular=True)
    msg = str(info.value)
    assert "\n" not in msg
    for word in (str(path), "column t_s", f"gap of {step:.6g} s", f"at t = {t[150]:.6g} s",
                 f"max_gap_s = {MAX_GAP_S:g} s", "--max-gap-s", "cut the log"):
        assert word in msg, msg
    # raising the limit (or no limit) reads it
    m = VehicleMotion.read(path, sample_rate_hz=None, resample_irregular=True, max_gap_s=1.0)
    assert m.duration_s == pytest.approx(t[-1] - t[0], abs=m.dt_s)
    VehicleMotion.read(path, sample_rate_hz=None, resample_irregular=True, max_gap_s=None)
    # a lower limit refuses the ordinary steps of the log, naming the first one over it
    with pytest.raises(wmds.InputFileError, match=r"longer than max_gap_s = 0\.05 s"):
        VehicleMotion.read(path, resample_irregular=True, max_gap_s=0.05)


def test_gap_counts_further_gaps(tmp_path):
    t = irregular_times()
    t[101:] += 0.3
    t[201:] += 0.4
    with pytest.raises(wmds.InputFileError, match=r"at t = .* s \(and 1 more\)"):
        VehicleMotion.read(write_log(tmp_path / "g.csv", t), resample_irregular=True)


@pytest.mark.parametrize("bad", [0.0, -0.1, float("nan"), float("inf"), "0.2"])
def test_bad_max_gap(tmp_path, bad):
    path = write_log(tmp_path / "u.csv", np.arange(11) * 0.1)
    with pytest.raises(wmds.ParameterError, match="max_gap_s"):
        VehicleMotion.read(path, resample_irregular=True, max_gap_s=bad)


def test_shared_function_per_channel_time_bases():
    """interpolate_to_grid, as read_mdf calls it: a time base per channel, the overlap, the
    fastest median step; the gap is named by that channel's label."""
    t_fast = np.arange(0.0, 10.0001, 0.01)
    t_slow = np.arange(0.5, 9.0001, 0.1)
    sig = {"v_mps": (t_fast, 2 * t_fast), "a_x_mps2": (t_slow, 3 * t_slow)}
    labels = {n: (f"time of channel {n}", f"channel {n}") for n in sig}
    t, ch = _filters.interpolate_to_grid(sig, labels=labels, source="x.mf4", max_gap_s=0.2, gap_hint="fix it.")
    assert t[0] == 0.5 and t[-1] <= 9.0 + 1e-9 and np.diff(t) == pytest.approx(0.01)
    np.testing.assert_allclose(ch["v_mps"], 2 * t, atol=1e-12)
    np.testing.assert_allclose(ch["a_x_mps2"], 3 * t, atol=1e-12)
    with pytest.raises(wmds.InputFileError, match=r"x\.mf4: time of channel a_x_mps2 has a gap of 0\.1 s .*fix it\."):
        _filters.interpolate_to_grid(sig, labels=labels, source="x.mf4", max_gap_s=0.05, gap_hint="fix it.")


# ---- uniform logs: read exactly as before ---------------------------------------------------


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
@pytest.mark.parametrize("jitter", [0.0, 0.004], ids=["exact", "logger-jitter"])
def test_regular_log_unchanged(tmp_path, suffix, jitter):
    rng = np.random.default_rng(1)
    t = 2.0 + np.arange(501) * 0.02
    t[1:-1] += jitter * 0.02 * rng.uniform(-1, 1, 499)  # within the 1 % a logger keeps
    path = write_log(tmp_path / f"regular{suffix}", t)
    table = pd.read_parquet(path) if suffix == ".parquet" else pd.read_csv(path)
    chans = {n: table[n].to_numpy() for n in CURVATURE_BOUND}
    chans["psi_rad"] = np.unwrap(chans["psi_rad"])
    tt = table["t_s"].to_numpy()
    for rate in (None, 1000.0):
        # before this change the reader did exactly this: shift, then resample_uniform
        if rate is None:
            want_t, want = tt - tt[0], chans
        else:
            want_t, want = _filters.resample_uniform(tt - tt[0], chans, rate)
        for flag in (False, True):
            m = VehicleMotion.read(path, sample_rate_hz=rate, resample_irregular=flag, max_gap_s=0.001)
            np.testing.assert_array_equal(m.t_s, want_t)
            for name in CURVATURE_BOUND:
                np.testing.assert_array_equal(m[name], want[name])


# ---- the CLI: every command that reads a drive has the two options, in the same words ------


DRIVE_COMMANDS = [("simulate",), ("energy",), ("scaling",), ("scenario", "stats")]


def test_cli_options_same_everywhere():
    import typer

    from wmds.cli import app

    root = typer.main.get_command(app)
    seen = {}
    for path in DRIVE_COMMANDS:
        cmd = root
        for word in path:
            cmd = cmd.commands[word]
        opts = {p.opts[0]: p for p in cmd.params if p.opts and p.opts[0].startswith("--")}
        assert "--resample-irregular" in opts and "--max-gap-s" in opts, path
        assert opts["--resample-irregular"].default is False
        assert opts["--max-gap-s"].default == MAX_GAP_S
        seen[path] = (opts["--resample-irregular"].help, opts["--max-gap-s"].help)
    assert len(set(seen.values())) == 1, seen


def test_cli_scenario_stats_irregular(capsys, tmp_path):
    path = write_log(tmp_path / "phone.csv", irregular_times())
    code, out, err = run_cli(capsys, "scenario", "stats", str(path), "--json")
    assert code == 1 and err.strip().startswith("error:") and "Traceback" not in err
    assert "--resample-irregular" in err
    code, out, err = run_cli(capsys, "scenario", "stats", str(path), "--resample-irregular", "--json")
    assert code == 0, err
    stats = json.loads(out)
    want = VehicleMotion.read(path, sample_rate_hz=None, resample_irregular=True)
    assert stats["duration_s"] == pytest.approx(want.duration_s)
    gappy = write_log(tmp_path / "gappy.csv", gappy_times())
    code, out, err = run_cli(capsys, "scenario", "stats", str(gappy), "--resample-irregular")
    assert code == 1 and "gap of" in err and "--max-gap-s" in err
    code, out, err = run_cli(capsys, "scenario", "stats", str(gappy), "--resample-irregular", "--max-gap-s", "1")
    assert code == 0, err


@pytest.mark.parametrize("command", [["simulate", "--out", "o"], ["energy"], ["scaling", "--scales", "1"]])
def test_cli_drive_commands_refuse_irregular_naming_the_option(capsys, tmp_path, monkeypatch, command):
    monkeypatch.chdir(tmp_path)
    path = write_log(tmp_path / "can.parquet", irregular_times())
    code, out, err = run_cli(capsys, *command, "--scenario", str(path))
    assert code == 1 and "--resample-irregular" in err and "Traceback" not in err, err
    gappy = write_log(tmp_path / "gappy.parquet", gappy_times())
    code, out, err = run_cli(capsys, *command, "--scenario", str(gappy), "--resample-irregular")
    assert code == 1 and "gap of" in err and "--max-gap-s" in err, err


def test_cli_simulate_irregular(capsys, tmp_path):
    path = write_log(tmp_path / "can.parquet", irregular_times(n=120))  # about 6.6 s
    code, out, err = run_cli(capsys, "simulate", "--scenario", str(path), "--resample-irregular",
                             "--out", str(tmp_path / "out"), "--json")
    assert code == 0, err
    summary = json.loads(out)
    assert summary["duration_s"] == pytest.approx(VehicleMotion.read(path, resample_irregular=True).duration_s)
