"""Scaling study: platform accelerations, speeds, power and energy versus the scaling factor s.

For every drive (seeded urban parcours or user scenarios) and every scaling factor the
horizontal chain (:func:`wmds.studies.horizontal_run`, ideal MCA + platform at the drive's time
step) is run, and the maximum, 90 % quantile and mean of the platform's acceleration magnitude
and speed are taken. Power laws Q(s) = Q(1) s^p are fitted by log-log regression over all drives
(07-power-latency.md, "Scaling study"). See ``docs/scaling.md``.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import re
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from wmds._errors import ParameterError
from wmds._io import atomic_write_text, json_default
from wmds._results import Result, json_field, not_json
from wmds.design import Design, load_design

DEFAULT_SCALES = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
"""Scaling grid of the study; the theses use s = 0.5 ... 1.0 with 0.7 as the reference."""

QUANTITIES = {
    "accel_max": "accel_max_mps2",
    "accel_q90": "accel_q90_mps2",
    "accel_mean": "accel_mean_mps2",
    "speed_max": "speed_max_mps",
    "speed_q90": "speed_q90_mps",
    "speed_mean": "speed_mean_mps",
}
"""Fitted quantities of the platform (name -> value key with unit)."""

COMMAND_QUANTITIES = {
    "accel_max": "cmd_accel_max_mps2",
    "accel_q90": "cmd_accel_q90_mps2",
    "accel_mean": "cmd_accel_mean_mps2",
}
"""The same acceleration statistics of the MCA's command (kinematic, before platform dynamics)."""

POWER_QUANTITIES = {"peak_power": "peak_power_w", "energy_per_hour": "energy_per_hour_kwh"}
"""Powertrain quantities (from ``wmds.powertrain.evaluate_energy``, when available)."""

_VERSION = 1  # bump when the meaning of a stored point changes; old points are then recomputed


def _evaluate_energy():
    """``wmds.powertrain.evaluate_energy`` or None when the powertrain package is not there."""
    try:
        from wmds.powertrain import evaluate_energy
    except ImportError:
        return None
    return evaluate_energy


@dataclass(frozen=True)
class PowerLawFit(Result):
    """Result of :func:`power_law_fit`: Q(s) = Q(1) s^p fitted in log-log.

    Attributes
    ----------
    slope : float or None
        The exponent p (None when fewer than two scaling factors are usable).
    ci95_low, ci95_high : float or None
        95 % confidence interval of p (Student t with n - D - 1 degrees of freedom; None when
        there are none left).
    at_s1 : float or None
        Geometric mean over drives of the fitted Q_d(1), in the unit of the values.
    points : int
        Points n used.
    drives : int
        Drives D used.
    unit : str or None
        Unit suffix of the quantity (``"mps2"``...); when set, the JSON key of ``at_s1`` carries
        it (``at_s1_mps2``) and comes last, as the scaling study writes its fits.
    """

    slope: float | None
    ci95_low: float | None
    ci95_high: float | None
    at_s1: float | None
    points: int
    drives: int
    unit: str | None = not_json(default=None)

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        if self.unit is not None:
            out[f"at_s1_{self.unit}"] = out.pop("at_s1")
        return out


@dataclass(frozen=True)
class Aggregate(Result):
    """One quantity of the scaling study over drives, aligned with ``scales``.

    Attributes
    ----------
    median, mean : tuple of float or None
        Median and mean over the drives at each scaling factor (None where no drive has it).
    per_drive : dict of str to tuple of float or None
        The values of each drive.
    """

    median: tuple[float | None, ...]
    mean: tuple[float | None, ...]
    per_drive: dict[str, tuple[float | None, ...]]


@dataclass(frozen=True)
class PowerScaling(Result):
    """Peak power and energy per hour versus s (:data:`POWER_QUANTITIES`).

    Attributes
    ----------
    peak_power_w : Aggregate, W
    energy_per_hour_kwh : Aggregate, kWh/h
    slopes : dict of str to PowerLawFit
        Keys ``peak_power``, ``energy_per_hour``.
    """

    peak_power_w: Aggregate
    energy_per_hour_kwh: Aggregate
    slopes: dict[str, PowerLawFit]


