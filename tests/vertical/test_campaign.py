"""Step-over-a-bar campaign: bar geometry, trial synchronisation, averaging, identification of the
heave mode against the closed form, and ``wmds vertical identify``."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from wmds.cli import main
from wmds.design import load_design
from wmds.vertical import (
    Bar,
    BarSetup,
    VerticalParams,
    bar_campaign,
    envelope_line,
    simulate_bar_trials,
    synchronise_trials,
)

FS = 1000.0


@pytest.fixture(scope="module")
def params():
    return VerticalParams.from_design(load_design("morpheus-vd2019"))


def heave_closed_form(p):
    """omega_0 = sqrt(3 k / m), D = 3 d / (2 sqrt(3 k m)) with k = rho (2 c1 delta_s + c2)."""
    ds = (-p.c2_npm + math.sqrt(p.c2_npm ** 2 + 4 * p.c1_npm2 * p.mass_kg * p.g / 3)) / (2 * p.c1_npm2)
    k = p.rolling_factor * (2 * p.c1_npm2 * ds + p.c2_npm)
    return math.sqrt(3 * k / p.mass_kg) / (2 * math.pi), 3 * p.damping_nspm / (2 * math.sqrt(3 * k * p.mass_kg))


# ---- bar geometry ---------------------------------------------------------------------------


def test_bar_seen_through_a_rigid_rim():
    bar = Bar(height_m=0.03, width_m=0.03, rim_radius_m=0.15)
    run = math.sqrt(2 * 0.15 * 0.03 - 0.03 ** 2)  # where the rim first touches the bar's edge
    assert bar.extent_m == pytest.approx((-run, 0.03 + run), rel=1e-12)
    assert bar.height([0.0, 0.015, 0.03]) == pytest.approx([0.03] * 3)  # on top
    assert bar.height([-run - 1e-6, 0.03 + run + 1e-6]) == pytest.approx([0.0, 0.0])
    # on the edge, the wheel centre (at height rho + h) is rho from the corner (0, H)
    d = np.linspace(0.0, run, 7)
    h = bar.height(-d)
    assert np.allclose(d ** 2 + (0.15 + h - 0.03) ** 2, 0.15 ** 2, rtol=0, atol=1e-15)
    sharp = Bar(rim_radius_m=0.0)
    assert sharp.height([-1e-9, 0.0, 0.03, 0.03 + 1e-9]) == pytest.approx([0, 0.03, 0.03, 0])
    cos = Bar(shape="cosine", width_m=0.1)
    assert cos.height([0.0, 0.05, 0.1]) == pytest.approx([0.0, 0.03, 0.0], abs=1e-15)


def test_each_wheel_meets_the_bar_at_its_own_time(params):
    """With no floor and a bar of point contact, wheel i's height steps up at t_i = t_lead + (x_1 - x_i)/v:
    wheel 1 (on +x) first, wheels 2 and 3 together (R + r)/v later."""
    setup = BarSetup(bar=Bar(rim_radius_m=0.0, width_m=0.2), floor_roughness_m3=0.0)
    tr = simulate_bar_trials(params, 2.0, 1, setup=setup)
    x = np.asarray(params.wheel_positions_m)[:, 0]
    assert tr.bar_time_s == pytest.approx(0.5 + (x.max() - x) / 2.0, rel=1e-12)
    a = 2.3  # triangle side: R + r = a sqrt(3) / 2
    assert tr.bar_time_s[1] - tr.bar_time_s[0] == pytest.approx(a * math.sqrt(3) / 2 / 2.0, rel=1e-9)
    # heave acceleration is zero before wheel 1 arrives and jumps up (rho k h / m > 0) when it does
    k0 = int(tr.bar_time_s[0] * FS)
    assert np.all(tr.a_z_mps2[0, : k0 - 1] == 0.0)
    assert tr.a_z_mps2[0, k0 + 2] > 1.0


# ---- synchronisation ------------------------------------------------------------------------


def test_synchronise_aligns_shifted_copies_exactly():
    t = np.arange(800) / FS
    pulse = np.exp(-4.0 * t) * np.sin(2 * np.pi * 7.0 * t)  # unique largest peak
    kp = int(np.argmax(pulse))
    shifts = [0, 13, 250, 401]
    trials = [np.concatenate([np.zeros(s + 200), pulse, np.zeros(50 + s)]) for s in shifts]  # lengths differ
    aligned, peaks = synchronise_trials(trials, FS, pre_s=0.1, post_s=0.5)
    assert peaks.tolist() == [s + 200 + kp for s in shifts]
    assert aligned.shape == (4, 600)
    for row in aligned:
        assert np.array_equal(row, aligned[0])
    assert np.array_equal(aligned[0, 100:], pulse[kp:kp + 500])
    # another channel of the same trials is cut at the same instants
    other, _ = synchronise_trials([2 * x for x in trials], FS, pre_s=0.1, post_s=0.5, peaks=peaks)
    assert np.array_equal(other, 2 * aligned)
    with pytest.raises(Exception, match="trial 0"):
        synchronise_trials(trials, FS, pre_s=0.3, post_s=0.5)


# ---- identification -------------------------------------------------------------------------


def test_envelope_line_reads_viscous_damping_and_flags_coulomb():
    f0, t = 6.9, np.arange(1500) / FS
    w0 = 2 * np.pi * f0
    for d in (0.05, 0.10):
        x = np.exp(-d * w0 * t) * np.cos(w0 * math.sqrt(1 - d * d) * t)
        line = envelope_line(x, FS, f0)
        # 3 %: measured bias of the band-pass + smoothed-envelope line on exact sines is <= 1 %
        assert line.damping_ratio == pytest.approx(d, rel=0.03)
        assert line.decay_rate_upper_per_s == pytest.approx(line.decay_rate_lower_per_s, rel=0.15)
    # Coulomb friction: the envelope falls linearly, dA/dt = const, so -slope/A grows at small A
    x = np.maximum(1.0 - 1.2 * t, 0.0) * np.cos(w0 * t)
    line = envelope_line(x, FS, f0)
    assert line.decay_rate_lower_per_s > 1.5 * line.decay_rate_upper_per_s


def test_linear_campaign_recovers_heave_mode(params):
    """Exactly linear tyre (tangent at the static load): the averaged bar response has the closed-form
    heave frequency and damping ratio."""
    f0, zeta = heave_closed_form(params)
    assert f0 == pytest.approx(0.7 * 9.7, abs=0.005)  # sqrt(0.49) x the thesis's 9.7 Hz static frequency
    setup = BarSetup(floor="tracks")
    c = bar_campaign(params.linearised(), (2.0, 3.0), 12, seed=3, setup=setup)
    for s in c.speeds:
        # 2 %: the PSD peak of a decaying acceleration lies between omega_d = 0.995 omega_0 and
        # omega_0 / sqrt(1 - 2 D^2) = 1.010 omega_0; the parabolic refinement of the 1.5 s record and
        # the floor's residual add < 1 % (seen 0.5 %).
        assert s.heave.natural_frequency_hz == pytest.approx(f0, rel=0.02)
        # 10 %: the Hilbert method reads 0.96 of D = 0.1 on exact sines (band-pass), plus the residual
        assert s.heave.damping_ratio == pytest.approx(zeta, rel=0.10)
        assert s.heave.line.damping_ratio == pytest.approx(zeta, rel=0.15)
        assert s.heave.hilbert_r_squared > 0.95  # viscous damping: ln A is a straight line


def test_nonlinear_small_bar_recovers_rolling_frequency(params):
    """Nonlinear tyre, 2 mm bar on a very smooth floor (so the response is the bar's), speeds at
    which no tyre leaves the floor (a 3 mm bar lifts the wheels off at 3 m/s: contact ends where
    the geometric deflection, 4.2 mm static, ends): the amplitudes stay in the near-linear range,
    so the identified values are the linearised ones."""
    f0, zeta = heave_closed_form(params)
    setup = BarSetup(floor="tracks", bar=Bar(height_m=0.002), floor_roughness_m3=1e-10)
    c = bar_campaign(params, (1.0, 3.0), 6, seed=1, setup=setup)
    for s in c.speeds:
        assert s.contact_lost_share == 0.0
        # 2 % and 10 %, as the linear case (seen 0.4-0.7 % low and 0.97-1.05 of D over eight
        # seeds: the stiffening c1 over the small deflections hardly shows)
        assert s.heave.natural_frequency_hz == pytest.approx(f0, rel=0.02)
        assert s.heave.damping_ratio == pytest.approx(zeta, rel=0.10)
        # the static (not the rolling) stiffness would give 1/sqrt(0.49) = 1.43 times the frequency
        assert s.heave.natural_frequency_hz < 0.8 * f0 / math.sqrt(params.rolling_factor)


def test_averaging_residual_falls_as_inverse_sqrt_of_trials(params):
    """Linear model: trial = bar response + floor response (independent, zero mean). Averaging n
    trials leaves a residual with mean square sigma^2 / n."""
    lin = params.linearised()
    # smooth floor: the peak sync is then exact to the sample (checked), so only averaging is tested;
    # the model is linear, so the ratio below does not depend on the floor's scale
    setup = BarSetup(floor="tracks", floor_roughness_m3=1e-10)
    tr = simulate_bar_trials(lin, 2.0, 64, setup=setup, seed=7)
    ref = simulate_bar_trials(lin, 2.0, 1, setup=replace(setup, floor_roughness_m3=0.0))
    _, peaks = synchronise_trials(tr.a_z_mps2, FS)
    _, ref_peak = synchronise_trials(ref.a_z_mps2, FS)
    assert np.all(peaks == ref_peak[0])
    dev = tr.a_z_mps2 - ref.a_z_mps2[0]
    ms = {}
    for n in (1, 4, 16):
        groups = dev.reshape(64 // n, n, -1).mean(axis=1)
        ms[n] = float(np.mean(groups ** 2))
    # n * ms_n / ms_1 = 1 in expectation; the record (3.5 s of a broadband response) and 4-64 groups
    # give a scatter of about 15 % (seen 0.82-1.26 over ten seeds); without cancelling it would be n = 16
    assert 4 * ms[4] / ms[1] == pytest.approx(1.0, abs=0.4)
    assert 16 * ms[16] / ms[1] == pytest.approx(1.0, abs=0.5)


def test_sensor_point_and_noise(params):
    setup = BarSetup(floor="tracks", floor_roughness_m3=0.0)
    cog = simulate_bar_trials(params, 2.0, 1, setup=setup)
    off = simulate_bar_trials(params, 2.0, 1, setup=replace(setup, sensor_position_m=(0.5, -0.4)))
    # a body point (x, y) moves by z - x theta + y phi
    expect = cog.a_z_mps2 - 0.5 * cog.pitch_acc_radps2 - 0.4 * cog.roll_acc_radps2
    assert np.allclose(off.a_z_mps2, expect, rtol=0, atol=1e-9)
    noisy = simulate_bar_trials(params, 2.0, 1, setup=replace(setup, noise_mps2=0.05))
    # 5 %: the standard deviation of 4000 normal samples scatters by 1 / sqrt(2 n) = 1.1 %
    assert np.std(noisy.a_z_mps2 - cog.a_z_mps2) == pytest.approx(0.05, rel=0.05)


# ---- CLI ------------------------------------------------------------------------------------


def run_cli(capsys, *args):
    code = main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_cli_identify_bar_csv(capsys, tmp_path, params):
    # few trials: a smooth floor, so that the file path (not the averaging) is what is tested
    tr = simulate_bar_trials(params.linearised(), 3.0, 4, setup=BarSetup(floor="tracks", floor_roughness_m3=1e-8),
                             seed=2)
    lines = ["t_s,trial,a_z_mps2,pitch_acc_radps2"]
    for k in range(4):
        lines += [f"{t:.4f},{k},{a:.9g},{p:.9g}" for t, a, p in zip(tr.t_s, tr.a_z_mps2[k], tr.pitch_acc_radps2[k])]
    path = tmp_path / "bar.csv"
    path.write_text("\n".join(lines) + "\n")
    code, out, err = run_cli(capsys, "vertical", "identify", path, "--json")
    assert code == 0, err
    res = json.loads(out)
    f0, zeta = heave_closed_form(params)
    assert res["trials"] == 4 and res["sample_rate_hz"] == pytest.approx(1000.0, rel=1e-6)
    assert res["a_z_mps2"]["natural_frequency_hz"] == pytest.approx(f0, rel=0.02)  # as the linear campaign
    assert res["a_z_mps2"]["damping_ratio"] == pytest.approx(zeta, rel=0.10)
    assert "natural_frequency_hz" in res["pitch_acc_radps2"]


def test_cli_identify_static_and_virtual(capsys, tmp_path, params):
    d = np.linspace(0.0, 0.008, 9)
    c1, c2 = params.c1_npm2, params.c2_npm
    path = tmp_path / "static.csv"
    path.write_text("deflection_m,force_n\n" + "\n".join(f"{x:.6g},{c1 * x * x + c2 * x:.10g}" for x in d) + "\n")
    code, out, err = run_cli(capsys, "vertical", "identify", path, "--experiment", "static", "--load", 3000, "--json")
    assert code == 0, err
    res = json.loads(out)
    assert res["c1_npm2"] == pytest.approx(c1, rel=1e-6) and res["c2_npm"] == pytest.approx(c2, rel=1e-6)
    ds = (-c2 + math.sqrt(c2 * c2 + 4 * c1 * 3000)) / (2 * c1)
    assert res["linearised_stiffness_npm"] == pytest.approx(2 * c1 * ds + c2, rel=1e-6)
    code, out, err = run_cli(capsys, "vertical", "identify", "--virtual", "--speeds", "3", "--trials", 2,
                             "--floor", "tracks", "--json")
    assert code == 0, err
    res = json.loads(out)
    assert res["speeds"][0]["speed_mps"] == 3.0 and res["model_modes"][0]["name"] == "heave"


@pytest.mark.parametrize("content, words", [
    ("t_s,trial,force\n" + "".join(f"{i / 1000},0,1\n" for i in range(20)), ["missing column", "a_z_mps2"]),
    ("t_s,a_z_mps2\n" + "".join(f"{i / 1000 + (0.0005 if i == 7 else 0)},1\n" for i in range(20)),
     ["not uniform"]),
    ("t_s,a_z_mps2\n" + "".join(f"{i / 1000},{'x' if i == 5 else 1}\n" for i in range(20)), ["non-numeric"]),
])
def test_cli_identify_bad_files(capsys, tmp_path, content, words):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    code, out, err = run_cli(capsys, "vertical", "identify", path, "--json")
    assert code == 1 and "Traceback" not in err
    assert err.strip().startswith("error:")
    for w in words:
        assert w in err, err


def test_cli_identify_usage_errors(capsys, tmp_path):
    code, _, err = run_cli(capsys, "vertical", "identify")
    assert code == 1 and "--virtual" in err
    code, _, err = run_cli(capsys, "vertical", "identify", tmp_path / "x.csv", "--experiment", "sweep")
    assert code == 1 and "bar, static or psd" in err


def test_cli_identify_psd_without_time_column(capsys, tmp_path):
    """A free decay x = e^(-D w0 t) cos(w_d t) sampled at --sample-rate (no t_s column)."""
    f0, d = 8.0, 0.05
    t = np.arange(3000) / FS
    w0 = 2 * np.pi * f0
    x = np.exp(-d * w0 * t) * np.cos(w0 * math.sqrt(1 - d * d) * t)
    path = tmp_path / "decay.csv"
    path.write_text("a_z_mps2\n" + "\n".join(f"{v:.10g}" for v in x) + "\n")
    code, out, err = run_cli(capsys, "vertical", "identify", path, "--experiment", "psd", "--sample-rate", 1000,
                             "--json")
    assert code == 0, err
    res = json.loads(out)
    # 1 %: PSD peak of a D = 0.05 decay (between omega_d and omega_0 / sqrt(1 - 2 D^2), +-0.25 %) plus
    # the parabolic refinement on 0.33 Hz bins; 5 %: the Hilbert method reads 1.00 of D = 0.05
    assert res["natural_frequency_hz"] == pytest.approx(f0, rel=0.01)
    assert res["damping_ratio"] == pytest.approx(d, rel=0.05)
