"""Energy study and its CLI: summary keys with units, constant consumers by hand, the
criterion's verdict; ``wmds powertrain identify`` JSON and errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wmds.cli import main
from wmds.design import load_design
from wmds.scenario import urban_parcours
from wmds.studies import energy_study

D = load_design("morpheus")


@pytest.fixture(scope="module")
def study():
    return energy_study(D, urban_parcours(1.0, seed=3), session_h=4.0)


def test_summary_by_hand(study):
    """Default s = 1 (the criterion's); the constant consumers by hand: auxiliaries 500 W and
    at least the hexapod standby 300 W and the three steering drives' p0 = 50 W over the run;
    the verdict is run time >= session."""
    s = study.summary.energy  # the powertrain's summary (keys with units)
    for key in ("energy_kwh", "energy_per_hour_kwh", "mean_power_w", "peak_power_w", "min_soc", "run_time_h",
                "energy_by_consumer_kwh", "recuperated_kwh", "losses_kwh", "energy_criterion"):
        assert key in study.summary.to_dict()
    assert study.summary.scale == 1.0
    hours = s["duration_s"] / 3600
    by = s["energy_by_consumer_kwh"]
    assert by["auxiliaries"] == pytest.approx(0.5 * hours, rel=1e-9)
    assert by["hexapod"] >= 0.3 * hours * (1 - 1e-9)
    assert by["steering"] >= 3 * 0.05 * hours * (1 - 1e-9)
    assert s["energy_per_hour_kwh"] == pytest.approx(s["mean_power_w"] / 1e3)  # kWh per hour = mean kW
    c = study.summary.energy_criterion
    assert c.passed == (c.run_time_h >= 4.0)
    assert np.all(np.isfinite(study.energy["p_total_w"]))


def test_resistance_and_holding_energy_follow_the_preset(study):
    """The study books the driving resistance of the preset's coasting fit,
    m int (k0 |v| + k1 v^2) dt (each wheel carries its load share at its own rolling speed: 1 %
    for yaw and slip), and the steering drives' conversion losses are the holding power of the
    recorded steering torques (the thesis's holding regression, 1 kW at 60 N m)."""
    from wmds.powertrain import holding_power_w

    s = study.summary.energy
    ch = study.run.platform.channels
    dt = s["dt_s"]
    pt = D.powertrain
    v = np.hypot(ch["v_p_x_mps"], ch["v_p_y_mps"])
    w_res = D.platform.mass_kg * np.sum(pt.resistance_k0_mps2 * v + pt.resistance_k1_per_s * v * v) * dt
    assert s["losses_by_kind_kwh"]["driving_resistance"] * 3.6e6 == pytest.approx(w_res, rel=0.01)
    hold = sum(np.sum(holding_power_w(D, ch[f"steer_torque{i}_nm"])) for i in (1, 2, 3)) * dt
    assert s["losses_by_kind_kwh"]["steering_conversion"] * 3.6e6 == pytest.approx(hold, rel=1e-9)
    assert 900.0 <= float(holding_power_w(D, 60.0)) <= 1100.0


def test_summary_has_the_json_keys(study):
    # `wmds energy --json` before the typed results: the powertrain's summary, then the study's keys
    out = study.summary.to_dict()
    assert set(out) == set(study.energy.summary) | {"scale", "session_h", "energy_criterion", "tracking_rms_mps2",
                                                     "max_speed_mps", "beyond_friction_s"}
    assert list(out)[:len(study.energy.summary)] == list(study.energy.summary)
    assert set(out["energy_criterion"]) == {"passed", "run_time_h", "session_h", "margin_h", "margin_ratio"}
    json.dumps(out, allow_nan=False)


def test_figure_draws(study):
    from wmds.report._figures_power import energy_figure

    fig = energy_figure(study.energy)
    assert len(fig.axes) == 3


def _cli(capsys, *args):
    code = main(list(args))
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_cli_energy_json_keys(capsys):
    code, out, err = _cli(capsys, "energy", "--minutes", "0.5", "--scale", "0.7", "--json")
    assert code == 0, err
    s = json.loads(out)
    for key in ("energy_kwh", "energy_per_hour_kwh", "mean_power_w", "peak_power_w", "run_time_h", "min_soc",
                "energy_by_consumer_kwh", "energy_criterion"):
        assert key in s
    assert set(s["energy_by_consumer_kwh"]) == {"drive", "steering", "hexapod", "auxiliaries"}
    assert {"passed", "margin_h", "session_h"} <= set(s["energy_criterion"])
    code, out, err = _cli(capsys, "energy", "--minutes", "0.5", "--accumulator", "ideal")
    assert code == 0 and "run time" in out


@pytest.mark.parametrize("experiment, keys", [("coasting", ("k0_mps2", "k1_per_s")),
                                              ("holding", ("p2_w_per_nm2", "p1_w_per_nm", "p0_w"))])
def test_cli_identify_virtual(capsys, experiment, keys):
    """The virtual experiments give back the preset's values (``true_*``): the coasting fit of
    the thesis within 2 % (k0) / 3 % (k1) (slip, smoothed sign), the holding regression exactly
    (no noise)."""
    code, out, err = _cli(capsys, "powertrain", "identify", "--experiment", experiment, "--virtual", "--json")
    assert code == 0, err
    res = json.loads(out)
    assert all(k in res for k in keys)
    for k in keys:
        assert res[k] == pytest.approx(res[f"true_{k}"], rel=0.03, abs=1e-6)


def test_cli_identify_csv_and_errors(capsys, tmp_path):
    path = tmp_path / "coast.csv"
    t = np.arange(0, 30, 0.01)
    v = 6.0 - 0.2 * t
    rows = "\n".join(f"{a:.3f},{b:.5f}" for a, b in zip(t, v) if b > 0)
    path.write_text("t_s,v_mps\n" + rows + "\n")
    code, out, err = _cli(capsys, "powertrain", "identify", str(path), "--experiment", "coasting", "--json")
    assert code == 0, err
    # the log's deceleration also spins up/down the wheels: k0 = 0.2 (m + 3 J_w/R^2) / m
    from wmds.powertrain._identify import rotating_mass_kg
    m = D.platform.mass_kg
    assert json.loads(out)["k0_mps2"] == pytest.approx(0.2 * (m + rotating_mass_kg(D)) / m, rel=1e-6)
    code, out, err = _cli(capsys, "powertrain", "identify", "--experiment", "coasting", "--json")
    assert code == 1 and "--virtual" in err
    code, out, err = _cli(capsys, "energy", "--scale", "5", "--json")
    assert code == 1 and "--scale" in err
