"""Solid against pneumatic tyres: the comparison of the vertical-dynamics thesis (06-hexapod.md,
"Pneumatic tyre"; 05-vertical.md).

For two or more tyres of one design (default: the solid tyre and the 205/60R15 as rigid rings)
on the same urban drive and the same floor realisations:

- the **acceptable roughness** over scaling factor and allowed exceedance (the search of
  :func:`wmds.studies.acceptable_surface`, per tyre, the hexapod locked);
- on the **reference floor** -- the first tyre's acceptable floor at the reference scale and the
  first exceedance -- each tyre's **wheel-load variations** as Weber ratios of the drive force
  (indirect disturbances), its **static tilt** under sustained horizontal acceleration (static
  disturbances; floor-independent), and the **weighted PSDs** of the head's vertical (Wk) and
  pitch (We) acceleration with their weighted r.m.s.;
- **with control**: the relative attenuation of the designed CLC per DoF for each tyre and
  controller variant (ideal, robust; the rigid rings' controller moves its second zero off the
  origin and raises the robust pole damping, :mod:`wmds.hexapod._control`), and the acceptable
  floor with each controller at the reference scale (the nonlinear model with hexapod).

Every (tyre, control, scale, seed) point is stored as it finishes with ``out_dir``; a rerun with
the same settings reuses it.
"""

from __future__ import annotations

import hashlib
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from scipy import signal

from wmds._errors import ParameterError
from wmds._results import Result
from wmds.design import Design
from wmds.hexapod import DOFS, design_control
from wmds.perception import weight
from wmds.studies._acceptable import (
    MODEL_REVISION,
    AcceptableSurfaceParams,
    Progress,
    _check_exceedance,
    _relation,
    _seed_point,
    _summarise,
    _trajectory,
    check_tyre,
    design_sha256,
    disturbances_on_floor,
    floor_excitation,
    points_folder,
    running_total_vibration,
    store_point,
    stored_point,
    vertical_params,
    vertical_response,
)
from wmds.vertical import modes

COMPARISON_TYRES = ("solid", "pneumatic")
"""The tyres the thesis compares (the first is the reference)."""

COMPARISON_CONTROLS = ("clc-ideal", "clc-robust")
"""Controllers of the comparison with control."""

PSD_SEGMENT = 8192
"""Welch segment of the weighted PSDs, samples [chosen: 0.12 Hz resolution at 1 kHz, below the
half-power width 2 zeta f of the pneumatic tyre's 4 Hz heave mode]."""


@dataclass(frozen=True)
class TyreFloorRow(Result):
    """Acceptable floor of one tyre at one scale and exceedance (hexapod locked or controlled).

    Attributes
    ----------
    tyre : str
    control : str
        "none" (the hexapod locked) or the controller.
    scale, exceedance : float
    roughness_coefficient_m3 : float, m^3
        Median over the seeds.
    roughness_coefficient_m3_range : (float, float), m^3
    depth_gauge_4m_m : float, m
    iso8608_class : str
    ratio_to_reference : float
        This roughness over the reference tyre's at the same scale and exceedance without
        control (> 1: this tyre tolerates a rougher floor).
    """

    tyre: str
    control: str
    scale: float
    exceedance: float
    roughness_coefficient_m3: float
    roughness_coefficient_m3_range: tuple[float, float]
    depth_gauge_4m_m: float
    iso8608_class: str
    ratio_to_reference: float


@dataclass(frozen=True)
class TyreVibration(Result):
    """One tyre on the reference floor.

    Attributes
    ----------
    tyre : str
    heave_frequency_hz, heave_damping : float
        Heave mode of the linearised tyre-sprung model.
    weber_ratio_max : float
        Largest Weber ratio of the floor-induced drive-force variations (indirect disturbances,
        1-7 m/s^2).
    tilt_deg_max : float, deg
        Largest static tilt from tyre deflection under sustained horizontal acceleration.
    static_weber_ratio_max : float
        Largest Weber ratio of the felt against the demanded specific force from that tilt.
    weighted_rms_z_mps2 : float, m/s^2
        Wk-weighted r.m.s. of the head's vertical acceleration.
    weighted_rms_pitch_radps2 : float, rad/s^2
        We-weighted r.m.s. of the pitch acceleration.
    psd_peak_z_hz : float, Hz
        Frequency of the largest weighted vertical PSD (0.5-80 Hz).
    share_above_threshold : float
        Share of the time with the running total vibration value above the threshold.
    """

    tyre: str
    heave_frequency_hz: float
    heave_damping: float
    weber_ratio_max: float
    tilt_deg_max: float
    static_weber_ratio_max: float
    weighted_rms_z_mps2: float
    weighted_rms_pitch_radps2: float
    psd_peak_z_hz: float
    share_above_threshold: float


