"""Vertical model with hexapod (DB, MRB) and the control design (CLC, OLC) against analytic
results, an independent pole-based stability check and python-control's margins."""

from __future__ import annotations

import json
import math

import control
import numpy as np
import pytest

from wmds.design import load_design
from wmds.hexapod import (
    ActuatorLoop,
    ControlSettings,
    HexapodPlant,
    LeadCompensator,
    design_control,
    loop_margins,
    loop_tf,
    nyquist_stable,
    olc_dof,
    relative_attenuation,
    robustness,
)
from wmds.hexapod._control import clc_loop_response, olc_loop_response
from wmds.vertical import VerticalParams, modes

DESIGN = load_design("morpheus-vd2019")


@pytest.fixture(scope="module")
def plant():
    return HexapodPlant.from_design(DESIGN)


@pytest.fixture(scope="module")
def act():
    return ActuatorLoop.from_design(DESIGN)


@pytest.fixture(scope="module")
def ideal():
    return design_control(DESIGN, variant="ideal")


def test_mrb_zero_and_pole_are_the_two_mass_frequencies(plant):
    """Heave MRB: zero pair at sqrt(C / m_B), pole pair at sqrt(C / (m_B + m_T)), C = 3 k."""
    vp = VerticalParams.from_design(DESIGN)
    c = 3.0 * vp.rolling_stiffness_npm
    m_t = DESIGN.hexapod.top_plate_mass_kg
    m_b = DESIGN.platform.mass_kg - m_t
    mrb = plant.heave.mrb()
    assert np.allclose(np.abs(mrb.zeros()), math.sqrt(c / m_b), rtol=1e-9)
    assert np.allclose(np.abs(mrb.poles()), math.sqrt(c / (m_b + m_t)), rtol=1e-9)
    assert math.sqrt(c / m_b) > math.sqrt(c / (m_b + m_t))  # the zero lies just above the pole
    assert plant.heave.zero_radps / (2 * math.pi) == pytest.approx(math.sqrt(c / m_b) / (2 * math.pi))


def test_db_resonance_is_the_tyre_sprung_model_mode(plant):
    """With the hexapod locked the two plates are one body: the DB poles are the vertical
    model's heave, pitch and roll modes (frequency and damping)."""
    by_name = {m.name: m for m in modes(VerticalParams.from_design(DESIGN))}
    for dof in ("heave", "pitch", "roll"):
        p = plant.dof(dof)
        assert p.pole_radps / (2 * math.pi) == pytest.approx(by_name[dof].frequency_hz, rel=1e-9)
        assert p.pole_damping == pytest.approx(by_name[dof].damping_ratio, rel=1e-9)


def test_motion_ratios_limits(plant):
    """DB(0) = MRB(0) = 1 (everything moves with the floor / the hexapod at low frequency);
    MRB(inf) = m_B / M (momentum: pushing the top plate up pushes the bottom plate down);
    Z_B / Z_H + MRB = 1 (z_T = z_B + z_H)."""
    p = plant.heave
    s = 2j * np.pi * np.array([1e-6, 1e5])
    assert abs(p.db_response(s)[0]) == pytest.approx(1.0, abs=1e-9)
    assert p.mrb_response(s)[0] == pytest.approx(1.0, abs=1e-9)
    assert p.mrb_response(s)[1].real == pytest.approx(p.base_inertia / p.total_inertia, rel=1e-6)
    s = 2j * np.pi * np.logspace(-1, 2, 50)
    assert np.allclose(p.mrb_base_response(s) + 1.0, p.mrb_response(s), atol=1e-12)


def test_floor_coordinates_invert_the_wheel_map(plant):
    z, th, ph = 0.01, 0.002, -0.003
    w = np.asarray(plant.vertical.wheel_positions_m)
    h = z - w[:, 0] * th + w[:, 1] * ph
    assert np.allclose(plant.floor_coordinates(h), [z, th, ph], atol=1e-15)


