"""Energy of platform runs against hand-computable answers: straight acceleration (kinetic
energy, rotating mass, driving resistance, efficiency), standstill consumers, hexapod tilt,
and the accumulator's power limit feeding back into the platform; coasting deceleration."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds._errors import DesignError
from wmds.design import G, load_design
from wmds.platform import PlatformModel, PlatformParams, WheelDrive, accumulator_wheel_power_limit_w, simulate_platform
from wmds.powertrain import Accumulator, EfficiencyMap, PowertrainParams, evaluate_energy, hexapod_power_w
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
    sum is up to 3 % higher); with a flat eta = 0.9 the electric energy is that work / 0.9
    plus the three drive controllers' constant 50 W over the time."""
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
    el = float(e["p_drive_el_w"][: k + 1].sum() * dt) - 3 * PT.controller_loss_w * t[k]
    assert hand / eta < el < 1.03 * hand / eta
    # the wheels' rotational energy: int p_wheel_inertia dt = sum_i J_w w_i^2 / 2 at t_k (from
    # rest; central differences of J w^2/2 telescope, 0.1 %)
    rot_k = sum(0.5 * JW * res[f"omega{i}_radps"][k] ** 2 for i in (1, 2, 3))
    assert e["p_wheel_inertia_w"][: k + 1].sum() * dt == pytest.approx(rot_k, rel=1e-3)
    # about 3 J_w (v/R)^2/2: w R_e = v (1 + kappa), R_e ~ 0.99 R and kappa ~ 1-2 %, so w is up
    # to 3 % and w^2 up to 6 % above (v/R)^2
    assert rot < rot_k < 1.08 * rot
    # slip dissipates: the integrated longitudinal and lateral slip powers are not negative
    # (pointwise they may be: the transient tyre stores and returns carcass energy)
    assert e["p_long_slip_w"].sum() * dt > 0 and e["p_lat_slip_w"].sum() * dt >= -1e-6


def test_whole_manoeuvre_resistance_and_recuperation(straight):
    """Accelerate, hold, brake to rest: the driving resistance does m (k0 s + k1 int v^2 dt) with
    s = v^2/a + v t_hold = 21 m and int v^2 dt = 2 v^3/(3a) + v^2 t_hold = 90 m^2/s (1 %: the
    platform's speed lags the reference slightly); the electric energy books motoring work / eta
    and generating work * eta per drive plus the controller's 50 W (exact); braking gives back
    eta x (kinetic energy less the resistance work while braking)."""
    res, e, eta = straight
    dt = res.t_s[1] - res.t_s[0]
    w_res = M * (PT.resistance_k0_mps2 * (V**2 / A + V * HOLD)
                 + PT.resistance_k1_per_s * (2 * V**3 / (3 * A) + V**2 * HOLD))
    assert e["p_resistance_w"].sum() * dt == pytest.approx(w_res, rel=0.01)
    for i in (1, 2, 3):
        p = e[f"p_drive{i}_mech_w"]
        expect = (np.maximum(p, 0).sum() / eta + np.minimum(p, 0).sum() * eta) * dt + PT.controller_loss_w * p.size * dt
        assert e[f"p_drive{i}_el_w"].sum() * dt == pytest.approx(expect, rel=1e-12)
    s = e.summary
    # braking recuperates: at least eta x (kinetic energy less resistance while braking) comes back
    kin = 0.5 * M * V**2 + 1.5 * JW * (V / R0) ** 2
    brake_res = M * (PT.resistance_k0_mps2 * V**2 / (2 * A) + PT.resistance_k1_per_s * V**3 / (3 * A))
    assert s["recuperated_kwh"] * 3.6e6 == pytest.approx(eta * (kin - brake_res) - 3 * PT.controller_loss_w * V / A,
                                                         rel=0.05)


def test_standstill_draws_controller_standby_and_auxiliary_power():
    """At rest: no mechanical power; the three drive controllers and the three steering drives
    (holding with p0) each draw controller_loss_w = 50 W, hexapod standby 300 W, auxiliaries
    500 W: 1100 W; 2 s -> 2200 J. With the ideal accumulator the run time is exactly the
    nominal energy over that power, 5328 Wh / 1100 W = 4.844 h."""
    n = 2000
    t = np.arange(1, n + 1) * 1e-3
    z = np.zeros(n)
    res = simulate_platform(D, t, {"a_cmd_x_mps2": z, "a_cmd_y_mps2": z}, record_every=10)
    e = evaluate_energy(D, res)
    np.testing.assert_allclose(e["p_total_w"], 1100.0, rtol=1e-9)
    np.testing.assert_allclose(e["p_drive_el_w"], 150.0, rtol=1e-9)
    assert e.summary["energy_kwh"] * 3.6e6 == pytest.approx(2200.0, rel=1e-9)
    assert e.summary["peak_power_w"] == pytest.approx(1100.0)
    ideal = evaluate_energy(D, res, params=PowertrainParams(accumulator=Accumulator.from_design(D, ideal=True)))
    assert ideal.summary["run_time_h"] == pytest.approx(5328.0 / 1100.0, rel=1e-12)
    # from a half-full pack to soc_empty = 0.2: (0.5 - 0.2) of the nominal energy
    half = Accumulator.from_design(D, ideal=True, soc_initial=0.5)
    e2 = evaluate_energy(D, res, params=PowertrainParams(accumulator=half, soc_empty=0.2))
    assert e2.summary["run_time_h"] == pytest.approx(0.3 * 5328.0 / 1100.0, rel=1e-12)