@dataclass(frozen=True)
class TyreControl(Result):
    """The designed CLC of one tyre and variant.

    Attributes
    ----------
    tyre : str
    control : {"clc-ideal", "clc-robust"}
    attenuation_heave_db, attenuation_pitch_db, attenuation_roll_db : float, dB
        20 log10 of the relative attenuation Lambda (negative: control helps).
    phase_margin_min_deg : float, deg
        Smallest phase margin of the three loops.
    stable : bool
        All three loops stable.
    second_zero_heave_hz : float, Hz
        The heave controller's second zero (0: at the origin).
    pole_damping_heave : float
        The heave controller's pole damping.
    """

    tyre: str
    control: str
    attenuation_heave_db: float
    attenuation_pitch_db: float
    attenuation_roll_db: float
    phase_margin_min_deg: float
    stable: bool
    second_zero_heave_hz: float
    pole_damping_heave: float


@dataclass(frozen=True)
class TyrePsd:
    """Weighted PSDs of one tyre on the reference floor (for the figure; not in the JSON)."""

    f_hz: np.ndarray
    z_m2ps4_per_hz: np.ndarray
    pitch_rad2ps4_per_hz: np.ndarray


@dataclass(frozen=True)
class TyreComparison(Result):
    """Result of :func:`tyre_comparison` (``wmds vertical compare-tyres``).

    Attributes
    ----------
    design : str
    tyres : tuple of str
        The compared tyres; the first is the reference.
    scales, exceedances : tuple of float
    reference_scale : float
        Scale of the reference floor and of the floors with control.
    minutes : float, min
    seeds : int
    reference_roughness_coefficient_m3 : float, m^3
        The reference floor: the first tyre's acceptable roughness at the reference scale and
        the first exceedance (median over the seeds; its first seed is the floor used).
    floors : tuple of TyreFloorRow
        Without control: per tyre, scale and exceedance; with control: per tyre, controller and
        exceedance at the reference scale.
    vibration : tuple of TyreVibration
        Per tyre on the reference floor.
    control : tuple of TyreControl
        Per tyre and controller.
    roughness_ratio_min, roughness_ratio_max : float
        Smallest and largest acceptable roughness of the second tyre over the first's, without
        control, over scales and exceedances (None with one tyre).
    points_reused : int
        Finished points read back from ``out_dir/points/``.
    elapsed_s : float, s
    """

    design: str
    tyres: tuple[str, ...]
    scales: tuple[float, ...]
    exceedances: tuple[float, ...]
    reference_scale: float
    minutes: float
    seeds: int
    reference_roughness_coefficient_m3: float
    floors: tuple[TyreFloorRow, ...]
    vibration: tuple[TyreVibration, ...]
    control: tuple[TyreControl, ...]
    roughness_ratio_min: float | None
    roughness_ratio_max: float | None
    points_reused: int
    elapsed_s: float
    psd: dict = field(default_factory=dict, metadata={"json": False})

    def findings(self) -> list[str]:
        """The comparison's findings in words (the console and the report show them)."""
        lines = []
        ref = self.tyres[0]
        if len(self.tyres) > 1:
            lo, hi = self.roughness_ratio_min, self.roughness_ratio_max
            word = "rougher" if lo >= 1.0 else ("smoother" if hi <= 1.0 else "rougher or smoother")
            lines.append(f"Without control the {self.tyres[1]} tyre tolerates a {word} floor than the {ref} tyre: "
                         f"{lo:.3g} ... {hi:.3g} times its acceptable roughness over the scales and exceedances.")
        for v in self.vibration:
            lines.append(f"{v.tyre}: heave {v.heave_frequency_hz:.2f} Hz (damping {v.heave_damping:.3f}); on the "
                         f"reference floor Wk r.m.s. {v.weighted_rms_z_mps2 * 1e3:.3g} mm/s^2 (PSD peak at "
                         f"{v.psd_peak_z_hz:.1f} Hz), Weber ratio of the wheel-load variations {v.weber_ratio_max:.3g}, "
                         f"static tilt up to {v.tilt_deg_max:.3g} deg (Weber ratio {v.static_weber_ratio_max:.3g}).")
        for c in self.control:
            txt = (f"{c.tyre}, {c.control}: Lambda heave {c.attenuation_heave_db:+.1f} dB, pitch "
                   f"{c.attenuation_pitch_db:+.1f} dB (phase margin >= {c.phase_margin_min_deg:.0f} deg, "
                   + ("stable" if c.stable else "UNSTABLE") + f"; second zero {c.second_zero_heave_hz:.2f} Hz, "
                   f"pole damping {c.pole_damping_heave:.2f})")
            floor = [r for r in self.floors if r.tyre == c.tyre and r.control == c.control
                     and r.exceedance == self.exceedances[0]]
            if floor:
                f = floor[0]
                txt += (f"; acceptable floor {f.roughness_coefficient_m3 * 1e6:.3g} cm^3 at s = {f.scale:g}, "
                        f"{f.ratio_to_reference:.3g} times the {ref} tyre's without control")
            lines.append(txt + ".")
        return lines

    def floor(self, tyre: str, scale: float, exceedance: float, control: str = "none") -> TyreFloorRow:
        """The row of ``tyre`` at ``scale`` and ``exceedance`` (KeyError if not computed)."""
        for r in self.floors:
            if (r.tyre == tyre and r.control == control and math.isclose(r.scale, scale)
                    and math.isclose(r.exceedance, exceedance)):
                return r
        raise KeyError(f"no floor for {tyre}, {control}, s = {scale:g}, exceedance {exceedance:g}")


