"""``wmds latency``: the acceleration-cue latency study (registered by :func:`register`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from wmds._cli_common import JsonOpt, check_out_file, out, print_json


def _ms(x: float | None) -> str:
    return "   -  " if x is None else f"{x * 1e3:6.1f}"  # None: not reached (or not measurable)


def _margin_ms(x: float | None) -> str:
    return "none (not reached)" if x is None else f"{x * 1e3:+.1f}"


def register(app: typer.Typer) -> None:
    """Add the ``latency`` command to ``app``."""

    @app.command("latency")
    def latency(
        design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus",
        quick: Annotated[bool, typer.Option("--quick", help="Reduced campaign (every case, fewer conditions).")
                         ] = False,
        out_file: Annotated[Optional[Path], typer.Option("--out", help="Also write the JSON result here.")] = None,
        as_json: JsonOpt = False,
    ) -> None:
        """Acceleration-cue latency: IACL_50% and IACL_gain per case on the virtual prototype,
        the worst case, the verdict against the limits and the comparison with passenger cars."""
        import json

        from wmds._progress import StudyProgress

        from wmds._io import atomic_write_text, json_default
        from wmds.design import load_design
        from wmds.latency import latency_study

        d = load_design(design)
        if out_file is not None:
            check_out_file(out_file)
        with StudyProgress("latency", enabled=not as_json) as bar:

            def step(done: int, total: int, label: str) -> None:
                bar.update(f"latency: {label} ({done}/{total})", done / total if total else None)

            result = latency_study(d, quick=quick, progress=step)
        data = result.to_dict()
        if out_file is not None:
            atomic_write_text(out_file, json.dumps(data, indent=2, allow_nan=False, default=json_default) + "\n")
        if as_json:
            print_json(data)
            return
        out.print(f"[bold]acceleration-cue latency[/] of {d.name} ({len(result.cases)} conditions x "
                  f"{result.repetitions} noisy repetitions, {'quick' if quick else 'full'} campaign)")
        out.print("  case   campaign direction     A m/s^2  v m/s  misal.  IACL50 mean/max ms  IACLgain mean/max ms")
        for e in result.cases:
            out.print(f"  {e.case:6s} {e.campaign:8s} {e.direction:12s} {e.amplitude_mps2:7.2f} "
                      f"{e.speed_mps:6.2f} {e.misalignment_deg:5.0f}deg  {_ms(e.iacl50_s)} "
                      f"{_ms(e.iacl50_max_s)}      {_ms(e.iaclgain_s)} {_ms(e.iaclgain_max_s)}")
        v = result.verdict
        out.print(f"  worst case {result.worst_case}: IACL_50% {_ms(result.worst_iacl50_s).strip()} ms "
                  f"(limit {v.iacl50_limit_s * 1e3:.0f}, margin {_margin_ms(v.iacl50_margin_s)}); "
                  f"IACL_gain {_ms(result.worst_iaclgain_s).strip()} ms in {result.worst_gain_case} "
                  f"(limit {v.iaclgain_limit_s * 1e3:.0f}, margin {_margin_ms(v.iaclgain_margin_s)})")
        for nr in v.not_reached:
            out.print(f"  [red]not reached[/]: {nr.case} {nr.direction} {nr.kind} "
                      f"{nr.amplitude_mps2:g} m/s^2 at {nr.speed_mps:g} m/s, peak {nr.peak_mps2:.2f} m/s^2 "
                      f"({nr.repetitions_reached} of {result.repetitions} repetitions reached both levels)")
        lo = v.lower_limit
        out.print(f"  verdict: {'[green]PASS[/]' if v.passed else '[red]FAIL[/]'} (upper limits); lower limit "
                  f"(visual latency {lo.visual_latency_s * 1e3:.0f} ms): fastest cue (unfiltered) "
                  f"{_ms(lo.fastest_iaclgain_s).strip()} ms, margin {_margin_ms(lo.margin_s)} ms "
                  f"{'ok' if lo.passed else '(the motion cue can lead the visual one)'}")
        req, meas = result.steer_90deg_requirement_s, result.steer_90deg_measured_s
        steer_ok = result.steer_90deg_step_s <= req and (meas is None or meas <= req)
        out.print(f"  90 deg steering step: {result.steer_90deg_step_s * 1e3:.1f} ms time-optimal, "
                  f"{_ms(meas).strip()} ms simulated (2 % settling at standstill, bore torque acting); "
                  f"requirement under {req * 1e3:.0f} ms: {'[green]PASS[/]' if steer_ok else '[red]FAIL[/]'}")
        out.print("  passenger cars (IACL_50% accelerating): condition, EV, ICE, WMDS")
        for r in result.comparison.rows:
            out.print(f"    {r.condition:20s} {r.electric_iacl50_s * 1e3:4.0f} ms {r.electric_vehicle:14s} "
                      f"{r.combustion_iacl50_s * 1e3:4.0f} ms {r.combustion_vehicle:20s} "
                      f"{_ms(r.wmds_iacl50_s)} ms")
