"""The acceptable floor with hexapod control and the hexapod's requirements (short drives)."""

from __future__ import annotations

import json
import math

import pytest

from wmds.design import load_design
from wmds.hexapod import design_control
from wmds.studies import AcceptableSurfaceParams, acceptable_surface, hexapod_requirements

DESIGN = load_design("morpheus-vd2019")


@pytest.fixture(scope="module")
def linear_pair():
    """Linear tyre (exact in one run): the acceptable roughness without and with CLC."""
    out = {}
    for control in ("none", "clc-ideal"):
        out[control] = acceptable_surface(DESIGN, minutes=1.0, seeds=1, disturbances=False,
                                          params=AcceptableSurfaceParams(tyre="linear", control=control))
    return out


def test_control_raises_the_acceptable_roughness_as_the_attenuation_predicts(linear_pair):
    """a_v scales with sqrt(Phi) and CLC divides the band's weighted r.m.s. by Lambda per DoF, so
    the acceptable roughness grows by about 1 / Lambda^2. Only about: the criterion is the peak
    of the 1-s running a_v, whose events sit near the tyre resonance where CLC attenuates more
    than its band average (measured: 4.8x against 1 / Lambda_heave^2 = 3.2), so the bounds are
    the worst DoF's prediction (minus 30 %) and twice the best one's."""
    des = design_control(DESIGN)
    gain = linear_pair["clc-ideal"].roughness_coefficient_m3 / linear_pair["none"].roughness_coefficient_m3
    lo = 1.0 / max(des.clc.heave.relative_attenuation, des.clc.pitch.relative_attenuation) ** 2
    hi = 1.0 / min(des.clc.heave.relative_attenuation, des.clc.pitch.relative_attenuation) ** 2
    assert 0.7 * lo < gain < 2.0 * hi
    assert gain > 1.0


def test_json_keys_with_control(linear_pair):
    d = linear_pair["clc-ideal"].to_dict()
    assert d["control"] == "clc-ideal"
    u = d["hexapod"]
    assert {"stroke_m", "velocity_mps", "acceleration_mps2", "stroke_limit_m", "within_limits"} <= set(u)
    assert 0 < u["stroke_m"] < u["stroke_limit_m"]
    assert "hexapod" not in linear_pair["none"].to_dict()
    json.dumps(d, allow_nan=False)


def test_requirements_scale_with_the_square_root_of_roughness():
    """Small floors: the loop is linear, so the legs' stroke grows with sqrt(Phi) (the solid tyre's
    nonlinearity and the dead time's rounding make it approximate: 10 %)."""
    r = hexapod_requirements(DESIGN, [1e-9, 1e-7], minutes=0.5)
    a, b = r.rows
    assert b.stroke_m / a.stroke_m == pytest.approx(math.sqrt(100), rel=0.1)
    assert b.velocity_mps / a.velocity_mps == pytest.approx(math.sqrt(100), rel=0.1)
    assert r.roughest_within_limits_m3 == pytest.approx(1e-7)


def test_cli_acceptable_surface_control(capsys):
    from wmds.cli import main

    assert main(["acceptable-surface", "--control", "clc-robust", "--tyre", "linear", "--minutes", "0.5",
                 "--seeds", "1", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["control"] == "clc-robust" and "hexapod" in d
    assert main(["acceptable-surface", "--control", "magic"]) == 1
    assert "clc-ideal" in capsys.readouterr().err


def test_cli_requirements(capsys, tmp_path):
    from wmds.cli import main

    assert main(["hexapod", "requirements", "--minutes", "0.5", "--roughness", "1e-8,1e-6", "--json",
                 "--out", str(tmp_path)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["rows"]) == 2 and d["rows"][0]["stroke_m"] > 0
    assert (tmp_path / "requirements.png").exists() and (tmp_path / "requirements.csv").exists()
    assert main(["hexapod", "requirements", "--roughness", "abc"]) == 1
    assert main(["hexapod", "requirements", "--control", "none"]) == 1