def _check(design: Design, tyres, scales, exceedances, reference_scale, controls, minutes, seeds):
    tyres = tuple(check_tyre(t) for t in tyres)
    if not tyres or len(set(tyres)) != len(tyres):
        raise ParameterError(f"tyres {list(tyres)}: give one or more different tyres")
    for t in tyres:
        vertical_params(design, t)  # a tyre the design cannot have (no worn data, a bad file) fails here
    es = tuple(_check_exceedance(float(e)) for e in exceedances)
    scs = tuple(float(s) for s in scales)
    if not scs or not es:
        raise ParameterError("give at least one scale and one exceedance")
    for s in scs + (float(reference_scale),):
        if not (math.isfinite(s) and 0.0 < s <= 2.0):
            raise ParameterError(f"scale {s!r}: must be in (0, 2]")
    if len({round(s, 6) for s in scs}) != len(scs):
        raise ParameterError(f"scales {list(scs)}: give each scaling factor once")
    bad = [c for c in controls if c not in COMPARISON_CONTROLS]
    if bad:
        raise ParameterError(f"controls {bad}: use {', '.join(COMPARISON_CONTROLS)}")
    if not (math.isfinite(minutes) and 0.0 < minutes <= 600.0):
        raise ParameterError(f"minutes {minutes!r}: must be in (0, 600]")
    if not (isinstance(seeds, int) and 1 <= seeds <= 1000):
        raise ParameterError(f"seeds {seeds!r}: give 1 ... 1000 floor realisations")
    return tyres, scs, es


