"""``wmds run``: the main job on built-in defaults, written as report.html and summary.json."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from wmds import __version__, perception, surface
from wmds._io import atomic_write_text, json_default
from wmds.design import Design, load_design, preset_names
from wmds.report import _figures as figures
from wmds.report._html import Section, Table, figure_from_matplotlib, write_report
from wmds.scenario import scenario_stats, urban_parcours
from wmds.studies import floor_overview, horizontal_run

#: The urban drive of the report's horizontal section [chosen]: short enough for a quick run.
HORIZONTAL_MINUTES = 3.0
HORIZONTAL_SCALE = 0.7

#: Best depth gauge over 4 m that asphalt reaches (the theses' target), m.
ASPHALT_DEPTH_GAUGE_M = 2.0e-3


def _design_section(design: Design) -> Section:
    p, w, acc = design.platform, design.wheel_unit, design.accumulator
    rows = [
        ["mass", f"{p.mass_kg:g} kg"],
        ["centre-of-gravity height", f"{p.cog_height_m:g} m"],
        ["triangle side / circumradius", f"{p.triangle_side_m:g} m / {p.circumradius_m:.3f} m"],
        ["quasi-static tipping limit g r / h", f"{p.tipping_acceleration_mps2():.2f} m/s^2"],
        ["tyre", f"{w.tyre.name} ({w.tyre.kind}), r = {w.tyre.radius_m:g} m, mu = {w.tyre.peak_friction:g}"],
        ["drive", f"{w.drive.motor}, {w.drive.motor_peak_power_w / 1e3:g} kW peak, ratio {w.drive.gear_ratio:g}"],
        ["accumulator", f"{acc.energy_wh / 1e3:.3g} kWh, {acc.max_power_w / 1e3:g} kW max"],
        ["hexapod", f"{design.hexapod.model}, dead time {design.hexapod.dead_time_s * 1e3:g} ms"],
        ["driving area", design.driving_area.shape
         + (f", radius {design.driving_area.radius_m:g} m" if design.driving_area.radius_m else "")],
        ["operation", f"{design.operation.max_speed_mps:g} m/s, {design.operation.max_acceleration_mps2:g} m/s^2"],
    ]
    return Section(
        "Design",
        paragraphs=[f"{design.description or design.name}. Values and their sources: "
                    "<code>wmds design show " + (design.name if design.name in preset_names() else "FILE")
                    + "</code> and docs/parameters.md."],
        tables=[Table("Key parameters", ["quantity", "value"], rows)],
    )


def _floor_sections(ov, asphalt_phi: float) -> tuple[Section, dict[str, Any]]:
    windows = ov.depth_gauge_windows_m
    rel = ov.relation
    predicted = float(rel.depth_gauge(ov.roughness_coefficient_m3))
    est_class = surface.iso8608_class(ov.estimated_roughness_m3, 2.0)
    data = {
        "roughness_coefficient_m3": ov.roughness_coefficient_m3,
        "waviness": ov.waviness,
        "iso8608_class": ov.iso8608_class,
        "seed": ov.seed,
        "estimated_roughness_coefficient_m3": ov.estimated_roughness_m3,
        "estimated_waviness": ov.estimated_waviness,
        "estimated_iso8608_class": est_class,
        "cut_roughness_coefficients_m3": ov.cut_roughness_m3.tolist(),
        "cut_directions_deg": ov.cut_directions_deg.tolist(),
        "depth_gauge_4m_mean_m": float(np.mean(windows)),
        "depth_gauge_4m_p95_m": float(np.quantile(windows, 0.95)),
        "depth_gauge_4m_max_m": float(np.max(windows)),
        "depth_gauge_4m_predicted_mean_m": predicted,
    }
    rows = [
        [f"{d:g} deg", f"{phi * 1e6:.3g}", f"{a.waviness:.3g}", surface.iso8608_class(phi, 2.0)]
        for d, phi, a in zip(ov.cut_directions_deg, ov.cut_roughness_m3, ov.cut_analyses)
    ]
    sec = Section(
        "Driving surface (ISO 8608)",
        verdict=(
            f"Default floor: roughness coefficient {ov.roughness_coefficient_m3 * 1e6:.3g} cm^3 (class "
            f"{ov.iso8608_class}); estimated from {len(rows)} straight cuts through the generated 2-D floor: "
            f"{ov.estimated_roughness_m3 * 1e6:.3g} cm^3, waviness {ov.estimated_waviness:.3g} (class {est_class}); "
            f"mean depth gauge over 4 m {data['depth_gauge_4m_mean_m'] * 1e3:.2f} mm "
            f"(relation: {predicted * 1e3:.2f} mm)."
        ),
        paragraphs=[
            "The floor is an isotropic Gaussian surface whose every straight cut has the one-sided "
            "displacement PSD Phi_h(Omega) = Phi_0 (Omega / 1 rad/m)^-w. The default is a documented choice "
            "[chosen]: a very good hall floor at the mean of ISO 8608 class A (see docs/surface.md).",
            f"Best asphalt reaches a depth gauge of about {ASPHALT_DEPTH_GAUGE_M * 1e3:g} mm over 4 m; by the "
            f"Monte-Carlo relation that is a roughness coefficient of {asphalt_phi * 1e6:.3g} cm^3 "
            f"(class {surface.iso8608_class(asphalt_phi, 2.0)}).",
        ],
        tables=[Table("Estimates per cut", ["direction", "roughness, cm^3", "waviness", "class"], rows)],
        figures=[
            figure_from_matplotlib(figures.floor_psd(ov, asphalt_phi_m3=asphalt_phi),
                                   "Displacement PSD of the cuts against the ISO 8608 class limits"),
            figure_from_matplotlib(figures.floor_map(ov), "A 10 m x 10 m window of the default floor"),
            figure_from_matplotlib(figures.depth_gauge_histogram(windows, predicted, 4.0),
                                   "Depth gauge over 4 m of every window along the cuts"),
            figure_from_matplotlib(
                figures.depth_gauge_relation(rel, floor_phi_m3=ov.roughness_coefficient_m3,
                                             asphalt_depth_m=ASPHALT_DEPTH_GAUGE_M),
                "Monte-Carlo relation between mean depth gauge over 4 m and roughness coefficient"),
        ],
    )
    return sec, data


def _horizontal_section(design: Design, seed: int) -> tuple[Section, dict[str, Any]]:
    motion = urban_parcours(HORIZONTAL_MINUTES, seed=seed)
    run = horizontal_run(design, motion, scale=HORIZONTAL_SCALE, record_every=10)
    s = run.summary
    stats = scenario_stats(motion)
    viol = s["threshold_violations"]
    verdict = (
        f"{HORIZONTAL_MINUTES:g} min of the synthetic urban parcours (seed {seed}) at scale {HORIZONTAL_SCALE:g}: "
        f"perceived horizontal specific force tracks the scaled demand with an r.m.s. error of "
        f"{s['tracking_rms_mps2']:.3f} m/s^2 (the kinematic MCA alone: {s['mca_tracking_rms_mps2']:.3f}); "
        f"largest friction use {s['max_friction_utilisation']:.2f}; top speed {s['max_speed_mps']:.2f} m/s; "
        f"farthest {s['max_distance_from_origin_m']:.1f} m from the origin"
        + (" - the platform LEFT the driving area." if s["left_driving_area"] else " (inside the driving area).")
    )
    rows = [
        ["virtual car: distance, mean speed, standstill",
         f"{stats['distance_m']:.0f} m, {stats['mean_speed_mps'] * 3.6:.1f} km/h, {100 * stats['standstill_share']:.0f} %"],
        ["real-time factor of MCA + platform (1 kHz)", f"{s['realtime_factor']:.0f}"],
        ["tracking r.m.s. (platform / kinematic MCA)",
         f"{s['tracking_rms_mps2']:.3f} / {s['mca_tracking_rms_mps2']:.3f} m/s^2"],
        ["largest tilt", f"{math.degrees(s['max_tilt_rad']):.1f} deg"],
        ["threshold violations (tilt rate, tilt acceleration, washout)",
         f"{viol['tilt_rate']['count']}, {viol['tilt_acceleration']['count']}, {viol['washout_acceleration']['count']}"],
        ["demand beyond friction, wheel lift-off", f"{s['beyond_friction_s']:.2f} s, {s['lift_off_s']:.2f} s"],
        ["largest position error against the MCA reference", f"{s['max_position_error_m']:.3f} m"],
    ]
    sec = Section(
        "Horizontal dynamics: urban drive",
        verdict=verdict,
        paragraphs=[
            "Scenario -> WMDS ideal MCA (scaling, tilt coordination within 6 deg/s and 6 deg/s^2, no "
            "translational high-pass, washout below the 0.17 m/s^2 threshold) -> motion control (load-"
            "proportional force distribution, kinematic steering with slip-angle feed-forward) -> planar "
            "platform with three wheel units and transient Magic Formula tyres, at 1 kHz. The hexapod is "
            "taken as ideal here (it realises the MCA's tilt exactly). Passages through standstill, where the "
            "wheels must re-orient before they can push, dominate the tracking error "
            "(docs/platform-dynamics.md).",
        ],
        tables=[Table("Urban drive", ["quantity", "value"], rows)],
        figures=[
            figure_from_matplotlib(figures.horizontal_overview(run),
                                   "Trajectory; demanded vs perceived specific force; speed and distance"),
            figure_from_matplotlib(figures.wheel_units(run), "Friction utilisation and steering angles per wheel"),
        ],
    )
    data = {k: v for k, v in s.items() if k != "design"}
    data.update({"minutes": HORIZONTAL_MINUTES, "seed": seed})
    return sec, data


def _perception_section(design: Design) -> tuple[Section, dict[str, Any]]:
    th = design.perception
    rows = [
        ["total vibration value (1 s running)", f"{th.vibration_total_mps2:g} m/s^2"],
        ["tilt rate", f"{math.degrees(th.tilt_rate_radps):.3g} deg/s"],
        ["tilt acceleration", f"{math.degrees(th.tilt_acceleration_radps2):.3g} deg/s^2"],
        ["translational acceleration", f"{th.translational_acceleration_mps2:g} m/s^2"],
        ["maximum tilt for tilt coordination", f"{math.degrees(th.tilt_max_rad):.3g} deg"],
        ["Weber coefficient", f"{th.weber_coefficient:g}"],
        ["direction JND", f"{math.degrees(th.direction_jnd_rad):.3g} deg"],
    ]
    f = np.array([1.0, 2.0, 4.0, 8.0, 16.0])
    wrows = [[n] + [f"{v:.3f}" for v in perception.weighting_factor(n, f)] for n in perception.WEIGHTINGS]
    sec = Section(
        "Perception (ISO 2631-1)",
        paragraphs=[
            "Frequency weightings of ISO 2631-1 / ISO 8041-1 computed from their analog definitions; "
            "total vibration value a_v = sqrt(sum k_j^2 a_wj^2) with k = 1 (x, y, z), 0.63, 0.40, "
            "0.20 m/rad (roll, pitch, yaw). Evaluate a measured or simulated record with "
            "<code>wmds vibration evaluate FILE</code>.",
        ],
        tables=[
            Table("Perception thresholds of this design", ["threshold", "value"], rows),
            Table("Weighting factors |W(f)|", ["weighting"] + [f"{v:g} Hz" for v in f], wrows),
        ],
        figures=[figure_from_matplotlib(figures.weightings(), "ISO 2631-1 frequency weightings")],
    )
    data = {**th.model_dump(), "weightings": list(perception.WEIGHTINGS)}
    return sec, data


def run_main_job(design_name: str, out_dir: str | Path, *, seed: int = 1, progress: bool = True) -> dict:
    """Run the main job and write ``report.html`` and ``summary.json`` into ``out_dir``.

    Parameters
    ----------
    design_name : str
        Preset name or design TOML file.
    out_dir : path-like
        Output folder (created if needed).
    seed : int
        Seed of the default floor.
    progress : bool
        Show a progress bar on the terminal.

    Returns
    -------
    dict
        The summary written to ``summary.json`` (keys carry units).
    """
    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    design = load_design(design_name)
    steps = ["floor", "relation", "horizontal", "perception", "report"]
    with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(),
                  disable=not progress, transient=True) as bar:
        task = bar.add_task("wmds run: floor", total=len(steps))
        ov = floor_overview(seed=seed)
        bar.update(task, advance=1, description="wmds run: depth-gauge relation")
        asphalt_phi = float(ov.relation.roughness(ASPHALT_DEPTH_GAUGE_M))
        floor_sec, floor_data = _floor_sections(ov, asphalt_phi)
        bar.update(task, advance=1, description="wmds run: horizontal dynamics")
        hor_sec, hor_data = _horizontal_section(design, seed)
        bar.update(task, advance=1, description="wmds run: perception")
        perc_sec, perc_data = _perception_section(design)
        bar.update(task, advance=1, description="wmds run: report")
        sections = [_design_section(design), floor_sec, hor_sec, perc_sec]
        summary = {
            "wmds_version": __version__,
            "design": design.name,
            "floor": floor_data,
            "depth_gauge_relation": {**ov.relation.to_dict(),
                                     "asphalt_depth_gauge_m": ASPHALT_DEPTH_GAUGE_M,
                                     "asphalt_roughness_coefficient_m3": asphalt_phi},
            "horizontal": hor_data,
            "perception": perc_data,
        }
        write_report(out_dir / "report.html", f"wmds report: {design.name}", sections,
                     {"wmds": __version__, "design": design.name, "floor seed": str(seed)})
        summary["elapsed_s"] = time.perf_counter() - t0
        atomic_write_text(out_dir / "summary.json", json.dumps(summary, indent=2, default=json_default) + "\n")
        bar.update(task, advance=1)
    return summary

