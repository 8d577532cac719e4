"""``wmds energy`` and ``wmds powertrain identify`` (registered on the main app by :func:`register`)."""

from __future__ import annotations

from contextlib import nullcontext
from pathlib import Path
from typing import Annotated, Optional

import typer

from wmds._cli_common import JsonOpt, MaxGapOpt, ResampleOpt, check_out_file, err, out, print_json
from wmds._errors import ParameterError


def register(app: typer.Typer) -> None:
    """Add ``energy`` and the ``powertrain`` sub-app (``identify``) to ``app``."""
    pt_app = typer.Typer(help="Powertrain: identification experiments (coasting, holding torque, efficiency map).",
                         no_args_is_help=True)
    app.add_typer(pt_app, name="powertrain")

    @pt_app.command("identify")
    def identify(
        file: Annotated[Optional[Path], typer.Argument(help="Measured CSV log (columns: docs/powertrain.md).")] = None,
        experiment: Annotated[str, typer.Option(help="coasting | holding | acceleration")] = "coasting",
        virtual: Annotated[bool, typer.Option("--virtual",
                                              help="Run the experiment on the virtual prototype.")] = False,
        design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus",
        map_out: Annotated[Optional[Path], typer.Option(
            "--map-out", help="acceleration: write the identified map CSV here.")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Identify driving resistance (coasting), steering holding power (holding) or the
        drive efficiency map (acceleration, Table 6.1) from a CSV log or the virtual prototype."""
        from wmds.design import load_design
        from wmds.powertrain import identify_experiment

        d = load_design(design)
        if map_out is not None:
            check_out_file(map_out, (".csv",), option="--map-out")
        with err.status(f"{experiment} experiment", spinner="dots") if not as_json else nullcontext():
            res = identify_experiment(d, experiment, file=file, virtual=virtual, map_out=map_out)
        if as_json:
            print_json(res)
            return
        out.print(f"[bold]{experiment}[/] from {res['source']}")
        if experiment == "coasting":
            out.print(f"  F_R = m (k0 + k1 v): k0 = {res['k0_mps2']:.4g} m/s^2, k1 = {res['k1_per_s']:.4g} 1/s "
                      f"({res['samples']} samples, r.m.s. residual {res['rms_residual_mps'] * 1e3:.2f} mm/s)")
        elif experiment == "holding":
            out.print(f"  P_hold = p2 T^2 + p1 T + p0: p2 = {res['p2_w_per_nm2']:.4g} W/(N m)^2, "
                      f"p1 = {res['p1_w_per_nm']:.4g} W/(N m), p0 = {res['p0_w']:.4g} W ({res['points']} levels)")
        else:
            out.print(f"  efficiency map: {res['identified_points']} of {res['grid_points']} grid points identified, "
                      f"max eta {res['max_efficiency']:.3f}" + (f" -> {res['map_file']}" if "map_file" in res else ""))

    @app.command("energy")
    def energy(
        design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus",
        scenario_src: Annotated[str, typer.Option("--scenario", help="Scenario .csv/.parquet, or 'urban'.")] = "urban",
        resample_irregular: ResampleOpt = False,
        max_gap_s: MaxGapOpt = 0.2,
        minutes: Annotated[float, typer.Option(help="Duration of the urban parcours, min.")] = 20.0,
        seed: Annotated[int, typer.Option(help="Seed of the urban parcours.", min=0)] = 0,
        scale: Annotated[float, typer.Option(
            help="Motion scaling factor s, 0 < s <= 2 (the criterion: s = 1).")] = 1.0,
        session_h: Annotated[Optional[float], typer.Option(
            "--session-h", help="Required session length, h [default: wmds.studies.SESSION_H_DEFAULT, 4 h].")] = None,
        accumulator: Annotated[Optional[str], typer.Option(
            help="Accumulator model: circuit | ideal (default: the design's).")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Energy study: power per consumer, energy per hour, state of charge, run time and the
        energy criterion (a session of --session-h hours)."""
        from wmds._progress import StudyProgress

        from wmds import scenario
        from wmds.design import load_design
        from wmds.studies import SESSION_H_DEFAULT, energy_study

        d = load_design(design)
        session_h = SESSION_H_DEFAULT if session_h is None else session_h
        if not (0.0 < scale <= 2.0):
            raise ParameterError(f"--scale {scale}: must be in (0, 2]")
        if accumulator not in (None, "circuit", "ideal"):
            raise ParameterError(f"--accumulator {accumulator!r}: choose circuit or ideal")
        if accumulator is not None:  # in the design, so that the platform's power cap agrees (ideal: none)
            d = d.model_copy(update={"powertrain": d.powertrain.model_copy(update={"accumulator_model": accumulator})})
        if scenario_src == "urban":
            if not (0 < minutes <= 600):
                raise ParameterError(f"--minutes {minutes}: must be in (0, 600]")
        with StudyProgress("energy study: scenario", enabled=not as_json) as bar:
            if scenario_src == "urban":
                motion = scenario.urban_parcours(minutes, seed=seed)
            else:
                motion = scenario.VehicleMotion.read(scenario_src, sample_rate_hz=1000.0,
                                                     resample_irregular=resample_irregular, max_gap_s=max_gap_s)
            bar.update("energy study: motion cueing + platform", 1 / 3)

            def step(done: int, total: int, label: str) -> None:
                nxt = {"motion cueing + platform": "energy", "energy": "done"}.get(label, label)
                bar.update(f"energy study: {nxt}", (1 + done) / 3)

            study = energy_study(d, motion, scale=scale, session_h=session_h, progress=step)
        summary = study.summary
        if as_json:
            extra = {"scenario": scenario_src, **({"minutes": minutes, "seed": seed} if scenario_src == "urban" else {})}
            print_json({**summary.to_dict(), **extra})
            return
        s, c = summary.energy, summary.energy_criterion  # the powertrain's summary (keys with units)
        out.print(f"[bold]wmds energy[/] {d.name}, {scenario_src} {s['duration_s'] / 60:.1f} min at s = {scale:g} "
                  f"({s['accumulator_model']} accumulator)")
        out.print(f"  energy {s['energy_kwh']:.3f} kWh, {s['energy_per_hour_kwh']:.2f} kWh/h; mean power "
                  f"{s['mean_power_w'] / 1e3:.2f} kW, peak {s['peak_power_w'] / 1e3:.1f} kW; min SoC {s['min_soc']:.3f}")
        by = s["energy_by_consumer_kwh"]
        out.print("  by consumer: " + ", ".join(f"{k} {v:.3f} kWh" for k, v in by.items())
                  + f"; recuperated {s['recuperated_kwh']:.3f} kWh, losses {s['losses_kwh']:.3f} kWh")
        rt = c.run_time_h
        verdict = "[green]PASSED[/]" if c.passed else "[red]FAILED[/]"
        out.print(f"  run time full to empty {rt:.2f} h vs session {c.session_h:g} h: {verdict} "
                  f"(margin {c.margin_h:+.2f} h, {c.margin_ratio:+.0%})" if rt is not None
                  else f"  the run did not discharge the accumulator: {verdict}")
