"""Scaling study: power-law regression, the acceleration exponent of the ideal MCA, resuming,
argument checks and the CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import stats

from wmds._errors import ParameterError
from wmds.cli import main
from wmds.cueing import IdealMcaParams
from wmds.design import load_design
from wmds.scenario import VehicleMotion, lateral_step
from wmds.studies import power_law_fit, scaling_study
from wmds.studies import _scaling

G = 9.80665


def _pulse(amplitude, *, start_s=0.5, width_s=1.0, duration_s=3.0, dt=1e-3):
    """Longitudinal sin^2 acceleration pulse of the virtual car (wheels already aligned)."""
    t = np.arange(0.0, duration_s + dt / 2, dt)
    a = np.where((t >= start_s) & (t <= start_s + width_s),
                 amplitude * np.sin(np.pi * (t - start_s) / width_s) ** 2, 0.0)
    zero = np.zeros_like(t)
    return VehicleMotion(t_s=t, v_mps=np.cumsum(a) * dt, a_x_mps2=a, a_y_mps2=zero, yaw_rate_radps=zero)


# ---- regression ----------------------------------------------------------------------------


def test_power_law_fit_recovers_a_known_exponent_exactly():
    s = np.array([0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    q1 = {"a": 0.5, "b": 2.0, "c": 8.0}  # drives at different levels share the exponent
    p = 1.37
    rows = [(si, q * si ** p, d) for d, q in q1.items() for si in s]
    fit = power_law_fit(*zip(*rows))
    # exact data: only rounding error remains
    assert fit.slope == pytest.approx(p, abs=1e-12)
    assert fit.ci95_high - fit.ci95_low < 1e-9
    assert fit.at_s1 == pytest.approx((0.5 * 2.0 * 8.0) ** (1 / 3), rel=1e-12)  # geometric mean
    assert (fit.points, fit.drives) == (18, 3)


def test_power_law_fit_single_drive_matches_scipy_linregress():
    rng = np.random.default_rng(3)
    s = np.linspace(0.4, 1.2, 9)
    q = 2.5 * s ** 0.8 * np.exp(rng.normal(0.0, 0.05, s.size))
    fit = power_law_fit(s, q)
    ref = stats.linregress(np.log(s), np.log(q))
    half = stats.t.ppf(0.975, s.size - 2) * ref.stderr
    assert fit.slope == pytest.approx(ref.slope, rel=1e-12)
    assert fit.ci95_low == pytest.approx(ref.slope - half, rel=1e-12)
    assert fit.ci95_high == pytest.approx(ref.slope + half, rel=1e-12)
    assert fit.at_s1 == pytest.approx(math.exp(ref.intercept), rel=1e-12)
    assert fit.ci95_low < 0.8 < fit.ci95_high


def test_power_law_fit_degenerate_inputs():
    one_scale = power_law_fit([0.7, 0.7], [1.0, 2.0], ["a", "b"])
    assert one_scale.slope is None and one_scale.ci95_low is None
    two_points = power_law_fit([0.5, 1.0], [1.0, 2.0])  # exact line, no degree of freedom left
    assert two_points.slope == pytest.approx(1.0) and two_points.ci95_low is None
    with_zero = power_law_fit([0.5, 0.8, 1.0], [0.0, 0.8 ** 2, 1.0])  # ln 0 left out
    assert with_zero.points == 2 and with_zero.slope == pytest.approx(2.0)


# ---- physics: the ideal MCA scales the acceleration by s -----------------------------------


def test_acceleration_maximum_scales_with_s_for_a_short_pulse():
    design = load_design("morpheus")
    amplitude, start, width = 4.0, 0.5, 0.6
    scales = np.array([0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    res = scaling_study(design, scales=scales, motions={"pulse": _pulse(amplitude, start_s=start, width_s=width)},
                        record_every=1)
    # The translational cue is a_tr = s a - g sin(theta) - washout. Before the pulse nothing moves,
    # so tilt, tilt rate and washout start at zero. Up to the pulse's peak (t_p - t_0 = width/2)
    # the tilt is bounded by the tilt-acceleration limit, theta <= th_acc (t_p - t_0)^2 / 2, and the
    # washout by its jerk limit, j (t_p - t_0); both bounds do not depend on s. Tilt and washout only
    # reduce the cue; after the pulse the cue is -g sin(theta), and the tilt never exceeds the
    # low-passed demand, below s A (1 - exp(-width/T)) < s A / 2 for T >= 0.9 s. So
    #   s A - c <= max|a_tr| <= s A,   c = g sin(th_acc (width/2)^2 / 2) + j width/2  (~0.08 m/s^2)
    # (exact tilted-head form vs. this small-angle form: relative error ~theta^2/2 < 1e-4).
    rise = width / 2
    c = G * math.sin(design.perception.tilt_acceleration_radps2 * rise ** 2 / 2) + IdealMcaParams().washout_jerk_max_mps3 * rise
    # ln Q_i = ln(s_i A) + e_i with ln(1 - c/(s_i A)) <= e_i <= 0; the least-squares slope is
    # 1 + sum w_i e_i (w_i = centred ln s_i / sum of squares): bound it by the worst e_i per sign.
    x = np.log(scales) - np.log(scales).mean()
    w = x / (x @ x)
    e_low = np.log(1 - c / (scales * amplitude))
    lo, hi = 1 + np.sum(np.where(w > 0, w * e_low, 0)), 1 + np.sum(np.where(w < 0, w * e_low, 0))
    assert 0.95 < lo < 1 < hi < 1.07  # the bound itself is tight enough to mean "slope ~ 1"
    cmd = res.command_slopes["accel_max"].slope
    assert lo <= cmd <= hi
    for j, s in enumerate(scales):
        assert s * amplitude - c <= res.cmd_accel_max_mps2.median[j] <= s * amplitude + 1e-9
    # The platform is a closed loop following the command; its linear part scales with s and cancels
    # in the slope. 0.02 covers what is not proportional (tyre and steering non-linearity at a friction
    # use up to about 0.5), a few per cent of the peak in each direction.
    plat = res.slopes["accel_max"].slope
    assert lo - 0.02 <= plat <= hi + 0.02


# ---- resuming ------------------------------------------------------------------------------


@pytest.mark.slow
def test_resume_from_out_dir_reuses_finished_points(tmp_path, monkeypatch):
    calls = []
    real = _scaling._run_point

    def counting(design, motion, scale, record_every, energy):
        calls.append(scale)
        return real(design, motion, scale, record_every, energy)

    monkeypatch.setattr(_scaling, "_run_point", counting)
    design = load_design("morpheus")
    motions = {"step": lateral_step(1.0, 0.5, duration_s=2.0)}
    first = scaling_study(design, scales=(0.5, 1.0), motions=motions, out_dir=tmp_path)
    assert calls == [0.5, 1.0] and (first.points_computed, first.points_reused) == (2, 0)
    assert {p.name for p in (tmp_path / "points").iterdir()} == {"step__s0.5000.json", "step__s1.0000.json"}
    # the study writes its numbers; the figure (scaling.png) is drawn by the caller, e.g. the CLI
    assert (tmp_path / "scaling.json").is_file() and (tmp_path / "scaling.csv").is_file()
    assert not (tmp_path / "scaling.png").exists()

    again = scaling_study(design, scales=(0.5, 1.0), motions=motions, out_dir=tmp_path)
    assert calls == [0.5, 1.0] and (again.points_computed, again.points_reused) == (0, 2)
    assert again.accel_max_mps2 == first.accel_max_mps2

    more = scaling_study(design, scales=(0.5, 0.7, 1.0), motions=motions, out_dir=tmp_path)
    assert calls[2:] == [0.7] and more.points_reused == 2

    # a changed drive under the same name is simulated again, not mixed with the old result
    changed = {"step": lateral_step(2.0, 0.5, duration_s=2.0)}
    scaling_study(design, scales=(0.5,), motions=changed, out_dir=tmp_path)
    assert calls[3:] == [0.5]


def test_interrupted_study_keeps_finished_points(tmp_path, monkeypatch):
    design = load_design("morpheus")
    motions = {"step": lateral_step(1.0, 0.5, duration_s=2.0)}

    def stop_after_first(done, total, label):
        if done == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        scaling_study(design, scales=(0.5, 1.0), motions=motions, out_dir=tmp_path, progress=stop_after_first)
    assert [p.name for p in (tmp_path / "points").iterdir()] == ["step__s0.5000.json"]
    res = scaling_study(design, scales=(0.5, 1.0), motions=motions, out_dir=tmp_path)
    assert (res.points_computed, res.points_reused) == (1, 1)


# ---- arguments -----------------------------------------------------------------------------


@pytest.mark.parametrize("kwargs, words", [
    ({"scales": ()}, "at least one"),
    ({"scales": (0.0, 1.0)}, "(0, 2]"),
    ({"scales": (0.5, 2.5)}, "(0, 2]"),
    ({"scales": (0.5, float("nan"))}, "(0, 2]"),
    ({"scales": (0.5, 0.5)}, "only once"),
    ({"scales": ("a",)}, "numbers"),
    ({"minutes": 0.0}, "minutes"),
    ({"seeds": 0}, "seeds"),
    ({"seeds": [1, 1]}, "only once"),
    ({"motions": {"x": 3}}, "VehicleMotion"),
    ({"motions": []}, "at least one"),
    ({"record_every": 0}, "record_every"),
])
def test_arguments_are_checked(kwargs, words):
    with pytest.raises(ParameterError) as info:
        scaling_study("morpheus", **kwargs)
    assert words in str(info.value)


# ---- CLI -----------------------------------------------------------------------------------


def _cli(capsys, *args):
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_cli_json_keys_and_files(tmp_path, capsys):
    scen = tmp_path / "pulse.csv"
    _pulse(2.0, duration_s=2.0).write(scen)
    code, out, err = _cli(capsys, "scaling", "--scenario", str(scen), "--scales", "0.5,0.75,1.0",
                          "--out", str(tmp_path / "out"), "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["scales"] == [0.5, 0.75, 1.0] and data["drives"] == ["pulse"]
    assert set(data["slopes"]) == {"accel_max", "accel_q90", "accel_mean", "speed_max", "speed_q90", "speed_mean"}
    for fit in data["slopes"].values():
        assert {"slope", "ci95_low", "ci95_high"} <= set(fit)
    for key in ("accel_max_mps2", "accel_q90_mps2", "accel_mean_mps2", "speed_max_mps", "speed_q90_mps",
                "speed_mean_mps"):
        assert len(data[key]["median"]) == len(data[key]["mean"]) == 3
        assert len(data[key]["per_drive"]["pulse"]) == 3
    if data["power"] is None:  # wmds.powertrain missing: said so, no numbers
        assert "powertrain" in data["power_note"]
    else:
        assert set(data["power"]["slopes"]) == {"peak_power", "energy_per_hour"}
        assert len(data["power"]["peak_power_w"]["median"]) == len(data["power"]["energy_per_hour_kwh"]["mean"]) == 3
    for name in ("scaling.json", "scaling.csv", "scaling.png"):
        assert (tmp_path / "out" / name).stat().st_size > 0
    header = (tmp_path / "out" / "scaling.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["drive", "scale"] and "accel_max_mps2" in header


def test_cli_urban_text_output(capsys):
    code, out, err = _cli(capsys, "scaling", "--minutes", "0.5", "--seeds", "1", "--scales", "0.5,1")
    assert code == 0, err
    assert "accel_max" in out
    # not a terminal: progress as log lines on stderr, never on stdout (issue 16)
    assert "scaling study: done" in err and "urban-seed0" not in out


@pytest.mark.parametrize("args, words", [
    (["--scales", "0.5,x"], "not a number"),
    (["--scales", "0,1"], "outside (0, 2]"),
    (["--scales", "0.5,3"], "outside (0, 2]"),
    (["--scales", ","], "comma-separated"),
    (["--scales", "0.5,0.5"], "only once"),
    (["--minutes", "0"], "--minutes"),
    (["--seeds", "0"], "--seeds"),
])
def test_cli_bad_arguments(capsys, args, words):
    code, out, err = _cli(capsys, "scaling", *args, "--json")
    assert code == 1 and "Traceback" not in err
    assert err.strip().startswith("error:") and words in err, err


def test_without_powertrain_the_power_part_is_left_out(monkeypatch):
    monkeypatch.setattr(_scaling, "_evaluate_energy", lambda: None)
    res = scaling_study("morpheus", scales=(0.5, 1.0), motions=[lateral_step(1.0, 0.5, duration_s=2.0)])
    assert res.power is None and "not available" in res.power_note
    assert res.drives == ("drive0",) and res.slopes["accel_q90"].slope is not None


# ---- typed result --------------------------------------------------------------------------

# the top-level keys of `wmds scaling --json` before the result became a dataclass
SCALING_KEYS = {"design", "scales", "drives", "accel_max_mps2", "accel_q90_mps2", "accel_mean_mps2", "speed_max_mps",
                "speed_q90_mps", "speed_mean_mps", "cmd_accel_max_mps2", "cmd_accel_q90_mps2", "cmd_accel_mean_mps2",
                "tracking_rms_mps2", "max_distance_from_origin_m", "max_friction_utilisation", "slopes",
                "command_slopes", "power", "points_computed", "points_reused", "record_rate_hz", "elapsed_s"}


def test_result_has_the_json_keys(monkeypatch):
    assert set(power_law_fit([0.5, 0.7, 1.0], [1.0, 1.4, 2.0]).to_dict()) == {
        "slope", "ci95_low", "ci95_high", "at_s1", "points", "drives"}
    motions = [lateral_step(1.0, 0.5, duration_s=2.0)]
    out = scaling_study("morpheus", scales=(0.5, 1.0), motions=motions).to_dict()
    assert set(out) == SCALING_KEYS
    assert set(out["accel_max_mps2"]) == {"median", "mean", "per_drive"}
    assert set(out["slopes"]["accel_max"]) == {"slope", "ci95_low", "ci95_high", "points", "drives", "at_s1_mps2"}
    assert set(out["slopes"]["speed_max"]) == {"slope", "ci95_low", "ci95_high", "points", "drives", "at_s1_mps"}
    assert set(out["power"]) == {"peak_power_w", "energy_per_hour_kwh", "slopes"}
    assert "at_s1_w" in out["power"]["slopes"]["peak_power"]
    json.dumps(out, allow_nan=False)
    monkeypatch.setattr(_scaling, "_evaluate_energy", lambda: None)
    bare = scaling_study("morpheus", scales=(0.5, 1.0), motions=motions).to_dict()
    assert set(bare) == SCALING_KEYS | {"power_note"} and bare["power"] is None
