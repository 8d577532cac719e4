"""Designs: presets, source tags, geometry and load physics, validation messages."""

from __future__ import annotations

import math
import re
import tomllib

import numpy as np
import pytest

from wmds import DesignError
from wmds.design import G, design_from_dict, design_to_toml, load_design, preset_names, preset_text
from wmds.tyre import VerticalCharacteristic

PRESETS = ("morpheus", "morpheus-vd2019", "full-scale")


def test_presets_shipped():
    assert set(PRESETS) <= set(preset_names())


@pytest.mark.parametrize("name", PRESETS)
def test_every_preset_value_has_a_source_tag(name):
    """09-presets.md: every value carries [F], [V] or [C] (or a combination like [F/V])."""
    untagged = []
    for lineno, line in enumerate(preset_text(name).splitlines(), 1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#") or stripped.startswith("["):
            continue
        if "=" in stripped and not re.search(r"#\s*\[(F|V|C)(/(F|V|C))*\]", stripped):
            untagged.append(f"{lineno}: {stripped}")
    assert not untagged, "values without source tag:\n" + "\n".join(untagged)


@pytest.mark.parametrize("name", PRESETS)
def test_preset_round_trip(name):
    design = load_design(name)
    again = design_from_dict(tomllib.loads(design_to_toml(design)))
    assert again == design


def test_morpheus_values_from_the_sources():
    d = load_design("morpheus")
    assert d.platform.mass_kg == 1302.0
    assert sum(d.platform.mass_breakdown_kg.values()) == pytest.approx(1302.0)
    assert d.accumulator.nominal_voltage_v * d.accumulator.capacity_ah == pytest.approx(5328.0)
    assert d.wheel_unit.drive.gear_ratio * d.wheel_unit.drive.motor_peak_torque_nm == pytest.approx(1200.0)


@pytest.mark.parametrize("name", PRESETS)
def test_wheel_geometry_is_an_equilateral_triangle(name):
    p = load_design(name).platform
    w = p.wheel_positions_m()
    sides = [np.linalg.norm(w[i] - w[(i + 1) % 3]) for i in range(3)]
    assert sides == pytest.approx([p.triangle_side_m] * 3, rel=1e-12)
    assert np.allclose(w.mean(axis=0), 0.0, atol=1e-12)  # centroid at the origin
    assert w[0, 1] == pytest.approx(0.0, abs=1e-12) and w[0, 0] > 0  # wheel 1 on +x


def _quasi_static_loads(p, ax, ay):
    """Wheel loads of the statically determinate three-point support, solved from the three
    equilibrium equations (vertical force, moments about x and y at the floor) by hand."""
    w = p.wheel_positions_m()
    m, h = p.mass_kg, p.cog_height_m
    # sum F_i = m g ; sum F_i y_i = m*ay*h (roll moment) ; sum F_i x_i = -m*ax*h (pitch)
    a = np.vstack([np.ones(3), w[:, 1], w[:, 0]])
    b = np.array([m * G, -m * ay * h, -m * ax * h])
    return np.linalg.solve(a, b)


@pytest.mark.parametrize("name", PRESETS)
def test_tipping_limit_is_where_a_wheel_load_reaches_zero(name):
    p = load_design(name).platform
    a_tip = p.tipping_acceleration_mps2()
    # Accelerating towards wheel 1 (+x) shifts load onto wheels 2 and 3 (the side at x = -r):
    # moment balance F1 R - (F2 + F3) r = -m a h with F1 = 0 gives a = g r / h.
    loads = _quasi_static_loads(p, a_tip, 0.0)
    assert loads[0] == pytest.approx(0.0, abs=1e-9 * p.mass_kg * G)
    assert loads.min() == pytest.approx(0.0, abs=1e-9 * p.mass_kg * G)
    assert loads.sum() == pytest.approx(p.mass_kg * G)
    # slightly below the limit every wheel still carries load; at rest each carries m g / 3
    assert _quasi_static_loads(p, 0.99 * a_tip, 0.0).min() > 0
    # the opposite direction tips about a corner only at g R / h = 2 a_tip
    assert _quasi_static_loads(p, -1.99 * a_tip, 0.0).min() > 0
    assert _quasi_static_loads(p, 0.0, 0.0) == pytest.approx([p.mass_kg * G / 3] * 3)
    # in any direction the limit is at least the inradius one
    for ang in np.linspace(0, 2 * np.pi, 13):
        assert _quasi_static_loads(p, a_tip * 0.999 * np.cos(ang), a_tip * 0.999 * np.sin(ang)).min() > 0


def test_morpheus_vd2019_tyre_reproduces_the_thesis_stiffness_and_frequency():
    """05-vertical.md: 1300 N/mm linearised at the static load and a 9.7 Hz static heave (the
    1050 kg configuration reconciles the two; issue 15)."""
    d = load_design("morpheus-vd2019")
    t = d.wheel_unit.tyre
    load = d.platform.mass_kg * G / 3
    ch = VerticalCharacteristic.of(t)
    k = ch.stiffness_npm(load)
    assert k == pytest.approx(1.3e6, rel=0.01)
    f = math.sqrt(k / (d.platform.mass_kg / 3)) / (2 * math.pi)
    assert f == pytest.approx(9.7, rel=0.002)
    # the static characteristic reproduces the load at the static deflection
    assert ch.force_n(ch.deflection_m(load)) == pytest.approx(load)


def _morpheus_dict():
    return tomllib.loads(preset_text("morpheus"))


def test_extends_overrides_only_given_values(tmp_path):
    f = tmp_path / "mine.toml"
    f.write_text('extends = "morpheus"\nname = "mine"\n[platform]\nmass_kg = 1400.0\n'
                 '[platform.mass_breakdown_kg]\nframe = 674.0\n')
    d = load_design(f)
    assert d.name == "mine" and d.platform.mass_kg == 1400.0
    assert d.platform.triangle_side_m == 2.3


@pytest.mark.parametrize(
    "section, key, value, words",
    [
        ("platform", "mass_kg", -5.0, ["platform.mass_kg", "-5.0", "greater than 0"]),
        ("platform", "cog_height_m", 3.0, ["cog_height_m", "overall_height_m"]),
        ("platform", "masss_kg", 1.0, ["platform.masss_kg", "unknown field"]),
        ("wheel_unit.tyre", "kind", "wooden", ["wheel_unit.tyre.kind", "solid", "pneumatic"]),
        ("operation", "max_acceleration_mps2", 20.0, ["tipping limit", "13.6"]),
        ("accumulator", "energy_wh", 9000.0, ["energy_wh", "5 %"]),
    ],
)
def test_bad_designs_are_explained(section, key, value, words):
    data = _morpheus_dict()
    target = data
    for part in section.split("."):
        target = target[part]
    target[key] = value
    if key == "mass_kg":
        data["platform"].pop("mass_breakdown_kg")
    with pytest.raises(DesignError) as info:
        design_from_dict(data, source="test.toml")
    msg = str(info.value)
    assert msg.startswith("test.toml")
    for w in words:
        assert w in msg, msg


def test_missing_section_and_bad_toml(tmp_path):
    data = _morpheus_dict()
    data.pop("accumulator")
    with pytest.raises(DesignError, match="accumulator: missing"):
        design_from_dict(data)
    bad = tmp_path / "bad.toml"
    bad.write_text("[platform\nmass_kg = 1\n")
    with pytest.raises(DesignError, match="not valid TOML"):
        load_design(bad)
    with pytest.raises(DesignError, match="neither a preset"):
        load_design(tmp_path / "absent.toml")


def test_driving_area_polygon():
    data = _morpheus_dict()
    data["driving_area"] = {"shape": "polygon", "vertices_m": [[-10, -10], [10, -10], [10, 10], [-10, 10]]}
    area = design_from_dict(data).driving_area
    assert area.contains(0.0, 0.0) and area.contains(9.9, -9.9) and not area.contains(10.1, 0.0)
    data["driving_area"] = {"shape": "polygon", "vertices_m": [[1, 1], [2, 1], [2, 2]]}
    with pytest.raises(DesignError, match="start point"):
        design_from_dict(data)


@pytest.mark.parametrize("name", PRESETS)
def test_every_preset_key_is_documented(name):
    from pathlib import Path

    doc = Path(__file__).resolve().parents[1] / "docs" / "parameters.md"
    if not doc.exists():
        pytest.skip("docs/parameters.md not in this tree")
    text = doc.read_text()

    def keys(d, prefix=""):
        for k, v in d.items():
            if isinstance(v, dict):
                yield from keys(v, f"{prefix}{k}.")
            else:
                yield f"{prefix}{k}"

    missing = [k for k in keys(tomllib.loads(preset_text(name)))
               if k not in ("schema_version", "name", "description") and f"`{k}`" not in text]
    assert not missing, f"keys of {name} not in docs/parameters.md: {missing}"


# --------------------------------------------------------------------------- steering check
def test_design_check_reports_the_90deg_steering_step(capsys, tmp_path):
    """``wmds design check``: the 90 deg steering step (time-optimal within the drive's limits,
    and the simulated rig's settling) against the 0.1 s requirement of the MORPHEUS table, with
    a pass/fail word; a design whose steering inertia is too large for its motor fails."""
    import json

    from wmds.cli import main
    from wmds.platform import SteeringDrive

    assert main(["design", "check", "--design", "morpheus", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    drive = SteeringDrive.from_design(load_design("morpheus"))
    assert data["valid"] is True
    assert data["steer_90deg_step_s"] == pytest.approx(drive.step_time_s(math.pi / 2)) == pytest.approx(0.093)
    assert data["steer_90deg_requirement_s"] == 0.1
    assert data["steer_90deg_step_ok"] is True
    assert 0.0 < data["steer_90deg_settle_s"] < 0.1
    assert data["steer_torque_max_nm"] <= data["steer_motor_torque_at_axis_nm"] == 1200.0
    assert data["steer_peak_power_w"] <= data["steer_motor_peak_power_w"] == 100.0e3
    assert main(["design", "check", "morpheus"]) == 0
    text = capsys.readouterr().out
    assert "90 deg steering step: 93.0 ms" in text and "requirement under 100 ms: PASS" in text
    # 1.5 kg m^2 read as the wheel unit alone, plus the EMRAX rotor reduced to the axis: the motor
    # caps the acceleration at 1200 N m / 2.55 kg m^2, 115.6 ms: FAIL
    heavy = tmp_path / "heavy.toml"
    heavy.write_text('extends = "morpheus"\nname = "heavy"\n[wheel_unit.steering]\ninertia_kgm2 = 2.5525\n')
    assert main(["design", "check", str(heavy), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["steer_90deg_step_ok"] is False
    assert data["steer_90deg_step_s"] == pytest.approx(2 * math.sqrt((math.pi / 2) * 2.5525 / 1200.0))
    assert main(["design", "check", str(heavy)]) == 0
    assert "FAIL" in capsys.readouterr().out
    # FILE or --design, exactly one
    assert main(["design", "check"]) == 1
    capsys.readouterr()
