"""Accumulator: kernel vs plain-Python reference, voltage sag V = OCV - R I, current/power limits
with the 200 A for 2 s peak, ideal bookkeeping, constant discharge by hand, running empty."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds.design import load_design
from wmds.powertrain import Accumulator, simulate_accumulator
from wmds.powertrain._accumulator import accumulator_reference

D = load_design("morpheus")
ACC = Accumulator.from_design(D)  # 600 V full, 0.3 ohm, 140 A / 200 A for 2 s, 104.5 kW
DT = 0.01


def test_pack_curve_matches_the_nominal_voltage():
    """The [chosen] OCV curve, scaled to 600 V at full charge, averages to MORPHEUS's 532.8 V
    nominal within 1 % (integral of OCV over SoC = mean voltage over the discharge)."""
    soc = np.linspace(0, 1, 10001)
    assert np.trapezoid(ACC.ocv(soc), soc) == pytest.approx(D.accumulator.nominal_voltage_v, rel=0.01)
    assert ACC.ocv(1.0) == pytest.approx(600.0)


def test_kernel_equals_reference_through_limits():
    rng = np.random.default_rng(1)
    p = np.concatenate([rng.normal(20e3, 40e3, 600), np.full(400, 150e3), rng.normal(-30e3, 20e3, 300)])
    tiny = Accumulator.from_design(D, capacity_ah=0.05, energy_wh=26.64)  # runs empty
    for acc in (ACC, Accumulator.from_design(D, ideal=True), tiny):
        res = simulate_accumulator(p, DT, acc)
        ref = accumulator_reference(p, DT, acc)
        for name, r in zip(("soc", "v_terminal_v", "current_a", "p_terminal_w", "limited"), ref):
            np.testing.assert_allclose(res[name], r, rtol=1e-12, atol=1e-9, err_msg=name)


def test_voltage_sag_follows_the_circuit():
    """P = 30 kW from full (OCV 600 V, R 0.3 ohm): 0.3 I^2 - 600 I + 30000 = 0 gives
    I = (600 - sqrt(600^2 - 4 0.3 30000)) / 0.6 = 51.31 A and V = 600 - 0.3 I = 584.6 V."""
    res = simulate_accumulator(np.full(10, 30e3), DT, ACC)
    i = (600 - math.sqrt(600**2 - 4 * 0.3 * 30e3)) / 0.6
    assert res["current_a"][0] == pytest.approx(i, rel=1e-9)
    assert res["v_terminal_v"][0] == pytest.approx(600 - 0.3 * i, rel=1e-9)
    assert res["p_terminal_w"][0] == pytest.approx(30e3, rel=1e-9)
    # charging raises the terminal voltage above OCV
    res = simulate_accumulator(np.full(10, -30e3), DT, Accumulator.from_design(D, soc_initial=0.5))
    assert np.all(res["v_terminal_v"] > ACC.ocv(0.5))


def test_peak_current_for_two_seconds_then_nominal_then_recovery():
    """100 kW needs I = (600 - sqrt(600^2 - 4 0.3 1e5)) / 0.6 = 183.5 A: above the nominal 140 A,
    below the 200 A peak. It flows for 2 s, then the current is held at 140 A (demand cut,
    flagged); after 20 s at rest (recovery 0.1) the peak is available again."""
    p = np.concatenate([np.full(500, 100e3), np.zeros(2000), np.full(100, 100e3)])
    res = simulate_accumulator(p, DT, ACC)
    i = res["current_a"]
    assert i[0] == pytest.approx((600 - math.sqrt(600**2 - 4 * 0.3 * 1e5)) / 0.6, rel=1e-6)
    assert np.all(i[:199] > 140.0) and np.all(i[:199] < 200.0) and not res["limited"][:199].any()
    assert np.allclose(i[200:500], 140.0) and res["limited"][200:500].all()
    assert res["p_terminal_w"][300] == pytest.approx(res["v_terminal_v"][300] * 140.0)
    assert res["p_terminal_w"][300] < 100e3
    assert i[2500] > 140.0 and not res["limited"][2500]  # recovered


def test_power_and_peak_current_limits():
    """150 kW is cut to the 104.5 kW limit; a 0.01 ohm pack at low OCV hits the 200 A peak."""
    res = simulate_accumulator(np.full(50, 150e3), DT, ACC)
    assert np.allclose(res["p_terminal_w"], 104.5e3) and res["limited"].all()
    low = Accumulator.from_design(D, internal_resistance_ohm=0.01, soc_initial=0.05)
    res = simulate_accumulator(np.full(50, 104e3), DT, low)
    assert np.allclose(res["current_a"], 200.0) and res["limited"].all()
    assert np.all(res["p_terminal_w"] < 104e3)


def test_constant_discharge_by_hand():
    """30 kW for 10 s from full: I = (600 - sqrt(600^2 - 4 0.3 30e3)) / 0.6 = 50.4 A, the SoC
    falls by I t / (10 A h) = 0.0140, the internal loss is R I^2 t = 7.62 kJ. Within 1 %: the
    OCV sinks by about 3 V as the SoC falls (the hand value takes the 600 V at full)."""
    res = simulate_accumulator(np.full(1000, 30e3), DT, ACC)
    i = (600 - math.sqrt(600**2 - 4 * 0.3 * 30e3)) / 0.6
    assert 1.0 - res["soc"][-1] == pytest.approx(i * 10.0 / (10.0 * 3600), rel=0.01)
    assert res.summary["internal_loss_kwh"] * 3.6e6 == pytest.approx(0.3 * i * i * 10.0, rel=0.01)
    assert res["p_terminal_w"] == pytest.approx(np.full(1000, 30e3), rel=1e-9)  # below every limit


def test_ideal_accumulator_books_energy_at_nominal_voltage():
    acc = Accumulator.from_design(D, ideal=True)
    p = np.full(1000, 50e3)
    res = simulate_accumulator(p, DT, acc)
    assert res["soc"][-1] == pytest.approx(1 - 50e3 * 10.0 / (5328.0 * 3600))
    assert np.allclose(res["v_terminal_v"], 532.8) and not res["limited"].any()


def test_running_empty_stops_delivery():
    small = Accumulator.from_design(D, capacity_ah=0.01, energy_wh=5.328)
    res = simulate_accumulator(np.full(2000, 20e3), DT, small)
    assert res.summary["empty_at_s"] is not None and res.summary["min_soc"] <= 0.0
    k = int(round(res.summary["empty_at_s"] / DT))
    assert np.all(res["p_terminal_w"][k + 1:] == 0.0) and res.summary["unserved_kwh"] > 0
