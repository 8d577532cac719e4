"""The vertical model with hexapod on pneumatic tyres (rigid rings) and its controller with the
second zero off the origin: the belt plant against the tyre-sprung model's modes and analytic
limits, the design's choices, and the time domain against the frequency domain."""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.signal import csd, welch

from wmds import ParameterError
from wmds.design import load_design
from wmds.hexapod import (
    ActuatorLoop,
    ControlSettings,
    HexapodPlant,
    HexapodVerticalModel,
    LeadCompensator,
    design_control,
    design_gain,
    resolve_tire,
    robustness,
)
from wmds.hexapod._control import clc_loop_response
from wmds.vertical import VerticalParams, modes

sys.path.insert(0, str(Path(__file__).parent))
from test_simulate import FS, _band_ratio, _brownian  # noqa: E402

DESIGN = load_design("morpheus-vd2019")


@pytest.fixture(scope="module")
def vp():
    return VerticalParams.from_design(DESIGN, "pneumatic")


@pytest.fixture(scope="module")
def plant(vp):
    return HexapodPlant.from_design(DESIGN, vp)


@pytest.fixture(scope="module")
def ideal():
    return design_control(DESIGN, tire="pneumatic", variant="ideal")


def test_locked_plant_poles_are_the_ring_model_modes(vp, plant):
    """With the hexapod locked the plant of each DoF is the body on its rings: the DB poles are
    the tyre-sprung model's body mode and belt mode of that DoF (frequency and damping), from an
    independent route (the 12-state model's eigenvalues)."""
    by_name = {m.name: m for m in modes(vp)}
    for dof in ("heave", "pitch", "roll"):
        p = plant.dof(dof)
        assert p.has_belt
        assert p.pole_radps / (2 * math.pi) == pytest.approx(by_name[dof].frequency_hz, rel=1e-7)
        assert p.pole_damping == pytest.approx(by_name[dof].damping_ratio, rel=1e-6)
        poles = p.db().poles()
        belt = poles[np.argmax(np.abs(poles))]
        assert abs(belt) / (2 * math.pi) == pytest.approx(by_name[f"belt {dof}"].frequency_hz, rel=1e-6)
        assert -belt.real / abs(belt) == pytest.approx(by_name[f"belt {dof}"].damping_ratio, rel=1e-5)


def test_ring_plant_limits(plant):
    """DB(0) = MRB(0) = 1; the static generalised stiffness is the series of sidewalls and residual
    spring (heave: 3 times the unit's, which equals the tyres' vertical stiffness); MRB(inf) =
    m_B / M; Z_B / Z_H + 1 = MRB."""
    p = plant.heave
    s0 = np.array([2j * np.pi * 1e-7])
    assert abs(p.db_response(s0)[0] - 1.0) < 1e-9
    assert abs(p.mrb_response(s0)[0] - 1.0) < 1e-9
    assert p.mrb_response(np.array([2j * np.pi * 1e6]))[0].real == pytest.approx(p.base_inertia / p.total_inertia,
                                                                              rel=1e-6)
    s = 2j * np.pi * np.logspace(-1, 2.5, 60)
    assert np.allclose(p.mrb_base_response(s) + 1.0, p.mrb_response(s), atol=1e-10)
    vp = plant.vertical
    assert p.static_stiffness == pytest.approx(3.0 * vp.rolling_stiffness_npm, rel=1e-12)
    # quasi-statically the body rides on the static stiffness: DB's pole ~ sqrt(C_static / M)
    assert p.pole_radps == pytest.approx(math.sqrt(p.static_stiffness / p.total_inertia), rel=0.03)


def test_massless_stiff_belt_tends_to_the_solid_plant(plant):
    """A belt of vanishing mass on a very stiff residual spring leaves the sidewalls alone: the
    responses approach those of the solid-tyre plant with the sidewall's stiffness and damping."""
    p = plant.heave
    thin = replace(p, belt_inertia=1e-9, residual_stiffness=p.stiffness * 1e7, residual_damping=0.0)
    solid = replace(p, belt_inertia=0.0, residual_stiffness=0.0, residual_damping=0.0)
    s = 2j * np.pi * np.logspace(-1, 2, 80)
    for a, b in ((thin.db_response(s), solid.db_response(s)), (thin.mrb_response(s), solid.mrb_response(s))):
        assert np.allclose(a, b, rtol=1e-5, atol=1e-8)
    assert solid.pole_radps == pytest.approx(math.sqrt(p.stiffness / p.total_inertia), rel=1e-12)


def test_bad_belt_is_refused(plant):
    with pytest.raises(ParameterError, match="residual_stiffness"):
        replace(plant.heave, residual_stiffness=0.0)


def test_pneumatic_design_meets_the_margin_and_attenuates(ideal):
    for dof in ("heave", "pitch", "roll"):
        c = getattr(ideal.clc, dof)
        assert c.stable
        assert c.phase_margin_deg >= 60.0 - 1e-6
        assert 0.0 < c.relative_attenuation < 1.0
        assert c.pole_hz == pytest.approx(c.mrb_zero_hz)  # ideal: the MRB zero cancelled exactly
        assert c.pole_damping == pytest.approx(c.mrb_zero_damping)
    assert ideal.tire == "pneumatic"