def test_clc_design_attenuates_with_the_required_margin(ideal):
    for dof in ("heave", "pitch", "roll"):
        c = getattr(ideal.clc, dof)
        assert c.stable
        assert c.phase_margin_deg >= 60.0 - 1e-6
        assert 0.0 < c.relative_attenuation < 1.0
        assert c.pole_hz == pytest.approx(c.mrb_zero_hz)  # ideal: exact cancellation
        assert c.pole_damping == pytest.approx(c.mrb_zero_damping)


def test_gain_is_a_constrained_minimum(plant, act, ideal):
    """Neighbouring gains that keep the margin attenuate less."""
    p, ctrl = plant.heave, ideal.controllers["heave"]
    lam0 = ideal.clc.heave.relative_attenuation
    for f in (0.8, 1.25):
        c = ctrl.with_gain(ctrl.gain * f)

        def loop(s, c=c):
            return clc_loop_response(p, c, act, s)

        if nyquist_stable(loop, act.dead_time_s) and loop_margins(loop, act.dead_time_s).phase_margin_deg >= 60:
            lam = relative_attenuation(p, lambda s, loop=loop: p.db_response(s) / (1 + loop(s)))
            assert lam >= lam0 * (1 - 1e-3)


def test_wrong_sign_does_not_attenuate(plant, act, ideal):
    """Positive feedback (K < 0) with the same magnitude amplifies or destabilises."""
    p, ctrl = plant.heave, ideal.controllers["heave"]
    c = ctrl.with_gain(-ctrl.gain)

    def loop(s):
        return clc_loop_response(p, c, act, s)

    if nyquist_stable(loop, act.dead_time_s):
        assert relative_attenuation(p, lambda s: p.db_response(s) / (1 + loop(s))) > 1.0


def _stable_by_poles(lp):
    return bool(np.all(control.feedback(lp, 1).poles().real < 0))


@pytest.mark.parametrize("gain_factor", [0.5, 1.0, 3.0, 10.0])
@pytest.mark.parametrize("dead_time", [0.0, 0.01, 0.02])
def test_nyquist_verdict_equals_the_closed_loop_poles(plant, act, ideal, gain_factor, dead_time):
    """The Nyquist count on the exact delay agrees with the poles of the Pade loop (order 10 is
    exact enough below omega tau = 10, where the loop's crossovers lie)."""
    p, ctrl = plant.heave, ideal.controllers["heave"]
    c = ctrl.with_gain(ctrl.gain * gain_factor)
    a = act.with_dead_time(dead_time)
    assert nyquist_stable(lambda s: clc_loop_response(p, c, a, s), dead_time) == _stable_by_poles(loop_tf(p, a, c))


@pytest.mark.parametrize("dead_time", [0.0, 0.02, 0.05])
def test_olc_verdict_from_poles(plant, act, dead_time):
    a = act.with_dead_time(dead_time)
    for dof in ("heave", "pitch"):
        p = plant.dof(dof)
        assert nyquist_stable(lambda s: olc_loop_response(p, a, s), dead_time) == _stable_by_poles(loop_tf(p, a))


def test_olc_unstable_for_a_light_base():
    """OLC's loop is -(m_T / M) G_act G_DT s^2 / (s^2 + ...): at the resonance |L| = (m_T / M) /
    (2 zeta); a top plate heavier than twice zeta times the whole mass must destabilise it
    once the dead time turns the phase."""
    p = HexapodPlant.from_design(DESIGN).heave
    from dataclasses import replace

    heavy = replace(p, base_inertia=p.total_inertia * 0.3, top_inertia=p.total_inertia * 0.7)
    a = ActuatorLoop.from_design(DESIGN, dead_time_s=0.02)
    peak = heavy.top_inertia / heavy.total_inertia / (2 * heavy.pole_damping)
    assert peak > 1.0
    r = olc_dof(heavy, a)
    assert r.stable is False
    assert r.stable is _stable_by_poles(loop_tf(heavy, a))


