"""The MORPHEUS presets against the feasibility thesis's identification experiments, computed
from the model (docs/powertrain.md, "Driving resistance" and "Steering"):

- coasting: the thesis's linear fit of the absolute deceleration runs from about 0.2 m/s^2 at
  standstill to about 0.7 m/s^2 at 3.5 m/s (the range of its coasting runs);
- holding torque: the holding power spans up to about 1 kW at 60 N m (the range of its test).
"""

from __future__ import annotations

import numpy as np
import pytest

from wmds.design import load_design
from wmds.platform import SteeringDrive
from wmds.powertrain import holding_power_w
from wmds.powertrain import _identify as idf

# the reading of the thesis's figures (docs/powertrain.md): deceleration of the coasting fit,
# m/s^2, at 0 and 3.5 m/s, "roughly", so 10 % either way; holding power at 60 N m, "about 1 kW"
COAST_BAND = {0.0: (0.18, 0.22), 3.5: (0.63, 0.77)}
HOLD_TORQUE_NM, HOLD_BAND_W = 60.0, (900.0, 1100.0)
MORPHEUS = ("morpheus", "morpheus-vd2019")


@pytest.mark.parametrize("name", MORPHEUS)
def test_virtual_coasting_decelerates_inside_the_thesis_band(name):
    """Roll out from 3.5 m/s with the drives off (the virtual coasting experiment); the
    deceleration -dv/dt of the simulated log, fitted linearly over 0.3 ... 3.4 m/s (below 0.3 m/s
    the smoothed sign of the wheel speed fades it out), lies inside the thesis's band at 0 and
    at 3.5 m/s. This is the absolute deceleration, rotating wheels and motors included."""
    d = load_design(name)
    log = idf.run_coasting(d, speed_mps=3.5)
    t, v = log["t_s"], log["v_mps"]
    a = -np.gradient(v, t)
    sel = (t > t[0] + 0.2) & (v > 0.3) & (v < 3.4)
    assert sel.sum() > 100
    slope, intercept = np.polyfit(v[sel], a[sel], 1)
    for speed, (lo, hi) in COAST_BAND.items():
        assert lo <= intercept + slope * speed <= hi, (name, speed, intercept + slope * speed)
    # and the regression form itself: a = m (k0 + k1 v) / (m + 3 J_w/R^2), within 2 % (slip)
    pt, m = d.powertrain, d.platform.mass_kg
    c = m / (m + idf.virtual_rotating_mass_kg(d))
    assert intercept == pytest.approx(c * pt.resistance_k0_mps2, rel=0.02)
    assert slope == pytest.approx(c * pt.resistance_k1_per_s, rel=0.03)


@pytest.mark.parametrize("name", MORPHEUS)
def test_holding_power_at_60_nm_spans_the_thesis_experiment(name):
    """The energy model's holding power at 60 N m, and the same from the virtual holding test
    (the position loop holds against a force raised step-wise, fitted as in the thesis), is
    about 1 kW; at zero torque only the controller's constant loss remains."""
    d = load_design(name)
    p60 = float(holding_power_w(d, HOLD_TORQUE_NM))
    assert HOLD_BAND_W[0] <= p60 <= HOLD_BAND_W[1]
    assert float(holding_power_w(d, 0.0)) == pytest.approx(d.powertrain.controller_loss_w)
    log = idf.run_holding(d, noise_w=5.0, seed=2)
    fit = idf.identify_holding(log)
    assert fit["torque_range_nm"][1] == pytest.approx(HOLD_TORQUE_NM, rel=0.01)  # the thesis's range
    p60_fit = fit["p2_w_per_nm2"] * HOLD_TORQUE_NM**2 + fit["p1_w_per_nm"] * HOLD_TORQUE_NM + fit["p0_w"]
    assert HOLD_BAND_W[0] <= p60_fit <= HOLD_BAND_W[1]
    assert p60_fit == pytest.approx(p60, rel=0.01)


def test_holding_power_is_not_extrapolated_beyond_the_experiment():
    """Above the test's 60 N m only the loss model's copper loss c_cu (T/i_s)^2 grows, so at
    the steering drive's torque limit the holding power stays a few kW, far below the EMRAX 228's
    100 kW peak power (the regression extrapolated linearly would give about 20 kW per drive)."""
    d = load_design("morpheus")
    pt = d.powertrain
    cu = pt.motor_copper_loss_w_per_nm2 / d.wheel_unit.steering.gear_ratio**2
    t_max = SteeringDrive.from_design(d).torque_max_nm
    t = np.array([60.0, 120.0, t_max])
    p = holding_power_w(d, t)
    np.testing.assert_allclose(p - float(holding_power_w(d, 60.0)), cu * (t**2 - 60.0**2), rtol=1e-12)
    assert p[-1] < 0.1 * d.wheel_unit.drive.motor_peak_power_w
    # below the range: the regression p2 T^2 + p1 |T| + p0 exactly, either sign of T
    p2, p1, p0 = idf.holding_coefficients(d)
    np.testing.assert_allclose(holding_power_w(d, [-30.0, 30.0]), p2 * 900 + p1 * 30 + p0, rtol=1e-12)
    # without a range the regression holds everywhere (the schema default)
    free = d.model_copy(update={"powertrain": pt.model_copy(update={"steering_hold_torque_max_nm": None})})
    assert float(holding_power_w(free, t_max)) == pytest.approx(p2 * t_max**2 + p1 * t_max + p0)
