"""The solid/pneumatic tyre comparison (``wmds vertical compare-tyres``): the physics it reports
against independent routes, its resumption and its bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from wmds import ParameterError
from wmds.design import load_design
from wmds.platform import quasi_static_wheel_loads
from wmds.studies import AcceptableSurfaceParams, tyre_comparison, vertical_params

DESIGN = load_design("morpheus-vd2019")
PARAMS = AcceptableSurfaceParams(disturbance_minutes=0.5)


@pytest.fixture(scope="module")
def cmp(tmp_path_factory):
    out = tmp_path_factory.mktemp("tyres")
    res = tyre_comparison(DESIGN, scales=(0.7,), exceedances=(0.0, 0.1), controls=("clc-ideal",), minutes=1.0,
                          params=PARAMS, out_dir=out)
    return res, out


def test_rows_and_reference(cmp):
    res, _ = cmp
    assert res.tyres == ("solid", "pneumatic")
    ref = res.floor("solid", 0.7, 0.0)
    assert ref.ratio_to_reference == 1.0
    assert res.reference_roughness_coefficient_m3 == ref.roughness_coefficient_m3
    pn = res.floor("pneumatic", 0.7, 0.0)
    assert pn.ratio_to_reference == pytest.approx(pn.roughness_coefficient_m3 / ref.roughness_coefficient_m3)
    # allowing 10 % of the time above the threshold never asks for a smoother floor
    for t in res.tyres:
        assert res.floor(t, 0.7, 0.1).roughness_coefficient_m3 >= res.floor(t, 0.7, 0.0).roughness_coefficient_m3
    assert {(r.tyre, r.control) for r in res.floors} == {("solid", "none"), ("pneumatic", "none"),
                                                         ("solid", "clc-ideal"), ("pneumatic", "clc-ideal")}
    assert res.roughness_ratio_min <= res.roughness_ratio_max


def test_psd_peaks_at_each_tyres_heave_mode(cmp):
    """The weighted vertical PSD at the head peaks at the tyre-sprung heave mode of each tyre (the
    pneumatic tyre's is the lower), within the Welch resolution plus 5 %."""
    res, _ = cmp
    vib = {v.tyre: v for v in res.vibration}
    for v in vib.values():
        assert v.psd_peak_z_hz == pytest.approx(v.heave_frequency_hz, rel=0.05, abs=0.25)
    assert vib["pneumatic"].heave_frequency_hz < 0.7 * vib["solid"].heave_frequency_hz
    p = res.psd["solid"]
    df = p.f_hz[1] - p.f_hz[0]
    assert df == pytest.approx(1000.0 / 8192)
    # Parseval: the PSD integrates to the weighted mean square
    assert math.sqrt(np.sum(p.z_m2ps4_per_hz) * df) == pytest.approx(vib["solid"].weighted_rms_z_mps2, rel=0.05)


def test_static_tilt_follows_the_tyre_stiffness(cmp):
    """Under a sustained acceleration the body tilts by the load transfer over the tyre stiffness:
    an independent estimate from the quasi-static wheel loads and each tyre's deflection law (the
    tilt of the plane through the deflected contact points, all directions) gives the study's
    largest tilt within 1 %."""
    res, _ = cmp
    vib = {v.tyre: v for v in res.vibration}
    for tyre in res.tyres:
        vp = vertical_params(DESIGN, tyre)
        w = np.asarray(vp.wheel_positions_m)
        a = max(x for x in PARAMS.disturbance_accelerations_mps2
                if all(quasi_static_wheel_loads(w, vp.mass_kg, DESIGN.platform.cog_height_m,
                                                x * np.cos(b), x * np.sin(b), g=vp.g).min() > 0
                       for b in np.linspace(0, 2 * np.pi, 72, endpoint=False)))
        best = 0.0
        for b in np.linspace(0, 2 * np.pi, 72, endpoint=False):
            loads = quasi_static_wheel_loads(w, vp.mass_kg, DESIGN.platform.cog_height_m, a * np.cos(b), a * np.sin(b),
                                             g=vp.g)
            dz = -vp.deflection_change_m(loads)
            m = np.column_stack([np.ones(3), -w[:, 0], w[:, 1]])
            z, th, ph = np.linalg.solve(m, dz)
            best = max(best, math.degrees(math.hypot(th, ph)))
        assert vib[tyre].tilt_deg_max == pytest.approx(best, rel=0.01)
    # the softer pneumatic tyre tilts more, about in the ratio of the static stiffnesses
    k = {t: vertical_params(DESIGN, t).rolling_stiffness_npm for t in res.tyres}
    ratio = vib["pneumatic"].tilt_deg_max / vib["solid"].tilt_deg_max
    assert ratio == pytest.approx(k["solid"] / k["pneumatic"], rel=0.35)
    assert ratio > 1.0


def test_control_rows(cmp):
    res, _ = cmp
    ctl = {(c.tyre, c.control): c for c in res.control}
    assert set(ctl) == {(t, c) for t in res.tyres for c in ("clc-ideal", "clc-robust")}
    assert all(c.stable and c.phase_margin_min_deg >= 60.0 - 1e-6 for c in ctl.values())
    assert ctl["solid", "clc-ideal"].second_zero_heave_hz == 0.0
    assert ctl["pneumatic", "clc-ideal"].second_zero_heave_hz > 0.0
    assert ctl["pneumatic", "clc-ideal"].attenuation_heave_db < 0.0
    # control helps the locked floor of each tyre
    for t in res.tyres:
        assert res.floor(t, 0.7, 0.0, "clc-ideal").roughness_coefficient_m3 > res.floor(t, 0.7, 0.0).roughness_coefficient_m3


def test_resumes_from_its_points(cmp):
    res, out = cmp
    again = tyre_comparison(DESIGN, scales=(0.7,), exceedances=(0.0, 0.1), controls=("clc-ideal",), minutes=1.0,
                            params=PARAMS, out_dir=out)
    assert again.points_reused == 4
    assert [r.to_dict() for r in again.floors] == [r.to_dict() for r in res.floors]
    assert len(list((out / "points").glob("*.json"))) == 4
    json.dumps(res.to_dict(), allow_nan=False)
    assert "psd" not in res.to_dict()


@pytest.mark.parametrize("kwargs, match", [
    ({"tyres": ("solid", "solid")}, "different tyres"),
    ({"tyres": ("solid", "wooden")}, "wooden"),
    ({"controls": ("olc",)}, "clc-ideal"),
    ({"scales": (0.7, 0.7)}, "once"),
    ({"scales": (3.0,)}, "scale"),
    ({"exceedances": (1.0,)}, "exceedance"),
    ({"seeds": 0}, "seeds"),
    ({"minutes": -1.0}, "minutes"),
])
def test_bad_arguments_fail_before_any_work(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        tyre_comparison(DESIGN, **kwargs)


def test_cli_bad_input(tmp_path, capsys):
    from wmds.cli import main

    assert main(["vertical", "compare-tyres", "--tyres", "solid,solid"]) == 1
    assert "different" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["vertical", "compare-tyres", "--out", str(blocker / "sub")]) == 1
    assert "cannot write" in capsys.readouterr().err
    assert main(["vertical", "compare-tyres", "--scales", "a"]) == 1