def test_second_zero_off_the_origin_is_what_helps(plant, ideal):
    """The documented choice: on the lightly damped rings, the heave controller with its second zero
    off the origin attenuates clearly better (> 3 dB) than the thesis's solid-tyre controller with both
    zeros at the origin, at the same phase margin."""
    act = ActuatorLoop.from_design(DESIGN)
    origin = design_gain(plant.heave, "ideal", act, ControlSettings(ring_zero_factors=(0.0,)))
    assert origin.zero_radps == 0.0
    moved = ideal.controllers["heave"]
    assert moved.zero_radps > 0.0
    from wmds.hexapod._control import _clc_dof

    lam_origin = _clc_dof(plant.heave, origin, act, ControlSettings()).relative_attenuation_db
    assert ideal.clc.heave.relative_attenuation_db < lam_origin - 3.0


def test_robust_ring_design_raises_the_pole_damping():
    st = ControlSettings()
    rob = design_control(DESIGN, tire="pneumatic", variant="robust", settings=st)
    for dof in ("heave", "pitch", "roll"):
        c = getattr(rob.clc, dof)
        assert c.pole_damping == pytest.approx(st.robust_pole_damping_rings)
        assert c.pole_damping > c.mrb_zero_damping
        assert c.stable and c.phase_margin_deg >= 60.0 - 1e-6
    solid = design_control(DESIGN, tire="solid", variant="robust", settings=st)
    assert solid.clc.heave.second_zero_hz == 0.0  # the thesis's solid-tyre controller is unchanged


def test_controller_zero_sign():
    """G_C = K s (s + w_z) / (...): the zero at -w_z (left half-plane) gives phase lead
    +90 deg + atan(w / w_z) below the poles; a zero at +w_z would lag instead."""
    c = LeadCompensator(1.0, 2 * math.pi * 50.0, 0.5, zero_radps=2 * math.pi * 2.0)
    w = 2 * math.pi * 2.0
    ph = math.degrees(np.angle(c.response(np.array([1j * w]))[0]))
    assert ph == pytest.approx(90.0 + 45.0 - math.degrees(math.atan2(2 * 0.5 * w * c.pole_radps,
                                                                     c.pole_radps**2 - w * w)), abs=1e-9)
    with pytest.raises(ParameterError):
        LeadCompensator(1.0, 10.0, 0.1, zero_radps=-1.0)
    tf = c.tf()
    assert np.allclose(np.sort(tf.zeros().real), [-c.zero_radps, 0.0], atol=1e-9)


def test_control_tyre_choices():
    assert resolve_tire(DESIGN, "design") == "solid"
    assert resolve_tire(load_design("full-scale"), "design") == "pneumatic"
    with pytest.raises(ParameterError, match="solid-worn"):
        resolve_tire(DESIGN, "wooden")
    with pytest.raises(ParameterError, match="not found"):
        resolve_tire(DESIGN, "missing.tir")


def test_robustness_runs_on_rings():
    rob = robustness(DESIGN, tire="pneumatic", frequency_factors=[0.9, 1.0, 1.2], damping_factors=[0.5, 1.0],
                     dead_times_s=[0.0, 0.02, 0.04])
    assert rob.tire == "pneumatic"
    assert rob.heave.dead_time_attenuation_db[1] is not None and rob.heave.dead_time_attenuation_db[1] < 0.0
    # more dead time, less attenuation (the loop's phase margin shrinks)
    vals = [v for v in rob.heave.dead_time_attenuation_db if v is not None]
    assert vals == sorted(vals)


def test_time_domain_on_rings_equals_the_frequency_domain(ideal):
    """The nonlinear model's linear rings with the designed controller (second zero off the origin,
    discretised by Tustin): the transfer from floor heave to top-plate acceleration estimated from a
    300 s random run equals s^2 DB / (1 + G_0) within 3 % away from the sharp open-loop resonance, and
    so does the locked model's s^2 DB; the pitch Lambda agrees within 3 %."""
    n = int(300 * FS)
    t = np.arange(n) / FS
    hz = _brownian(n, 1)
    th = _brownian(n, 2)
    x = np.asarray(DESIGN.platform.wheel_positions_m())[:, 0]
    p, ctrl, act = ideal.plant.heave, ideal.controllers["heave"], ideal.actuator
    runs = {}
    for control in ("none", "clc-ideal"):
        m = HexapodVerticalModel.from_design(DESIGN, control=control, linear=True, limits=False, input_rate_hz=FS,
                                             tire="pneumatic")
        runs[control] = m.simulate(t, {f"h{i + 1}_m": hz for i in range(3)})["top_z_acc_mps2"]
        runs[control, "pitch"] = m.simulate(t, {f"h{i + 1}_m": -x[i] * th for i in range(3)})["top_pitch_acc_radps2"]
    for control in ("none", "clc-ideal"):
        f, pxy = csd(hz, runs[control], FS, nperseg=8192)
        _, pxx = welch(hz, FS, nperseg=8192)
        s = 2j * np.pi * f
        pred = s**2 * p.db_response(s)
        if control != "none":
            pred = pred / (1.0 + clc_loop_response(p, ctrl, act, s))
        for fq in (1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 20.0, 40.0):
            k = int(np.argmin(np.abs(f - fq)))
            assert abs(pxy[k] / pxx[k]) == pytest.approx(abs(pred[k]), rel=0.03), (control, fq)
    lam = _band_ratio(runs["clc-ideal", "pitch"], runs["none", "pitch"], "We")
    assert lam == pytest.approx(ideal.clc.pitch.relative_attenuation, rel=0.03)
