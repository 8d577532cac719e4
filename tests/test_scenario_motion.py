"""VehicleMotion container, files, resampling and filters, statistics of a constructed motion."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import wmds
from wmds.scenario import VehicleMotion, read_mdf, scenario_stats


def sine_motion(fs, duration, comps, channel="a_x_mps2"):
    t = np.arange(int(round(duration * fs)) + 1) / fs
    sig = sum(amp * np.sin(2 * np.pi * f * t) for f, amp in comps)
    z = np.zeros(t.size)
    ch = {"v_mps": z + 5.0, "a_x_mps2": z, "a_y_mps2": z, "yaw_rate_radps": z}
    ch[channel] = sig
    return VehicleMotion(t_s=t, **ch)


def test_container_is_frozen_and_read_only():
    m = sine_motion(100.0, 1.0, [(1.0, 1.0)])
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.v_mps = m.v_mps
    with pytest.raises(ValueError):
        m.a_x_mps2[0] = 1.0
    assert m.dt_s == pytest.approx(0.01) and m.duration_s == pytest.approx(1.0)
    assert list(m.to_frame().columns) == ["t_s", "v_mps", "a_x_mps2", "a_y_mps2", "yaw_rate_radps"]
    with pytest.raises(wmds.ParameterError, match="x_m"):
        m.channel("x_m")
    s = m.slice(0.2, 0.5)
    assert s.t_s[0] == pytest.approx(0.2) and s.t_s[-1] == pytest.approx(0.5)
    with pytest.raises(wmds.ParameterError, match="samples"):
        VehicleMotion(t_s=[0, 1, 2], v_mps=[0, 1], a_x_mps2=[0, 0, 0], a_y_mps2=[0, 0, 0], yaw_rate_radps=[0, 0, 0])


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_round_trip(tmp_path, suffix):
    m = sine_motion(50.0, 2.0, [(1.3, 0.7)])
    m = VehicleMotion(t_s=m.t_s, v_mps=m.v_mps, a_x_mps2=m.a_x_mps2, a_y_mps2=-m.a_x_mps2,
                      yaw_rate_radps=m.a_x_mps2 / 5, x_m=np.cumsum(m.v_mps) * 0.02, psi_rad=m.t_s * 0.1)
    path = m.write(tmp_path / f"drive{suffix}")
    back = VehicleMotion.read(path, sample_rate_hz=None)
    assert back.channel_names == m.channel_names
    for name in m.channel_names:
        np.testing.assert_array_equal(back.channel(name), m.channel(name))
    assert not list(tmp_path.glob(".*part*"))  # atomic write leaves no temporary file


def test_downsampling_keeps_low_and_removes_high(tmp_path):
    # 2 kHz file: 5 Hz (kept) + 300 Hz (above the new Nyquist 100 Hz: must not alias)
    m = sine_motion(2000.0, 4.0, [(5.0, 1.0), (300.0, 0.5)])
    path = m.write(tmp_path / "fast.parquet")
    r = VehicleMotion.read(path, sample_rate_hz=200.0)
    assert r.sample_rate_hz == pytest.approx(200.0)
    want = np.sin(2 * np.pi * 5.0 * r.t_s)
    # Kaiser design: pass band ripple ~1e-3, stop band 60 dB (5e-4 of 0.5)
    np.testing.assert_allclose(r.a_x_mps2, want, atol=3e-3)


def test_upsampling_cubic(tmp_path):
    m = sine_motion(100.0, 3.0, [(2.0, 1.0)])
    r = m.resample(1000.0)
    inner = (r.t_s > 0.1) & (r.t_s < 2.9)
    # cubic spline error ~ (w h)^4 / 384 relative: (2 pi 2 / 100)^4 / 384 = 6e-7
    np.testing.assert_allclose(r.a_x_mps2[inner], np.sin(2 * np.pi * 2.0 * r.t_s[inner]), atol=1e-5)


def test_fir_cutoff(tmp_path):
    m = sine_motion(1000.0, 6.0, [(2.0, 1.0), (50.0, 1.0)])
    path = m.write(tmp_path / "meas.csv")
    r = VehicleMotion.read(path, sample_rate_hz=1000.0, cutoff_hz=10.0)
    inner = (r.t_s > 1.0) & (r.t_s < 5.0)
    np.testing.assert_allclose(r.a_x_mps2[inner], np.sin(2 * np.pi * 2.0 * r.t_s[inner]), atol=3e-3)
    # constant channels stay exact (unit DC gain, odd reflection at the ends)
    np.testing.assert_allclose(r.v_mps, 5.0, atol=1e-9)


def write(tmp_path, text, name="bad.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


HEADER = "t_s,v_mps,a_x_mps2,a_y_mps2,yaw_rate_radps\n"


@pytest.mark.parametrize(
    "text, match",
    [
        ("t_s,v_mps,a_x_mps2,a_y_mps2\n0,1,0,0\n0.1,1,0,0\n", "yaw_rate_radps"),
        (HEADER + "0,1,0,0,0\n0.2,1,0,0,0\n0.1,1,0,0,0\n", "increase"),
        (HEADER + "0,1,0,0,0\n0.1,nan,0,0,0\n0.2,1,0,0,0\n", "v_mps"),
        (HEADER + "0,1,0,0,0\n0.1,1,0,0,0,7\n0.2,1,0,0,0\n", "parse"),
    ],
    ids=["missing-channel", "non-monotonic", "nan", "ragged"],
)
def test_bad_files(tmp_path, text, match):
    with pytest.raises(wmds.InputFileError, match=match) as info:
        VehicleMotion.read(write(tmp_path, text), sample_rate_hz=None)
    assert "\n" not in str(info.value)


def test_mdf_needs_optional_extra(tmp_path):
    try:
        import asammdf  # noqa: F401
    except ImportError:
        cmap = {"v_mps": "v", "a_x_mps2": "ax", "a_y_mps2": "ay", "yaw_rate_radps": "r"}
        with pytest.raises(wmds.InputFileError, match=r"wmds\[mdf\]"):
            read_mdf(tmp_path / "x.mf4", cmap)
    else:  # pragma: no cover
        pytest.skip("asammdf installed")


def test_stats_of_constructed_motion():
    # 101 samples, 10 Hz: standing for 21 samples (t <= 2 s), then 5 m/s
    t = np.arange(101) * 0.1
    v = np.where(np.arange(101) <= 20, 0.0, 5.0)
    ax = np.arange(101) / 100.0  # 0, 0.01, ..., 1.0: quantile p sits exactly on sample 100 p
    z = np.zeros(101)
    m = VehicleMotion(t_s=t, v_mps=v, a_x_mps2=ax, a_y_mps2=z, yaw_rate_radps=z)
    s = scenario_stats(m)
    assert s["duration_s"] == pytest.approx(10.0)
    assert s["distance_m"] == pytest.approx(0.5 * 5.0 * 0.1 + 5.0 * 7.9)  # trapezoid by hand
    assert s["mean_speed_mps"] == pytest.approx(s["distance_m"] / 10.0)
    assert s["standstill_share"] == pytest.approx(21 / 101)
    assert s["standstill_periods"] == 1
    assert s["a_abs_q50_mps2"] == pytest.approx(0.5)
    assert s["a_abs_q90_mps2"] == pytest.approx(0.9)
    assert s["a_x_abs_q99_mps2"] == pytest.approx(0.99)
    assert s["a_abs_max_mps2"] == pytest.approx(1.0)
    assert s["a_y_abs_max_mps2"] == 0.0
    assert "counts" not in s  # no manoeuvre log
    assert sum(s["speed_histogram"]["share"]) == pytest.approx(1.0)
    import json

    json.dumps(s)