@dataclass(frozen=True)
class ScalingStudy(Result):
    """Result of :func:`scaling_study`; ``to_dict()`` is ``scaling.json`` and the ``--json`` output.

    Attributes
    ----------
    design : str
        Design name.
    scales : tuple of float
        Scaling factors, sorted.
    drives : tuple of str
        Drive names (``urban-seed<N>`` or the scenarios' names).
    accel_max_mps2, accel_q90_mps2, accel_mean_mps2 : Aggregate, m/s^2
        Maximum, 90 % quantile and mean of the platform's |a|.
    speed_max_mps, speed_q90_mps, speed_mean_mps : Aggregate, m/s
        The same of its |v|.
    cmd_accel_max_mps2, cmd_accel_q90_mps2, cmd_accel_mean_mps2 : Aggregate, m/s^2
        The same of the MCA's command (kinematic, before platform dynamics).
    tracking_rms_mps2 : Aggregate, m/s^2
        Tracking error of each run.
    max_distance_from_origin_m : Aggregate, m
    max_friction_utilisation : Aggregate
    slopes : dict of str to PowerLawFit
        Fits of the platform quantities (keys of :data:`QUANTITIES`).
    command_slopes : dict of str to PowerLawFit
        Fits of the command (keys of :data:`COMMAND_QUANTITIES`).
    power : PowerScaling or None
        None when ``wmds.powertrain`` is not available.
    power_note : str or None
        Why ``power`` is None (left out of the JSON otherwise).
    points_computed, points_reused : int
        (drive, scale) points simulated and read back from ``out_dir/points/``.
    record_rate_hz : dict of str to float, Hz
        Recording rate of the platform per drive.
    elapsed_s : float, s
        Wall time.
    points : dict of (str, float) to dict
        The values of every (drive, scale) point (not in the JSON; ``scaling.csv`` has them).
    """

    design: str
    scales: tuple[float, ...]
    drives: tuple[str, ...]
    accel_max_mps2: Aggregate
    accel_q90_mps2: Aggregate
    accel_mean_mps2: Aggregate
    speed_max_mps: Aggregate
    speed_q90_mps: Aggregate
    speed_mean_mps: Aggregate
    cmd_accel_max_mps2: Aggregate
    cmd_accel_q90_mps2: Aggregate
    cmd_accel_mean_mps2: Aggregate
    tracking_rms_mps2: Aggregate
    max_distance_from_origin_m: Aggregate
    max_friction_utilisation: Aggregate
    slopes: dict[str, PowerLawFit]
    command_slopes: dict[str, PowerLawFit]
    power: PowerScaling | None
    power_note: str | None = json_field(omit_if_none=True)
    points_computed: int
    points_reused: int
    record_rate_hz: dict[str, float]
    elapsed_s: float
    points: dict[tuple[str, float], dict[str, float]] = not_json(repr=False)


def power_law_fit(scales: Sequence[float], values: Sequence[float],
                  drives: Sequence[object] | None = None) -> PowerLawFit:
    """Fit Q(s) = Q_d(1) s^p by least squares on ln Q = c_d + p ln s.

    Each drive d gets its own intercept c_d (drives differ in level), all share the exponent p.
    Points with Q <= 0 or non-finite Q are left out (no logarithm).

    Parameters
    ----------
    scales : sequence of float
        Scaling factor of each point.
    values : sequence of float
        The quantity at each point (any unit).
    drives : sequence, optional
        Drive label of each point; default: all points belong to one drive.

    Returns
    -------
    PowerLawFit
        ``slope`` p, ``ci95_low``/``ci95_high`` (Student t with n - D - 1 degrees of freedom;
        None when there are none left), ``at_s1`` (geometric mean over drives of the fitted
        Q_d(1), in the unit of ``values``), ``points`` n and ``drives`` D used. ``slope`` and
        ``at_s1`` are None when fewer than two scaling factors are usable.
    """
    s = np.asarray(scales, dtype=float)
    q = np.asarray(values, dtype=float)
    g = np.zeros(s.size, dtype=int) if drives is None else np.unique(np.asarray(drives, dtype=str),
                                                                     return_inverse=True)[1]
    if not (s.size == q.size == g.size):
        raise ParameterError("power_law_fit: scales, values and drives must have the same length")
    keep = np.isfinite(q) & (q > 0) & np.isfinite(s) & (s > 0)
    x, y, g = np.log(s[keep]), np.log(q[keep]), g[keep]
    groups = np.unique(g)
    xd, yd = x.copy(), y.copy()
    for k in groups:  # within-drive deviations remove the intercepts c_d
        xd[g == k] -= x[g == k].mean()
        yd[g == k] -= y[g == k].mean()
    sxx = float(xd @ xd)
    out = PowerLawFit(slope=None, ci95_low=None, ci95_high=None, at_s1=None, points=int(x.size),
                      drives=int(groups.size))
    if sxx <= 1e-24:
        return out
    p = float(xd @ yd) / sxx
    c = np.array([y[g == k].mean() - p * x[g == k].mean() for k in groups])
    out = replace(out, slope=p, at_s1=float(np.exp(c.mean())))
    dof = x.size - groups.size - 1
    if dof >= 1:
        resid = yd - p * xd
        half = float(stats.t.ppf(0.975, dof)) * math.sqrt(float(resid @ resid) / dof / sxx)
        out = replace(out, ci95_low=p - half, ci95_high=p + half)
    return out