def tyre_comparison(design: Design, *, tyres: Sequence[str] = COMPARISON_TYRES,
                    scales: Sequence[float] = (0.5, 0.7, 1.0), exceedances: Sequence[float] = (0.0, 0.1),
                    reference_scale: float = 0.7, controls: Sequence[str] = COMPARISON_CONTROLS,
                    minutes: float = 10.0, seeds: int = 1, scenario_seed: int = 0, floor_seed0: int = 1,
                    motion=None, horizontal=None, params: AcceptableSurfaceParams | None = None,
                    out_dir: str | Path | None = None, progress: Progress | None = None) -> TyreComparison:
    """Compare tyres of ``design`` as the vertical-dynamics thesis does (module docstring).

    Parameters
    ----------
    design : Design
    tyres : sequence of str
        Tyre choices of :func:`wmds.studies.vertical_params` ("solid", "solid-worn", "pneumatic",
        a ``.tir`` path, ...); the first is the reference.
    scales : sequence of float
        Scaling factors of the acceptable-floor sweep without control.
    exceedances : sequence of float
        Allowed shares of time above the threshold.
    reference_scale : float
        Scale of the reference floor and of the floors with control.
    controls : sequence of {"clc-ideal", "clc-robust"}
        Controllers of the comparison with control (empty: none).
    minutes : float, min
        Length of the urban parcours (ignored with ``motion``).
    seeds : int
        Floor realisations per point (median over them).
    scenario_seed, floor_seed0 : int
    motion : wmds.scenario.VehicleMotion, optional
        A drive instead of the parcours (1 kHz).
    horizontal : HorizontalRun, optional
        The horizontal chain already run on ``motion`` at ``reference_scale``.
    params : AcceptableSurfaceParams, optional
        Search settings (their ``tyre`` and ``control`` are set per point).
    out_dir : path, optional
        Folder whose ``points/`` keeps every finished point (resumable).
    progress : callable(description, fraction), optional
    """
    from wmds.scenario import urban_parcours

    t0 = time.perf_counter()
    p = params or AcceptableSurfaceParams()
    tyres, scs, es = _check(design, tyres, scales, exceedances, reference_scale, controls, minutes, seeds)
    ref_s = float(reference_scale)
    if horizontal is not None and motion is None:
        raise ParameterError("pass the motion that the horizontal run was made with")
    folder = points_folder(out_dir)
    if motion is None:
        motion = urban_parcours(minutes, seed=scenario_seed)
    if horizontal is not None and not math.isclose(float(horizontal.summary.scale), ref_s):
        raise ParameterError(f"the horizontal run is at s = {horizontal.summary.scale:g}, not at the reference scale "
                             f"{ref_s:g}")
    settings = {"study": "tyre-comparison", "model_revision": MODEL_REVISION, "design": design.name,
                "design_sha256": design_sha256(design),
                "drive_sha256": _motion_sha256(motion), "exceedances": list(es),
                "params": repr(replace(p, tyre="design", control="none"))}
    relation = _relation(p.waviness)
    vps = {t: vertical_params(design, t) for t in tyres}
    all_scales = scs + ((ref_s,) if all(not math.isclose(ref_s, s) for s in scs) else ())
    # per scale: its (tyre, control) pairs; per floor seed one sampling of the floor, shared by them
    pairs = {s: [(t, "none") for t in tyres] + ([(t, c) for t in tyres for c in controls]
                                                 if math.isclose(s, ref_s) else []) for s in all_scales}
    total = sum(len(v) for v in pairs.values()) * seeds + 2 * len(tyres)
    done, reused = 0, 0
    poses: dict[float, tuple] = {}
    if horizontal is not None:
        pl = horizontal.platform
        poses[ref_s] = (pl.t_s, pl["x_m"], pl["y_m"], pl["psi_rad"])

    def pose_at(s: float):
        key = next((k for k in poses if math.isclose(k, s)), None)
        if key is None:
            if progress is not None:
                progress(f"s = {s:g}: horizontal chain", done / total)
            poses[s] = _trajectory(design, motion, s, p)[1]
            key = s
        return poses[key]

    points: dict[tuple[str, str, float], list] = {}
    ref_exc = None  # the reference floor (reference scale, first seed), kept once sampled
    for s in all_scales:
        for j in range(seeds):
            seed = floor_seed0 + j
            exc = None  # sampled when the first pair needs it, dropped after the seed
            for t, c in pairs[s]:
                name = f"{_slug(t)}_{c}_scale{s:.6g}_seed{seed}.json"
                key = {**settings, "tyre": t, "control": c, "scale": s, "seed": seed}
                point = stored_point(folder, name, key)
                if point is None:
                    if progress is not None:
                        progress(f"s = {s:g}, seed {seed}: {t} tyre, control {c}", done / total)
                    if exc is None:
                        exc = floor_excitation(design, motion.t_s, *pose_at(s), seed=seed, params=p)
                        if seed == floor_seed0 and math.isclose(s, ref_s):
                            ref_exc = exc
                    point = _seed_point(design, vps[t], motion, pose_at(s), seed, es,
                                        replace(p, tyre=t, control=c), None, exc=exc)
                    store_point(folder, name, key, point)
                else:
                    reused += 1
                points.setdefault((t, c, s), []).append(point)
                done += 1
    summaries = {(t, c, s, e): _summarise(pts, e, relation) for (t, c, s), pts in points.items() for e in es}

    def ref_of(s: float, e: float):
        return next(v for (t, c, s2, e2), v in summaries.items()
                    if t == tyres[0] and c == "none" and math.isclose(s2, s) and e2 == e)

    floors = []
    for (t, c, s, e), r in summaries.items():
        if c == "none" and all(not math.isclose(s, x) for x in scs):
            continue  # the reference scale, computed only for the reference floor
        floors.append(TyreFloorRow(
            tyre=t, control=c, scale=s, exceedance=e, roughness_coefficient_m3=r.roughness_coefficient_m3,
            roughness_coefficient_m3_range=r.roughness_coefficient_m3_range, depth_gauge_4m_m=r.depth_gauge_4m_m,
            iso8608_class=r.iso8608_class,
            ratio_to_reference=r.roughness_coefficient_m3 / ref_of(s, e).roughness_coefficient_m3))
    phi_ref = ref_of(ref_s, es[0]).roughness_coefficient_m3

    # --- every tyre on the reference floor ---
    vib, psd = [], {}
    pose = pose_at(ref_s)
    exc = ref_exc if ref_exc is not None else floor_excitation(design, motion.t_s, *pose, seed=floor_seed0, params=p)
    fs = 1.0 / float(motion.t_s[1] - motion.t_s[0])
    threshold = design.perception.vibration_total_mps2
    for t in tyres:
        if progress is not None:
            progress(f"{t} tyre on the reference floor", done / total)
        vp = vps[t]
        res = vertical_response(vp, exc, phi_ref)
        a_v = running_total_vibration(res, tau_s=p.tau_s)
        wz = weight(res["head_a_z_mps2"], fs, "Wk")
        wp = weight(res["pitch_acc_radps2"], fs, "We")
        nper = min(PSD_SEGMENT, wz.size)
        f, pz = signal.welch(wz, fs=fs, nperseg=nper)
        _, pp = signal.welch(wp, fs=fs, nperseg=nper)
        psd[t] = TyrePsd(f, pz, pp)
        band = (f >= 0.5) & (f <= 80.0)
        dist = disturbances_on_floor(design, vp, motion, pose, phi_ref, seed=floor_seed0, params=replace(p, tyre=t))
        heave = next(m for m in modes(vp) if m.name == "heave")
        vib.append(TyreVibration(
            tyre=t, heave_frequency_hz=float(heave.frequency_hz), heave_damping=float(heave.damping_ratio),
            weber_ratio_max=dist.indirect.weber_ratio_max, tilt_deg_max=dist.static.tilt_deg_max,
            static_weber_ratio_max=dist.static.weber_ratio_max,
            weighted_rms_z_mps2=float(np.sqrt(np.mean(wz**2))), weighted_rms_pitch_radps2=float(np.sqrt(np.mean(wp**2))),
            psd_peak_z_hz=float(f[band][np.argmax(pz[band])]), share_above_threshold=float(np.mean(a_v > threshold))))
        done += 1

    # --- the control designs ---
    ctrl_rows = []
    for t in tyres:
        if progress is not None:
            progress(f"{t} tyre: control design", done / total)
        for c in COMPARISON_CONTROLS:
            des = design_control(design, tire=_control_tyre(design, t), variant=c.split("-")[1])
            loops = [getattr(des.clc, d) for d in DOFS]
            ctrl_rows.append(TyreControl(
                tyre=t, control=c, attenuation_heave_db=des.clc.heave.relative_attenuation_db,
                attenuation_pitch_db=des.clc.pitch.relative_attenuation_db,
                attenuation_roll_db=des.clc.roll.relative_attenuation_db,
                phase_margin_min_deg=min(x.phase_margin_deg for x in loops), stable=all(x.stable for x in loops),
                second_zero_heave_hz=des.clc.heave.second_zero_hz, pole_damping_heave=des.clc.heave.pole_damping))
        done += 1

    ratios = [r.ratio_to_reference for r in floors if r.tyre == tyres[1] and r.control == "none"] if len(tyres) > 1 else []
    return TyreComparison(
        design=design.name, tyres=tyres, scales=scs, exceedances=es, reference_scale=ref_s,
        minutes=float(motion.t_s[-1] - motion.t_s[0]) / 60.0, seeds=seeds,
        reference_roughness_coefficient_m3=phi_ref, floors=tuple(floors), vibration=tuple(vib),
        control=tuple(ctrl_rows), roughness_ratio_min=min(ratios) if ratios else None,
        roughness_ratio_max=max(ratios) if ratios else None, points_reused=reused,
        elapsed_s=time.perf_counter() - t0, psd=psd)


def _motion_sha256(motion) -> str:
    """A short digest of a drive's samples (a stored point is reused only on the same drive)."""
    h = hashlib.sha256(np.ascontiguousarray(motion.t_s, dtype=float).tobytes())
    for name in sorted(motion.names):
        h.update(name.encode())
        h.update(np.ascontiguousarray(motion[name], dtype=float).tobytes())
    return h.hexdigest()[:16]


def _control_tyre(design: Design, tyre: str) -> str:
    """The control design's tyre for a study's tyre choice ("linear": the design's own)."""
    return "design" if tyre == "linear" else tyre


def _slug(tyre: str) -> str:
    """A file-name-safe form of a tyre choice (a ``.tir`` path becomes its stem)."""
    name = Path(tyre).stem if tyre.lower().endswith(".tir") else tyre
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name)
