"""``wmds run``: the main job on built-in defaults, written as report.html and summary.json."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

from wmds import __version__, perception, surface
from wmds._io import atomic_write_text, json_default
from wmds._progress import StudyProgress
from wmds.design import Design, load_design, preset_names
from wmds.report import _figures as figures
from wmds.report._html import Section, Table, figure_from_matplotlib, write_report
from wmds.report._summary import (
    MainJobAcceptable,
    MainJobDepthGauge,
    MainJobEnergy,
    MainJobFloor,
    MainJobHexapod,
    MainJobHorizontal,
    MainJobLatency,
    MainJobPerception,
    MainJobSummary,
    MainJobTyre,
    MainJobTyres,
    MainJobVerdict,
    MainJobVerdicts,
    MainJobVertical,
)
from wmds.scenario import scenario_stats, urban_parcours
from wmds.studies import (
    ASPHALT_DEPTH_GAUGE_M,
    DEFAULT_FLOOR_ROUGHNESS_M3,
    SESSION_H_DEFAULT,
    COMPARISON_TYRES,
    AcceptableSurfaceParams,
    acceptable_surface,
    floor_excitation,
    floor_overview,
    hexapod_requirements,
    horizontal_run,
    running_total_vibration,
    tyre_comparison,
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

#: Exceedances of the report's acceptable-floor estimate (with and without control).
REPORT_EXCEEDANCES = (0.0, 0.1, 0.5)
#: Control of the report's acceptable floor with the hexapod [chosen]: the designed CLC.
REPORT_CONTROL = "clc-ideal"
#: Urban drive of the report's hexapod-requirements sweep [chosen]: 2 min keeps `wmds run` quick.
REQUIREMENTS_MINUTES = 2.0


def _acceptable_params(control: str = "none") -> AcceptableSurfaceParams:
    """The acceptable-surface parameters of the report (the vertical and the hexapod section)."""
    return AcceptableSurfaceParams(disturbance_minutes=REPORT_DISTURBANCE_MINUTES, control=control)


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

    params = _acceptable_params()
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
    acc = acceptable_surface(design, exceedance=list(REPORT_EXCEEDANCES), seeds=VERTICAL_SEEDS, floor_seed0=seed,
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
            "Transient horizontal-dynamic disturbances (the body pitched and rolled on its tyres when the "
            "platform accelerates; thresholds 0.17 m/s², 6 °/s, 6 °/s² at the head; "
            "<code>wmds vertical transient</code>): " + " ".join(acc.transient.findings()),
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
            by_exceedance=acc.by_exceedance, asphalt=acc.asphalt, scale=acc.scale, minutes=acc.minutes,
            transient_ok=acc.transient_ok, transient_max_horizontal_accel_mps2=acc.transient_max_horizontal_accel_mps2),
    )
    return sec, data


_DOF_NAMES = ("heave", "pitch", "roll")


def _margin_cell(x: float, fmt: str) -> str:
    """A margin or an attenuation for a table: '–' where it is infinite (no crossover)."""
    return f"{x:{fmt}}" if math.isfinite(x) else "–"


def _usage_per_exceedance(acc, exceedance: float):
    """Largest hexapod use over the seeds on the acceptable floors of ``exceedance``
    (``(stroke_m, velocity_mps, acceleration_mps2, within_limits)``, None without control)."""
    uses = [pt.by_exceedance[f"{exceedance:g}"].hexapod for pt in acc.seeds]
    uses = [u for u in uses if u is not None]
    if not uses:
        return None
    return (max(u.stroke_m for u in uses), max(u.velocity_mps for u in uses),
            max(u.acceleration_mps2 for u in uses), all(u.within_limits for u in uses))


def _exceeded(stroke_m, velocity_mps, acceleration_mps2, req) -> list[str]:
    """Names of the hexapod limits a use reaches or exceeds (stroke: strict, like the study)."""
    out = []
    if stroke_m >= req.stroke_limit_m:
        out.append("stroke")
    if velocity_mps > req.velocity_limit_mps:
        out.append("velocity")
    if acceleration_mps2 > req.acceleration_limit_mps2:
        out.append("acceleration")
    return out


def _attenuation_phrase(lam: float) -> str:
    db = 20.0 * math.log10(lam)
    return f"{'attenuates' if lam < 1.0 else 'amplifies'} {{}} by {abs(db):.1f} dB"


def _hexapod_section(design: Design, motion, run, seed: int, without) -> tuple[Section, MainJobHexapod]:
    """Run the hexapod studies of the report and build its section; ``without`` is the vertical
    section's acceptable floor without control (:class:`MainJobAcceptable`)."""
    from wmds import hexapod

    ctrl = hexapod.design_control(design)
    rob = hexapod.robustness(design, variant="robust")
    acc = acceptable_surface(design, exceedance=list(REPORT_EXCEEDANCES), seeds=VERTICAL_SEEDS, floor_seed0=seed,
                             motion=motion, horizontal=run, params=_acceptable_params(REPORT_CONTROL),
                             disturbances=False)
    req = hexapod_requirements(design, minutes=REQUIREMENTS_MINUTES, seed=seed, scale=HORIZONTAL_SCALE)
    return _hexapod_section_from(ctrl, rob, without, acc, req)