def _with_unit(value_key: str, fit: PowerLawFit) -> PowerLawFit:
    """A fit whose ``at_s1`` carries the quantity's unit in the JSON (e.g. ``at_s1_mps2``)."""
    return replace(fit, unit=value_key.rsplit("_", 1)[1])


def _magnitude_stats(prefix: str, x: np.ndarray, y: np.ndarray, unit: str) -> dict:
    m = np.hypot(x, y)
    return {f"{prefix}_max_{unit}": float(m.max()), f"{prefix}_q90_{unit}": float(np.quantile(m, 0.9)),
            f"{prefix}_mean_{unit}": float(m.mean())}


def _run_point(design: Design, motion, scale: float, record_every: int, energy) -> dict:
    """Simulate one (drive, scale) point and return its values (JSON-ready)."""
    from wmds.studies._horizontal import horizontal_run

    run = horizontal_run(design, motion, scale=scale, record_every=record_every)
    ch = run.platform.channels
    values = {
        **_magnitude_stats("accel", ch["a_x_mps2"], ch["a_y_mps2"], "mps2"),
        **_magnitude_stats("speed", ch["v_x_mps"], ch["v_y_mps"], "mps"),
        **_magnitude_stats("cmd_accel", run.mca["a_cmd_x_mps2"], run.mca["a_cmd_y_mps2"], "mps2"),
        "tracking_rms_mps2": run.summary.tracking_rms_mps2,
        "max_distance_from_origin_m": run.summary.max_distance_from_origin_m,
        "max_friction_utilisation": run.summary.max_friction_utilisation,
        "duration_s": run.summary.duration_s,
        "dt_s": run.summary.dt_s,
    }
    if energy is not None:
        summ = energy(design, run.platform, mca=run.mca).summary
        values["peak_power_w"] = float(summ["peak_power_w"])
        values["energy_per_hour_kwh"] = float(summ["energy_per_hour_kwh"])
    return values


def _motion_digest(motion) -> str:
    h = hashlib.sha256()
    for name in ("t_s", "a_x_mps2", "a_y_mps2", "yaw_rate_radps"):
        h.update(np.ascontiguousarray(getattr(motion, name), dtype=np.float64).tobytes())
    return h.hexdigest()


def _check_scales(scales: Sequence[float]) -> list[float]:
    try:
        out = [float(s) for s in scales]
    except (TypeError, ValueError):
        raise ParameterError(f"scales {scales!r}: give numbers, e.g. 0.5, 0.7, 1.0") from None
    if not out:
        raise ParameterError("scales: give at least one scaling factor (two or more for a power-law fit)")
    for s in out:
        if not (math.isfinite(s) and 0.0 < s <= 2.0):
            raise ParameterError(f"scale {s!r}: every scaling factor must be in (0, 2]")
    if len(set(out)) != len(out):
        raise ParameterError(f"scales {out}: each scaling factor may appear only once")
    return sorted(out)


