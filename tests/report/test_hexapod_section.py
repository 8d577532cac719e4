"""The hexapod section of the main job's report, built from real (small) study results: its tables
carry the studies' values, its summary the same values, its figures are rendered."""

from __future__ import annotations

import base64
import math

import pytest

from wmds import hexapod, surface
from wmds.design import load_design
from wmds.report._main_job import _hexapod_section_from, _usage_per_exceedance
from wmds.report._summary import MainJobHexapod
from wmds.scenario import urban_parcours
from wmds.studies import (
    AcceptableSurfaceParams,
    acceptable_surface,
    hexapod_requirements,
    horizontal_run,
)

DOFS = ("heave", "pitch", "roll")


@pytest.fixture(scope="module")
def built():
    design = load_design("morpheus")
    ctrl = hexapod.design_control(design)
    rob = hexapod.robustness(design, variant="robust", frequency_factors=[0.9, 1.0, 1.2, 1.5],
                             damping_factors=[0.5, 1.0, 1.5], dead_times_s=[0.0, 0.02, 0.04, 0.06])
    motion = urban_parcours(0.5, seed=1)
    run = horizontal_run(design, motion, scale=0.7, record_every=10)
    kw = {"exceedance": [0.0, 0.5], "seeds": 1, "floor_seed0": 1, "motion": motion, "horizontal": run,
          "disturbances": False}
    without = acceptable_surface(design, params=AcceptableSurfaceParams(), **kw)
    with_ctrl = acceptable_surface(design, params=AcceptableSurfaceParams(control="clc-ideal"), **kw)
    # the roughest floor makes the legs exceed a limit (the verdict's "up to class X" branch)
    req = hexapod_requirements(design, roughnesses_m3=(1e-8, 1e-6, 1e-3), minutes=0.5, seed=1)
    sec, data = _hexapod_section_from(ctrl, rob, without, with_ctrl, req)
    return {"ctrl": ctrl, "rob": rob, "without": without, "acc": with_ctrl, "req": req, "sec": sec, "data": data}


def _table(sec, start: str):
    return next(t for t in sec.tables if t.caption.startswith(start))


def _num(cell: str) -> float:
    return float(cell.strip().rstrip("%"))


def _close(cell: str, value: float) -> bool:
    """A table cell shows ``value`` to its displayed precision (3 significant digits or 2 decimals)."""
    return _num(cell) == pytest.approx(value, rel=6e-3, abs=6e-3)


def test_attenuation_table_carries_the_control_design(built):
    ctrl, sec = built["ctrl"], built["sec"]
    t = _table(sec, "Attenuation per DoF")
    col = {h: i for i, h in enumerate(t.header)}
    assert [r[0] for r in t.rows] == list(DOFS)
    bw = {"heave": ctrl.command_bandwidth_hz, "pitch": ctrl.command_bandwidth_pitch_hz,
          "roll": ctrl.command_bandwidth_roll_hz}
    for row in t.rows:
        c, o = getattr(ctrl.clc, row[0]), getattr(ctrl.olc, row[0])
        assert _close(row[col["CLC Λ"]], c.relative_attenuation)
        assert _close(row[col["CLC Λ, dB"]], c.relative_attenuation_db)
        assert _close(row[col["phase margin, deg"]], c.phase_margin_deg)
        gm = row[col["gain margin, dB"]]
        assert gm == "–" if math.isinf(c.gain_margin_db) else _close(gm, c.gain_margin_db)
        assert row[col["CLC stable"]] == ("yes" if c.stable else "NO")
        assert row[col["OLC stable without dead time"]] == ("yes" if o.stable_without_dead_time else "no")
        assert row[col[f"OLC stable with {ctrl.dead_time_s * 1e3:g} ms"]] == ("yes" if o.stable else "no")
        lam = row[col["OLC Λ"]]
        assert lam == "–" if o.relative_attenuation is None else _close(lam, o.relative_attenuation)
        assert _close(row[col["command bandwidth, Hz"]], bw[row[0]])


def test_robustness_table_and_summary(built):
    rob, sec, data = built["rob"], built["sec"], built["data"]
    t = _table(sec, "Robustness")
    for row in t.rows:
        d = getattr(rob, row[0])
        assert _num(row[1]) / 100.0 == pytest.approx(d.max_stable_frequency_increase, abs=5e-3)
        assert _num(row[2]) * 1e-3 == pytest.approx(d.dead_time_break_even_s)
        assert getattr(data, f"robust_{row[0]}_dead_time_break_even_s") == d.dead_time_break_even_s
    assert f"{rob.heave.dead_time_break_even_s * 1e3:g} ms (heave)" in sec.verdict


