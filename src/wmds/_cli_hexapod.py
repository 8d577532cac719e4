"""``wmds hexapod ...`` and ``wmds control ...`` (registered on the main app by :func:`register`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from wmds._cli_common import JsonOpt, check_out_dir, err, out, parse_floats, print_json
from wmds._errors import ParameterError

DesignOpt = Annotated[str, typer.Option(help="Preset name or design TOML file.")]
ControlTyreOpt = Annotated[str, typer.Option(
    "--tire", "--tyre", help="Tyre: design (the design's own) | solid | solid-worn (the solid-tyre law, new or "
                             "worn) | pneumatic (rigid rings; the second controller zero moves off the origin) | "
                             "PATH of an MF-Swift .tir.")]


def register(app: typer.Typer) -> None:
    """Add the ``hexapod`` and ``control`` sub-apps to ``app``."""
    hexapod_app = typer.Typer(help="Hexapod: kinematics, workspace, actuators, requirements.", no_args_is_help=True)
    control_app = typer.Typer(help="Vertical-dynamics control with the hexapod: design and robustness.",
                              no_args_is_help=True)
    app.add_typer(hexapod_app, name="hexapod")
    app.add_typer(control_app, name="control")

    # --- wmds hexapod kinematics / workspace ---
    import math

    def parse_pose(text: str, degrees: bool) -> list[float]:
        """``x,y,z,roll,pitch,yaw`` -> six finite floats (angles in rad)."""
        parts = [p.strip() for p in text.split(",")]
        try:
            values = [float(p) for p in parts]
        except ValueError:
            values = []
        if len(values) != 6 or not all(math.isfinite(v) for v in values):
            raise ParameterError(f"--pose {text!r}: give six finite comma-separated numbers x,y,z,roll,pitch,yaw "
                                 f"(m from the neutral pose; rad, or deg with --degrees), e.g. 0,0,0.05,0,0.1,0")
        if degrees:
            values[3:] = [math.radians(v) for v in values[3:]]
        return values

    @hexapod_app.command("kinematics")
    def kinematics_cmd(
        design: DesignOpt = "morpheus",
        pose: Annotated[str, typer.Option(
            help="x,y,z,roll,pitch,yaw relative to the neutral pose: m, and rad (deg with --degrees).")] = "0,0,0,0,0,0",
        degrees: Annotated[bool, typer.Option("--degrees", help="Angles of --pose in degrees.")] = False,
        as_json: JsonOpt = False,
    ) -> None:
        """Inverse kinematics of one pose: leg lengths, stroke used, Jacobian condition, limits."""
        from wmds.design import load_design
        from wmds.hexapod import SINGULAR_CONDITION, Hexapod

        values = parse_pose(pose, degrees)
        d = load_design(design)
        hx = Hexapod.from_design(d)
        position = hx.neutral_position_m + values[:3]
        rpy = values[3:]
        lengths = hx.inverse(position, rpy)
        used = lengths - hx.neutral_lengths_m
        cond = hx.condition(position, rpy)
        singular = not cond <= SINGULAR_CONDITION
        inside = hx.within_limits(lengths)
        if as_json:
            print_json({"design": d.name, "leg_lengths_m": lengths.tolist(), "stroke_used_m": used.tolist(),
                        "jacobian_condition": cond if math.isfinite(cond) else None, "singular": singular,
                        "within_limits": inside})
            return
        from rich.table import Table

        tab = Table(title=f"hexapod of {d.name}: pose {', '.join(f'{v:g}' for v in values[:3])} m, "
                          f"{', '.join(f'{math.degrees(v):.3g}' for v in rpy)} deg from neutral")
        for col in ("leg", "length mm", "stroke used mm", "limits mm"):
            tab.add_column(col, justify="right")
        for i in range(6):
            ok = hx.leg_min_m[i] <= lengths[i] <= hx.leg_max_m[i]
            tab.add_row(str(i + 1), f"{lengths[i] * 1e3:.2f}", f"{used[i] * 1e3:+.2f}" + ("" if ok else " [red]out[/]"),
                        f"{hx.leg_min_m[i] * 1e3:.1f} ... {hx.leg_max_m[i] * 1e3:.1f}")
        out.print(tab)
        out.print(f"Jacobian condition {cond:.4g} ({'[red]singular[/]' if singular else 'regular'}, singular above "
                  f"{SINGULAR_CONDITION:g}); within limits: {'[green]yes[/]' if inside else '[red]no[/]'}")

    @hexapod_app.command("workspace")
    def workspace_cmd(design: DesignOpt = "morpheus", as_json: JsonOpt = False) -> None:
        """Per-DoF workspace: extents from the neutral pose, one DoF at a time (stroke and singularity)."""
        from wmds.design import load_design
        from wmds.hexapod import Hexapod

        d = load_design(design)
        ws = Hexapod.from_design(d).workspace()
        if as_json:
            print_json({"design": d.name, **ws.to_dict()})
            return
        from rich.table import Table

        tab = Table(title=f"hexapod workspace of {d.name} (one DoF at a time from neutral)")
        for col in ("DoF", "min", "max", "unit", "limited by (min / max)"):
            tab.add_column(col, justify="right")
        for dof in ("x", "y", "z", "roll", "pitch", "yaw"):
            lo, hi = ws.extent(dof)
            scale, unit = (1e3, "mm") if dof in ("x", "y", "z") else (180.0 / math.pi, "deg")
            tab.add_row(dof, f"{lo * scale:.1f}", f"{hi * scale:.1f}", unit,
                        f"{ws.limited_by[dof + '_min']} / {ws.limited_by[dof + '_max']}")
        out.print(tab)

    # --- wmds hexapod actuator ---
    @hexapod_app.command("actuator")
    def actuator_cmd(design: DesignOpt = "morpheus", as_json: JsonOpt = False) -> None:
        """Actuator cascade (current, speed, position loop): calibrated K_x, rise time, overshoot,
        bandwidth, delays, Padé order and the PI gains."""
        from wmds.design import load_design
        from wmds.hexapod import ActuatorParams, actuator_report

        d = load_design(design)
        rep = actuator_report(ActuatorParams.from_design(d))
        if as_json:
            print_json({"design": d.name, **rep.to_dict()})
            return
        out.print(f"[bold]actuators of {d.name}[/]: T = {rep.current_loop_time_constant_s * 1e3:.4g} ms, "
                  f"a = {rep.speed_loop_factor_a:g}")
        out.print(f"  position loop K_x = {rep.position_gain_per_s:.4g} 1/s: rise (10-90 %) "
                  f"{rep.rise_time_s * 1e3:.3f} ms, overshoot {rep.overshoot:.2%}, bandwidth {rep.bandwidth_hz:.2f} Hz")
        out.print(f"  delay at 1 Hz {rep.phase_delay_at_1hz_s * 1e3:.2f} ms (with dead time and hold "
                  f"{rep.total_delay_at_1hz_s * 1e3:.2f} ms); dead time {rep.dead_time_s * 1e3:.1f} ms as Padé "
                  f"order {rep.pade_order} (phase error <= {rep.pade_phase_error_deg:.2f} deg to {rep.pade_band_hz:g} Hz)")
        out.print(f"  speed loop (symmetric optimum, set-point filter): bandwidth {rep.speed_loop_bandwidth_hz:.1f} Hz, "
                  f"overshoot {rep.speed_loop_overshoot:.1%} ({rep.speed_loop_overshoot_unfiltered:.1%} without filter)")
        out.print(f"  gains: current PI K_p = {rep.current_kp_v_per_a:.4g} V/A, T_i = {rep.current_ti_s * 1e3:.3g} ms; "
                  f"speed PI K_p = {rep.speed_kp_a_s_per_m:.4g} A s/m, T_n = {rep.speed_tn_s * 1e3:.3g} ms")
        out.print(f"  motor \\[chosen]: R = {rep.resistance_ohm:g} ohm, L = {rep.inductance_h * 1e3:g} mH, "
                  f"K_F = {rep.force_constant_n_per_a:g} N/A, moved mass {rep.moved_mass_kg:.4g} kg")

    # --- wmds hexapod requirements ---
    @hexapod_app.command("requirements")
    def requirements_cmd(
        design: DesignOpt = "morpheus-vd2019",
        control: Annotated[str, typer.Option(help="clc-ideal | clc-robust | olc")] = "clc-ideal",
        roughness: Annotated[Optional[str], typer.Option(
            help="Roughness coefficients of the floors, m^3, comma-separated (default 1e-10 ... 1.6e-5).")] = None,
        minutes: Annotated[float, typer.Option(help="Length of the urban parcours, min.")] = 5.0,
        scale: Annotated[float, typer.Option(help="Motion scaling factor.")] = 0.7,
        seed: Annotated[int, typer.Option(help="Floor seed (>= 0).", min=0)] = 1,
        out_dir: Annotated[Optional[Path], typer.Option(
            "--out", help="Folder for requirements.json, .csv and .png.")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Stroke, velocity and acceleration the hexapod's legs use against floor roughness."""
        from wmds._io import atomic_path
        from wmds.design import load_design
        from wmds.studies import DEFAULT_ROUGHNESSES_M3, hexapod_requirements

        _check_choice("control", control, ("clc-ideal", "clc-robust", "olc"))
        phis = DEFAULT_ROUGHNESSES_M3 if roughness is None else parse_floats(roughness, "--roughness")
        if any(v <= 0 for v in phis):
            raise ParameterError(f"--roughness {roughness!r}: give positive roughness coefficients, m^3")
        if seed < 0:
            raise ParameterError(f"--seed {seed}: give a non-negative integer")
        if out_dir is not None:
            check_out_dir(out_dir)
        d = load_design(design)
        with err.status("hexapod on the floors", spinner="dots") if not as_json else _null():
            res = hexapod_requirements(d, phis, control=control, minutes=minutes, scale=scale, seed=seed)
        if out_dir is not None:
            import json

            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            import pandas as pd

            data = res.to_dict()
            with atomic_path(out_dir / "requirements.json") as tmp:
                tmp.write_text(json.dumps(data, indent=2))
            with atomic_path(out_dir / "requirements.csv") as tmp:
                pd.DataFrame(data["rows"]).to_csv(tmp, index=False)
            fig, axes = plt.subplots(1, 3, figsize=(11, 3.4), constrained_layout=True)
            phi = [r.roughness_coefficient_m3 * 1e6 for r in res.rows]
            for ax, key, lim, label in ((axes[0], "stroke_m", res.stroke_limit_m, "stroke from mid, m"),
                                        (axes[1], "velocity_mps", res.velocity_limit_mps, "velocity, m/s"),
                                        (axes[2], "acceleration_mps2", res.acceleration_limit_mps2,
                                         "acceleration, m/s^2")):
                ax.loglog(phi, [getattr(r, key) for r in res.rows], "o-")
                ax.axhline(lim, color="r", ls="--", label="limit")
                ax.set_xlabel("roughness coefficient, cm^3")
                ax.set_ylabel(label)
                ax.grid(True, which="both", alpha=0.3)
            axes[0].legend()
            fig.suptitle(f"{d.name}: hexapod use with {control}")
            with atomic_path(out_dir / "requirements.png") as tmp:
                fig.savefig(tmp, format="png", dpi=110)
            plt.close(fig)
        if as_json:
            print_json(res)
            return
        out.print(f"[bold]{d.name}[/]: hexapod use with {control} ({minutes:g} min urban drive, s = {scale:g}, seed {seed})")
        out.print("  roughness cm^3  class  stroke mm  velocity m/s  acceleration m/s^2  a_v max m/s^2")
        for r in res.rows:
            flag = "" if r.within_limits else "  [bold red]beyond limits[/]"
            out.print(f"  {r.roughness_coefficient_m3 * 1e6:12.3g}  {r.iso8608_class:5s}  {r.stroke_m * 1e3:9.3g}  "
                      f"{r.velocity_mps:12.3g}  {r.acceleration_mps2:18.3g}  {r.a_v_max_mps2:13.3g}{flag}")
        out.print(f"  limits: stroke {res.stroke_limit_m * 1e3:.0f} mm, velocity {res.velocity_limit_mps:g} m/s, "
                  f"acceleration {res.acceleration_limit_mps2:g} m/s^2; roughest floor within them: "
                  + ("none" if res.roughest_within_limits_m3 is None
                     else f"{res.roughest_within_limits_m3 * 1e6:.3g} cm^3"))

    # --- wmds control design / robustness ---

    @control_app.command("design")
    def control_design(
        design: DesignOpt = "morpheus-vd2019",
        tire: ControlTyreOpt = "design",
        variant: Annotated[str, typer.Option(help="ideal | robust (controller pole damping).")] = "ideal",
        dead_time: Annotated[Optional[float], typer.Option(
            "--dead-time", help="Dead time to design for, s (default: the design's).")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Design closed-loop control (CLC) per DoF and analyse open-loop compensation (OLC)."""
        from wmds.design import load_design
        from wmds.hexapod import design_control, resolve_tire

        _check_choice("variant", variant, ("ideal", "robust"))
        d = load_design(design)
        tire = resolve_tire(d, tire)
        res = design_control(d, tire=tire, variant=variant, dead_time_s=dead_time)
        if as_json:
            print_json(res)
            return
        out.print(f"[bold]{d.name}[/]: CLC ({variant}), {tire} tyre, dead time {res.dead_time_s * 1e3:.0f} ms, "
                  f"actuator K_x {res.actuator_position_gain_per_s:.1f} 1/s")
        out.print("  DoF    Lambda          PM       GM      K       poles           zero     stable   OLC (0 / tau)")
        for dof in ("heave", "pitch", "roll"):
            c, o = getattr(res.clc, dof), getattr(res.olc, dof)
            gm = "  -  " if c.gain_margin_db == float("inf") else f"{c.gain_margin_db:4.1f}"
            olc_txt = f"{'stable' if o.stable_without_dead_time else 'UNSTABLE'} / {'stable' if o.stable else 'UNSTABLE'}"
            if o.relative_attenuation is not None:
                olc_txt += f" (Lambda {o.relative_attenuation:.2f})"
            out.print(f"  {dof:6s} {c.relative_attenuation:5.3f} ({c.relative_attenuation_db:+5.1f} dB) "
                      f"{c.phase_margin_deg:5.1f} deg {gm} dB {c.gain:6.3f}  {c.pole_hz:5.2f} Hz/{c.pole_damping:.3f}  "
                      f"{c.second_zero_hz:5.2f} Hz {'yes' if c.stable else 'NO':6s}   {olc_txt}")
        out.print(f"  command bandwidth (pre-filtered, +-3 dB): heave {res.command_bandwidth_hz:.1f} Hz, "
                  f"pitch {res.command_bandwidth_pitch_hz:.1f} Hz, roll {res.command_bandwidth_roll_hz:.1f} Hz; "
                  f"washout {res.washout.frequency_hz:g} Hz, damping {res.washout.damping:g}")

    @control_app.command("robustness")
    def control_robustness(
        design: DesignOpt = "morpheus-vd2019",
        tire: ControlTyreOpt = "design",
        variant: Annotated[str, typer.Option(help="ideal | robust (controller pole damping).")] = "robust",
        dead_time: Annotated[Optional[float], typer.Option(
            "--dead-time", help="Dead time the controllers are designed for, s (default: the design's).")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Relative attenuation (dB) of a fixed CLC design under natural-frequency, damping and
        dead-time deviations."""
        from wmds.design import load_design
        from wmds.hexapod import resolve_tire, robustness

        _check_choice("variant", variant, ("ideal", "robust"))
        d = load_design(design)
        tire = resolve_tire(d, tire)
        with err.status("robustness maps", spinner="dots") if not as_json else _null():
            res = robustness(d, tire=tire, variant=variant, dead_time_s=dead_time)
        if as_json:
            print_json(res)
            return
        out.print(f"[bold]{d.name}[/]: CLC ({variant}) designed for {res.dead_time_s * 1e3:.0f} ms dead time")
        for dof in ("heave", "pitch", "roll"):
            r = getattr(res, dof)
            out.print(f"  {dof:6s} stays stable up to +{r.max_stable_frequency_increase:.0%} natural frequency "
                      f"(nominal damping); beats no control up to {r.dead_time_break_even_s * 1e3:.0f} ms dead time")


def _check_choice(name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ParameterError(f"--{name} {value!r}: use one of {', '.join(choices)}")


def _null():
    from contextlib import nullcontext

    return nullcontext()