def _drives(minutes: float, seeds, motions) -> list[tuple[str, dict, Callable[[], object]]]:
    """(name, identity for the resume key, generator) of every drive."""
    from wmds.scenario import VehicleMotion, urban_parcours

    if motions is not None:
        items = list(motions.items()) if isinstance(motions, Mapping) else [
            (f"drive{i}", m) for i, m in enumerate(motions)]
        if not items:
            raise ParameterError("motions: give at least one scenario")
        out, names = [], set()
        for name, m in items:
            if not isinstance(m, VehicleMotion):
                raise ParameterError(f"motions[{name!r}]: expected a wmds.scenario.VehicleMotion, "
                                     f"got {type(m).__name__}")
            safe = re.sub(r"[^A-Za-z0-9._-]+", "_", str(name)) or "drive"
            if safe in names:
                raise ParameterError(f"motions: drive name {name!r} is used twice (after making it "
                                     "file-name safe); give each drive its own name")
            names.add(safe)
            out.append((safe, {"motion_sha256": _motion_digest(m)}, lambda m=m: m))
        return out
    if not (isinstance(minutes, (int, float)) and math.isfinite(minutes) and 0 < minutes <= 600):
        raise ParameterError(f"minutes {minutes!r}: the urban parcours must last (0, 600] min")
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ParameterError(f"seeds {seeds}: give the number of drives (>= 1) or a list of seeds")
        seeds = range(int(seeds))
    try:
        seed_list = [int(s) for s in seeds]
    except (TypeError, ValueError):
        raise ParameterError(f"seeds {seeds!r}: give the number of drives or a list of integer seeds") from None
    if not seed_list or len(set(seed_list)) != len(seed_list):
        raise ParameterError(f"seeds {seed_list}: give at least one seed, each only once")
    return [(f"urban-seed{s}", {"urban_parcours_min": float(minutes), "seed": s},
             lambda s=s: urban_parcours(float(minutes), seed=s)) for s in seed_list]


def _aggregate(points: dict, drives: list[str], scales: list[float], key: str) -> Aggregate:
    per_drive = {d: tuple(points[d, s].get(key) for s in scales) for d in drives}
    med, mean = [], []
    for j in range(len(scales)):
        col = [per_drive[d][j] for d in drives if per_drive[d][j] is not None]
        med.append(float(np.median(col)) if col else None)
        mean.append(float(np.mean(col)) if col else None)
    return Aggregate(median=tuple(med), mean=tuple(mean), per_drive=per_drive)


def _fits(points: dict, drives: list[str], scales: list[float], table: dict) -> dict[str, PowerLawFit]:
    out = {}
    for name, key in table.items():
        rows = [(s, points[d, s][key], d) for d in drives for s in scales if key in points[d, s]]
        fit = power_law_fit(*zip(*rows)) if rows else power_law_fit([], [], [])
        out[name] = _with_unit(key, fit)
    return out


