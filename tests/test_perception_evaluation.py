"""Vibration evaluation at the driver, the vibration-file reader, Weber ratio, direction deviation."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import wmds
from wmds.perception import (
    DIRECTION_WEIGHTINGS,
    PerceptionThresholds,
    VibrationEvaluation,
    direction_deviation,
    evaluate_vibration,
    load_vibration_file,
    weber_ratio,
    weighting_factor,
)

TO_DICT_KEYS = {
    "weighted_rms_mps2",
    "total_vibration_value_max_mps2",
    "total_vibration_value_mps2",
    "share_above_threshold",
    "threshold_mps2",
}


def sine(t, amplitude, f_hz):
    return amplitude * np.sin(2 * np.pi * f_hz * t)


# --------------------------------------------------------------------------------- evaluate


def test_direction_weightings_follow_iso2631():
    assert dict(DIRECTION_WEIGHTINGS) == {
        "x": "Wd", "y": "Wd", "z": "Wk", "roll": "We", "pitch": "We", "yaw": "We"
    }


def test_evaluate_sines_in_z_and_pitch():
    # z: 5 Hz, 0.05 m/s^2 on top of gravity; pitch: 1 Hz, 0.02 rad/s^2. Expected weighted
    # r.m.s. |W(f)| A / sqrt(2) (analog), total value with k_pitch = 0.40 m/rad.
    fs = 200.0
    t = np.arange(int(60 * fs)) / fs
    a_z, a_pitch = 0.05, 0.02
    ev = evaluate_vibration(t, {"z": 9.81 + sine(t, a_z, 5.0), "pitch": sine(t, a_pitch, 1.0)})
    wz = float(weighting_factor("Wk", 5.0)) * a_z / math.sqrt(2)
    wp = float(weighting_factor("We", 1.0)) * a_pitch / math.sqrt(2)
    # 5e-3: bilinear warp at f/fs = 0.025 is 2e-3; the start-up transient (< 1 s of 60 s) adds
    # less than 1e-3 to the overall r.m.s.
    assert ev.weighted_rms_mps2["z"] == pytest.approx(wz, rel=5e-3)
    assert ev.weighted_rms_mps2["pitch"] == pytest.approx(wp, rel=5e-3)
    a_v = math.hypot(wz, 0.40 * wp)
    assert ev.total_vibration_value_mps2 == pytest.approx(a_v, rel=5e-3)
    # 1-s window holds whole periods of both sines: the running value is constant once the
    # filters have settled (10 s), and equals the overall one.
    steady = ev.running_total_vibration_value_mps2[int(10 * fs):]
    np.testing.assert_allclose(steady, a_v, rtol=5e-3)
    assert ev.total_vibration_value_max_mps2 == pytest.approx(np.max(ev.running_total_vibration_value_mps2))
    assert ev.total_vibration_value_max_mps2 >= ev.total_vibration_value_mps2 * (1 - 1e-3)
    assert ev.threshold_mps2 == 0.015
    assert ev.share_above_threshold == pytest.approx(1.0, abs=2 / 60)  # all but the first second


def test_evaluate_fft_and_iir_agree_with_the_analog_value():
    # 100 Hz sampling. FFT: exact at every frequency for a periodic record (whole periods),
    # also at 30 Hz = 0.3 fs, beyond the IIR's verified band (fs/10). IIR at 4 Hz <= fs/10:
    # within its 5 % design margin.
    fs = 100.0
    t = np.arange(int(30 * fs)) / fs
    ch = {"x": sine(t, 0.1, 30.0), "z": sine(t, 0.1, 4.0)}
    fft = evaluate_vibration(t, ch, weighting_method="fft")
    iir = evaluate_vibration(t, ch)
    for d, name, f in (("x", "Wd", 30.0), ("z", "Wk", 4.0)):
        exact = float(weighting_factor(name, f)) * 0.1 / math.sqrt(2)
        assert fft.weighted_rms_mps2[d] == pytest.approx(exact, rel=1e-9)
    exact_z = float(weighting_factor("Wk", 4.0)) * 0.1 / math.sqrt(2)
    assert iir.weighted_rms_mps2["z"] == pytest.approx(exact_z, rel=0.05)
    with pytest.raises(wmds.ParameterError, match="weighting_method"):
        evaluate_vibration(t, ch, weighting_method="fir")


def test_share_above_threshold_of_a_half_on_record():
    # 20 s of vibration (running a_v 0.03 m/s^2, twice the threshold), then 20 s of nothing:
    # above the threshold from ~0.25 s (window a quarter full) to ~0.75 s after the stop
    # (window still a quarter full), i.e. 20.5 s of 40 s; +-0.5 s for filter settling.
    fs = 200.0
    t = np.arange(int(40 * fs)) / fs
    amplitude = 0.03 * math.sqrt(2) / float(weighting_factor("Wk", 8.0))
    a_z = np.where(t < 20.0, sine(t, amplitude, 8.0), 0.0)
    ev = evaluate_vibration(t, {"z": a_z})
    assert ev.share_above_threshold == pytest.approx(20.5 / 40.0, abs=0.5 / 40.0)
    strict = evaluate_vibration(t, {"z": a_z}, thresholds=PerceptionThresholds(vibration_total_mps2=0.5))
    assert strict.threshold_mps2 == 0.5 and strict.share_above_threshold == 0.0


def test_evaluation_is_frozen_and_json_ready():
    fs = 100.0
    t = np.arange(500) / fs
    ev = evaluate_vibration(t, {"x": sine(t, 0.1, 3.0), "roll": sine(t, 0.1, 2.0)}, tau_s=0.5,
                            running_method="exponential")
    assert isinstance(ev, VibrationEvaluation)
    d = ev.to_dict()
    assert set(d) == TO_DICT_KEYS
    assert set(d["weighted_rms_mps2"]) == {"x", "roll"}
    json.dumps(d)
    with pytest.raises(dataclasses.FrozenInstanceError):
        ev.threshold_mps2 = 1.0
    with pytest.raises(ValueError):
        ev.running_total_vibration_value_mps2[0] = 1.0  # read-only array
    assert ev.running_total_vibration_value_mps2.shape == t.shape


@pytest.mark.parametrize(
    ("t", "channels", "match"),
    [
        (np.arange(100) / 100.0, {}, "at least one"),
        (np.arange(100) / 100.0, {"heave": np.zeros(100)}, "unknown direction"),
        (np.arange(100) / 100.0, {"z": np.zeros(99)}, "99 samples but t_s has 100"),
        (np.arange(100) / 100.0, {"z": np.r_[np.zeros(50), np.nan, np.zeros(49)]}, "finite"),
        (np.r_[np.arange(50), np.arange(50, 100) * 1.5] / 100.0, {"z": np.zeros(100)}, "not uniform"),
        (np.r_[np.arange(50), np.arange(48, 98)] / 100.0, {"z": np.zeros(100)}, "increase strictly"),
        (np.r_[np.arange(99) / 100.0, np.nan], {"z": np.zeros(100)}, "finite"),
        (np.zeros((2, 50)), {"z": np.zeros(100)}, "1-D"),
        (np.arange(100) / 20.0, {"z": np.zeros(100)}, "too low"),  # 20 Hz for Wk
    ],
)
def test_evaluate_rejects_bad_input(t, channels, match):
    with pytest.raises(wmds.ParameterError, match=match):
        evaluate_vibration(t, channels)


def test_evaluate_rejects_wrong_thresholds_type():
    t = np.arange(200) / 100.0
    with pytest.raises(wmds.ParameterError, match="PerceptionThresholds"):
        evaluate_vibration(t, {"x": np.zeros(200)}, thresholds={"vibration_total_mps2": 0.01})


# ----------------------------------------------------------------------------------- reader


def write_csv(path, columns: dict[str, np.ndarray]):
    pd.DataFrame(columns).to_csv(path, index=False)
    return path


def test_reader_csv_with_rates_differentiates(tmp_path):
    fs, f, rate_amp = 200.0, 1.0, 0.1
    t = np.arange(400) / fs
    w = 2 * np.pi * f
    path = write_csv(tmp_path / "drive.csv", {
        "t_s": t,
        "a_z_mps2": sine(t, 0.2, 4.0),
        "pitch_rate_radps": rate_amp * np.sin(w * t),
        "comment_col": np.ones_like(t),
    })
    t_read, ch = load_vibration_file(path)
    np.testing.assert_allclose(t_read, t, rtol=1e-12)
    assert list(ch) == ["z", "pitch"]
    np.testing.assert_allclose(ch["z"], sine(t, 0.2, 4.0), atol=1e-12)
    # d/dt (B sin wt) = B w cos wt; central differences err by (w dt)^2/6 = 1.6e-4 relative,
    # the one-sided ends by (w dt)^2/3: allow 1e-3 of the amplitude B w.
    np.testing.assert_allclose(ch["pitch"], rate_amp * w * np.cos(w * t), atol=1e-3 * rate_amp * w)
    ev = evaluate_vibration(t_read, ch)
    assert set(ev.weighted_rms_mps2) == {"z", "pitch"}


def test_reader_parquet_with_accelerations_preferred_over_rates(tmp_path):
    t = np.arange(300) / 100.0
    frame = pd.DataFrame({
        "t_s": t,
        "roll_acc_radps2": np.cos(t),
        "roll_rate_radps": 100 * np.ones_like(t),  # ignored: the acceleration is given
        "a_x_mps2": np.sin(t),
        "a_y_mps2": np.zeros_like(t),
        "yaw_acc_radps2": 0.5 * np.ones_like(t),
    })
    path = tmp_path / "drive.parquet"
    frame.to_parquet(path)
    _, ch = load_vibration_file(path)
    assert list(ch) == ["x", "y", "roll", "yaw"]
    np.testing.assert_array_equal(ch["roll"], np.cos(t))


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ("a_z_mps2\n0.1\n0.2\n0.3\n", "missing column"),
        ("t_s,speed_mps\n0,1\n0.01,1\n0.02,1\n", "at least one of"),
        ("t_s,a_z_mps2\n0,0.1\n0.01,\n0.02,0.3\n", "missing or non-finite"),
        ("t_s,a_z_mps2\n0,0.1\n0.02,0.2\n0.01,0.3\n", "increase strictly"),
        ("t_s,a_z_mps2\n0,0.1\n0.01,0.2,7\n0.02,0.3\n", "cannot parse"),
        ("t_s,a_z_mps2\n0,0.1\n0.01,abc\n0.02,0.3\n", "non-numeric"),
        ("t_s,a_z_mps2\n0,0.1\n0.01,0.2\n", "at least 3"),
        ("", "empty"),
    ],
)
def test_reader_bad_csv_files(tmp_path, content, match):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(wmds.InputFileError, match=match) as info:
        load_vibration_file(path)
    assert "\n" not in str(info.value)


def test_reader_unreadable_files(tmp_path):
    with pytest.raises(wmds.InputFileError, match="not found"):
        load_vibration_file(tmp_path / "missing.csv")
    (tmp_path / "x.txt").write_text("t_s\n")
    with pytest.raises(wmds.InputFileError, match="unknown file type"):
        load_vibration_file(tmp_path / "x.txt")
    (tmp_path / "junk.parquet").write_bytes(b"\x00\x01not parquet")
    with pytest.raises(wmds.InputFileError, match="cannot read"):
        load_vibration_file(tmp_path / "junk.parquet")


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    n=st.integers(min_value=3, max_value=60),
    dt=st.floats(min_value=1e-3, max_value=0.1),
    t0=st.floats(min_value=-100.0, max_value=100.0),
    cols=st.sets(st.sampled_from(["a_x_mps2", "a_y_mps2", "a_z_mps2", "yaw_acc_radps2"]), min_size=1),
    seed=st.integers(0, 2**31),
)
def test_reader_roundtrip_property(tmp_path, n, dt, t0, cols, seed):
    rng = np.random.default_rng(seed)
    t = t0 + dt * np.arange(n)
    data = {"t_s": t, **{c: rng.normal(scale=10.0, size=n) for c in sorted(cols)}}
    path = tmp_path / "p.csv"
    pd.DataFrame(data).to_csv(path, index=False, float_format="%.17g")
    t_read, ch = load_vibration_file(path)
    np.testing.assert_array_equal(t_read, t)
    names = {"a_x_mps2": "x", "a_y_mps2": "y", "a_z_mps2": "z", "yaw_acc_radps2": "yaw"}
    assert set(ch) == {names[c] for c in cols}
    for c in cols:
        np.testing.assert_array_equal(ch[names[c]], data[c])


# ---------------------------------------------------------------------------- Weber, angle


def test_weber_ratio_scalars():
    # W = |dA| / (k |a_ref| + a_th), k = 0.1, a_th = 0.17 m/s^2
    assert weber_ratio(1.1, 1.0) == pytest.approx(0.1 / (0.1 + 0.17), rel=1e-14)
    # zero reference: just noticeable exactly at the absolute threshold
    assert weber_ratio(0.17, 0.0) == pytest.approx(1.0, rel=1e-14)
    assert weber_ratio(-0.17, 0.0) == pytest.approx(1.0, rel=1e-14)
    # large reference: Weber's law, dA = k a_ref + a_th gives 1
    ref = np.array([2.0, 5.0, -8.0])
    perceived = ref + np.sign(ref) * (0.1 * np.abs(ref) + 0.17)
    np.testing.assert_allclose(weber_ratio(perceived, ref), 1.0, rtol=1e-14)
    assert weber_ratio(3.0, 2.0, weber_coefficient=0.2, absolute_threshold_mps2=0.1) == pytest.approx(1 / 0.5)


def test_weber_ratio_vectors():
    # reference (3, 4) m/s^2, |a_ref| = 5; perpendicular deviation of length k*5 + a_th = 0.67
    ref = np.array([3.0, 4.0])
    perp = np.array([-0.8, 0.6])
    assert weber_ratio(ref + 0.67 * perp, ref, vectors=True) == pytest.approx(1.0, rel=1e-14)
    many_ref = np.tile(ref, (4, 1))
    many = many_ref + np.outer([0.0, 0.335, 0.67, 1.34], perp)
    np.testing.assert_allclose(weber_ratio(many, many_ref, vectors=True), [0.0, 0.5, 1.0, 2.0], rtol=1e-12)
    with pytest.raises(wmds.ParameterError, match="length 2"):
        weber_ratio(np.zeros((4, 3)), np.zeros((4, 3)), vectors=True)
    with pytest.raises(wmds.ParameterError, match="absolute_threshold"):
        weber_ratio(1.0, 1.0, absolute_threshold_mps2=0.0)


def test_direction_deviation():
    assert direction_deviation([1.0, 0.0], [0.0, 2.0]) == pytest.approx(math.pi / 2, rel=1e-15)
    assert direction_deviation([1.0, 0.0], [-3.0, 0.0]) == pytest.approx(math.pi, rel=1e-15)
    assert direction_deviation([1.0, 1.0], [2.0, 2.0]) == pytest.approx(0.0, abs=1e-15)
    # a vector rotated by the 6 deg direction JND, at any magnitude and base angle
    base = np.linspace(-np.pi, np.pi, 7)
    ref = np.stack([np.cos(base), np.sin(base)], axis=-1) * 2.0
    rot = np.stack([np.cos(base + math.radians(6)), np.sin(base + math.radians(6))], axis=-1) * 0.3
    np.testing.assert_allclose(direction_deviation(rot, ref), math.radians(6), rtol=1e-12)
    out = direction_deviation(np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 0.0], [0.0, 0.0]]))
    assert np.all(np.isnan(out))
    with pytest.raises(wmds.ParameterError, match="length 2"):
        direction_deviation([1.0, 2.0, 3.0], [1.0, 0.0, 0.0])
