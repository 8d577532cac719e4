"""``wmds scaling``: the scaling study (registered on the main app by :func:`register`)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Optional

import typer

from wmds._cli_common import JsonOpt, MaxGapOpt, ResampleOpt, check_out_dir, out, print_json
from wmds._errors import ParameterError


def parse_scales(text: str) -> list[float]:
    """Parse ``--scales`` (comma-separated numbers, each in (0, 2])."""
    parts = [p.strip() for p in text.split(",") if p.strip()]
    if not parts:
        raise ParameterError(f"--scales {text!r}: give comma-separated factors, e.g. 0.5,0.7,1.0")
    values = []
    for p in parts:
        try:
            v = float(p)
        except ValueError:
            raise ParameterError(f"--scales {text!r}: {p!r} is not a number; write e.g. 0.5,0.7,1.0") from None
        if not (math.isfinite(v) and 0.0 < v <= 2.0):
            raise ParameterError(f"--scales {text!r}: {p} is outside (0, 2]")
        values.append(v)
    if len(set(values)) != len(values):
        raise ParameterError(f"--scales {text!r}: each factor may appear only once")
    return values


def register(app: typer.Typer) -> None:
    """Add the ``scaling`` command to ``app``."""

    @app.command("scaling")
    def scaling(
        design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus",
        scales: Annotated[str, typer.Option(help="Scaling factors, comma-separated, each in (0, 2].")
                          ] = "0.5,0.6,0.7,0.8,0.9,1.0",
        minutes: Annotated[float, typer.Option(help="Duration of each urban parcours, min.")] = 60.0,
        seeds: Annotated[int, typer.Option(help="Number of urban drives (seeds 0..N-1).")] = 4,
        scenario: Annotated[Optional[list[Path]], typer.Option(
            "--scenario", help="Scenario .csv/.parquet instead of the urban parcours (repeatable).")] = None,
        resample_irregular: ResampleOpt = False,
        max_gap_s: MaxGapOpt = 0.2,
        out_dir: Annotated[Optional[Path], typer.Option(
            "--out", help="Folder for points/, scaling.json, scaling.csv, scaling.png; reruns reuse "
                          "finished points.")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Scaling study: platform |a| and |v| (max, q90, mean), power and energy versus s, with
        power-law fits Q(s) = Q(1) s^p."""
        from wmds._progress import StudyProgress

        from wmds.design import load_design
        from wmds.report import write_scaling_figure
        from wmds.scenario import VehicleMotion
        from wmds.studies import scaling_study

        scale_list = parse_scales(scales)
        if not (0 < minutes <= 600):
            raise ParameterError(f"--minutes {minutes}: must be in (0, 600]")
        if seeds < 1:
            raise ParameterError(f"--seeds {seeds}: give the number of urban drives, at least 1")
        d = load_design(design)
        if out_dir is not None:
            check_out_dir(out_dir)
        motions = None
        if scenario:
            motions = {}
            for path in scenario:
                name = path.stem
                if name in motions:
                    raise ParameterError(f"--scenario {path}: another scenario has the same name {name!r}; "
                                         "rename one of the files")
                motions[name] = VehicleMotion.read(path, sample_rate_hz=1000.0, resample_irregular=resample_irregular,
                                                   max_gap_s=max_gap_s)
        with StudyProgress("scaling study", enabled=not as_json) as bar:

            def step(done: int, total: int, label: str) -> None:
                bar.update(f"scaling study: {label} ({done}/{total})", done / total if total else None)

            result = scaling_study(d, scales=scale_list, minutes=minutes, seeds=seeds, motions=motions,
                                   out_dir=out_dir, progress=step)
        if out_dir is not None:
            write_scaling_figure(result, out_dir / "scaling.png")
        if as_json:
            print_json(result.to_dict())
            return
        out.print(f"[bold]wmds scaling[/] design [cyan]{result.design}[/], {len(result.drives)} drive(s), "
                  f"{result.points_computed} point(s) simulated, {result.points_reused} reused, "
                  f"{result.elapsed_s:.1f} s" + (f" -> {out_dir}" if out_dir else ""))
        head = "  s     " + " ".join(f"{k:>11s}" for k in ("a_max", "a_q90", "a_mean", "v_max", "v_q90", "v_mean"))
        out.print(head + "   (median of drives; m/s^2, m/s)")
        keys = ["accel_max_mps2", "accel_q90_mps2", "accel_mean_mps2", "speed_max_mps", "speed_q90_mps",
                "speed_mean_mps"]
        for j, s in enumerate(result.scales):
            out.print(f"  {s:<5g} " + " ".join(f"{getattr(result, k).median[j]:11.3f}" for k in keys))
        for name, fit in result.slopes.items():
            if fit.slope is None:
                out.print(f"  {name:11s} no fit (needs two or more scales)")
            elif fit.ci95_low is None:
                out.print(f"  {name:11s} p = {fit.slope:.3f}")
            else:
                out.print(f"  {name:11s} p = {fit.slope:.3f}  95 % CI [{fit.ci95_low:.3f}, "
                          f"{fit.ci95_high:.3f}]")
        if result.power is None:
            out.print(f"  power: {result.power_note}")
        else:
            pw = result.power
            for j, s in enumerate(result.scales):
                out.print(f"  s = {s:<5g} peak power {pw.peak_power_w.median[j] / 1e3:8.2f} kW, "
                          f"energy {pw.energy_per_hour_kwh.median[j]:7.3f} kWh/h")