def scaling_study(
    design: Design | str,
    *,
    scales: Sequence[float] = DEFAULT_SCALES,
    minutes: float = 60.0,
    seeds: int | Sequence[int] = 4,
    motions: Mapping[str, object] | Sequence[object] | None = None,
    out_dir: str | Path | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    record_every: int = 10,
) -> ScalingStudy:
    """Run the scaling study and fit power laws Q(s) = Q(1) s^p.

    Parameters
    ----------
    design : Design or str
        The simulator design (or a preset name / TOML file).
    scales : sequence of float
        Scaling factors s, each in (0, 2]; sorted, no repeats.
    minutes : float
        Duration of each urban parcours, min (used when ``motions`` is None).
    seeds : int or sequence of int
        Number of urban drives (seeds 0 .. n-1) or the seeds themselves. The theses use four
        drives; [chosen] 4 seeds of the synthetic parcours stand in for them.
    motions : mapping of name to VehicleMotion, or sequence of VehicleMotion, optional
        User scenarios instead of the urban parcours (a sequence is named drive0, drive1, ...).
    out_dir : path-like, optional
        Each finished (drive, scale) point is written atomically to
        ``out_dir/points/<drive>__s<scale>.json`` and reused by a later call with the same
        design, drive, scale, ``record_every`` and powertrain availability (not the code: after
        updating wmds use a fresh folder); an interrupted study keeps what it finished. At the
        end ``scaling.json`` and ``scaling.csv`` are written there (the figure, ``scaling.png``,
        is drawn by the caller: ``wmds.report.write_scaling_figure``).
    progress : callable, optional
        ``progress(done, total, label)`` after each point (also reused ones).
    record_every : int
        Keep every n-th platform step ([chosen] 10: 100 Hz at 1 kHz, enough for the
        jerk-limited urban accelerations, and an hour's run stays near 200 MB). The statistics
        of the MCA command use every step.

    Returns
    -------
    ScalingStudy
        ``design``, ``scales``, ``drives``; for each quantity key of :data:`QUANTITIES`,
        :data:`COMMAND_QUANTITIES` and further ``tracking_rms_mps2``,
        ``max_distance_from_origin_m``, ``max_friction_utilisation``: an :class:`Aggregate`
        (``median``, ``mean``, ``per_drive``) aligned with ``scales``; ``slopes`` (keys of
        :data:`QUANTITIES`) and ``command_slopes`` (keys of :data:`COMMAND_QUANTITIES`), each a
        :class:`PowerLawFit` whose ``at_s1`` carries the unit in the JSON (``at_s1_mps2``);
        ``power``: ``peak_power_w``, ``energy_per_hour_kwh`` aggregates and their ``slopes``, or
        None when ``wmds.powertrain`` is not available (``power_note`` says so);
        ``points_computed``, ``points_reused``, ``record_rate_hz`` and ``elapsed_s``.
    """
    t0 = time.perf_counter()
    if isinstance(design, (str, Path)):
        design = load_design(design)
    scale_list = _check_scales(scales)
    if isinstance(record_every, bool) or not isinstance(record_every, (int, np.integer)) or record_every < 1:
        raise ParameterError(f"record_every {record_every!r}: must be a whole number >= 1")
    drives = _drives(minutes, seeds, motions)
    energy = _evaluate_energy()
    point_dir = Path(out_dir) / "points" if out_dir is not None else None
    design_json = design.model_dump(mode="json")
    points: dict[tuple[str, float], dict] = {}
    computed = reused = 0
    total = len(drives) * len(scale_list)
    for name, identity, make in drives:
        motion = None
        for s in scale_list:
            key = hashlib.sha256(json.dumps(
                {"version": _VERSION, "design": design_json, "drive": identity, "scale": s,
                 "record_every": int(record_every), "power": energy is not None},
                sort_keys=True, default=json_default).encode()).hexdigest()
            path = point_dir / f"{name}__s{s:.4f}.json" if point_dir is not None else None
            stored = None
            if path is not None and path.is_file():
                try:
                    stored = json.loads(path.read_text(encoding="utf-8"))
                except (OSError, ValueError):
                    stored = None  # unreadable leftover: compute again
            if stored is not None and stored.get("key") == key:
                values = stored["values"]
                reused += 1
            else:
                if motion is None:
                    motion = make()
                values = _run_point(design, motion, s, int(record_every), energy)
                computed += 1
                if path is not None:
                    atomic_write_text(path, json.dumps({"key": key, "drive": name, "scale": s,
                                                        "values": values}, indent=1) + "\n")
            points[name, s] = values
            if progress is not None:
                progress(computed + reused, total, f"{name} s={s:g}")
        del motion

    names = [d[0] for d in drives]
    aggregates = {key: _aggregate(points, names, scale_list, key)
                  for key in [*QUANTITIES.values(), *COMMAND_QUANTITIES.values(), "tracking_rms_mps2",
                              "max_distance_from_origin_m", "max_friction_utilisation"]}
    have_power = all("peak_power_w" in v for v in points.values())
    power, power_note = None, None
    if have_power:
        power = PowerScaling(**{k: _aggregate(points, names, scale_list, k) for k in POWER_QUANTITIES.values()},
                             slopes=_fits(points, names, scale_list, POWER_QUANTITIES))
    else:
        power_note = ("wmds.powertrain is not available in this installation; peak power and "
                      "energy per hour were not computed")
    result = ScalingStudy(
        design=design.name, scales=tuple(scale_list), drives=tuple(names), **aggregates,
        slopes=_fits(points, names, scale_list, QUANTITIES),
        command_slopes=_fits(points, names, scale_list, COMMAND_QUANTITIES),
        power=power, power_note=power_note, points_computed=computed, points_reused=reused,
        record_rate_hz={d: 1.0 / (record_every * points[d, scale_list[0]]["dt_s"]) for d in names},
        elapsed_s=time.perf_counter() - t0, points=points)
    if out_dir is not None:
        _write_outputs(Path(out_dir), result)
    return result


def _write_outputs(out_dir: Path, result: ScalingStudy) -> None:
    """``scaling.json`` and ``scaling.csv`` (one row per drive and scale)."""
    points = result.points
    atomic_write_text(out_dir / "scaling.json",
                      json.dumps(result.to_dict(), indent=2, default=json_default) + "\n")
    columns = sorted({k for v in points.values() for k in v})
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["drive", "scale", *columns])
    for (drive, s), values in points.items():
        writer.writerow([drive, s, *(repr(values[c]) if c in values else "" for c in columns)])
    atomic_write_text(out_dir / "scaling.csv", buf.getvalue())
