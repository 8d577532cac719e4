"""The nonlinear vertical model with hexapod in the time domain against the linear frequency-domain
design, the tyre-sprung model, its own plain-Python reference, and its limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import welch

from wmds import ParameterError
from wmds.design import load_design
from wmds.hexapod import HexapodVerticalModel, design_control
from wmds.hexapod._sim_kernels import hexapod_vertical_run
from wmds.perception import weight
from wmds.vertical import VerticalModel

DESIGN = load_design("morpheus-vd2019")
FS = 1000.0


def _brownian(n, seed, step=1e-5):
    """A floor whose temporal displacement PSD is f^-2 (waviness 2): a random walk."""
    h = np.cumsum(np.random.default_rng(seed).normal(size=n) * step)
    return h - np.linspace(h[0], h[-1], n)


def _band_ratio(a, b, weighting):
    """sqrt of the ratio of weighted PSD integrals over 0.5-80 Hz (Welch)."""
    fa, pa = welch(weight(a, FS, weighting), FS, nperseg=16384)
    _, pb = welch(weight(b, FS, weighting), FS, nperseg=16384)
    band = (fa >= 0.5) & (fa <= 80.0)
    return math.sqrt(np.trapezoid(pa[band], fa[band]) / np.trapezoid(pb[band], fa[band]))


@pytest.fixture(scope="module")
def linear_runs():
    """600 s on a Brownian floor: heave (equal heights) and pitch (a tilting floor) excitation;
    linear tyres, no limits, input rate = sample rate (the linear design's assumptions)."""
    n = int(600 * FS)
    t = np.arange(n) / FS
    hz = _brownian(n, 1)
    th = _brownian(n, 2, step=1e-5)
    x = np.asarray(DESIGN.platform.wheel_positions_m())[:, 0]
    heave = {f"h{i + 1}_m": hz for i in range(3)}
    pitch = {f"h{i + 1}_m": -x[i] * th for i in range(3)}
    out = {}
    for control in ("none", "clc-ideal", "olc"):
        m = HexapodVerticalModel.from_design(DESIGN, control=control, linear=True, limits=False, input_rate_hz=FS)
        out[control, "heave"] = m.simulate(t, heave)
        if control != "olc":
            out[control, "pitch"] = m.simulate(t, pitch)
    return out


def test_time_domain_attenuation_equals_the_frequency_domain(linear_runs):
    """Lambda from a long linear time-domain run on a random floor equals the design's Lambda
    from the frequency domain within 3 % (Welch estimate over 36 segments: ~2 % scatter)."""
    des = design_control(DESIGN)
    none, clc = linear_runs["none", "heave"], linear_runs["clc-ideal", "heave"]
    lam_t = _band_ratio(clc["top_z_acc_mps2"], none["top_z_acc_mps2"], "Wk")
    assert lam_t == pytest.approx(des.clc.heave.relative_attenuation, rel=0.03)
    none, clc = linear_runs["none", "pitch"], linear_runs["clc-ideal", "pitch"]
    lam_t = _band_ratio(clc["top_pitch_acc_radps2"], none["top_pitch_acc_radps2"], "We")
    assert lam_t == pytest.approx(des.clc.pitch.relative_attenuation, rel=0.03)


def test_time_domain_olc_equals_the_frequency_domain(linear_runs):
    des = design_control(DESIGN)
    lam_t = _band_ratio(linear_runs["olc", "heave"]["top_z_acc_mps2"], linear_runs["none", "heave"]["top_z_acc_mps2"],
                        "Wk")
    assert lam_t == pytest.approx(des.olc.heave.relative_attenuation, rel=0.03)


def test_locked_hexapod_is_the_tyre_sprung_model():
    """Control "none": the hexapod holds its pose; the bottom plate moves exactly as the
    tyre-sprung model (same RK4), the top plate with it."""
    n = 3000
    t = np.arange(n) / FS
    h = {f"h{i}_m": 2e-3 * np.sin(2 * np.pi * (3 + i) * t) for i in (1, 2, 3)}
    hexa = HexapodVerticalModel.from_design(DESIGN, control="none").simulate(t, h)
    vert = VerticalModel.from_design(DESIGN).simulate(t, h)
    for c in ("z_m", "pitch_rad", "roll_rad", "z_acc_mps2", "f1_n"):
        np.testing.assert_array_equal(hexa[c], vert[c])
    np.testing.assert_allclose(hexa["top_z_acc_mps2"], vert["z_acc_mps2"], atol=1e-9)
    assert max(hexa.leg_stroke_max_m) < 1e-12


def test_kernel_equals_its_python_reference():
    """The compiled kernel against its own plain-Python execution (numba's ``py_func``)."""
    model = HexapodVerticalModel.from_design(DESIGN, control="clc-ideal")
    n = 150
    t = np.arange(n) / FS
    h = np.column_stack([3e-3 * np.sin(2 * np.pi * 7 * t + i) for i in range(3)])
    args = model._arrays(1 / FS)
    hp, base, top, bank, ca, cb, cc, cd = args
    outs = []
    for fn in (hexapod_vertical_run, hexapod_vertical_run.py_func):
        st = model.initial_state().writable()
        rows = np.empty((n, 21))
        fn(model.vertical.as_array(), hp, base, top, bank.ad, bank.bd, ca, cb, cc, cd, h, h, True, 1 / FS, st, rows)
        outs.append((rows, st))
    np.testing.assert_allclose(outs[0][0], outs[1][0], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(outs[0][1], outs[1][1], rtol=1e-10, atol=1e-12)


def test_hexapod_reaction_conserves_momentum():
    """Floor still, hexapod driven by OLC from an initial heave velocity of the platform: the
    tyre force is the only external force, so M z_B'' + m_T z_H'' = sum (F - F_s) holds at
    every sample (heave)."""
    model = HexapodVerticalModel.from_design(DESIGN, control="olc", linear=True, limits=False)
    st0 = model.initial_state().writable()
    st0[3] = 0.05  # z_rate of the bottom plate
    from wmds.hexapod import HexapodVerticalState

    n = 400
    t = np.arange(n) / FS
    r = model.simulate(t, {f"h{i}_m": np.zeros(n) for i in (1, 2, 3)}, HexapodVerticalState(st0))
    m = DESIGN.platform.mass_kg
    mt = DESIGN.hexapod.top_plate_mass_kg
    fs = m * 9.80665 / 3
    lhs = m * r["z_acc_mps2"] + mt * (r["top_z_acc_mps2"] - r["z_acc_mps2"])
    rhs = r["f1_n"] + r["f2_n"] + r["f3_n"] - 3 * fs
    np.testing.assert_allclose(lhs, rhs, atol=1e-6 * np.max(np.abs(rhs)))
    assert np.max(np.abs(r["hex_z_m"])) > 1e-4  # the hexapod did move


def test_limits_hold_on_a_rough_floor():
    n = 4000
    t = np.arange(n) / FS
    h = {f"h{i}_m": 0.2 * np.sin(2 * np.pi * 4 * t + i) for i in (1, 2, 3)}
    model = HexapodVerticalModel.from_design(DESIGN, control="olc")
    r = model.simulate(t, h)
    hx = DESIGN.hexapod
    assert max(r.leg_stroke_max_m) <= hx.stroke_m / 2 + 1e-12
    assert max(r.leg_velocity_max_mps) <= hx.velocity_max_mps * 1.01
    assert max(r.leg_stroke_max_m) > 0.1  # it did reach into the stops


def test_bad_arguments():
    with pytest.raises(ParameterError, match="control"):
        HexapodVerticalModel.from_design(DESIGN, control="lqr")
    model = HexapodVerticalModel.from_design(DESIGN, control="none", dead_time_s=0.0205)
    with pytest.raises(ParameterError, match="whole number"):
        model.simulate(np.arange(10) / FS, {f"h{i}_m": np.zeros(10) for i in (1, 2, 3)})
    with pytest.raises(ParameterError, match="h1_m"):
        model.simulate(np.arange(10) / FS, {})
