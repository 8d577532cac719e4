"""``wmds vertical identify``: identification of users' measurements (and of the virtual prototype).

Registered on the ``vertical`` sub-app by :func:`register`. CSV/Parquet formats
(docs/vertical-identification.md):

- ``bar`` and ``psd``: ``t_s`` (s; or give ``--sample-rate``), optional ``trial`` (integer id, one
  record per id), ``a_z_mps2`` (m/s^2; another column with ``--column``), optional
  ``pitch_acc_radps2`` (rad/s^2, bar: identified at the a_z peaks).
- ``static``: ``deflection_m`` (m), ``force_n`` (N).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Optional

import numpy as np
import typer

from wmds._cli_common import JsonOpt, out, print_json

from wmds._errors import InputFileError, ParameterError


def _records(path: Path, column: str, extra: list[str], sample_rate: float | None):
    """Per-trial records of ``column`` (and of the ``extra`` columns present) and the sample rate."""
    from wmds._io import check_time_vector, read_table

    table = read_table(path, required=[column] + ([] if sample_rate else ["t_s"]), min_rows=16)
    trial = table.get("trial")
    ids = [0.0] if trial is None else list(dict.fromkeys(trial.tolist()))
    extra = [c for c in extra if c in table]
    out: dict[str, list[np.ndarray]] = {c: [] for c in [column] + extra}
    rates = []
    for i in ids:
        rows = np.ones(len(table[column]), bool) if trial is None else trial == i
        if "t_s" in table and not sample_rate:
            label = f"{path}: t_s" + ("" if trial is None else f" of trial {i:g}")
            rates.append(1.0 / check_time_vector(table["t_s"][rows], source=label))
        for c in out:
            out[c].append(table[c][rows])
    if sample_rate:
        fs = float(sample_rate)
    else:
        fs = float(np.median(rates))
        if max(abs(r - fs) for r in rates) > 0.01 * fs:
            raise InputFileError(f"{path}: the trials have different sample rates "
                                 f"({min(rates):.6g} to {max(rates):.6g} Hz); resample them to one rate.")
    if not (fs > 0 and np.isfinite(fs)):
        raise ParameterError("--sample-rate must be a positive number of Hz")
    return out, fs


def _identify_file(file: Path, experiment: str, column: str, sample_rate: float | None, pre_s: float,
                   post_s: float, load_n: float | None) -> dict[str, Any]:
    from wmds.vertical import (fit_static_characteristic, hilbert_damping, identify_decay,
                               natural_frequency_psd, synchronise_trials)

    if experiment == "static":
        from wmds._io import read_table

        table = read_table(file, required=["deflection_m", "force_n"], min_rows=3)
        fit = fit_static_characteristic(table["deflection_m"], table["force_n"])
        res: dict[str, Any] = {"experiment": "static", "c1_npm2": fit.c1_npm2, "c2_npm": fit.c2_npm,
                               "r_squared": fit.r_squared, "points": fit.points}
        if load_n is not None:
            res["load_n"] = load_n
            res["linearised_stiffness_npm"] = fit.linearised_stiffness_npm(load_n)
        return res
    recs, fs = _records(file, column, ["pitch_acc_radps2"], sample_rate)
    if experiment == "psd":
        per = []
        for i, x in enumerate(recs[column]):
            f0 = natural_frequency_psd(x, fs)
            k = int(np.argmax(x))
            hd = hilbert_damping(x[k:], fs, f0)
            per.append({"trial": i, "natural_frequency_hz": f0, "damping_ratio": hd.damping_ratio,
                        "decay_rate_per_s": hd.decay_rate_per_s, "hilbert_r_squared": hd.r_squared})
        return {"experiment": "psd", "column": column, "sample_rate_hz": fs,
                "natural_frequency_hz": float(np.median([p["natural_frequency_hz"] for p in per])),
                "damping_ratio": float(np.median([p["damping_ratio"] for p in per])), "trials": per}
    aligned, peaks = synchronise_trials(recs[column], fs, pre_s=pre_s, post_s=post_s)
    start = int(round(pre_s * fs))
    res = {"experiment": "bar", "column": column, "sample_rate_hz": fs, "trials": len(peaks),
           "pre_s": pre_s, "post_s": post_s, column: identify_decay(aligned, fs, start_index=start).to_dict()}
    if "pitch_acc_radps2" in recs and column != "pitch_acc_radps2":
        pitch, _ = synchronise_trials(recs["pitch_acc_radps2"], fs, pre_s=pre_s, post_s=post_s, peaks=peaks)
        res["pitch_acc_radps2"] = identify_decay(pitch, fs, start_index=start).to_dict()
    return res


def register(vertical_app: typer.Typer) -> None:
    """Add ``identify`` to the ``wmds vertical`` sub-app."""

    @vertical_app.command("identify")
    def identify(
        file: Annotated[Optional[Path], typer.Argument(help="CSV or Parquet file of measurements.")] = None,
        experiment: Annotated[str, typer.Option(help="bar (synchronise, average, PSD + Hilbert), "
                                                     "static (fit c1 d^2 + c2 d) or psd (per record).")] = "bar",
        column: Annotated[str, typer.Option(help="Signal column for bar/psd.")] = "a_z_mps2",
        sample_rate: Annotated[Optional[float], typer.Option("--sample-rate", help="Hz, if the file has no t_s.")] = None,
        pre_s: Annotated[float, typer.Option("--pre", help="Window before the peak, s.")] = 0.1,
        post_s: Annotated[float, typer.Option("--post", help="Window after the peak, s.")] = 1.5,
        load_n: Annotated[Optional[float], typer.Option("--load", help="static: linearise at this load, N.")] = None,
        virtual: Annotated[bool, typer.Option("--virtual", help="Run the bar campaign on a design instead.")] = False,
        design: Annotated[str, typer.Option(help="--virtual: preset name or design TOML.")] = "morpheus-vd2019",
        speeds: Annotated[str, typer.Option(help="--virtual: speeds, m/s, comma separated.")] = "1,2,3",
        trials: Annotated[int, typer.Option(help="--virtual: trials per speed.")] = 20,
        seed: Annotated[int, typer.Option(help="--virtual: seed of floors and noise.", min=0)] = 0,
        floor: Annotated[str, typer.Option(help="--virtual: surface (2-D field) or tracks (1-D profiles).")] = "surface",
        bar_height: Annotated[float, typer.Option(help="--virtual: bar height, m.")] = 0.03,
        as_json: JsonOpt = False,
    ) -> None:
        """Identify natural frequency and damping (or the static tyre fit) from measurements."""

        if virtual:
            result = _virtual(design, speeds, trials, seed, floor, bar_height, pre_s, post_s, progress=not as_json)
        else:
            if file is None:
                raise ParameterError("give a measurement FILE, or --virtual to run the bar campaign on a design")
            if experiment not in ("bar", "static", "psd"):
                raise ParameterError(f"--experiment {experiment!r}: use bar, static or psd")
            result = _identify_file(file, experiment, column, sample_rate, pre_s, post_s, load_n)
        if as_json:
            print_json(result)
            return
        _print_text(out, result)

    @vertical_app.command("validate")
    def validate(
        floor_file: Annotated[Path, typer.Argument(help="Measured floor: a .npz grid (x_m, y_m, z_m), as "
                                                        "`wmds surface generate` writes.")],
        trials_file: Annotated[Path, typer.Argument(help="Measured trials: CSV/Parquet with t_s, optional trial, "
                                                         "a_z_mps2, optional pitch_acc_radps2, roll_acc_radps2.")],
        speed: Annotated[float, typer.Option(help="Speed of the trials, m/s.")],
        design: Annotated[str, typer.Option(help="Preset name or design TOML file.")] = "morpheus-vd2019",
        start_x: Annotated[float, typer.Option(help="Start of the run on the floor grid, x (E), m.")] = 0.0,
        start_y: Annotated[float, typer.Option(help="Start of the run on the floor grid, y (E), m.")] = 0.0,
        heading: Annotated[float, typer.Option(help="Direction of the run, rad (0: along +x).")] = 0.0,
        sample_rate: Annotated[Optional[float], typer.Option("--sample-rate", help="Hz, if the file has no t_s.")] = None,
        third_octaves: Annotated[bool, typer.Option("--third-octaves", help="Third-octave instead of octave bands.")] = False,
        as_json: JsonOpt = False,
    ) -> None:
        """Simulate a measured floor and compare band r.m.s. and total-vibration-value distribution
        with the measured trials (docs/vertical-identification.md)."""
        from wmds.design import load_design
        from wmds.surface import GridSurface
        from wmds.vertical import VerticalParams, validate_on_floor

        d = load_design(design)
        grid = GridSurface.from_npz(floor_file)
        records, fs = _records(trials_file, "a_z_mps2", ["pitch_acc_radps2", "roll_acc_radps2"], sample_rate)
        result = validate_on_floor(VerticalParams.from_design(d), grid, records, fs, speed_mps=speed,
                                   start_m=(start_x, start_y), heading_rad=heading,
                                   fraction=3 if third_octaves else 1)
        result = {"design": d.name, "floor_file": str(floor_file), "trials_file": str(trials_file), **result}
        if as_json:
            print_json(result)
            return
        out.print(f"{d.name} over {floor_file} at {speed:g} m/s against {result['trials']} measured trial(s):")
        for name, share in result["share_inside_range"].items():
            out.print(f"  {name}: simulated band r.m.s. inside the measured range in {share:.0%} of the bands")
        tv = result["tvv"]
        out.print(f"  total vibration value: median simulated / measured {tv['median_ratio']:.3g}, "
                  f"KS statistic {tv['ks_statistic']:.3g}")


def _virtual(design: str, speeds: str, trials: int, seed: int, floor: str, bar_height: float, pre_s: float,
             post_s: float, *, progress: bool) -> dict[str, Any]:
    from wmds.design import load_design
    from wmds.vertical import Bar, BarSetup, VerticalParams, bar_campaign

    try:
        vs = [float(s) for s in speeds.split(",") if s.strip()]
    except ValueError:
        raise ParameterError(f"--speeds {speeds!r}: give speeds in m/s separated by commas, e.g. 1,2,3") from None
    d = load_design(design)
    setup = BarSetup(bar=Bar(height_m=bar_height), floor=floor)  # type: ignore[arg-type]
    p = VerticalParams.from_design(d)
    if progress:
        from rich.progress import Progress

        with Progress(transient=True) as bar:
            task = bar.add_task("bar campaign", total=len(vs))
            c = bar_campaign(p, vs, trials, seed, setup=setup, pre_s=pre_s, post_s=post_s,
                             progress=lambda done, total: bar.update(task, completed=done))
    else:
        c = bar_campaign(p, vs, trials, seed, setup=setup, pre_s=pre_s, post_s=post_s)
    return {"experiment": "bar", "design": d.name, "virtual": True, **c.to_dict()}


def _g(v: float | None) -> str:
    return "-" if v is None else f"{v:.3g}"


def _print_text(out, r: dict[str, Any]) -> None:
    if r["experiment"] == "static":
        out.print(f"static fit F = c1 d^2 + c2 d: c1 {r['c1_npm2'] / 1e6:.4g} N/mm^2, c2 {r['c2_npm'] / 1e3:.4g} N/mm, "
                  f"r^2 {r['r_squared']:.4f} ({r['points']} points)")
        if "linearised_stiffness_npm" in r:
            out.print(f"  linearised at {r['load_n']:g} N: {r['linearised_stiffness_npm'] / 1e3:.4g} N/mm")
        return
    if r["experiment"] == "psd":
        out.print(f"{r['column']}: natural frequency {r['natural_frequency_hz']:.3f} Hz, damping ratio "
                  f"{r['damping_ratio']:.3f} (median of {len(r['trials'])} record(s))")
        return

    def line(name: str, d: dict[str, Any]) -> None:
        out.print(f"  {name}: {d['natural_frequency_hz']:.3f} Hz, damping ratio {d['damping_ratio']:.3f} "
                  f"(Hilbert, r^2 {d['hilbert_r_squared']:.3f}); dA/dt line {d['line_damping_ratio']:.3f} "
                  f"(delta upper {_g(d['line_decay_rate_upper_per_s'])}, lower {_g(d['line_decay_rate_lower_per_s'])} 1/s)")

    if r.get("virtual"):
        out.print(f"bar campaign on {r['design']}: bar {r['bar_height_m'] * 1e3:g} mm, floor "
                  f"{r['floor_roughness_m3'] * 1e6:g} cm^3")
        for m in r["model_modes"]:
            out.print(f"  model {m['name']:6s} {m['frequency_hz']:.3f} Hz, damping ratio {m['damping_ratio']:.3f}")
        for s in r["speeds"]:
            out.print(f"{s['speed_mps']:g} m/s ({s['heave']['trials']} trials, residual {s['residual_rms_mps2']:.3g} "
                      f"m/s^2, contact lost in {100 * s['contact_lost_share']:.0f} %)")
            line("heave", s["heave"])
            if s["pitch"] is not None:
                line("pitch", s["pitch"])
        return
    out.print(f"bar experiment: {r['trials']} trial(s) at {r['sample_rate_hz']:g} Hz, synchronised at the "
              f"largest peak of {r['column']}")
    for key in (r["column"], "pitch_acc_radps2"):
        if key in r:
            line(key, r[key])
