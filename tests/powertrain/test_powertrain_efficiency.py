"""Loss model and efficiency map: hand-computed points, bilinear interpolation, quadrants, CSV."""

from __future__ import annotations

import numpy as np
import pytest

from wmds._errors import InputFileError, ParameterError
from wmds.design import load_design
from wmds.powertrain import EfficiencyMap, MotorLossModel

D = load_design("morpheus")
LOSS = MotorLossModel.from_design(D)  # 0.069 T^2 + 1.0 w + 0.0017 w^2 + 50


def test_loss_model_by_hand():
    """T = 100 N m, w = 200 rad/s: P = 20 kW; loss 0.069 1e4 + 200 + 0.0017 4e4 + 50 = 1008 W;
    eta = 20000 / 21008 = 0.952. Generating (T = -100): P_el = -20000 + 1008 (less returned)."""
    assert LOSS.loss_w(200.0, 100.0) == pytest.approx(1008.0)
    assert LOSS.motoring_efficiency(200.0, 100.0) == pytest.approx(20000 / 21008)
    assert LOSS.electric_power_w(200.0, -100.0) == pytest.approx(-20000 + 1008)
    assert LOSS.electric_power_w(-200.0, -100.0) == pytest.approx(20000 + 1008)  # reverse motoring


def test_map_is_bilinear_and_reproduces_its_grid():
    """A bilinear function of (speed, torque) is interpolated exactly; outside the grid the
    edge value is kept; below eta_min the floor applies."""
    s, t = np.array([0.0, 100.0, 300.0]), np.array([0.0, 50.0, 200.0])
    f = lambda a, b: 0.5 + 1e-3 * a + 1e-3 * b - 2e-6 * a * b  # noqa: E731 - bilinear, within (0, 1)
    emap = EfficiencyMap(s, t, f(s[:, None], t[None, :]))
    rng = np.random.default_rng(0)
    a, b = rng.uniform(0, 300, 200), rng.uniform(0, 200, 200)
    np.testing.assert_allclose(emap(a, b), f(a, b), rtol=1e-12)
    np.testing.assert_allclose(emap(-a, -b), f(a, b), rtol=1e-12)  # |speed|, |torque|
    assert emap(1000.0, 50.0) == pytest.approx(f(300.0, 50.0))
    low = EfficiencyMap(s, t, np.zeros((3, 3)), eta_min=0.05)
    assert low(10.0, 10.0) == 0.05


def test_motoring_divides_generating_multiplies():
    emap = EfficiencyMap.constant(0.8)
    assert emap.electric_power_w(100.0, 10.0) == pytest.approx(1000 / 0.8)
    assert emap.electric_power_w(100.0, -10.0) == pytest.approx(-1000 * 0.8)
    assert emap.electric_power_w(-100.0, -10.0) == pytest.approx(1000 / 0.8)


def test_loss_model_map_at_grid_points_and_physical_shape():
    """The design's map samples the loss model without its constant 50 W (an idle loss is no
    efficiency; ``evaluate_energy`` books it per drive): at 200 rad/s, 100 N m eta is
    20000 / (20000 + 958) = 0.954 there instead of 20000 / 21008."""
    emap = EfficiencyMap.for_design(D)
    np.testing.assert_allclose(emap.efficiency, LOSS.without_constant().motoring_efficiency(
        emap.speed_radps[:, None], emap.torque_nm[None, :]))
    assert LOSS.without_constant().motoring_efficiency(200.0, 100.0) == pytest.approx(20000 / 20958)
    assert emap.torque_nm[-1] == 240.0  # motor peak torque
    assert emap.speed_radps[-1] == pytest.approx(1.25 * 12.0 / 0.15 * 5.0)
    # physically shaped: zero at zero torque/speed, best in the middle, 0.9...0.97 at its peak
    assert emap.efficiency[0].max() == 0.0 and emap.efficiency[:, 0].max() == 0.0
    assert 0.9 < emap.efficiency.max() < 0.975


def test_csv_round_trip_and_errors(tmp_path):
    emap = EfficiencyMap.for_design(D)
    path = emap.write_csv(tmp_path / "map.csv")
    back = EfficiencyMap.read_csv(path)
    np.testing.assert_allclose(back.efficiency, emap.efficiency, rtol=1e-9)
    np.testing.assert_allclose(back.torque_nm, emap.torque_nm, rtol=1e-9)
    bad = tmp_path / "bad.csv"
    bad.write_text("speed_radps,torque_nm,efficiency\n0,0,0.5\n1,0,0.5\n0,1,0.5\n")
    with pytest.raises(InputFileError, match="full speed x torque grid"):
        EfficiencyMap.read_csv(bad)
    with pytest.raises(InputFileError, match="cannot read"):
        EfficiencyMap.read_csv(tmp_path / "missing.csv")
    with pytest.raises(ParameterError, match="within 0 ... 1"):
        EfficiencyMap(np.array([0.0, 1.0]), np.array([0.0, 1.0]), np.full((2, 2), 1.5))
    design = D.model_copy(update={"powertrain": D.powertrain.model_copy(update={"efficiency_map": str(path)})})
    assert EfficiencyMap.for_design(design).efficiency.shape == emap.efficiency.shape


def test_no_loss_at_rest_gives_zero_efficiency_not_nan():
    """With controller_loss_w = 0 the loss at (0, 0) is 0 and P/(P + loss) is 0/0: eta is
    defined as 0 there (no mechanical power), and the map stays valid."""
    loss = LOSS.without_constant()
    assert loss.motoring_efficiency(0.0, 0.0) == 0.0
    assert loss.motoring_efficiency(0.0, 50.0) == 0.0  # stall: copper loss, no power
    design = D.model_copy(update={"powertrain": D.powertrain.model_copy(update={"controller_loss_w": 0.0})})
    assert np.all(np.isfinite(EfficiencyMap.for_design(design).efficiency))
