"""The ``wmds`` command: thin over the packages.

Every command prints a short human summary, or with ``--json`` one JSON object whose keys carry
their units. User errors (bad designs, files, arguments) print one line and exit with status 1;
usage errors exit with status 2.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import typer
from rich.text import Text

from wmds import _cli_hexapod, _cli_latency, _cli_power, _cli_scaling, _cli_vertical_studies, _cli_vertical_tools
from wmds._cli_common import (JsonOpt, MaxGapOpt, ResampleOpt, TyreOpt, check_out_dir, check_out_file, err, out,
                              parse_floats, print_json)
from wmds._errors import ParameterError, WmdsError
from wmds._io import json_default

app = typer.Typer(
    name="wmds",
    help="Virtual prototype of a wheeled mobile driving simulator (WMDS).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        from wmds import __version__

        out.print(f"wmds {__version__}")
        raise typer.Exit()


@app.callback()
def _main(version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                                help="Print the version and exit.")] = False) -> None:
    """Virtual prototype of a wheeled mobile driving simulator (WMDS)."""


design_app = typer.Typer(help="Simulator designs: list, show and check.", no_args_is_help=True)
surface_app = typer.Typer(help="Driving surfaces (ISO 8608): generate, analyze, depth gauge.",
                          no_args_is_help=True)
vibration_app = typer.Typer(help="Whole-body vibration (ISO 2631-1).", no_args_is_help=True)
scenario_app = typer.Typer(help="Driving scenarios: urban parcours, manoeuvres, statistics.",
                           no_args_is_help=True)
app.add_typer(design_app, name="design")
app.add_typer(scenario_app, name="scenario")
app.add_typer(surface_app, name="surface")
app.add_typer(vibration_app, name="vibration")
vertical_app = typer.Typer(help="Vertical dynamics of the tyre-sprung platform.", no_args_is_help=True)
app.add_typer(vertical_app, name="vertical")



# --------------------------------------------------------------------------------------------
# wmds run
# --------------------------------------------------------------------------------------------


@app.command()
def run(
    design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus",
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("wmds-out"),
    seed: Annotated[int, typer.Option(help="Seed of the default floor.", min=0)] = 1,
    as_json: JsonOpt = False,
) -> None:
    """Run the main job on built-in defaults: write report.html and summary.json."""
    from wmds.design import load_design
    from wmds.report import run_main_job

    load_design(design)  # a bad design, and an output folder that cannot be written, fail before the work
    check_out_dir(out_dir)
    summary = run_main_job(design, out_dir, seed=seed, progress=not as_json)
    if as_json:
        print_json(summary.to_dict())
        return
    floor = summary.floor
    out.print(f"[bold]wmds run[/] design [cyan]{summary.design}[/] -> {out_dir}/report.html")
    out.print(
        f"  default floor: roughness {floor.roughness_coefficient_m3 * 1e6:.3g} cm^3 "
        f"(class {floor.iso8608_class}), estimated {floor.estimated_roughness_coefficient_m3 * 1e6:.3g} cm^3, "
        f"depth gauge 4 m mean {floor.depth_gauge_4m_mean_m * 1e3:.2f} mm"
    )
    rel = summary.depth_gauge_relation
    out.print(
        f"  depth gauge relation: d = {rel.relation.coefficient:.4g} * Phi^{rel.relation.exponent:.3g}; "
        f"asphalt (2 mm) ~ {rel.asphalt_roughness_coefficient_m3 * 1e6:.3g} cm^3"
    )
    hor = summary.horizontal
    out.print(
        f"  urban drive {hor.minutes:g} min at s = {hor.scale:g}: tracking r.m.s. {hor.tracking_rms_mps2:.3f} m/s^2, "
        f"max friction use {hor.max_friction_utilisation:.2f}, farthest {hor.max_distance_from_origin_m:.1f} m"
        + (" (left the driving area)" if hor.left_driving_area else "")
    )
    ver = summary.vertical
    acc = ver.acceptable
    out.print(
        f"  vertical: on the default floor a_v reaches {ver.a_v_max_mps2:.3g} m/s^2 (above "
        f"{ver.threshold_mps2:g} m/s^2 {ver.share_above_threshold:.0%} of the time); acceptable floor at "
        f"s = {acc.scale:g}: {acc.roughness_coefficient_m3 * 1e6:.3g} cm^3, depth gauge "
        f"{acc.depth_gauge_4m_m * 1e3:.3g} mm, class {acc.iso8608_class}; asphalt (2 mm) is "
        + ("acceptable" if acc.asphalt.acceptable else "too rough")
        + "; transient horizontal-dynamic disturbances "
        + ("below the thresholds" if acc.transient_ok else
           f"PERCEIVED (largest imperceptible step {acc.transient_max_horizontal_accel_mps2:.2g} m/s^2)")
    )
    hx = summary.hexapod
    out.print(
        f"  hexapod: CLC heave Lambda {hx.clc_heave_relative_attenuation:.2f} ({hx.clc_heave_relative_attenuation_db:+.1f} dB, "
        f"PM {hx.clc_heave_phase_margin_deg:.0f} deg), OLC at {hx.dead_time_s * 1e3:.0f} ms "
        + ("stable" if hx.olc_heave_stable else "UNSTABLE")
        + f"; acceptable floor with control {hx.acceptable_roughness_with_control_m3 * 1e6:.3g} cm^3 (without "
        f"{hx.acceptable_roughness_without_control_m3 * 1e6:.3g}), hexapod "
        + ("within its limits" if hx.hexapod_within_limits else "BEYOND its limits")
    )
    ty = summary.tyres
    t0, t1 = ty.tyres
    out.print(
        f"  tyres at s = {ty.scale:g}: {t1.tyre} tolerates {ty.roughness_ratio:.3g} times the {t0.tyre} tyre's floor "
        f"({t1.acceptable_roughness_m3 * 1e6:.3g} against {t0.acceptable_roughness_m3 * 1e6:.3g} cm^3); with "
        f"{ty.control} {t1.acceptable_roughness_with_control_m3 * 1e6:.3g} against "
        f"{t0.acceptable_roughness_with_control_m3 * 1e6:.3g} cm^3; static tilt {t1.tilt_deg_max:.2g} against "
        f"{t0.tilt_deg_max:.2g} deg"
    )
    en, lat = summary.energy, summary.latency
    out.print(
        f"  energy: {en.energy_per_hour_kwh:.2f} kWh per hour, peak {en.peak_power_w / 1e3:.1f} kW, run time "
        + (f"{en.run_time_h:.2f} h" if en.run_time_h is not None else "beyond the drive")
        + f" (criterion {en.session_h:g} h)"
    )
    out.print(
        f"  latency: worst case {lat.worst_case}, IACL_50% {_ms_or_not_reached(lat.worst_iacl50_s)}, IACL_gain "
        f"{_ms_or_not_reached(lat.worst_iaclgain_s)}: " + ("passed" if lat.verdict.passed else "FAILED")
    )
    from rich.table import Table

    tab = Table(title="verdicts (details in the report's first section)")
    for col in ("criterion", "verdict", "found", "against"):
        tab.add_column(col)
    for r in summary.verdicts.details:
        tab.add_row(r.criterion.replace("_", " "), "[green]PASS[/]" if r.passed else "[bold red]FAIL[/]", r.value, r.limit)
    out.print(tab)
    out.print(f"  done in {summary.elapsed_s:.1f} s")


def _ms_or_not_reached(x: float | None) -> str:
    return "not reached" if x is None else f"{x * 1e3:.0f} ms"


# --------------------------------------------------------------------------------------------
# wmds simulate
# --------------------------------------------------------------------------------------------


@app.command()
def simulate(
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder (platform.parquet, summary.json).")],
    design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus",
    scenario_src: Annotated[str, typer.Option("--scenario", help="Scenario .csv/.parquet, or 'urban'.")] = "urban",
    resample_irregular: ResampleOpt = False,
    max_gap_s: MaxGapOpt = 0.2,
    minutes: Annotated[float, typer.Option(help="Duration of the urban parcours, min.")] = 10.0,
    seed: Annotated[int, typer.Option(help="Seed of the urban parcours.", min=0)] = 0,
    scale: Annotated[float, typer.Option(help="Motion scaling factor s.")] = 0.7,
    record_rate: Annotated[float, typer.Option(help="Sample rate of platform.parquet, Hz.")] = 100.0,
    as_json: JsonOpt = False,
) -> None:
    """Scenario -> motion cueing -> motion control -> platform dynamics at 1 kHz."""
    from wmds import scenario
    from wmds._io import atomic_path, atomic_write_text
    from wmds.design import load_design
    from wmds.studies import horizontal_run

    d = load_design(design)
    check_out_dir(out_dir)
    if not (0.0 < scale <= 2.0):
        raise ParameterError(f"--scale {scale}: must be in (0, 2]")
    if scenario_src == "urban":
        if not (0 < minutes <= 600):
            raise ParameterError(f"--minutes {minutes}: must be in (0, 600]")
        with err.status(f"generating {minutes:g} min of urban parcours"):
            motion = scenario.urban_parcours(minutes, seed=seed)
    else:
        motion = scenario.VehicleMotion.read(scenario_src, sample_rate_hz=1000.0,
                                             resample_irregular=resample_irregular, max_gap_s=max_gap_s)
    every = max(1, int(round(1.0 / (record_rate * motion.dt_s))))
    with err.status(f"simulating {motion.duration_s / 60:.1f} min at {1 / motion.dt_s:g} Hz"):
        result = horizontal_run(d, motion, scale=scale, record_every=every)
    frame = result.platform.to_frame().astype("float32")
    frame["t_s"] = result.platform.t_s
    frame["f_perceived_x_mps2"] = result.perceived_x_mps2.astype("float32")
    frame["f_perceived_y_mps2"] = result.perceived_y_mps2.astype("float32")
    frame["a_ref_x_mps2"] = result.demand_x_mps2.astype("float32")
    frame["a_ref_y_mps2"] = result.demand_y_mps2.astype("float32")
    with atomic_path(out_dir / "platform.parquet") as tmp:
        frame.to_parquet(tmp, index=False)
    summary = {**result.summary.to_dict(), "scenario": scenario_src, "record_rate_hz": 1.0 / (every * motion.dt_s)}
    atomic_write_text(out_dir / "summary.json", json.dumps(summary, indent=2, default=json_default) + "\n")
    if as_json:
        print_json(summary)
        return
    out.print(
        f"simulated {summary['duration_s'] / 60:.1f} min of {scenario_src} at s = {scale:g} with {d.name} "
        f"(real-time factor {summary['realtime_factor']:.0f}) -> {out_dir}"
    )
    out.print(
        f"  tracking r.m.s. {summary['tracking_rms_mps2']:.3f} m/s^2, max speed {summary['max_speed_mps']:.2f} m/s, "
        f"max distance {summary['max_distance_from_origin_m']:.1f} m"
        + (" (LEFT the driving area)" if summary["left_driving_area"] else "")
        + f", max friction use {summary['max_friction_utilisation']:.2f}"
    )


# --------------------------------------------------------------------------------------------
# wmds design
# --------------------------------------------------------------------------------------------


@design_app.command("list")
def design_list(as_json: JsonOpt = False) -> None:
    """List the shipped presets."""
    from wmds.design import load_design, preset_names

    names = preset_names()
    if as_json:
        print_json({"presets": names})
        return
    for name in names:
        out.print(f"{name:18s} {load_design(name).description}")


@design_app.command("show")
def design_show(
    name: Annotated[str, typer.Argument(help="Preset name or design TOML file.")],
) -> None:
    """Print a design as TOML (presets with their source tags): a starting point for your own."""
    from wmds.design import design_to_toml, load_design, preset_names, preset_text

    if name in preset_names():
        sys.stdout.write(preset_text(name))
    else:
        sys.stdout.write(design_to_toml(load_design(name)))


def _steering_check(d) -> dict[str, Any]:
    """The design's steering drive against the 90 deg step requirement (``wmds design check``)."""
    from wmds.latency import STEER_90DEG_REQUIREMENT_S
    from wmds.platform import SteeringDrive

    sd = d.wheel_unit.steering
    drive = SteeringDrive.from_design(d)
    step, settle = drive.step_time_s(math.pi / 2), drive.settle_time_s(math.pi / 2)
    req = STEER_90DEG_REQUIREMENT_S
    motor_t = None if sd.motor_peak_torque_nm is None else sd.motor_peak_torque_nm * sd.gear_ratio
    return {"steer_90deg_step_s": step, "steer_90deg_settle_s": _json_float(settle),
            "steer_90deg_requirement_s": req, "steer_90deg_step_ok": bool(step <= req and settle <= req),
            "steer_torque_max_nm": drive.torque_max_nm, "steer_motor_torque_at_axis_nm": motor_t,
            "steer_peak_power_w": drive.step_peak_power_w(math.pi / 2), "steer_motor_peak_power_w": sd.motor_peak_power_w}


