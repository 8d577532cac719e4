"""``wmds run``: the main job on built-in defaults, written as report.html and summary.json."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from wmds import __version__, perception, surface
from wmds._io import atomic_write_text, json_default
from wmds.design import Design, load_design, preset_names
from wmds.report import _figures as figures
from wmds.report._html import Section, Table, figure_from_matplotlib, write_report
from wmds.report._summary import (
    MainJobAcceptable,
    MainJobDepthGauge,
    MainJobEnergy,
    MainJobFloor,
    MainJobHorizontal,
    MainJobLatency,
    MainJobPerception,
    MainJobSummary,
    MainJobVertical,
)
from wmds.scenario import scenario_stats, urban_parcours
from wmds.studies import (
    ASPHALT_DEPTH_GAUGE_M,
    DEFAULT_FLOOR_ROUGHNESS_M3,
    SESSION_H_DEFAULT,
    AcceptableSurfaceParams,
    acceptable_surface,
    floor_excitation,
    floor_overview,
    horizontal_run,
    running_total_vibration,
    vertical_params,
    vertical_response,
)
from wmds.vertical import modes

#: The urban drive of the report's horizontal section [chosen]: short enough for a quick run.
HORIZONTAL_MINUTES = 3.0
HORIZONTAL_SCALE = 0.7

#: Floor seeds of the report's acceptable-floor estimate [chosen]: 3, for a median and a spread.
VERTICAL_SEEDS = 3
#: Record of tyre loads for the report's indirect disturbances [chosen]: 1 min keeps `wmds run` quick.
REPORT_DISTURBANCE_MINUTES = 1.0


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


def _floor_sections(ov, asphalt_phi: float) -> tuple[Section, MainJobFloor]:
    windows = ov.depth_gauge_windows_m
    rel = ov.relation
    predicted = float(rel.depth_gauge(ov.roughness_coefficient_m3))
    est_class = surface.iso8608_class(ov.estimated_roughness_m3, 2.0)
    data = MainJobFloor(
        roughness_coefficient_m3=ov.roughness_coefficient_m3,
        waviness=ov.waviness,
        iso8608_class=ov.iso8608_class,
        seed=ov.seed,
        estimated_roughness_coefficient_m3=ov.estimated_roughness_m3,
        estimated_waviness=ov.estimated_waviness,
        estimated_iso8608_class=est_class,
        cut_roughness_coefficients_m3=tuple(ov.cut_roughness_m3.tolist()),
        cut_directions_deg=tuple(ov.cut_directions_deg.tolist()),
        depth_gauge_4m_mean_m=float(np.mean(windows)),
        depth_gauge_4m_p95_m=float(np.quantile(windows, 0.95)),
        depth_gauge_4m_max_m=float(np.max(windows)),
        depth_gauge_4m_predicted_mean_m=predicted,
    )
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
            f"mean depth gauge over 4 m {data.depth_gauge_4m_mean_m * 1e3:.2f} mm "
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


def _horizontal_section(design: Design, seed: int):
    motion = urban_parcours(HORIZONTAL_MINUTES, seed=seed)
    run = horizontal_run(design, motion, scale=HORIZONTAL_SCALE, record_every=10)
    s = run.summary
    stats = scenario_stats(motion)
    viol = s.threshold_violations
    verdict = (
        f"{HORIZONTAL_MINUTES:g} min of the synthetic urban parcours (seed {seed}) at scale {HORIZONTAL_SCALE:g}: "
        f"perceived horizontal specific force tracks the scaled demand with an r.m.s. error of "
        f"{s.tracking_rms_mps2:.3f} m/s^2 (the kinematic MCA alone: {s.mca_tracking_rms_mps2:.3f}); "
        f"largest friction use {s.max_friction_utilisation:.2f}; top speed {s.max_speed_mps:.2f} m/s; "
        f"farthest {s.max_distance_from_origin_m:.1f} m from the origin"
        + (" - the platform LEFT the driving area." if s.left_driving_area else " (inside the driving area).")
    )
    rows = [
        ["virtual car: distance, mean speed, standstill",
         f"{stats['distance_m']:.0f} m, {stats['mean_speed_mps'] * 3.6:.1f} km/h, {100 * stats['standstill_share']:.0f} %"],
        ["real-time factor of MCA + platform (1 kHz)", f"{s.realtime_factor:.0f}"],
        ["tracking r.m.s. (platform / kinematic MCA)",
         f"{s.tracking_rms_mps2:.3f} / {s.mca_tracking_rms_mps2:.3f} m/s^2"],
        ["largest tilt", f"{math.degrees(s.max_tilt_rad):.1f} deg"],
        ["threshold violations (tilt rate, tilt acceleration, washout)",
         f"{viol['tilt_rate']['count']}, {viol['tilt_acceleration']['count']}, {viol['washout_acceleration']['count']}"],
        ["demand beyond friction, wheel lift-off", f"{s.beyond_friction_s:.2f} s, {s.lift_off_s:.2f} s"],
        ["largest position error against the MCA reference", f"{s.max_position_error_m:.3f} m"],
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
    data = MainJobHorizontal(
        scale=s.scale, duration_s=s.duration_s, dt_s=s.dt_s, wall_time_s=s.wall_time_s,
        realtime_factor=s.realtime_factor, tracking_rms_mps2=s.tracking_rms_mps2,
        mca_tracking_rms_mps2=s.mca_tracking_rms_mps2, max_speed_mps=s.max_speed_mps,
        max_distance_from_origin_m=s.max_distance_from_origin_m, max_friction_utilisation=s.max_friction_utilisation,
        left_driving_area=s.left_driving_area, beyond_friction_s=s.beyond_friction_s, lift_off_s=s.lift_off_s,
        max_position_error_m=s.max_position_error_m, max_tilt_rad=s.max_tilt_rad,
        threshold_violations=s.threshold_violations, minutes=HORIZONTAL_MINUTES, seed=seed)
    return sec, data, motion, run


def _vertical_section(design: Design, motion, run, seed: int) -> tuple[Section, MainJobVertical]:
    from scipy import signal

    params = AcceptableSurfaceParams(disturbance_minutes=REPORT_DISTURBANCE_MINUTES)
    vp = vertical_params(design, params.tyre)
    pl = run.platform
    exc = floor_excitation(design, motion.t_s, pl.t_s, pl["x_m"], pl["y_m"], pl["psi_rad"], seed=seed, params=params)
    phi = DEFAULT_FLOOR_ROUGHNESS_M3
    res = vertical_response(vp, exc, phi)
    a_v = running_total_vibration(res, tau_s=params.tau_s)
    fs = 1.0 / float(motion.t_s[1] - motion.t_s[0])
    psd = {}
    for name, ch, w in (("z at the head (Wk)", "head_a_z_mps2", "Wk"), ("pitch (We), rad/s²", "pitch_acc_radps2", "We"),
                        ("roll (We), rad/s²", "roll_acc_radps2", "We")):
        aw = perception.weight(res[ch], fs, w)
        psd[name] = signal.welch(aw, fs=fs, nperseg=8192)
    threshold = design.perception.vibration_total_mps2
    share = float(np.mean(a_v > threshold))
    acc = acceptable_surface(design, exceedance=[0.0, 0.1, 0.5], seeds=VERTICAL_SEEDS, floor_seed0=seed,
                             motion=motion, horizontal=run, params=params)
    asphalt = acc.asphalt
    zero = acc.by_exceedance[0]
    verdict = (
        f"On the default floor ({phi * 1e6:g} cm^3, class {surface.iso8608_class(phi)}) the running total vibration "
        f"value at the driver's head reaches {a_v.max():.3g} m/s^2 and is above the {threshold:g} m/s^2 threshold "
        f"{share:.0%} of the time: the driver " + ("feels" if share > 0 else "does not feel")
        + f" the floor. Not to feel it at all ({HORIZONTAL_MINUTES:g}-min drive, s = {HORIZONTAL_SCALE:g}) the floor "
        f"needs a roughness coefficient of at most {zero.roughness_coefficient_m3 * 1e6:.3g} cm^3 (depth gauge over "
        f"4 m {zero.depth_gauge_4m_m * 1e3:.3g} mm, class {zero.iso8608_class}); asphalt (2 mm) is "
        + ("good enough." if asphalt.acceptable else
           f"{asphalt.roughness_coefficient_m3 / zero.roughness_coefficient_m3:.3g} times too rough.")
    )
    rows = [[f"{r.exceedance:.0%}", f"{r.roughness_coefficient_m3 * 1e6:.3g}",
             f"{r.roughness_coefficient_m3_range[0] * 1e6:.3g} ... {r.roughness_coefficient_m3_range[1] * 1e6:.3g}",
             f"{r.depth_gauge_4m_m * 1e3:.3g}", r.iso8608_class] for r in acc.by_exceedance]
    rows.append(["asphalt", f"{asphalt.roughness_coefficient_m3 * 1e6:.3g}", "", "2", surface.iso8608_class(
        asphalt.roughness_coefficient_m3)])
    modes_rows = [[m.name, f"{m.frequency_hz:.2f} Hz", f"{m.damping_ratio:.3f}"] for m in modes(vp)]
    sec = Section(
        "Vertical dynamics: the acceptable floor",
        verdict=verdict,
        paragraphs=[
            "The platform has no suspension: its solid tyres (nonlinear static characteristic, rolling "
            "factor, damping, loss of contact) carry the body in heave, pitch and roll. The floor is sampled "
            "under the three wheels along the simulated trajectory of the horizontal section; a_v is the 1-s "
            "running total vibration value at the head (z with Wk; pitch, roll with We and 0.40, 0.63 m/rad). "
            "The acceptable roughness is the largest one whose a_v stays above the threshold for at most the "
            "allowed share of the time (bracket and bisect in log roughness, nonlinear tyre), median and range "
            f"over {VERTICAL_SEEDS} floor realisations. This is a quick estimate on the short drive; the study "
            "proper is <code>wmds acceptable-surface --minutes 60 --seeds 5</code> and its <code>--grid</code> "
            "over scaling factors (docs/acceptable-surface.md).",
            f"On the 0 % floor: Weber ratio of floor-induced drive-force variations up to "
            f"{acc.weber_ratio_max:.3g} (1-7 m/s^2, isolated wheel at constant torque); static tilt on the "
            f"tyres under sustained acceleration up to {acc.tilt_deg_max:.3g} deg, direction error up to "
            f"{acc.direction_deviation_deg_max:.3g} deg (JND 6 deg).",
        ],
        tables=[Table(f"Acceptable floor (s = {acc.scale:g})", ["allowed time above threshold", "roughness, cm^3 (median)",
                                                     "range, cm^3", "depth gauge 4 m, mm", "ISO 8608 class"], rows),
                Table("Modes of the linearised model", ["mode", "natural frequency", "damping ratio"], modes_rows)],
        figures=[
            figure_from_matplotlib(figures.vertical_overview(exc.t_s, a_v, threshold, psd),
                                   "Running total vibration value at the head on the default floor; weighted PSDs"),
            figure_from_matplotlib(figures.acceptable_floor_bars(acc.by_exceedance,
                                                                 asphalt.roughness_coefficient_m3, phi),
                                   "Acceptable roughness beside the default floor and asphalt"),
        ],
    )
    data = MainJobVertical(
        default_floor_roughness_coefficient_m3=phi,
        a_v_max_mps2=float(a_v.max()),
        share_above_threshold=share,
        threshold_mps2=threshold,
        acceptable=MainJobAcceptable(
            roughness_coefficient_m3=acc.roughness_coefficient_m3,
            roughness_coefficient_m3_range=acc.roughness_coefficient_m3_range,
            depth_gauge_4m_m=acc.depth_gauge_4m_m, iso8608_class=acc.iso8608_class,
            exceedance_share=acc.exceedance_share, weber_ratio_max=acc.weber_ratio_max,
            tilt_deg_max=acc.tilt_deg_max, direction_deviation_deg_max=acc.direction_deviation_deg_max,
            by_exceedance=acc.by_exceedance, asphalt=acc.asphalt, scale=acc.scale, minutes=acc.minutes),
    )
    return sec, data


def _energy_section(design: Design, run) -> tuple[Section, MainJobEnergy]:
    from wmds.powertrain import evaluate_energy
    from wmds.report._figures_power import energy_figure

    energy = evaluate_energy(design, run.platform, mca=run.mca)
    s = energy.summary
    rt = s["run_time_h"]
    by = s["energy_by_consumer_kwh"]
    verdict = (
        f"{HORIZONTAL_MINUTES:g} min of urban driving at s = {HORIZONTAL_SCALE:g} draw {s['mean_power_w'] / 1e3:.2f} kW on "
        f"average ({s['energy_per_hour_kwh']:.2f} kWh per hour), peak {s['peak_power_w'] / 1e3:.1f} kW; at that rate the "
        f"{design.accumulator.energy_wh / 1e3:.3g} kWh accumulator lasts "
        + (f"{rt:.2f} h" if rt is not None else "longer than the drive shows")
        + f" against the {SESSION_H_DEFAULT:g} h session of the energy criterion: "
        + ("passed." if rt is None or rt >= SESSION_H_DEFAULT else "FAILED.")
        + " The criterion proper is for unscaled driving over an hour: <code>wmds energy --scale 1 --minutes 60</code>."
    )
    rows = [[name, f"{value:.3f}"] for name, value in by.items()]
    rows += [["recuperated", f"{s['recuperated_kwh']:.3f}"], ["losses", f"{s['losses_kwh']:.3f}"],
             ["total from the accumulator", f"{s['energy_kwh']:.3f}"]]
    sec = Section(
        "Power and energy",
        verdict=verdict,
        paragraphs=[
            "Consumers on the high-voltage accumulator (drives with their efficiency map, motoring and "
            "recuperating; steering with bore torque, holding power and inertia; hexapod) plus constant "
            "low-voltage auxiliaries, evaluated on the simulated platform of the horizontal section; the "
            "accumulator is an equivalent circuit (open-circuit voltage over state of charge, internal "
            "resistance, current and power limits). Many powertrain values are [chosen] estimates "
            "(docs/powertrain.md, docs/parameters.md).",
        ],
        tables=[Table("Energy by consumer, kWh", ["consumer", "energy"], rows)],
        figures=[figure_from_matplotlib(energy_figure(energy), "Power over time, energy by consumer, state of charge")],
    )
    data = MainJobEnergy(
        energy_kwh=s["energy_kwh"], energy_per_hour_kwh=s["energy_per_hour_kwh"], mean_power_w=s["mean_power_w"],
        peak_power_w=s["peak_power_w"], min_soc=s["min_soc"], run_time_h=s["run_time_h"],
        energy_by_consumer_kwh=s["energy_by_consumer_kwh"], recuperated_kwh=s["recuperated_kwh"],
        losses_kwh=s["losses_kwh"], session_h=SESSION_H_DEFAULT, scale=HORIZONTAL_SCALE, minutes=HORIZONTAL_MINUTES)
    return sec, data


def _latency_section(design: Design) -> tuple[Section, MainJobLatency]:
    from wmds.latency import CASE_DESCRIPTIONS, latency_summary_for_report
    from wmds.report._figures_latency import latency_figure

    lat = latency_summary_for_report(design)
    v = lat.verdict
    low = v.lower_limit

    def ms(x: float | None, fmt: str = ".0f", unit: str = " ms") -> str:  # None: a step never reached
        return "not reached" if x is None else f"{x * 1e3:{fmt}}{unit}"

    verdict = (
        f"Worst case {lat.worst_case} ({CASE_DESCRIPTIONS.get(lat.worst_case, '')}): IACL_50% "
        f"{ms(lat.worst_iacl50_s)} (limit {v.iacl50_limit_s * 1e3:.0f} ms, margin "
        f"{ms(v.iacl50_margin_s, '+.0f')}), IACL_gain {ms(lat.worst_iaclgain_s)} (limit "
        f"{v.iaclgain_limit_s * 1e3:.0f} ms, margin {ms(v.iaclgain_margin_s, '+.0f')}): "
        + ("passed" if v.passed else "FAILED")
        + f". Lower limit: the fastest cue ({ms(low.fastest_iaclgain_s)}) "
        + (f"does not lead the visual cue ({low.visual_latency_s * 1e3:.0f} ms)." if low.passed else
           f"leads the visual cue ({low.visual_latency_s * 1e3:.0f} ms) by "
           f"{ms(None if low.margin_s is None else -low.margin_s)}: "
           "delay the motion command or speed up the image.")
    )
    case_rows = [[c, CASE_DESCRIPTIONS.get(c, ""), ms(d.wmds_iacl50_max_s, unit=""),
                  ms(d.wmds_iaclgain_max_s, unit="")] for c, d in lat.per_case.items()]
    car_rows = [[r.condition, ms(r.wmds_iacl50_s, unit=""),
                 f"{r.electric_iacl50_s * 1e3:.0f} ({r.electric_vehicle})",
                 f"{r.combustion_iacl50_s * 1e3:.0f} ({r.combustion_vehicle})"] for r in lat.comparison.rows]
    sec = Section(
        "Motion-cue latency",
        verdict=verdict,
        paragraphs=[
            "Acceleration steps and 90 deg steering steps of the virtual car on the virtual prototype, the "
            "acceleration at the driver filtered as a measured signal would be (docs/latency.md); the quick "
            f"campaign here, the full one with <code>wmds latency</code>. Time-optimal 90 deg steering step: "
            f"{lat.steer_90deg_step_s * 1e3:.0f} ms (full-scale requirement "
            f"{lat.steer_90deg_requirement_s * 1e3:.0f} ms).",
        ],
        tables=[Table("Worst latency per case, ms", ["case", "condition", "IACL_50%", "IACL_gain"], case_rows),
                Table("IACL_50% when accelerating, ms", ["initial condition", "WMDS", "electric car", "combustion car"],
                      car_rows)],
        figures=[figure_from_matplotlib(latency_figure(design, lat),
                                        "Worst-case step response with its indicators; the WMDS against cars")],
    )
    data = MainJobLatency(worst_case=lat.worst_case, worst_iacl50_s=lat.worst_iacl50_s,
                          worst_iaclgain_s=lat.worst_iaclgain_s, steer_90deg_step_s=lat.steer_90deg_step_s,
                          verdict=lat.verdict)
    return sec, data


def _perception_section(design: Design) -> tuple[Section, MainJobPerception]:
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
    data = MainJobPerception(thresholds=th, weightings=tuple(perception.WEIGHTINGS))
    return sec, data


def run_main_job(design_name: str, out_dir: str | Path, *, seed: int = 1, progress: bool = True) -> MainJobSummary:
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
    MainJobSummary
        Its ``to_dict()`` is what is written to ``summary.json`` (keys carry units).
    """
    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    design = load_design(design_name)
    steps = ["floor", "relation", "horizontal", "vertical", "energy", "latency", "perception", "report"]
    with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(),
                  disable=not progress, transient=True) as bar:
        task = bar.add_task("wmds run: floor", total=len(steps))
        ov = floor_overview(seed=seed)
        bar.update(task, advance=1, description="wmds run: depth-gauge relation")
        asphalt_phi = float(ov.relation.roughness(ASPHALT_DEPTH_GAUGE_M))
        floor_sec, floor_data = _floor_sections(ov, asphalt_phi)
        bar.update(task, advance=1, description="wmds run: horizontal dynamics")
        hor_sec, hor_data, motion, run = _horizontal_section(design, seed)
        bar.update(task, advance=1, description="wmds run: vertical dynamics and the acceptable floor")
        ver_sec, ver_data = _vertical_section(design, motion, run, seed)
        bar.update(task, advance=1, description="wmds run: power and energy")
        en_sec, en_data = _energy_section(design, run)
        bar.update(task, advance=1, description="wmds run: motion-cue latency")
        lat_sec, lat_data = _latency_section(design)
        bar.update(task, advance=1, description="wmds run: perception")
        perc_sec, perc_data = _perception_section(design)
        bar.update(task, advance=1, description="wmds run: report")
        sections = [_design_section(design), floor_sec, hor_sec, ver_sec, en_sec, lat_sec, perc_sec]
        write_report(out_dir / "report.html", f"wmds report: {design.name}", sections,
                     {"wmds": __version__, "design": design.name, "floor seed": str(seed)})
        summary = MainJobSummary(
            wmds_version=__version__,
            design=design.name,
            floor=floor_data,
            depth_gauge_relation=MainJobDepthGauge(relation=ov.relation, asphalt_depth_gauge_m=ASPHALT_DEPTH_GAUGE_M,
                                                   asphalt_roughness_coefficient_m3=asphalt_phi),
            horizontal=hor_data,
            vertical=ver_data,
            energy=en_data,
            latency=lat_data,
            perception=perc_data,
            elapsed_s=time.perf_counter() - t0,
        )
        atomic_write_text(out_dir / "summary.json",
                          json.dumps(summary.to_dict(), indent=2, default=json_default) + "\n")
        bar.update(task, advance=1)
    return summary

