"""End-to-end validation against a measured floor: grid floors and `wmds vertical validate`."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from wmds.cli import main
from wmds.design import load_design
from wmds.surface import GridSurface, SurfaceField, save_surface_npz
from wmds.vertical import VerticalParams, validate_on_floor

PARAMS = VerticalParams.from_design(load_design("morpheus-vd2019"))
FS = 1000.0


def test_grid_surface_is_exact_on_polynomials_and_accurate_on_a_floor():
    x = np.linspace(0.0, 4.0, 41)
    y = np.linspace(-1.0, 1.0, 21)
    X, Y = np.meshgrid(x, y)
    # a bicubic interpolant reproduces cubic polynomials exactly, with their slopes
    g = GridSurface(x, y, 0.01 * X ** 3 - 0.02 * X * Y + 0.003 * Y ** 2)
    px, py = np.array([0.37, 2.21, 3.9]), np.array([-0.55, 0.1, 0.93])
    z, zx, zy = g.sample(px, py)
    np.testing.assert_allclose(z, 0.01 * px ** 3 - 0.02 * px * py + 0.003 * py ** 2, atol=1e-12)
    np.testing.assert_allclose(zx, 0.03 * px ** 2 - 0.02 * py, atol=1e-10)
    np.testing.assert_allclose(zy, -0.02 * px + 0.006 * py, atol=1e-10)
    with pytest.raises(Exception, match="outside the floor grid"):
        g.sample([5.0], [0.0])


def _measured_floor():
    field = SurfaceField(1e-8, seed=4, omega_max=2 * np.pi / 0.1)  # shortest wave 10 cm
    x = np.arange(0.0, 30.0, 0.01)
    y = np.arange(-1.5, 1.5, 0.01)
    X, Y = np.meshgrid(x, y)
    z = field.height(X, Y)
    return x, y, z


def _trials(grid, n, scale=1.0, seed=0):
    """'Measured' trials: the same model over the floor plus sensor noise (a stand-in for a rig)."""
    rng = np.random.default_rng(seed)
    from wmds.surface import path_track_heights
    from wmds.vertical import floor_state, simulate_vertical

    t = np.arange(4000) / FS
    h, hd = path_track_heights(grid, t, 2.0 + 2.0 * t, 0 * t, 0 * t, np.asarray(PARAMS.wheel_positions_m))
    res = simulate_vertical(PARAMS, t, h, hd, initial_state=floor_state(PARAMS, h[0], hd[0]))
    noise = 0.05 * np.abs(res["z_acc_mps2"]).std()
    trials = {"a_z_mps2": [scale * res["z_acc_mps2"] + noise * rng.normal(size=t.size) for _ in range(n)],
              "pitch_acc_radps2": [scale * res["pitch_acc_radps2"] + 0.05 * np.abs(res["pitch_acc_radps2"]).std()
                                   * rng.normal(size=t.size) for _ in range(n)]}
    return trials


def test_simulation_of_the_measured_floor_lies_in_the_trials_and_a_wrong_gain_does_not():
    grid = GridSurface(*_measured_floor())
    trials = _trials(grid, 6)
    ok = validate_on_floor(PARAMS, grid, trials, FS, speed_mps=2.0, start_m=(2.0, 0.0))
    # the same model and floor with 5 % sensor noise: the simulation sits inside the trials' band
    # spread nearly everywhere, and the running-value distributions agree in the median
    assert ok["share_inside_range"]["z"] >= 0.6
    assert ok["tvv"]["median_ratio"] == pytest.approx(1.0, rel=0.05)
    doubled = _trials(grid, 6, scale=2.0)
    bad = validate_on_floor(PARAMS, grid, doubled, FS, speed_mps=2.0, start_m=(2.0, 0.0))
    # trials twice as strong as the simulation: no band inside, medians halve
    assert bad["share_inside_range"]["z"] <= 0.2
    assert bad["tvv"]["median_ratio"] == pytest.approx(0.5, rel=0.05)


def test_cli_validate(tmp_path, capsys):
    x, y, z = _measured_floor()
    save_surface_npz(tmp_path / "floor.npz", x, y, z)
    grid = GridSurface(x, y, z)
    trials = _trials(grid, 3)
    rows = [pd.DataFrame({"t_s": np.arange(a.size) / FS, "trial": k, "a_z_mps2": a,
                          "pitch_acc_radps2": p}) for k, (a, p) in enumerate(zip(trials["a_z_mps2"],
                                                                                  trials["pitch_acc_radps2"]))]
    pd.concat(rows).to_csv(tmp_path / "trials.csv", index=False)
    args = ["vertical", "validate", str(tmp_path / "floor.npz"), str(tmp_path / "trials.csv"), "--speed", "2",
            "--start-x", "2", "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["trials"] == 3 and set(out["bands"]) == {"z", "pitch"}
    assert "simulated_rms_radps2" in out["bands"]["pitch"]["bands"][0]
    # a run that leaves the measured floor is refused with a clear message
    assert main(args[:-1] + ["--start-x", "29"]) == 1
    assert "outside the floor grid" in capsys.readouterr().err