def _hexapod_section_from(ctrl, rob, without, acc, req) -> tuple[Section, MainJobHexapod]:
    """The hexapod section from its studies' results: ``ctrl`` a :class:`wmds.hexapod.ControlDesign`
    (with its plant, controllers and actuator), ``rob`` a :class:`wmds.hexapod.Robustness`,
    ``without`` / ``acc`` the acceptable floor without / with control (``acc`` an
    :class:`wmds.studies.AcceptableSurface`), ``req`` a :class:`wmds.studies.HexapodRequirements`."""
    tau_ms = ctrl.dead_time_s * 1e3
    clc = {d: getattr(ctrl.clc, d) for d in _DOF_NAMES}
    olc = {d: getattr(ctrl.olc, d) for d in _DOF_NAMES}
    bw = {"heave": ctrl.command_bandwidth_hz, "pitch": ctrl.command_bandwidth_pitch_hz,
          "roll": ctrl.command_bandwidth_roll_hz}

    # --- verdict: CLC, OLC -------------------------------------------------------------------
    clc_parts = []
    for d, c in clc.items():
        if not c.stable:
            clc_parts.append(f"is UNSTABLE in {d}")
        else:
            clc_parts.append(_attenuation_phrase(c.relative_attenuation).format(d)
                             + f" with {_margin_cell(c.phase_margin_deg, '.0f')}° phase margin")
    olc_parts = []
    for d, o in olc.items():
        if not o.stable_without_dead_time:
            olc_parts.append(f"is unstable in {d} even without dead time")
        elif not o.stable:
            olc_parts.append(f"is unstable in {d}")
        elif o.relative_attenuation is None:
            olc_parts.append(f"gives no attenuation in {d}")
        else:
            olc_parts.append(_attenuation_phrase(o.relative_attenuation).format(d))
    h0 = olc["heave"].relative_attenuation_without_dead_time
    verdict_control = (
        f"CLC ({ctrl.variant}) " + ", ".join(clc_parts) + "; OLC " + ", ".join(olc_parts)
        + f" with the {tau_ms:g} ms dead time"
        + ("" if h0 is None or tau_ms == 0 else
           " (without dead time OLC " + _attenuation_phrase(h0).format("heave") + ")")
        + f". Heave command bandwidth {ctrl.command_bandwidth_hz:.2g} Hz."
    )

    # --- verdict: robustness -----------------------------------------------------------------
    f_end = float(max(rob.frequency_factors)) - 1.0
    t_end = float(max(rob.dead_times_s))
    rh = rob.heave
    inc = rh.max_stable_frequency_increase
    verdict_robust = (
        f"The {rob.variant} CLC design stays stable in heave for natural-frequency increases up to "
        + (f"at least {inc:+.0%} (the end of the sweep)" if inc >= f_end else f"{inc:+.0%}")
        + f" and beats no control up to a dead time (design: {rob.dead_time_s * 1e3:g} ms) of "
        + ", ".join(f"{getattr(rob, d).dead_time_break_even_s * 1e3:g} ms ({d})" for d in _DOF_NAMES)
        + (f" (sweep up to {t_end * 1e3:g} ms)." if any(getattr(rob, d).dead_time_break_even_s >= t_end
                                                          for d in _DOF_NAMES) else ".")
    )

    # --- verdict: acceptable floor with control ----------------------------------------------
    phi0, phic = without.roughness_coefficient_m3, acc.roughness_coefficient_m3
    use = acc.hexapod
    asphalt = acc.asphalt
    verdict_acc = (
        f"With {acc.control} the acceptable floor (0 % of the time above the threshold) is {phic * 1e6:.3g} cm^3 "
        f"(class {acc.iso8608_class}, depth gauge over 4 m {acc.depth_gauge_4m_m * 1e3:.3g} mm), "
        f"{phic / phi0:.3g} times the {phi0 * 1e6:.3g} cm^3 without control; asphalt (2 mm) is "
        + ("acceptable with control." if asphalt.acceptable else
           f"not acceptable with control ({asphalt.roughness_coefficient_m3 / phic:.3g} times too rough).")
    )
    if use is not None:
        over = _exceeded(use.stroke_m, use.velocity_mps, use.acceleration_mps2, req)
        verdict_acc += (
            f" On it the hexapod uses at most {use.stroke_m * 1e3:.3g} mm of its ±{use.stroke_limit_m * 1e3:g} mm "
            f"stroke, {use.velocity_mps:.3g} of {use.velocity_limit_mps:g} m/s and {use.acceleration_mps2:.3g} of "
            f"{use.acceleration_limit_mps2:g} m/s^2: "
            + ("within its limits." if use.within_limits else
               f"its {', '.join(over) or 'limits'} limit is EXCEEDED.")
        )

    # --- verdict: requirements ---------------------------------------------------------------
    rows_r = sorted(req.rows, key=lambda r: r.roughness_coefficient_m3)
    ok_phi = req.roughest_within_limits_m3
    bad = [r for r in rows_r if not r.within_limits]
    if ok_phi is None:
        verdict_req = (f"The hexapod exceeds a limit on every floor of the sweep, from "
                       f"{rows_r[0].roughness_coefficient_m3 * 1e6:.3g} cm^3 on.")
    elif not bad:
        verdict_req = (f"The hexapod stays within its limits on every floor of the sweep, up to "
                       f"{ok_phi * 1e6:.3g} cm^3 (class {surface.iso8608_class(ok_phi)}).")
    else:
        first = bad[0]
        over = _exceeded(first.stroke_m, first.velocity_mps, first.acceleration_mps2, req)
        monotone = all(r.within_limits for r in rows_r if r.roughness_coefficient_m3 <= ok_phi)
        verdict_req = (
            (f"The hexapod stays within its limits up to {ok_phi * 1e6:.3g} cm^3 (class "
             f"{surface.iso8608_class(ok_phi)})" if monotone else
             f"The roughest floor of the sweep with every leg within its limits is {ok_phi * 1e6:.3g} cm^3 (class "
             f"{surface.iso8608_class(ok_phi)}), but not every smoother one is")
            + f"; at {first.roughness_coefficient_m3 * 1e6:.3g} cm^3 (class {first.iso8608_class}) its "
            + (", ".join(over) or "limit") + (" exceeds its limit." if len(over) <= 1 else " exceed their limits.")
        )
    verdict = f"{verdict_control} {verdict_acc} {verdict_req} {verdict_robust}"

    # --- tables -----------------------------------------------------------------------------
    att_rows = []
    for d in _DOF_NAMES:
        c, o = clc[d], olc[d]
        att_rows.append([
            d, _margin_cell(c.relative_attenuation, ".3g"), _margin_cell(c.relative_attenuation_db, ".2f"),
            _margin_cell(c.phase_margin_deg, ".1f"), _margin_cell(c.gain_margin_db, ".2f"),
            "yes" if c.stable else "NO", "yes" if o.stable_without_dead_time else "no", "yes" if o.stable else "no",
            "–" if o.relative_attenuation is None else f"{o.relative_attenuation:.3g}", f"{bw[d]:.3g}",
        ])
    rob_rows = [[d, f"{getattr(rob, d).max_stable_frequency_increase:+.0%}",
                 f"{getattr(rob, d).dead_time_break_even_s * 1e3:g}"] for d in _DOF_NAMES]
    lim_s, lim_v, lim_a = req.stroke_limit_m, req.velocity_limit_mps, req.acceleration_limit_mps2
    without_by_e = {r.exceedance: r for r in without.by_exceedance}
    acc_rows = []
    for r in acc.by_exceedance:
        w = without_by_e.get(r.exceedance)
        u = _usage_per_exceedance(acc, r.exceedance)
        acc_rows.append([
            f"{r.exceedance:.0%}", "" if w is None else f"{w.roughness_coefficient_m3 * 1e6:.3g}",
            f"{r.roughness_coefficient_m3 * 1e6:.3g}", f"{r.depth_gauge_4m_m * 1e3:.3g}", r.iso8608_class,
            *(["", "", "", ""] if u is None else
              [f"{u[0] * 1e3:.3g}", f"{u[1]:.3g}", f"{u[2]:.3g}", "yes" if u[3] else "NO"]),
        ])
    req_rows = [[f"{r.roughness_coefficient_m3 * 1e6:.3g}", r.iso8608_class, f"{r.depth_gauge_4m_m * 1e3:.3g}",
                 f"{r.stroke_m * 1e3:.3g}", f"{r.velocity_mps:.3g}", f"{r.acceleration_mps2:.3g}",
                 f"{r.a_v_max_mps2:.3g}", "yes" if r.within_limits else "NO"] for r in rows_r]
    limits = f"stroke ±{lim_s * 1e3:g} mm, velocity {lim_v:g} m/s, acceleration {lim_a:g} m/s²"
    sec = Section(
        "Hexapod: active vertical-dynamics control",
        verdict=verdict,
        paragraphs=[
            "The hexapod between the tyre-sprung platform and the cockpit cancels the floor's vibration. "
            "Closed-loop control (CLC): the IMU on the top plate measures its motion, the lead compensator "
            "G_C (zero pair at the origin, on pneumatic tyres its second zero off it; pole pair at the MRB zero) "
            "commands the hexapod, whose actuators "
            "G_act follow after the dead time G_DT; the open loop is G_0 = G_C G_act G_DT MRB and the "
            "controlled disturbance response DB / (1 + G_0). Open-loop compensation (OLC) commands the "
            "negative measured bottom-plate motion. Λ is the weighted r.m.s. acceleration of the top plate "
            "controlled / hexapod locked (Wk heave, We pitch and roll, 0.5-80 Hz, floor PSD ~ f^-2); "
            "Λ < 1 (negative dB) means control helps. Stability from the Nyquist criterion with the exact "
            "dead time (docs: <code>wmds control design</code>, <code>wmds control robustness</code>).",
            f"Acceptable floor with control: the same search as in the vertical section ({VERTICAL_SEEDS} floor "
            f"seeds, the same drive) on the nonlinear time-domain model with the six actuators, kinematics, "
            f"sample and hold, dead time and limits (<code>wmds acceptable-surface --control {acc.control}</code>). "
            f"Requirements: the legs' largest stroke, velocity and acceleration on floors of increasing "
            f"roughness, {req.minutes:g} min urban drive at s = {req.scale:g}, {req.control} "
            f"(<code>wmds hexapod requirements</code>).",
        ],
        tables=[
            Table(f"Attenuation per DoF (CLC {ctrl.variant}, dead time {tau_ms:g} ms)",
                  ["DoF", "CLC Λ", "CLC Λ, dB", "phase margin, deg", "gain margin, dB", "CLC stable",
                   "OLC stable without dead time", f"OLC stable with {tau_ms:g} ms", "OLC Λ",
                   "command bandwidth, Hz"], att_rows),
            Table(f"Robustness of the {rob.variant} CLC",
                  ["DoF", "largest stable natural-frequency increase", "break-even dead time, ms"], rob_rows),
            Table(f"Acceptable floor with and without control (s = {acc.scale:g}, {acc.control}); "
                  f"hexapod use on it, largest over the seeds ({limits})",
                  ["allowed time above threshold", "roughness without control, cm^3", "with control, cm^3",
                   "depth gauge 4 m with control, mm", "ISO 8608 class with control", "stroke, mm",
                   "velocity, m/s", "acceleration, m/s²", "within limits"], acc_rows),
            Table(f"Hexapod requirements against roughness ({req.control}; {limits})",
                  ["roughness, cm^3", "ISO 8608 class", "depth gauge 4 m, mm", "stroke, mm", "velocity, m/s",
                   "acceleration, m/s²", "a_v max, m/s²", "within limits"], req_rows),
        ],
        figures=[
            figure_from_matplotlib(figures.hexapod_bode(ctrl),
                                   "Bode plots of DB, MRB and the CLC open loop G_0 (heave, pitch)"),
            figure_from_matplotlib(figures.hexapod_robustness(rob),
                                   "Robustness of the CLC: Λ over natural-frequency and damping factors (heave; "
                                   "hatched: unstable) and against the dead time"),
            figure_from_matplotlib(figures.hexapod_requirements(req),
                                   "Largest leg stroke, velocity and acceleration against roughness, with the limits"),
        ],
    )

    def gm(x: float) -> float | None:
        return x if math.isfinite(x) else None

    per_dof = {}
    for d in _DOF_NAMES:
        c, o = clc[d], olc[d]
        per_dof |= {f"clc_{d}_relative_attenuation": c.relative_attenuation,
                    f"clc_{d}_relative_attenuation_db": c.relative_attenuation_db,
                    f"clc_{d}_phase_margin_deg": c.phase_margin_deg, f"clc_{d}_gain_margin_db": gm(c.gain_margin_db),
                    f"clc_{d}_stable": c.stable, f"olc_{d}_stable_without_dead_time": o.stable_without_dead_time,
                    f"olc_{d}_stable": o.stable, f"olc_{d}_relative_attenuation": o.relative_attenuation,
                    f"robust_{d}_max_stable_frequency_increase": getattr(rob, d).max_stable_frequency_increase,
                    f"robust_{d}_dead_time_break_even_s": getattr(rob, d).dead_time_break_even_s}
    data = MainJobHexapod(
        control_variant=ctrl.variant, dead_time_s=ctrl.dead_time_s, command_bandwidth_hz=ctrl.command_bandwidth_hz,
        robustness_variant=rob.variant, robust_frequency_increase_sweep_end=f_end,
        acceptable_control=acc.control,
        acceptable_roughness_without_control_m3=phi0, acceptable_roughness_with_control_m3=phic,
        acceptable_roughness_with_control_m3_range=acc.roughness_coefficient_m3_range,
        acceptable_depth_gauge_4m_with_control_m=acc.depth_gauge_4m_m,
        acceptable_iso8608_class_with_control=acc.iso8608_class,
        asphalt_acceptable_with_control=acc.asphalt.acceptable,
        acceptable_by_exceedance_with_control=acc.by_exceedance,
        hexapod_stroke_used_m=None if use is None else use.stroke_m,
        hexapod_velocity_used_mps=None if use is None else use.velocity_mps,
        hexapod_acceleration_used_mps2=None if use is None else use.acceleration_mps2,
        hexapod_stroke_limit_m=lim_s, hexapod_velocity_limit_mps=lim_v, hexapod_acceleration_limit_mps2=lim_a,
        hexapod_within_limits=None if use is None else use.within_limits,
        requirements_minutes=req.minutes, requirements_control=req.control, requirements_rows=tuple(rows_r),
        requirements_roughest_within_limits_m3=ok_phi,
        requirements_roughest_within_limits_class=None if ok_phi is None else surface.iso8608_class(ok_phi),
        **per_dof,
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
        + " The criterion proper is for unscaled driving over an hour: `wmds energy --scale 1 --minutes 60`."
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
            f"{lat.steer_90deg_step_s * 1e3:.0f} ms against the requirement of "
            f"{lat.steer_90deg_requirement_s * 1e3:.0f} ms (prototype and full-scale concept): "
            + ("met." if lat.steer_90deg_step_s <= lat.steer_90deg_requirement_s else "NOT met."),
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


#: Floor seeds of the report's tyre comparison [chosen]: one, to keep `wmds run` quick.
TYRE_SEEDS = 1


def _tyre_section(design: Design, motion, run, seed: int) -> tuple[Section, MainJobTyres]:
    """Solid against pneumatic tyres on the report's drive and scale."""
    cmp = tyre_comparison(design, tyres=COMPARISON_TYRES, scales=(HORIZONTAL_SCALE,), exceedances=REPORT_EXCEEDANCES,
                          reference_scale=HORIZONTAL_SCALE, controls=(REPORT_CONTROL,), seeds=TYRE_SEEDS,
                          floor_seed0=seed, motion=motion, horizontal=run, params=_acceptable_params())
    e0 = cmp.exceedances[0]
    floors = {(r.tyre, r.control, r.exceedance): r for r in cmp.floors}
    vib = {v.tyre: v for v in cmp.vibration}
    ctl = {(c.tyre, c.control): c for c in cmp.control}
    floor_rows = []
    for e in cmp.exceedances:
        row = [f"{e:.0%}"]
        for t in cmp.tyres:
            row += [f"{floors[t, 'none', e].roughness_coefficient_m3 * 1e6:.3g}",
                    f"{floors[t, REPORT_CONTROL, e].roughness_coefficient_m3 * 1e6:.3g}"]
        row.append(f"{floors[cmp.tyres[1], 'none', e].ratio_to_reference:.3g}")
        floor_rows.append(row)
    vib_rows = [[v.tyre, f"{v.heave_frequency_hz:.2f}", f"{v.heave_damping:.3f}", f"{v.weighted_rms_z_mps2 * 1e3:.3g}",
                 f"{v.psd_peak_z_hz:.1f}", f"{v.weber_ratio_max:.3g}", f"{v.tilt_deg_max:.3g}",
                 f"{v.static_weber_ratio_max:.3g}"] for v in cmp.vibration]
    ctl_rows = [[c.tyre, c.control, f"{c.attenuation_heave_db:+.1f}", f"{c.attenuation_pitch_db:+.1f}",
                 f"{c.attenuation_roll_db:+.1f}", f"{c.phase_margin_min_deg:.0f}", "yes" if c.stable else "NO",
                 f"{c.second_zero_heave_hz:.2f}", f"{c.pole_damping_heave:.3f}"] for c in cmp.control]
    findings = cmp.findings()
    t0, t1 = cmp.tyres
    with0, with1 = floors[t0, REPORT_CONTROL, e0], floors[t1, REPORT_CONTROL, e0]
    verdict = (f"{findings[0]} With {REPORT_CONTROL} the {t1} tyre's acceptable floor is "
               f"{with1.roughness_coefficient_m3 * 1e6:.3g} cm^3, the {t0} tyre's {with0.roughness_coefficient_m3 * 1e6:.3g} "
               f"cm^3 (exceedance {e0:.0%}); the {t1} tyre tilts the body {vib[t1].tilt_deg_max:.3g} deg under "
               f"sustained acceleration against {vib[t0].tilt_deg_max:.3g} deg on {t0} tyres.")
    head = ["allowed time above threshold"] + [f"{t} {c}, cm^3" for t in cmp.tyres for c in ("locked", REPORT_CONTROL)]
    sec = Section(
        f"Tyres: {t0} against {t1}",
        verdict=verdict,
        paragraphs=[
            f"The comparison of the vertical-dynamics thesis: the {t0} tyre's law against the 205/60R15 91V "
            "pneumatic tyre at 2.2 bar as rigid rings (belt on sidewall spring-dampers, a residual spring "
            "between belt and floor, the effective road of tandem elliptical cams, loss of contact). Both run "
            f"on the same drive and floor ({TYRE_SEEDS} floor seed, s = {cmp.reference_scale:g}); the "
            f"reference floor is the {t0} tyre's acceptable floor ({cmp.reference_roughness_coefficient_m3 * 1e6:.3g} "
            "cm^3), on which the wheel-load variations (Weber ratio of the drive force), the static tilt and the "
            "weighted PSDs are compared. The pneumatic tyre's controller moves its second zero off the origin "
            "(the best of a few positions around the MRB pole) and its robust design raises the pole damping "
            "further (docs/hexapod.md). The sweep over scaling factors is "
            "<code>wmds vertical compare-tyres</code> (docs/tyre.md).",
            *findings[1:],
        ],
        tables=[
            Table(f"Acceptable floor per tyre (s = {cmp.reference_scale:g}), hexapod locked and with {REPORT_CONTROL}",
                  head + [f"{t1} / {t0} locked"], floor_rows),
            Table("On the reference floor", ["tyre", "heave, Hz", "heave damping", "Wk r.m.s. z, mm/s²",
                                            "PSD peak, Hz", "Weber ratio (wheel loads)", "static tilt max, deg",
                                            "Weber ratio (tilt)"], vib_rows),
            Table("CLC per tyre and design", ["tyre", "design", "Λ heave, dB", "Λ pitch, dB", "Λ roll, dB",
                                              "phase margin min, deg", "stable", "second zero (heave), Hz",
                                              "pole damping (heave)"], ctl_rows),
        ],
        figures=[figure_from_matplotlib(figures.tyre_comparison_figure(cmp),
                                        "Acceptable roughness per tyre (squares: with control); weighted PSD of the "
                                        "head's vertical acceleration on the reference floor")],
    )
    data = MainJobTyres(
        scale=cmp.reference_scale, control=REPORT_CONTROL,
        reference_roughness_coefficient_m3=cmp.reference_roughness_coefficient_m3,
        roughness_ratio=floors[t1, "none", e0].ratio_to_reference,
        tyres=tuple(MainJobTyre(
            tyre=t, acceptable_roughness_m3=floors[t, "none", e0].roughness_coefficient_m3,
            acceptable_roughness_with_control_m3=floors[t, REPORT_CONTROL, e0].roughness_coefficient_m3,
            heave_frequency_hz=vib[t].heave_frequency_hz, weber_ratio_max=vib[t].weber_ratio_max,
            tilt_deg_max=vib[t].tilt_deg_max, weighted_rms_z_mps2=vib[t].weighted_rms_z_mps2,
            clc_ideal_heave_attenuation_db=ctl[t, "clc-ideal"].attenuation_heave_db,
            clc_robust_heave_attenuation_db=ctl[t, "clc-robust"].attenuation_heave_db) for t in cmp.tyres),
    )
    return sec, data


def _verdicts(design: Design, hor, ver, hexa, en, lat) -> MainJobVerdicts:
    """One verdict per criterion from the sections' data (:class:`MainJobVerdicts`)."""
    acc = ver.acceptable
    asphalt = acc.asphalt.roughness_coefficient_m3
    viol = {k: v["count"] if isinstance(v, dict) else getattr(v, "count", 0)
            for k, v in dict(hor.threshold_violations).items()}
    t90 = design.wheel_unit.steering.step_90deg_time_s
    lower = lat.verdict.lower_limit
    rows = [
        MainJobVerdict("floor", ver.share_above_threshold == 0.0,
                       f"a_v above the threshold {ver.share_above_threshold:.0%} of the time on the default floor",
                       f"{ver.threshold_mps2:g} m/s², never"),
        MainJobVerdict("tracking", not hor.left_driving_area and not any(viol.values()),
                       ("left the driving area" if hor.left_driving_area else "inside the driving area") + ", "
                       + (", ".join(f"{k.replace('_', ' ')} above its threshold {n} times" for k, n in viol.items() if n)
                          or "cueing below its thresholds"),
                       "inside the area, none"),
        MainJobVerdict("friction", hor.beyond_friction_s == 0.0 and hor.lift_off_s == 0.0,
                       f"{hor.beyond_friction_s:.3g} s beyond friction, {hor.lift_off_s:.3g} s with a wheel lifted",
                       "0 s"),
        MainJobVerdict("vertical", bool(acc.asphalt.acceptable),
                       f"acceptable floor {acc.roughness_coefficient_m3 * 1e6:.3g} cm³ (s = {acc.scale:g}, 0 %)",
                       f"asphalt, {asphalt * 1e6:.3g} cm³"),
        MainJobVerdict("vertical_with_control",
                       bool(hexa.acceptable_roughness_with_control_m3 >= asphalt and bool(hexa.hexapod_within_limits)),
                       f"{hexa.acceptable_roughness_with_control_m3 * 1e6:.3g} cm³ with {hexa.acceptable_control}, hexapod "
                       + ("within" if hexa.hexapod_within_limits else "beyond") + " its limits",
                       f"asphalt, {asphalt * 1e6:.3g} cm³"),
        MainJobVerdict("transient", bool(acc.transient_ok),
                       "largest imperceptible acceleration step "
                       + ("not computed" if acc.transient_max_horizontal_accel_mps2 is None else
                          f"{acc.transient_max_horizontal_accel_mps2:.2g} m/s² (50 ms rise)"),
                       "a 2 m/s² step and the drive below the thresholds"),
        MainJobVerdict("steering", lat.steer_90deg_step_s <= t90 + 1e-12,
                       f"90° step {lat.steer_90deg_step_s * 1e3:.0f} ms", f"{t90 * 1e3:g} ms"),
        MainJobVerdict("energy", en.run_time_h is None or en.run_time_h >= en.session_h,
                       "run time " + ("beyond the drive" if en.run_time_h is None else f"{en.run_time_h:.2f} h")
                       + f" at s = {en.scale:g}", f"{en.session_h:g} h"),
        MainJobVerdict("latency_upper", bool(lat.verdict.passed),
                       "worst IACL_50% " + ("not reached" if lat.worst_iacl50_s is None else
                                            f"{lat.worst_iacl50_s * 1e3:.0f} ms")
                       + ", IACL_gain " + ("not reached" if lat.worst_iaclgain_s is None else
                                           f"{lat.worst_iaclgain_s * 1e3:.0f} ms") + f" (case {lat.worst_case})",
                       f"{lat.verdict.iacl50_limit_s * 1e3:.0f} ms, {lat.verdict.iaclgain_limit_s * 1e3:.0f} ms"),
        MainJobVerdict("latency_lower", bool(lower.passed),
                       "no cue measured" if lower.fastest_iaclgain_s is None else
                       f"fastest cue {lower.fastest_iaclgain_s * 1e3:.1f} ms (case {lower.fastest_case})",
                       f"not before the visual latency, {lower.visual_latency_s * 1e3:.0f} ms"),
    ]
    flags = {r.criterion: r.passed for r in rows}
    return MainJobVerdicts(**flags, all_passed=all(flags.values()), details=tuple(rows))


def _verdict_section(v: MainJobVerdicts) -> Section:
    failed = [r.criterion for r in v.details if not r.passed]
    return Section(
        "Verdicts",
        verdict=("Every criterion passed." if not failed else
                 f"{len(failed)} of {len(v.details)} criteria failed: {', '.join(failed)}."),
        paragraphs=["Each criterion is explained in its section below; <code>summary.json</code> has them under "
                    "<code>verdicts</code>."],
        tables=[Table("Verdicts", ["criterion", "verdict", "found", "against"],
                      [[r.criterion.replace("_", " "), "PASS" if r.passed else "FAIL", r.value, r.limit]
                       for r in v.details])],
    )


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
    steps = ["floor", "relation", "horizontal", "vertical", "hexapod", "tyres", "energy", "latency", "perception",
             "report"]
    with StudyProgress("wmds run", enabled=progress) as bar:
        done = iter(range(1, len(steps) + 1))
        bar.update("wmds run: floor", 0.0)
        ov = floor_overview(seed=seed)
        bar.update("wmds run: depth-gauge relation", next(done) / len(steps))
        asphalt_phi = float(ov.relation.roughness(ASPHALT_DEPTH_GAUGE_M))
        floor_sec, floor_data = _floor_sections(ov, asphalt_phi)
        bar.update("wmds run: horizontal dynamics", next(done) / len(steps))
        hor_sec, hor_data, motion, run = _horizontal_section(design, seed)
        bar.update("wmds run: vertical dynamics and the acceptable floor", next(done) / len(steps))
        ver_sec, ver_data = _vertical_section(design, motion, run, seed)
        bar.update("wmds run: hexapod control and the floor with control", next(done) / len(steps))
        hex_sec, hex_data = _hexapod_section(design, motion, run, seed, ver_data.acceptable)
        bar.update("wmds run: solid against pneumatic tyres", next(done) / len(steps))
        tyre_sec, tyre_data = _tyre_section(design, motion, run, seed)
        bar.update("wmds run: power and energy", next(done) / len(steps))
        en_sec, en_data = _energy_section(design, run)
        bar.update("wmds run: motion-cue latency", next(done) / len(steps))
        lat_sec, lat_data = _latency_section(design)
        bar.update("wmds run: perception", next(done) / len(steps))
        perc_sec, perc_data = _perception_section(design)
        bar.update("wmds run: report", next(done) / len(steps))
        verdicts = _verdicts(design, hor_data, ver_data, hex_data, en_data, lat_data)
        sections = [_verdict_section(verdicts), _design_section(design), floor_sec, hor_sec, ver_sec, hex_sec, tyre_sec,
                    en_sec, lat_sec, perc_sec]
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
            hexapod=hex_data,
            tyres=tyre_data,
            energy=en_data,
            latency=lat_data,
            perception=perc_data,
            verdicts=verdicts,
            elapsed_s=time.perf_counter() - t0,
        )
        atomic_write_text(out_dir / "summary.json",
                          json.dumps(summary.to_dict(), indent=2, default=json_default) + "\n")
    return summary

