"""``wmds vertical compare-tyres`` (solid against pneumatic tyres) and ``wmds vertical transient``
(transient horizontal-dynamic disturbances), registered on the ``vertical`` sub-app by
:func:`register`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer

import math

from wmds._cli_common import JsonOpt, TyreOpt, check_out_dir, err, out, parse_floats, print_json
from wmds._errors import ParameterError


def register(vertical_app: typer.Typer) -> None:
    """Add ``compare-tyres`` and ``transient`` to the ``vertical`` sub-app."""

    @vertical_app.command("transient")
    def transient(
        design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus-vd2019",
        tyre: TyreOpt = "design",
        accel: Annotated[float, typer.Option(help="Magnitude of the reference step, m/s^2.")] = 2.0,
        rise_time: Annotated[float, typer.Option(help="Its rise time (a linear ramp), s; 0: a true step.")] = 0.05,
        directions: Annotated[int, typer.Option(help="Directions of the step checked over 360 deg.")] = 72,
        minutes: Annotated[float, typer.Option(help="Urban drive to evaluate along, min (0: none).")] = 3.0,
        scale: Annotated[float, typer.Option(help="Motion scaling factor of the drive.")] = 0.7,
        scenario_seed: Annotated[int, typer.Option(help="Seed of the urban parcours.", min=0)] = 0,
        as_json: JsonOpt = False,
    ) -> None:
        """Transient horizontal-dynamic disturbances: the body pitched and rolled on its tyres by a
        horizontal acceleration step and along an urban drive, against the translational,
        rotational-rate and rotational-acceleration thresholds."""
        from wmds.design import load_design
        from wmds.studies import transient_disturbances, vertical_params

        d = load_design(design)
        vertical_params(d, tyre)
        if not (0.0 <= minutes <= 600.0):
            raise ParameterError(f"--minutes {minutes!r}: give 0 ... 600 (0: no drive)")
        if not (0.0 < scale <= 2.0):
            raise ParameterError(f"--scale {scale!r}: must be in (0, 2]")
        transient_disturbances(d, tyre=tyre, acceleration_mps2=accel, rise_time_s=rise_time,
                               directions=directions)  # bad arguments fail before the drive is run
        drive = None
        if minutes > 0.0:
            from wmds.scenario import urban_parcours
            from wmds.studies import horizontal_run

            with err.status("horizontal chain on the urban drive", spinner="dots") if not as_json else _null():
                drive = horizontal_run(d, urban_parcours(minutes, seed=scenario_seed), scale=scale).platform
        res = transient_disturbances(d, tyre=tyre, acceleration_mps2=accel, rise_time_s=rise_time,
                                     directions=directions, drive=drive)
        if as_json:
            print_json(res)
            return
        p = res.step.peaks
        out.print(f"[bold]{d.name}[/] ({tyre} tyre, {res.concept}): {accel:g} m/s^2 step, {rise_time * 1e3:g} ms rise, "
                  f"worst direction {res.step.direction_deg:g} deg, static tilt {res.step.static_tilt_deg:.3g} deg")
        out.print(f"  translational acceleration {p.translational_acceleration_max_mps2:.3g} m/s^2 "
                  f"({p.translational_ratio:.3g} x {res.translational_threshold_mps2:g})")
        out.print(f"  rotational velocity {math.degrees(p.rotational_velocity_max_radps):.3g} deg/s "
                  f"({p.rotational_velocity_ratio:.3g} x {math.degrees(res.rotational_velocity_threshold_radps):g})")
        out.print(f"  rotational acceleration {math.degrees(p.rotational_acceleration_max_radps2):.3g} deg/s^2 "
                  f"({p.rotational_acceleration_ratio:.3g} x "
                  f"{math.degrees(res.rotational_acceleration_threshold_radps2):g})")
        verdict = "[green]below the thresholds[/]" if res.ok else "[bold red]perceived[/]"
        out.print(f"  verdict: {verdict}")
        for line in res.findings():
            out.print("  " + line)

    @vertical_app.command("compare-tyres")
    def compare_tyres(
        design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus-vd2019",
        tyres: Annotated[str, typer.Option(
            "--tires", "--tyres", help="Comma-separated tyres, the first the reference: solid | solid-worn | pneumatic "
                                       "| PATH of an MF-Swift .tir.")] = "solid,pneumatic",
        scales: Annotated[str, typer.Option(help="Scaling factors of the sweep without control.")] = "0.5,0.7,1.0",
        exceed: Annotated[str, typer.Option(help="Allowed shares of time with a_v above the threshold.")] = "0,0.1",
        reference_scale: Annotated[float, typer.Option(
            help="Scale of the reference floor (the first tyre's acceptable floor) and of the floors with control.")] = 0.7,
        controls: Annotated[str, typer.Option(
            help="Controllers of the floors with control: clc-ideal,clc-robust, one of them, or none.")] = "clc-ideal,clc-robust",
        minutes: Annotated[float, typer.Option(help="Length of the urban parcours, min.")] = 10.0,
        seeds: Annotated[int, typer.Option(help="Floor realisations per point (median and range).")] = 1,
        scenario_seed: Annotated[int, typer.Option(help="Seed of the urban parcours.", min=0)] = 0,
        out_dir: Annotated[Optional[Path], typer.Option(
            "--out", help="Folder for tyre_comparison.json, .csv, .png and the finished points (resumable).")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Solid against pneumatic tyres as the vertical-dynamics thesis compares them: acceptable
        floors over scaling and exceedance, Weber ratios, static tilt, weighted PSDs, control."""

        from wmds.design import load_design
        from wmds.studies import tyre_comparison

        d = load_design(design)
        tyre_list = [t.strip() for t in tyres.split(",") if t.strip()]
        ctrl_list = [] if controls.strip() == "none" else [c.strip() for c in controls.split(",") if c.strip()]
        kwargs = dict(tyres=tyre_list, scales=parse_floats(scales, "--scales"), exceedances=parse_floats(exceed, "--exceed"),
                      reference_scale=reference_scale, controls=ctrl_list, minutes=minutes, seeds=seeds,
                      scenario_seed=scenario_seed)
        if out_dir is not None:
            check_out_dir(out_dir)
        from wmds._progress import StudyProgress

        with StudyProgress("tyre comparison", enabled=not as_json) as bar:
            res = tyre_comparison(d, out_dir=out_dir, progress=bar.update, **kwargs)
        data = res.to_dict()
        if out_dir is not None:
            _write_outputs(res, data, out_dir)
        if as_json:
            print_json(data)
            return
        _print(res)


