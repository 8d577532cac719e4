"""Energy of platform runs against hand-computable answers: straight acceleration (kinetic
energy, rotating mass, driving resistance, efficiency), standstill consumers, hexapod tilt,
and the accumulator's power limit feeding back into the platform; coasting deceleration."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds.design import G, load_design
from wmds.platform import PlatformParams, simulate_platform
from wmds.platform._dynamics import accumulator_wheel_power_limit_w
from wmds.powertrain import EfficiencyMap, PowertrainParams, evaluate_energy, hexapod_power_w
from wmds.scenario import straight_acceleration

D = load_design("morpheus")
M = D.platform.mass_kg
PT = D.powertrain
JW = 0.0421 * 25 + 0.15  # the platform's default wheel inertia, kg m^2
R0 = D.wheel_unit.tyre.radius_m
A, V, HOLD, LEAD = 2.0, 6.0, 0.5, 0.2


@pytest.fixture(scope="module")
def straight():
    m = straight_acceleration(A, V, hold_s=HOLD, lead_s=LEAD, tail_s=0.5)
    res = simulate_platform(D, m.t_s, {"a_cmd_x_mps2": m.a_x_mps2, "a_cmd_y_mps2": m.a_y_mps2})
    eta = 0.9
    e = evaluate_energy(D, res, params=PowertrainParams(efficiency_map=EfficiencyMap.constant(eta)))
    return res, e, eta


def test_straight_acceleration_energy_balance(straight):
    """Accelerating 1302 kg at 2 m/s^2 to 6 m/s (t_a = 3 s): the drives' work equals the body's
    kinetic energy m v^2/2, the wheels' 3 J_w (v/R)^2/2 and the resistance work
    m (k0 v^2/(2a) + k1 v^3/(3a)) plus slip losses (the tyres slip ~1-2 % while driving, so the
    sum is up to 3 % higher); with a flat eta = 0.9 the electric energy is that work / 0.9."""
    res, e, eta = straight
    t = res.t_s
    dt = t[1] - t[0]
    k = int(np.searchsorted(t, LEAD + V / A))  # end of the acceleration phase
    v = float(np.hypot(res["v_x_mps"], res["v_y_mps"])[k])
    kin = 0.5 * M * v**2
    rot = 1.5 * JW * (v / R0) ** 2
    w_res = M * (PT.resistance_k0_mps2 * V**2 / (2 * A) + PT.resistance_k1_per_s * V**3 / (3 * A))
    work = float(e["p_drive_mech_w"][: k + 1].sum() * dt)
    hand = kin + rot + w_res
    assert hand < work < 1.03 * hand
    # body kinetic energy from tyre forces x contact velocities: explicit Euler, within 0.2 %
    assert e["p_body_w"][: k + 1].sum() * dt == pytest.approx(kin, rel=2e-3)
    el = float(e["p_drive_el_w"][: k + 1].sum() * dt)
    assert hand / eta < el < 1.03 * hand / eta


def test_whole_manoeuvre_resistance_and_recuperation(straight):
    """Accelerate, hold, brake to rest: the driving resistance does m (k0 s + k1 int v^2 dt) with
    s = v^2/a + v t_hold = 21 m and int v^2 dt = 2 v^3/(3a) + v^2 t_hold = 90 m^2/s (1 %: the
    platform's speed lags the reference slightly); the electric energy books motoring work / eta
    and generating work * eta per drive (exact); the balance electric = mechanical + losses closes."""
    res, e, eta = straight
    dt = res.t_s[1] - res.t_s[0]
    w_res = M * (PT.resistance_k0_mps2 * (V**2 / A + V * HOLD)
                 + PT.resistance_k1_per_s * (2 * V**3 / (3 * A) + V**2 * HOLD))
    assert e["p_resistance_w"].sum() * dt == pytest.approx(w_res, rel=0.01)
    for i in (1, 2, 3):
        p = e[f"p_drive{i}_mech_w"]
        expect = (np.maximum(p, 0).sum() / eta + np.minimum(p, 0).sum() * eta) * dt
        assert e[f"p_drive{i}_el_w"].sum() * dt == pytest.approx(expect, rel=1e-12)
    s = e.summary
    assert s["energy_by_consumer_kwh"]["drive"] == pytest.approx(
        s["mechanical_kwh"]["drive"] + s["losses_by_kind_kwh"]["drive_conversion"], rel=1e-9)
    # braking recuperates: at least eta x (kinetic energy less resistance while braking) comes back
    kin = 0.5 * M * V**2 + 1.5 * JW * (V / R0) ** 2
    brake_res = M * (PT.resistance_k0_mps2 * V**2 / (2 * A) + PT.resistance_k1_per_s * V**3 / (3 * A))
    assert s["recuperated_kwh"] * 3.6e6 == pytest.approx(eta * (kin - brake_res), rel=0.05)
    total = sum(s["energy_by_consumer_kwh"].values())
    assert s["energy_kwh"] == pytest.approx(total, rel=1e-12)


def test_standstill_draws_holding_standby_and_auxiliary_power():
    """At rest: no drive power, three steering drives holding with p0 = 50 W, hexapod standby
    300 W, auxiliaries 500 W: 950 W; 2 s -> 1900 J."""
    n = 2000
    t = np.arange(1, n + 1) * 1e-3
    z = np.zeros(n)
    res = simulate_platform(D, t, {"a_cmd_x_mps2": z, "a_cmd_y_mps2": z}, record_every=10)
    e = evaluate_energy(D, res)
    np.testing.assert_allclose(e["p_total_w"], 950.0, rtol=1e-9)
    assert e.summary["energy_kwh"] * 3.6e6 == pytest.approx(1900.0, rel=1e-9)
    assert e.summary["peak_power_w"] == pytest.approx(950.0)


def test_hexapod_tilt_cycle_costs_the_lift_of_the_moved_mass():
    """Tilt to 5 deg and back: lowering the moved mass (lever l above the tilt centre) is not
    recuperated, lifting it back costs m_h g l (1 - cos 5 deg) / eta (kinetic part vanishes at
    both ends; 1 % for the finite-difference rates)."""
    t = np.linspace(0, 20, 20001)
    th = math.radians(5) * np.sin(np.pi * t / 20) ** 2
    p_el, p_mech = hexapod_power_w(D, t, th, np.zeros_like(th))
    dt = t[1] - t[0]
    m, lev, eta = D.hexapod.top_plate_mass_kg, PT.hexapod_lever_m, PT.hexapod_efficiency
    lift = m * G * lev * (1 - math.cos(math.radians(5)))
    assert np.sum(p_el - PT.hexapod_standby_w) * dt == pytest.approx(lift / eta, rel=0.01)
    assert abs(np.sum(p_mech) * dt) < 1e-3 * lift  # a closed cycle: no net mechanical work


def test_accumulator_power_limit_caps_the_platform():
    """An accumulator of 15 kW leaves each drive eta (P - P_aux)/3 = 0.9 (15000 - 500)/3 = 4350 W;
    at 5 m/s a 3 m/s^2 demand gives only (3 P/v - m (k0 + k1 v))/(m + 3 J_w/R_e^2) ~ 1.6 m/s^2
    (3 %: slip), while the MORPHEUS accumulator (31 kW per drive) follows the demand."""
    acc = D.accumulator.model_copy(update={"max_power_w": 15e3})
    small = D.model_copy(update={"accumulator": acc})
    p = accumulator_wheel_power_limit_w(small)
    assert p == pytest.approx(0.9 * (15000 - 500) / 3)
    n = 400
    t = np.arange(1, n + 1) * 1e-3
    ref = {"a_cmd_x_mps2": np.full(n, 3.0), "a_cmd_y_mps2": np.zeros(n)}
    late = (t > 0.1) & (t < 0.2)
    res = simulate_platform(small, t, ref, initial={"v_x_mps": 5.0})
    for i in (1, 2, 3):
        assert np.all(np.abs(res[f"torque_cmd{i}_nm"][1:] * res[f"omega{i}_radps"][:-1]) <= p * (1 + 1e-9))
    v = np.hypot(res["v_x_mps"], res["v_y_mps"])[late]
    re = R0 * 0.99  # effective rolling radius of the solid tyre, about 1 % below R0
    expected = (3 * p / v - M * (PT.resistance_k0_mps2 + PT.resistance_k1_per_s * v)) / (M + 3 * JW / re**2)
    np.testing.assert_allclose(res["a_x_mps2"][late], expected, rtol=0.03)
    assert res["a_x_mps2"][late].max() < 0.6 * 3.0
    full = simulate_platform(D, t, ref, initial={"v_x_mps": 5.0})
    assert full["a_x_mps2"][late].mean() > 0.97 * 3.0  # reaches the demand (the feedback overshoots a little)


def test_coasting_decelerates_as_the_driving_resistance_says():
    """Drives off: (m + 3 J_w/R^2) dv/dt = -m (k0 + k1 v) on the virtual prototype (2 %: slip
    and the effective rolling radius), with a non-default k0 = 0.3 m/s^2, k1 = 0.03 1/s."""
    design = D.model_copy(update={"powertrain": PT.model_copy(update={"resistance_k0_mps2": 0.3,
                                                                      "resistance_k1_per_s": 0.03})})
    n = 3000
    t = np.arange(1, n + 1) * 1e-3
    z = np.zeros(n)
    res = simulate_platform(design, t, {"a_cmd_x_mps2": z, "a_cmd_y_mps2": z}, initial={"v_x_mps": 6.0},
                            params=PlatformParams(coast=True, k_v_1ps=0, k_p_1ps2=0, k_r_1ps=0, k_psi_1ps2=0))
    v = res["v_x_mps"][500:]
    expected = -(0.3 + 0.03 * v) * M / (M + 3 * JW / R0**2)
    np.testing.assert_allclose(res["a_x_mps2"][500:], expected, rtol=0.02)
    assert np.all(res["torque1_nm"] == 0.0)