def test_acceptable_floor_table_with_and_without_control(built):
    without, acc, req, sec = built["without"], built["acc"], built["req"], built["sec"]
    t = _table(sec, "Acceptable floor with and without control")
    col = {h: i for i, h in enumerate(t.header)}
    assert len(t.rows) == len(acc.by_exceedance) == len(without.by_exceedance)
    for row, r, w in zip(t.rows, acc.by_exceedance, without.by_exceedance):
        assert _num(row[0]) / 100.0 == pytest.approx(r.exceedance)
        assert _close(row[col["roughness without control, cm^3"]], w.roughness_coefficient_m3 * 1e6)
        assert _close(row[col["with control, cm^3"]], r.roughness_coefficient_m3 * 1e6)
        assert _close(row[col["depth gauge 4 m with control, mm"]], r.depth_gauge_4m_m * 1e3)
        assert row[col["ISO 8608 class with control"]] == r.iso8608_class
        use = acc.seeds[0].by_exceedance[f"{r.exceedance:g}"].hexapod  # one seed: its use is the largest
        assert _close(row[col["stroke, mm"]], use.stroke_m * 1e3)
        assert _close(row[col["velocity, m/s"]], use.velocity_mps)
        assert _close(row[col["acceleration, m/s²"]], use.acceleration_mps2)
        assert row[col["within limits"]] == ("yes" if use.within_limits else "NO")
    # exceedance 0: the section's summary is the study's headline
    data = built["data"]
    assert data.acceptable_roughness_with_control_m3 == acc.roughness_coefficient_m3
    assert data.acceptable_roughness_without_control_m3 == without.roughness_coefficient_m3
    assert data.hexapod_stroke_used_m == acc.hexapod.stroke_m == _usage_per_exceedance(acc, 0.0)[0]
    assert data.asphalt_acceptable_with_control == acc.asphalt.acceptable
    assert data.hexapod_stroke_limit_m == req.stroke_limit_m
    assert ("asphalt (2 mm) is acceptable with control" in sec.verdict) == acc.asphalt.acceptable


def test_requirements_table_figure_and_verdict(built):
    req, sec, data = built["req"], built["sec"], built["data"]
    t = _table(sec, "Hexapod requirements")
    assert len(t.rows) == len(req.rows)
    for row, r in zip(t.rows, sorted(req.rows, key=lambda r: r.roughness_coefficient_m3)):
        assert _close(row[0], r.roughness_coefficient_m3 * 1e6)
        assert row[1] == r.iso8608_class
        assert _close(row[2], r.depth_gauge_4m_m * 1e3)
        assert _close(row[3], r.stroke_m * 1e3)
        assert _close(row[4], r.velocity_mps)
        assert _close(row[5], r.acceleration_mps2)
        assert _close(row[6], r.a_v_max_mps2)
        assert row[7] == ("yes" if r.within_limits else "NO")
    assert data.requirements_roughest_within_limits_m3 == req.roughest_within_limits_m3
    assert not req.rows[-1].within_limits  # 1000 cm^3 is far beyond what the legs can follow
    ok = req.roughest_within_limits_m3
    assert f"up to {ok * 1e6:.3g} cm^3 (class {surface.iso8608_class(ok)})" in sec.verdict


def test_verdict_names_clc_and_olc(built):
    ctrl, sec = built["ctrl"], built["sec"]
    h = ctrl.clc.heave
    word = "attenuates" if h.relative_attenuation < 1 else "amplifies"
    assert f"{word} heave by {abs(h.relative_attenuation_db):.1f} dB with {h.phase_margin_deg:.0f}° phase margin" \
        in sec.verdict
    assert f"with the {ctrl.dead_time_s * 1e3:g} ms dead time" in sec.verdict


def test_figures_are_rendered_and_summary_is_json(built):
    sec, data = built["sec"], built["data"]
    assert len(sec.figures) == 3
    for fig in sec.figures:
        assert base64.b64decode(fig.png_base64)[:8] == b"\x89PNG\r\n\x1a\n"
    assert isinstance(data, MainJobHexapod)
    d = data.to_dict()
    assert d["clc_heave_relative_attenuation"] == built["ctrl"].clc.heave.relative_attenuation
    assert {"clc_heave_phase_margin_deg", "acceptable_roughness_with_control_m3", "hexapod_stroke_used_m",
            "requirements_roughest_within_limits_m3", "olc_roll_relative_attenuation"} <= set(d)
    assert all(isinstance(r, dict) for r in d["requirements_rows"])