def _json_float(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


@design_app.command("check")
def design_check(
    file: Annotated[Optional[Path], typer.Argument(help="Design TOML file (or preset name) to validate.")] = None,
    design: Annotated[Optional[str], typer.Option("--design", help="Preset name or design TOML file "
                                                  "(instead of FILE).")] = None,
    as_json: JsonOpt = False,
) -> None:
    """Validate a design file and explain each problem (field, value, allowed range); report its
    90 deg steering step against the 0.1 s requirement."""
    from wmds.design import load_design

    if (file is None) == (design is None):
        raise ParameterError("give the design either as FILE or as --design NAME, not both or neither")
    src = file if file is not None else design
    d = load_design(src)
    st = _steering_check(d)
    if as_json:
        print_json({"valid": True, "name": d.name, "mass_kg": d.platform.mass_kg,
                     "tipping_acceleration_mps2": d.platform.tipping_acceleration_mps2(), **st})
    else:
        out.print(f"[green]ok[/] {src}: design '{d.name}' is valid "
                  f"(mass {d.platform.mass_kg:g} kg, tipping limit "
                  f"{d.platform.tipping_acceleration_mps2():.3g} m/s^2)")
        settle = st["steer_90deg_settle_s"]
        motor = ("" if st["steer_motor_torque_at_axis_nm"] is None else
                 f" of the motor's {st['steer_motor_torque_at_axis_nm']:.0f} N m")
        power = ("" if st["steer_motor_peak_power_w"] is None else
                 f" of {st['steer_motor_peak_power_w'] / 1e3:.0f} kW")
        out.print(f"  90 deg steering step: {st['steer_90deg_step_s'] * 1e3:.1f} ms time-optimal, "
                  f"{'never' if settle is None else f'{settle * 1e3:.0f} ms'} to settle within 2 %, "
                  f"requirement under {st['steer_90deg_requirement_s'] * 1e3:.0f} ms: "
                  + ("[green]PASS[/]" if st["steer_90deg_step_ok"] else "[red]FAIL[/]")
                  + f" (torque limit {st['steer_torque_max_nm']:.0f} N m{motor} at the axis, "
                  f"peak {st['steer_peak_power_w'] / 1e3:.1f} kW{power})")


# --------------------------------------------------------------------------------------------
# wmds surface
# --------------------------------------------------------------------------------------------


def _parse_size(size: str) -> tuple[float, float]:
    try:
        lx, ly = (float(v) for v in size.lower().split("x"))
    except ValueError:
        raise ParameterError(f"--size {size!r}: write it as LXxLY in metres, e.g. 20x10") from None
    if not (lx > 0 and ly > 0 and math.isfinite(lx) and math.isfinite(ly)):
        raise ParameterError(f"--size {size!r}: both sides must be positive")
    return lx, ly


@surface_app.command("generate")
def surface_generate(
    out_file: Annotated[Path, typer.Option("--out", help="Output: .csv/.parquet (1-D profile), .npz or .crg (2-D window).")],
    seed: Annotated[int, typer.Option(help="Random seed.", min=0)],
    roughness: Annotated[Optional[float], typer.Option(
        help="Roughness coefficient Phi_h(1 rad/m) in m^3 (1 cm^3 = 1e-6).")] = None,
    iso_class: Annotated[Optional[str], typer.Option("--class", help="ISO 8608 class A..H (its mean).")] = None,
    waviness: Annotated[float, typer.Option(help="Waviness w.")] = 2.0,
    length: Annotated[Optional[float], typer.Option(help="1-D profile length, m.")] = None,
    size: Annotated[Optional[str], typer.Option(help="2-D window LXxLY in m, e.g. 20x10.")] = None,
    dx: Annotated[float, typer.Option(help="Sample spacing, m.")] = 0.01,
    as_json: JsonOpt = False,
) -> None:
    """Generate a 1-D profile (--length) or a 2-D isotropic surface window (--size)."""
    import numpy as np

    from wmds import surface

    check_out_file(out_file, (".csv", ".parquet", ".npz", ".crg"))
    if (roughness is None) == (iso_class is None):
        raise ParameterError("give exactly one of --roughness PHI_M3 or --class A..H")
    if (length is None) == (size is None):
        raise ParameterError("give exactly one of --length L (1-D profile) or --size LXxLY (2-D window)")
    if not (dx > 0 and math.isfinite(dx)):
        raise ParameterError(f"--dx {dx}: must be a positive spacing in metres")
    phi0 = roughness if roughness is not None else surface.class_roughness(iso_class.upper(), waviness=waviness)
    if phi0 < 0 or not math.isfinite(phi0):
        raise ParameterError(f"--roughness {phi0}: must be a non-negative number in m^3 (1 cm^3 = 1e-6)")
    suffix = out_file.suffix.lower()
    if length is not None:
        if suffix not in (".csv", ".parquet"):
            raise ParameterError(f"--out {out_file}: a 1-D profile is written as .csv or .parquet")
        if not (length > 2 * dx):
            raise ParameterError(f"--length {length}: must be longer than two samples ({2 * dx} m)")
        x, z = surface.generate_profile(length, dx, phi0, waviness, seed=seed)
        surface.write_profile(out_file, x, z)
        info = {"kind": "profile", "samples": int(x.size), "length_m": float(x[-1] - x[0] + dx)}
        rms = float(np.std(z))
    else:
        if suffix not in (".npz", ".crg"):
            raise ParameterError(f"--out {out_file}: a 2-D window is written as .npz (or .crg, OpenCRG)")
        lx, ly = _parse_size(size)
        nx, ny = int(round(lx / dx)), int(round(ly / dx))
        if nx * ny > 60e6:
            raise ParameterError(
                f"--size {size} at --dx {dx} is {nx * ny / 1e6:.0f} million points; stay below 60 million "
                "(coarser --dx or a smaller window)"
            )
        field = surface.SurfaceField(phi0, waviness, seed=seed, omega_max=math.pi / dx)
        xs, ys = np.arange(nx) * dx, np.arange(ny) * dx
        z = field.window(xs, ys)
        if suffix == ".crg":
            surface.save_surface_crg(out_file, xs, ys, z)
        else:
            surface.save_surface_npz(out_file, xs, ys, z)
        info = {"kind": "surface", "nx": nx, "ny": ny}
        rms = float(np.std(z))
    result = {"out": str(out_file), "roughness_coefficient_m3": phi0, "waviness": waviness,
              "iso8608_class": surface.iso8608_class(phi0, waviness), "rms_m": rms, **info}
    if as_json:
        print_json(result)
    else:
        out.print(f"wrote {out_file} ({info['kind']}, class {result['iso8608_class']}, r.m.s. {rms * 1e3:.3g} mm)")


def _read_surface_rows(path: Path):
    """Profile to analyse: a 1-D file, or the rows (x direction) of a 2-D .npz window joined
    with one NaN gap between rows, so estimation and depth gauge never span two rows."""
    import numpy as np

    from wmds import surface

    if path.suffix.lower() == ".npz":
        x, _y, z = surface.load_surface_npz(path)
        if x.size < 2:
            raise ParameterError(f"{path}: the window needs at least two points in x")
        dx = float(x[1] - x[0])
        rows = np.hstack([z, np.full((z.shape[0], 1), np.nan)]).ravel()[:-1]
        return np.arange(rows.size) * dx, rows
    return surface.read_profile(path)


@surface_app.command("analyze")
def surface_analyze(
    file: Annotated[Path, typer.Argument(help="Profile (.csv/.parquet with x_m,z_m) or 2-D .npz.")],
    as_json: JsonOpt = False,
) -> None:
    """Estimate roughness coefficient, waviness and ISO 8608 class of a measured profile."""
    from wmds import surface

    x, z = _read_surface_rows(file)
    result = surface.analyze_profile(x, z).to_dict()
    if as_json:
        print_json(result)
    else:
        out.print(
            f"{file}: roughness {result['roughness_coefficient_m3'] * 1e6:.4g} cm^3, waviness "
            f"{result['waviness']:.3g}, class {result['iso8608_class']}, r.m.s. {result['rms_m'] * 1e3:.3g} mm"
        )


@surface_app.command("depth-gauge")
def surface_depth_gauge(
    file: Annotated[Path, typer.Argument(help="Profile (.csv/.parquet with x_m,z_m) or 2-D .npz.")],
    length: Annotated[float, typer.Option(help="Distance of the measuring points, m.")] = 4.0,
    method: Annotated[str, typer.Option(help="chord or straightedge.")] = "chord",
    as_json: JsonOpt = False,
) -> None:
    """Depth gauge (Stichmass, DIN 18202) over windows of the given length."""
    from wmds import surface

    if method not in ("chord", "straightedge"):
        raise ParameterError(f"--method {method!r}: use chord or straightedge")
    x, z = _read_surface_rows(file)
    dx = float(x[1] - x[0])
    result = surface.depth_gauge(z, dx, length_m=length, method=method).to_dict()
    if as_json:
        print_json(result)
    else:
        out.print(
            f"{file}: depth gauge over {length:g} m ({method}): mean {result['depth_gauge_mean_m'] * 1e3:.3g} mm, "
            f"95 % {result['depth_gauge_p95_m'] * 1e3:.3g} mm, max {result['depth_gauge_max_m'] * 1e3:.3g} mm"
        )


@surface_app.command("relation")
def surface_relation(
    length: Annotated[float, typer.Option(help="Distance of the measuring points, m.")] = 4.0,
    as_json: JsonOpt = False,
) -> None:
    """Monte-Carlo relation: mean depth gauge = coefficient * Phi^exponent (chord method)."""
    from wmds import surface

    rel = surface.depth_gauge_relation(length_m=length)
    result = rel.to_dict()
    if as_json:
        print_json(result)
    else:
        lo, hi = result["coefficient_ci95"]
        out.print(
            f"mean depth gauge over {length:g} m = {result['coefficient']:.4g} [{lo:.4g}, {hi:.4g}] "
            f"* Phi_m3^{result['exponent']:.3g}  ({result['samples']} profiles)"
        )


# --------------------------------------------------------------------------------------------
# wmds scenario
# --------------------------------------------------------------------------------------------

# CLI options of each manoeuvre: (function keyword, CLI option name, default, conversion)
_MANOEUVRE_OPTIONS: dict[str, list[tuple[str, str, float, Any]]] = {
    "straight-acceleration": [("a_mps2", "acceleration", 2.0, float), ("target_speed_mps", "target_speed", 10.0, float)],
    "steering-step": [("speed_mps", "speed", 5.0, float), ("steering_wheel_angle_rad", "steering_deg", 90.0, math.radians)],
    "lateral-step": [("a_y_mps2", "acceleration", 2.0, float), ("speed_mps", "speed", 0.5, float)],
    "turn-90": [("target_speed_mps", "target_speed", 8.0, float), ("radius_m", "radius", 10.0, float)],
    "figure-eight": [("radius_m", "radius", 10.0, float), ("speed_mps", "speed", 5.0, float)],
    "coasting": [("speed_mps", "speed", 10.0, float)],
}


def _write_motion(motion, out_file: Path) -> None:
    if out_file.suffix.lower() not in (".csv", ".parquet"):
        raise ParameterError(f"--out {out_file}: write a scenario as .csv or .parquet")
    motion.write(out_file)


def _print_stats(stats: dict, as_json: bool, header: str) -> None:
    if as_json:
        print_json(stats)
        return
    out.print(header)
    out.print(
        f"  {stats['duration_s'] / 60:.1f} min, {stats['distance_m'] / 1e3:.2f} km, mean speed "
        f"{stats['mean_speed_mps'] * 3.6:.1f} km/h (max {stats['max_speed_mps'] * 3.6:.1f}), standstill "
        f"{100 * stats['standstill_share']:.1f} %"
    )


@scenario_app.command("urban")
def scenario_urban(
    out_file: Annotated[Path, typer.Option("--out", help="Output .csv or .parquet.")],
    minutes: Annotated[float, typer.Option(help="Duration, min.")] = 60.0,
    seed: Annotated[int, typer.Option(help="Random seed.", min=0)] = 0,
    rate: Annotated[float, typer.Option(help="Sample rate, Hz.")] = 1000.0,
    as_json: JsonOpt = False,
) -> None:
    """Generate the synthetic representative urban parcours (seeded, reproducible)."""
    from wmds import scenario

    if not (0 < minutes <= 600):
        raise ParameterError(f"--minutes {minutes}: must be in (0, 600]")
    if out_file.suffix.lower() not in (".csv", ".parquet"):
        raise ParameterError(f"--out {out_file}: write a scenario as .csv or .parquet")
    check_out_file(out_file, (".csv", ".parquet"))
    motion = scenario.urban_parcours(minutes, seed=seed, sample_rate_hz=rate)
    _write_motion(motion, out_file)
    _print_stats({"out": str(out_file), **scenario.scenario_stats(motion)}, as_json,
                 f"wrote {out_file} (urban parcours, seed {seed})")


@scenario_app.command("manoeuvre")
def scenario_manoeuvre(
    name: Annotated[str, typer.Argument(help="straight-acceleration, steering-step, lateral-step, "
                                             "turn-90, figure-eight or coasting.")],
    out_file: Annotated[Path, typer.Option("--out", help="Output .csv or .parquet.")],
    speed: Annotated[Optional[float], typer.Option(help="Speed, m/s (steering-step 5, lateral-step 0.5, "
                                                        "figure-eight 5, coasting 10).")] = None,
    target_speed: Annotated[Optional[float], typer.Option(
        help="Target speed, m/s (straight-acceleration 10, turn-90 8).")] = None,
    acceleration: Annotated[Optional[float], typer.Option(
        help="Acceleration, m/s^2 (straight-acceleration 2, lateral-step 2).")] = None,
    radius: Annotated[Optional[float], typer.Option(help="Radius, m (turn-90, figure-eight: 10).")] = None,
    steering_deg: Annotated[Optional[float], typer.Option(help="Steering-wheel step, deg (90).")] = None,
    rate: Annotated[float, typer.Option(help="Sample rate, Hz.")] = 1000.0,
    as_json: JsonOpt = False,
) -> None:
    """Generate a synthetic manoeuvre (identification and latency experiments)."""
    from wmds import scenario

    if name not in _MANOEUVRE_OPTIONS:
        raise ParameterError(f"unknown manoeuvre {name!r}; use one of {', '.join(_MANOEUVRE_OPTIONS)}")
    given = {"speed": speed, "target_speed": target_speed, "acceleration": acceleration,
             "radius": radius, "steering_deg": steering_deg}
    used = {opt for _, opt, _, _ in _MANOEUVRE_OPTIONS[name]}
    extra = [f"--{k.replace('_', '-')}" for k, v in given.items() if v is not None and k not in used]
    if extra:
        raise ParameterError(f"{name} does not take {', '.join(extra)}; it takes "
                             + ", ".join(f"--{o.replace('_', '-')}" for o in sorted(used)))
    check_out_file(out_file, (".csv", ".parquet"))
    kwargs = {kw: conv(given[opt] if given[opt] is not None else default)
              for kw, opt, default, conv in _MANOEUVRE_OPTIONS[name]}
    motion = scenario.MANOEUVRES[name](**kwargs, sample_rate_hz=rate)
    _write_motion(motion, out_file)
    _print_stats({"out": str(out_file), "manoeuvre": name, **scenario.scenario_stats(motion)}, as_json,
                 f"wrote {out_file} ({name})")


@scenario_app.command("stats")
def scenario_stats_cmd(
    file: Annotated[Path, typer.Argument(help="Scenario .csv/.parquet (t_s, v_mps, a_x_mps2, a_y_mps2, "
                                              "yaw_rate_radps).")],
    resample_irregular: ResampleOpt = False,
    max_gap_s: MaxGapOpt = 0.2,
    as_json: JsonOpt = False,
) -> None:
    """Statistics of a scenario: speeds, standstill, acceleration quantiles."""
    from wmds import scenario

    motion = scenario.VehicleMotion.read(file, sample_rate_hz=None, resample_irregular=resample_irregular,
                                         max_gap_s=max_gap_s)
    _print_stats(scenario.scenario_stats(motion), as_json, f"{file}:")


# --------------------------------------------------------------------------------------------
# wmds vibration
# --------------------------------------------------------------------------------------------


@vibration_app.command("evaluate")
def vibration_evaluate(
    file: Annotated[Path, typer.Argument(help="CSV/Parquet with t_s and a_x_mps2, ..., *_rate_radps.")],
    design: Annotated[str, typer.Option(help="Design whose perception thresholds apply.")] = "morpheus",
    as_json: JsonOpt = False,
) -> None:
    """ISO 2631-1 weighted r.m.s. per direction and the 1-s running total vibration value."""
    from wmds import perception
    from wmds.design import load_design

    thresholds = load_design(design).perception
    t, channels = perception.load_vibration_file(file)
    result = perception.evaluate_vibration(t, channels, thresholds=thresholds).to_dict()
    if as_json:
        print_json(result)
        return
    for key, value in result["weighted_rms_mps2"].items():
        unit = "m/s^2" if key in ("x", "y", "z") else "rad/s^2"
        out.print(f"  {key:6s} weighted r.m.s. {value:.4g} {unit}")
    out.print(
        f"  total vibration value (1 s running) max {result['total_vibration_value_max_mps2']:.4g} m/s^2, "
        f"{100 * result['share_above_threshold']:.1f} % of the time above {result['threshold_mps2']:g} m/s^2"
    )


# --------------------------------------------------------------------------------------------
# wmds vertical
# --------------------------------------------------------------------------------------------


@vertical_app.command("modes")
def vertical_modes(
    design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus-vd2019",
    tyre: TyreOpt = "design",
    as_json: JsonOpt = False,
) -> None:
    """Natural frequencies and damping ratios of heave, pitch and roll (linearised, rolling), and
    the belt modes of pneumatic tyres."""
    from wmds.design import load_design
    from wmds.studies import vertical_params
    from wmds.vertical import modes

    d = load_design(design)
    p = vertical_params(d, tyre)
    tyre_name = p.ring.tyre.name if p.ring is not None else ("solid (worn)" if tyre == "solid-worn" else "solid")
    found = modes(p)
    result = {
        "design": d.name,
        "tire": tyre_name,
        "tyres_per_wheel_unit": d.wheel_unit.tyre.wheels_per_unit,
        "rolling_stiffness_per_wheel_unit_npm": p.rolling_stiffness_npm,
        "static_deflection_m": p.static_deflection_m,
        "damping_per_wheel_unit_nspm": (p.damping_nspm if p.ring is None
                                        else p.equivalent_tyre(found[0].frequency_hz)[1]),
        "modes": [{"name": m.name, "frequency_hz": float(m.frequency_hz), "damping_ratio": float(m.damping_ratio)}
                  for m in found],
    }
    if as_json:
        print_json(result)
        return
    out.print(f"{d.name} on {tyre_name}: {'static' if p.ring is not None else 'rolling'} stiffness "
              f"{p.rolling_stiffness_npm / 1e3:.0f} N/mm per wheel unit, static deflection "
              f"{p.static_deflection_m * 1e3:.2f} mm")
    for m in result["modes"]:
        out.print(f"  {m['name']:10s} {m['frequency_hz']:6.2f} Hz  damping ratio {m['damping_ratio']:.3f}")


# --------------------------------------------------------------------------------------------
# wmds acceptable-surface
# --------------------------------------------------------------------------------------------




@app.command("acceptable-surface")
def acceptable_surface_cmd(
    design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus-vd2019",
    tyre: TyreOpt = "design",
    scale: Annotated[float, typer.Option(help="Motion scaling factor s (--grid: use --scales).")] = 0.7,
    control: Annotated[str, typer.Option(help="Vertical-dynamics control by the hexapod: none | clc-ideal | "
                                              "clc-robust | olc (docs/hexapod.md).")] = "none",
    exceed: Annotated[str, typer.Option(help="Allowed share(s) of time with a_v above 0.015 m/s^2, e.g. 0 or 0,0.1,0.5 "
                                             "(--grid: always 0, 0.1, 0.5).")] = "0",
    minutes: Annotated[float, typer.Option(help="Length of the urban parcours, min.")] = 60.0,
    seeds: Annotated[int, typer.Option(help="Floor realisations (median and range).")] = 3,
    scenario_seed: Annotated[int, typer.Option(help="Seed of the urban parcours.", min=0)] = 0,
    grid: Annotated[bool, typer.Option("--grid", help="Sweep --scales and exceedances 0, 10, 50 %.")] = False,
    scales: Annotated[str, typer.Option(help="Scaling factors of --grid.")] = "0.5,0.6,0.7,0.8,0.9,1.0",
    out_dir: Annotated[Optional[Path], typer.Option("--out", help="Folder for the result (acceptable_surface.json); with "
                                                                  "--grid also the finished points, table and figure.")] = None,
    as_json: JsonOpt = False,
) -> None:
    """The roughest floor whose vibration the driver does not perceive (docs/acceptable-surface.md)."""
    from wmds._io import atomic_path
    from wmds._progress import StudyProgress
    from wmds.design import load_design
    from wmds.studies import AcceptableSurfaceParams, acceptable_surface, acceptable_surface_grid

    d = load_design(design)
    if out_dir is not None:
        check_out_dir(out_dir)
    params = AcceptableSurfaceParams(tyre=tyre, control=control)
    exceedances = parse_floats(exceed, "--exceed") if not grid else [0.0, 0.1, 0.5]
    with StudyProgress("acceptable surface", enabled=not as_json) as bar:
        progress = bar.update
        if grid:
            result = acceptable_surface_grid(d, scales=parse_floats(scales, "--scales"), exceedances=exceedances,
                                             minutes=minutes, seeds=seeds, scenario_seed=scenario_seed,
                                             params=params, out_dir=out_dir, progress=progress)
        else:
            result = acceptable_surface(d, scale=scale, exceedance=exceedances, minutes=minutes, seeds=seeds,
                                        scenario_seed=scenario_seed, params=params, progress=progress)
    data = result.to_dict()
    if out_dir is not None and not grid:
        with atomic_path(out_dir / "acceptable_surface.json") as tmp:
            tmp.write_text(json.dumps(data, indent=2, default=json_default))
    if grid and out_dir is not None:
        import pandas as pd

        from wmds.report import acceptable_roughness_vs_scale

        table = pd.DataFrame([{**{k: v for k, v in r.items() if not isinstance(v, list)},
                               "roughness_coefficient_m3_min": r["roughness_coefficient_m3_range"][0],
                               "roughness_coefficient_m3_max": r["roughness_coefficient_m3_range"][1]}
                              for r in data["rows"]])
        with atomic_path(out_dir / "acceptable_surface.csv") as tmp:
            table.to_csv(tmp, index=False)
        fig = acceptable_roughness_vs_scale(result)
        with atomic_path(out_dir / "acceptable_surface.png") as tmp:
            fig.savefig(tmp, format="png", dpi=120)
        with atomic_path(out_dir / "acceptable_surface.json") as tmp:
            tmp.write_text(json.dumps(data, indent=2, default=json_default))
    if as_json:
        print_json(data)
        return
    if grid:
        from rich.table import Table

        tab = Table(title=f"acceptable floor of {d.name} ({tyre} tyre, control {control}, {minutes:g} min, "
                          f"{seeds} seeds)")
        for col in ("scale", "exceedance", "roughness cm^3 (median)", "range cm^3", "depth gauge 4 m mm", "class"):
            tab.add_column(col)
        for r in result.rows:
            lo, hi = r.roughness_coefficient_m3_range
            tab.add_row(f"{r.scale:g}", f"{r.exceedance:.0%}", f"{r.roughness_coefficient_m3 * 1e6:.3g}",
                        f"{lo * 1e6:.3g} ... {hi * 1e6:.3g}", f"{r.depth_gauge_4m_m * 1e3:.3g}", r.iso8608_class)
        out.print(tab)
        out.print(f"asphalt (2 mm depth gauge) is {result.asphalt_roughness_coefficient_m3 * 1e6:.3g} cm^3; "
                  f"{result.points_reused} finished point(s) reused")
        return
    for r in result.by_exceedance:
        lo, hi = r.roughness_coefficient_m3_range
        out.print(f"exceedance {r.exceedance:.0%}: roughness {r.roughness_coefficient_m3 * 1e6:.3g} cm^3 "
                  f"({lo * 1e6:.3g} ... {hi * 1e6:.3g}), depth gauge 4 m {r.depth_gauge_4m_m * 1e3:.3g} mm, "
                  f"class {r.iso8608_class}, time above threshold {r.exceedance_share:.1%}")
    a = result.asphalt
    out.print(f"asphalt (2 mm, {a.roughness_coefficient_m3 * 1e6:.3g} cm^3) is "
              + ("acceptable" if a.acceptable else "too rough"))
    if result.hexapod is not None:
        u = result.hexapod
        out.print(f"hexapod ({control}) on that floor: stroke {u.stroke_m * 1e3:.3g} of {u.stroke_limit_m * 1e3:.0f} mm, "
                  f"velocity {u.velocity_mps:.3g} of {u.velocity_limit_mps:g} m/s, acceleration "
                  f"{u.acceleration_mps2:.3g} of {u.acceleration_limit_mps2:g} m/s^2: "
                  + ("[green]within its limits[/]" if u.within_limits else "[bold red]beyond its limits[/]"))
    out.print(f"on that floor: Weber ratio max {result.weber_ratio_max:.3g}, tilt max {result.tilt_deg_max:.3g} deg, "
              f"direction deviation max {result.direction_deviation_deg_max:.3g} deg ({result.elapsed_s:.0f} s)")
    if result.transient is not None:
        word = "[green]below the thresholds[/]" if result.transient_ok else "[bold red]perceived[/]"
        out.print(f"transient horizontal-dynamic disturbances (tyre-sprung, hexapod locked): {word}; "
                  + " ".join(result.transient.findings()))


# --------------------------------------------------------------------------------------------
# command groups in their own modules

_cli_scaling.register(app)
_cli_power.register(app)
_cli_vertical_tools.register(vertical_app)
_cli_vertical_studies.register(vertical_app)
_cli_latency.register(app)
_cli_hexapod.register(app)


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI, turning user errors into one line and an exit status.

    Returns 0 on success, 1 for a user error (bad design, file or argument; the message says
    what is wrong) and 2 for a usage error (unknown option, missing argument).
    """
    try:
        app(args=argv, prog_name="wmds")
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 1)
    except WmdsError as exc:
        err.print(Text.assemble(("error: ", "bold red"), str(exc)), highlight=False, soft_wrap=True)
        return 1
    except KeyboardInterrupt:
        err.print("interrupted")
        return 130
    return 0
