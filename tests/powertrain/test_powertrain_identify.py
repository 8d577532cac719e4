"""Identification: coasting recovers the resistance the prototype was simulated with (and the
coefficients of an analytic roll-out log), the holding test recovers the quadratic holding
power, the Table 6.1 runs recover the efficiency map; CSV logs and their errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds._errors import InputFileError
from wmds.design import load_design
from wmds.powertrain import EfficiencyMap, holding_coefficients
from wmds.powertrain import _identify as idf

D = load_design("morpheus")


def _with(**kw):
    return D.model_copy(update={"powertrain": D.powertrain.model_copy(update=kw)})


def test_coasting_on_the_virtual_prototype_recovers_k0_k1():
    """Simulated with k0 = 0.25 m/s^2, k1 = 0.02 1/s (not the defaults): the fit recovers
    them within 1 % (k0) and 3 % (k1; the tyre's slip ~0.2 % and the smoothed sign below
    0.1 m/s act like a small extra speed term)."""
    design = _with(resistance_k0_mps2=0.25, resistance_k1_per_s=0.02)
    log = idf.run_coasting(design, speed_mps=8.0)
    fit = idf.identify_coasting(log, mass_kg=design.platform.mass_kg,
                                 rotating_mass_kg=idf.virtual_rotating_mass_kg(design))
    assert fit["k0_mps2"] == pytest.approx(0.25, rel=0.01)
    assert fit["k1_per_s"] == pytest.approx(0.02, rel=0.03)


def test_coasting_fit_of_an_analytic_log_from_csv(tmp_path):
    """v(t) = (v0 + k0/k1) exp(-k1 t) - k0/k1 (no rotating mass) with 5 mm/s noise, written as
    CSV: k0 = 0.15, k1 = 0.01 back within 2 % (noise over a 40 s roll-out)."""
    k0, k1, v0 = 0.15, 0.01, 8.0
    t = np.arange(0.0, 40.0, 0.01)
    v = (v0 + k0 / k1) * np.exp(-k1 * t) - k0 / k1
    v += np.random.default_rng(0).normal(0, 0.005, t.size)
    path = tmp_path / "coast.csv"
    path.write_text("t_s,v_mps\n" + "\n".join(f"{a:.4f},{b:.6f}" for a, b in zip(t, v)) + "\n")
    fit = idf.identify_coasting(idf.read_log(path, "coasting"), mass_kg=1000.0)
    assert fit["k0_mps2"] == pytest.approx(k0, rel=0.02) and fit["k1_per_s"] == pytest.approx(k1, rel=0.02)


def test_holding_test_recovers_the_quadratic():
    """Without explicit coefficients, the steering drive's copper loss c_cu (T/i_s)^2 and
    constant 50 W: p2 = 0.069/25, p1 = 0, p0 = 50 W over 0 ... 80 % of the drive's torque limit;
    with 5 W measurement noise on 1 s steps, within 1 % / 0.02 W/(N m) / 1 W."""
    from wmds.platform import SteeringDrive

    design = _with(steering_hold_p1_w_per_nm=None, steering_hold_torque_max_nm=None)
    log = idf.run_holding(design, noise_w=5.0, seed=1)
    fit = idf.identify_holding(log)
    p2, p1, p0 = holding_coefficients(design)
    assert (p2, p1, p0) == (pytest.approx(0.069 / 25), 0.0, 50.0)
    assert fit["p2_w_per_nm2"] == pytest.approx(p2, rel=0.01)
    assert abs(fit["p1_w_per_nm"]) < 0.02
    assert fit["p0_w"] == pytest.approx(p0, abs=1.0)
    # the position loop really held: the applied torque is balanced, the angle stays small
    assert np.max(np.abs(log["delta_rad"])) < math.radians(2)
    assert fit["torque_range_nm"][1] == pytest.approx(0.8 * SteeringDrive.from_design(design).torque_max_nm, rel=0.01)


def test_holding_test_recovers_the_preset_coefficients():
    """The MORPHEUS preset (p1 = 15.7 W/(N m) from the thesis's holding test, p2 and p0 derived,
    range 0 ... 60 N m): the virtual test runs over that range and gets p1 and p0 back
    (5 W noise: p1 within 1 %, p0 within 5 W; p2 adds only 10 W at 60 N m, so it is loose)."""
    log = idf.run_holding(D, noise_w=5.0, seed=1)
    fit = idf.identify_holding(log)
    p2, p1, p0 = holding_coefficients(D)
    assert (p1, p0) == (D.powertrain.steering_hold_p1_w_per_nm, D.powertrain.controller_loss_w)
    assert fit["torque_range_nm"][1] == pytest.approx(D.powertrain.steering_hold_torque_max_nm, rel=0.01)
    assert fit["p1_w_per_nm"] == pytest.approx(p1, rel=0.01)
    assert fit["p0_w"] == pytest.approx(p0, abs=5.0)
    assert abs(fit["p2_w_per_nm2"] - p2) < 0.01


def test_efficiency_map_round_trip():
    """Identified from three Table 6.1 runs (eta = sum P_mech / sum P_el per grid cell) against
    the loss model's map at the identified grid points from 25 N m and 40 rad/s (1.2 m/s):
    within 0.01 (the cell averages over samples around the grid point; eta varies by < 0.01
    across a cell there, but by up to 0.06 in the light-load / creeping cells left out; the
    cruise against the coasting-fit resistance, about 20 N m at 400 rad/s, lies in such a
    cell: 15 ... 29 N m, eta 0.90 ... 0.94, identified 0.013 off)."""
    log = idf.run_acceleration(D, matrix=((1.2, 10.0), (3.0, 12.0), (7.2, 12.0)))
    true = EfficiencyMap.for_design(D)
    emap, ok = idf.identify_efficiency_map(log, true.speed_radps, true.torque_nm, idle_w=D.powertrain.controller_loss_w)
    sel = ok & (true.torque_nm[None, :] >= 25.0) & (true.speed_radps[:, None] >= 40.0)
    assert sel.sum() >= 20
    np.testing.assert_allclose(emap.efficiency[sel], true.efficiency[sel], atol=0.01)
    assert np.all(np.isfinite(emap.efficiency))  # gaps filled


def test_log_errors_name_the_missing_columns(tmp_path):
    path = tmp_path / "hold.csv"
    path.write_text("t_s,torque_nm\n0,1\n1,2\n2,3\n")
    with pytest.raises(InputFileError, match="missing column.*p_el_w"):
        idf.read_log(path, "holding")
    path.write_text("t_s,v_mps\n0,1\n0,2\n1,3\n")
    with pytest.raises(InputFileError, match="increase"):
        idf.read_log(path, "coasting")
