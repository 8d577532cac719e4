"""``wmds vertical compare-tyres``: solid against pneumatic tyres (registered on the ``vertical``
sub-app by :func:`register`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer

from wmds._cli_common import JsonOpt, err, out, parse_floats, print_json
from wmds._errors import ParameterError


def _check_out(path: Path) -> None:
    """Create ``path`` and check it can be written, before any work is done."""
    import tempfile

    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path):
            pass
    except OSError as exc:
        raise ParameterError(f"--out {path}: cannot write there ({exc.strerror}); choose a writable folder") from None


def register(vertical_app: typer.Typer) -> None:
    """Add ``compare-tyres`` to the ``vertical`` sub-app."""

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
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        from wmds.design import load_design
        from wmds.studies import tyre_comparison

        d = load_design(design)
        tyre_list = [t.strip() for t in tyres.split(",") if t.strip()]
        ctrl_list = [] if controls.strip() == "none" else [c.strip() for c in controls.split(",") if c.strip()]
        kwargs = dict(tyres=tyre_list, scales=parse_floats(scales, "--scales"), exceedances=parse_floats(exceed, "--exceed"),
                      reference_scale=reference_scale, controls=ctrl_list, minutes=minutes, seeds=seeds,
                      scenario_seed=scenario_seed)
        if out_dir is not None:
            _check_out(out_dir)
        with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(), console=err,
                      disable=as_json, transient=True) as bar:
            task = bar.add_task("tyre comparison", total=1.0)

            def progress(description: str, fraction: float) -> None:
                bar.update(task, description=description, completed=fraction)

            res = tyre_comparison(d, out_dir=out_dir, progress=progress, **kwargs)
        data = res.to_dict()
        if out_dir is not None:
            _write_outputs(res, data, out_dir)
        if as_json:
            print_json(data)
            return
        _print(res)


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