def test_hexapod_tilt_cycle_costs_the_lift_of_the_moved_mass():
    """Tilt to 5 deg and back: lowering the moved mass (lever l above the tilt centre) is not
    recuperated, lifting it back costs m_h g l (1 - cos 5 deg) / eta (kinetic part vanishes at
    both ends; 1 % for the finite-difference rates). The mass sits above the tilt centre, so
    tilting out lowers it: the first half gives int P_mech dt = m g l (cos 5 deg - 1) < 0, the
    way back the same amount positive (fails if the potential energy's sign were wrong)."""
    t = np.linspace(0, 20, 20001)
    th = math.radians(5) * np.sin(np.pi * t / 20) ** 2
    p_el, p_mech = hexapod_power_w(D, t, th, np.zeros_like(th))
    dt = t[1] - t[0]
    m, lev, eta = D.hexapod.top_plate_mass_kg, PT.hexapod_lever_m, PT.hexapod_efficiency
    lift = m * G * lev * (1 - math.cos(math.radians(5)))
    half = t.size // 2  # t = 10 s: tilted out, at rest
    assert np.sum(p_mech[:half]) * dt == pytest.approx(-lift, rel=0.01)
    assert np.sum(p_mech[half:]) * dt == pytest.approx(lift, rel=0.01)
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


def test_cap_only_with_a_limited_accumulator_and_bad_auxiliaries_raise():
    """The ideal accumulator has no limits, so it caps nothing (the motor's 100 kW remains);
    auxiliaries that take the whole accumulator power leave nothing to drive: DesignError."""
    ideal = D.model_copy(update={"powertrain": PT.model_copy(update={"accumulator_model": "ideal"})})
    assert accumulator_wheel_power_limit_w(ideal) == math.inf
    assert WheelDrive.from_design(ideal).power_max_w == D.wheel_unit.drive.motor_peak_power_w
    greedy = D.model_copy(update={"powertrain": PT.model_copy(update={"auxiliary_power_w": 2e5})})
    with pytest.raises(DesignError, match="auxiliary_power_w"):
        accumulator_wheel_power_limit_w(greedy)


def test_steering_split_on_a_rest_to_rest_steering_step():
    """At rest with the wheels at 0, a lateral demand turns all three by 90 deg (rate 0 at both
    ends) before they push. The steering inertia's power integrates to its kinetic energy
    change, 0 (within 1 % of its absolute work: the final rate is not exactly 0); the rest of
    the steering work, after the aligning part, is the bore torque's and dissipative: close to
    (2/3) mu F_z r_b int |d delta| per wheel (the bore model's saturated torque; 10 %: the
    tyre's friction at this load differs from the design's 0.8, the rate smoothing and the
    fade with the creeping speed)."""
    n = 400
    t = np.arange(1, n + 1) * 1e-3
    ref = {"a_cmd_x_mps2": np.zeros(n), "a_cmd_y_mps2": np.full(n, 0.5)}
    res = simulate_platform(D, t, ref, initial_steering_rad=0.0)
    e = evaluate_energy(D, res)
    dt = t[1] - t[0]
    for i in (1, 2, 3):
        assert res[f"delta{i}_rad"][-1] == pytest.approx(math.pi / 2, abs=0.01)
    inertia = e["p_steering_inertia_w"]
    assert abs(inertia.sum() * dt) < 0.01 * np.abs(inertia).sum() * dt
    bore = e.summary["mechanical_kwh"]["steering_bore_remainder"] * 3.6e6
    rb = PlatformModel.from_design(D).bore_radius_m
    hand = sum(2 / 3 * D.wheel_unit.tyre.peak_friction * res[f"fz{i}_n"].mean() * rb
               * np.abs(res[f"delta_rate{i}_radps"]).sum() * dt for i in (1, 2, 3))
    assert bore == pytest.approx(hand, rel=0.1)
    total = e.summary["mechanical_kwh"]["steering"] * 3.6e6
    assert total == pytest.approx(bore + e.summary["mechanical_kwh"]["steering_aligning"] * 3.6e6
                                  + inertia.sum() * dt, rel=1e-9)