def _null():
    from contextlib import nullcontext

    return nullcontext()


def _write_outputs(res, data: dict, out_dir: Path) -> None:
    import pandas as pd

    from wmds._io import atomic_path, json_default
    from wmds.report import tyre_comparison_figure

    rows = [{**{k: v for k, v in r.items() if not isinstance(v, list)},
             "roughness_coefficient_m3_min": r["roughness_coefficient_m3_range"][0],
             "roughness_coefficient_m3_max": r["roughness_coefficient_m3_range"][1]} for r in data["floors"]]
    with atomic_path(out_dir / "tyre_comparison.csv") as tmp:
        pd.DataFrame(rows).to_csv(tmp, index=False)
    fig = tyre_comparison_figure(res)
    with atomic_path(out_dir / "tyre_comparison.png") as tmp:
        fig.savefig(tmp, format="png", dpi=120)
    with atomic_path(out_dir / "tyre_comparison.json") as tmp:
        tmp.write_text(json.dumps(data, indent=2, default=json_default))


def _print(res) -> None:
    from rich.table import Table

    tab = Table(title=f"acceptable floor of {res.design} per tyre, cm^3 (median of {res.seeds} seed(s), "
                      f"{res.minutes:g} min urban drive)")
    tab.add_column("scale")
    tab.add_column("exceedance")
    tab.add_column("control")
    for t in res.tyres:
        tab.add_column(t)
    if len(res.tyres) > 1:
        tab.add_column(f"{res.tyres[1]} / {res.tyres[0]}")
    keys = list(dict.fromkeys((r.scale, r.exceedance, r.control) for r in res.floors))
    for s, e, c in keys:
        cells = [res.floor(t, s, e, c) for t in res.tyres]
        row = [f"{s:g}", f"{e:.0%}", c] + [f"{x.roughness_coefficient_m3 * 1e6:.3g} ({x.iso8608_class})" for x in cells]
        if len(res.tyres) > 1:
            row.append(f"{cells[1].roughness_coefficient_m3 / cells[0].roughness_coefficient_m3:.3g}")
        tab.add_row(*row)
    out.print(tab)
    out.print(f"reference floor: the {res.tyres[0]} tyre's acceptable floor at s = {res.reference_scale:g}, "
              f"{res.reference_roughness_coefficient_m3 * 1e6:.3g} cm^3")
    for line in res.findings():
        out.print("  " + line)
    out.print(f"  ({res.points_reused} finished point(s) reused, {res.elapsed_s:.0f} s)")