def test_olc_with_an_ideal_actuator_cancels_everything(plant):
    """G_act = 1, no dead time: the top plate stays still (Z_T = Z_B (1 - G_act) = 0)."""
    fast = ActuatorLoop(position_gain_per_s=1e6, time_constant_s=1e-9, factor_a=2.0, dead_time_s=0.0)
    r = olc_dof(plant.heave, fast)
    assert r.stable_without_dead_time and r.relative_attenuation_without_dead_time < 1e-3


def test_margins_match_python_control(plant, act, ideal):
    """Phase and gain margins of the dense sweep against python-control on the Pade loop."""
    for dof in ("heave", "pitch"):
        p, ctrl = plant.dof(dof), ideal.controllers[dof]
        mg = loop_margins(lambda s: clc_loop_response(p, ctrl, act, s), act.dead_time_s)
        lp = loop_tf(p, act, ctrl, pade_order=10)
        w = np.logspace(-2, 4, 200000)
        mag, phase, _ = control.frequency_response(lp, w)
        mag, phase = np.asarray(mag).ravel(), np.asarray(phase).ravel()
        i = np.nonzero(np.diff(np.sign(mag - 1.0)))[0]
        pm_ref = min(180.0 - abs(math.degrees(math.remainder(phase[k], 2 * math.pi))) for k in i)
        assert mg.phase_margin_deg == pytest.approx(pm_ref, abs=0.5)
        gm, pm, *_ = control.stability_margins(lp)
        if math.isfinite(mg.gain_margin_db) and gm > 1.0:
            assert mg.gain_margin_db == pytest.approx(20 * math.log10(gm), abs=0.3)


def test_robust_variant_raises_the_pole_damping(plant):
    st = ControlSettings(robust_pole_damping=0.3)
    c = LeadCompensator.for_plant(plant.heave, "robust", settings=st)
    assert c.pole_damping == pytest.approx(0.3)
    assert LeadCompensator.for_plant(plant.heave, "ideal").pole_damping == pytest.approx(plant.heave.zero_damping)


def test_command_bandwidth_with_prefilter(ideal):
    """The pre-filter restores the low-frequency command (0 dB up to several Hz)."""
    assert 3.0 < ideal.command_bandwidth_hz < 20.0


def test_robustness_maps():
    r = robustness(DESIGN, variant="ideal", frequency_factors=[1.0, 1.2, 1.5], damping_factors=[0.5, 1.0],
                   dead_times_s=[0.0, 0.02, 0.04, 0.06])
    h = r.heave
    assert len(h.attenuation_db) == 2 and len(h.attenuation_db[0]) == 3
    nominal = h.dead_time_attenuation_db[1]
    assert nominal == pytest.approx(design_control(DESIGN).clc.heave.relative_attenuation_db, abs=1e-6)
    assert nominal < 0.0
    assert 0.0 <= h.dead_time_break_even_s <= 0.06
    assert h.max_stable_frequency_increase >= 0.0
    json.dumps(r.to_dict(), allow_nan=False)


def test_cli_control_design_json(capsys):
    from wmds.cli import main

    assert main(["control", "design", "--design", "morpheus-vd2019", "--tire", "solid", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for dof in ("heave", "pitch", "roll"):
        c = d["clc"][dof]
        assert {"relative_attenuation", "phase_margin_deg", "gain_margin_db", "stable", "gain"} <= set(c)
        assert {"stable", "stable_without_dead_time"} <= set(d["olc"][dof])
    assert d["command_bandwidth_hz"] > 0


def test_cli_control_bad_input(capsys):
    from wmds.cli import main

    assert main(["control", "design", "--variant", "optimal"]) == 1
    assert "ideal" in capsys.readouterr().err
    assert main(["control", "design", "--dead-time", "-1"]) == 1
    assert main(["control", "design", "--tire", "wooden"]) == 1
    assert "solid-worn" in capsys.readouterr().err
