"""The hexapod's requirements against floor roughness (06-hexapod.md): the stroke, velocity and
acceleration its legs use while the vertical-dynamics control cancels the floor, on floors of
increasing roughness along the platform's trajectory of an urban drive."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wmds._errors import ParameterError
from wmds._results import Result
from wmds.design import Design
from wmds.hexapod import HexapodVerticalModel
from wmds.studies._acceptable import (
    AcceptableSurfaceParams,
    Progress,
    _relation,
    _trajectory,
    _usage,
    floor_excitation,
    hexapod_tyre,
    hexapod_response,
    running_total_vibration,
)
from wmds.surface import iso8608_class

DEFAULT_ROUGHNESSES_M3 = (1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 4e-6, 1.6e-5)
"""Roughness coefficients of the default sweep, m^3 (0.1 mm^3 ... 16 cm^3: ISO 8608 classes A-C)."""


@dataclass(frozen=True)
class RequirementRow(Result):
    """What the hexapod used on one floor.

    Attributes
    ----------
    roughness_coefficient_m3 : float, m^3
    depth_gauge_4m_m : float, m
    iso8608_class : str
    stroke_m, velocity_mps, acceleration_mps2 : float
        Largest leg extension from mid-stroke, velocity and acceleration.
    within_limits : bool
    a_v_max_mps2 : float, m/s^2
        Largest running total vibration value at the driver on that floor, with control.
    exceedance_share : float
        Share of time with a_v above the threshold.
    """

    roughness_coefficient_m3: float
    depth_gauge_4m_m: float
    iso8608_class: str
    stroke_m: float
    velocity_mps: float
    acceleration_mps2: float
    within_limits: bool
    a_v_max_mps2: float
    exceedance_share: float


@dataclass(frozen=True)
class HexapodRequirements(Result):
    """``wmds hexapod requirements``: the legs' use against floor roughness.

    Attributes
    ----------
    design, control, tyre : str
    scale : float
    minutes : float, min
    seed : int
        Floor seed.
    stroke_limit_m, velocity_limit_mps, acceleration_limit_mps2 : float
    rows : tuple of RequirementRow
    roughest_within_limits_m3 : float or None, m^3
        Roughest floor of the sweep on which every leg stayed within its limits.
    elapsed_s : float, s
    """

    design: str
    control: str
    tyre: str
    scale: float
    minutes: float
    seed: int
    stroke_limit_m: float
    velocity_limit_mps: float
    acceleration_limit_mps2: float
    rows: tuple[RequirementRow, ...]
    roughest_within_limits_m3: float | None
    elapsed_s: float


def hexapod_requirements(design: Design, roughnesses_m3: Sequence[float] = DEFAULT_ROUGHNESSES_M3, *,
                         control: str = "clc-ideal", scale: float = 0.7, minutes: float = 5.0, seed: int = 1,
                         scenario_seed: int = 0, params: AcceptableSurfaceParams | None = None,
                         progress: Progress | None = None) -> HexapodRequirements:
    """The nonlinear vertical model with hexapod (limits on) on floors of each roughness along
    the trajectory of an urban drive: the largest leg stroke, velocity and acceleration.

    Parameters
    ----------
    design : Design
    roughnesses_m3 : sequence of float, m^3
        Roughness coefficients Phi(1 rad/m) of the floors (one shape, scaled by sqrt(Phi)).
    control : {"clc-ideal", "clc-robust", "olc"}
    scale : float
        Motion scaling factor of the drive.
    minutes : float, min
        Length of the urban parcours.
    seed : int
        Floor seed (>= 0).
    """
    from wmds.scenario import urban_parcours

    t0 = time.perf_counter()
    if control not in ("clc-ideal", "clc-robust", "olc"):
        raise ParameterError(f"control {control!r}: use clc-ideal, clc-robust or olc")
    phis = [float(v) for v in roughnesses_m3]
    if not phis or not all(math.isfinite(v) and v > 0 for v in phis):
        raise ParameterError("roughnesses_m3: give at least one positive roughness coefficient (m^3)")
    if not (0.0 < minutes <= 600.0):
        raise ParameterError(f"minutes {minutes!r}: must be in (0, 600]")
    if not (0.0 < scale <= 2.0):
        raise ParameterError(f"scale {scale!r}: must be in (0, 2]")
    if not (isinstance(seed, int) and seed >= 0):
        raise ParameterError(f"seed {seed!r}: give a non-negative integer")
    p = params or AcceptableSurfaceParams()
    motion = urban_parcours(minutes, seed=scenario_seed)
    if progress is not None:
        progress("horizontal chain (trajectory)", 0.0)
    _, pose = _trajectory(design, motion, scale, p)
    exc = floor_excitation(design, motion.t_s, *pose, seed=seed, params=p)
    model = HexapodVerticalModel.from_design(design, control=control, linear=p.tyre == "linear",
                                             tire=hexapod_tyre(design, p.tyre))
    relation = _relation(p.waviness)
    threshold = design.perception.vibration_total_mps2
    rows = []
    for k, phi in enumerate(sorted(phis)):
        if progress is not None:
            progress(f"floor {phi * 1e6:.3g} cm^3", k / len(phis))
        res = hexapod_response(model, exc, phi)
        a_v = running_total_vibration(res, tau_s=p.tau_s)
        u = _usage(design, res)
        rows.append(RequirementRow(
            roughness_coefficient_m3=phi, depth_gauge_4m_m=float(relation.depth_gauge(phi)),
            iso8608_class=iso8608_class(phi, p.waviness), stroke_m=u.stroke_m, velocity_mps=u.velocity_mps,
            acceleration_mps2=u.acceleration_mps2, within_limits=u.within_limits, a_v_max_mps2=float(np.max(a_v)),
            exceedance_share=float(np.mean(a_v > threshold))))
    ok = [r.roughness_coefficient_m3 for r in rows if r.within_limits]
    h = design.hexapod
    return HexapodRequirements(
        design=design.name, control=control, tyre=p.tyre, scale=scale, minutes=minutes, seed=seed,
        stroke_limit_m=h.stroke_m / 2.0, velocity_limit_mps=h.velocity_max_mps,
        acceleration_limit_mps2=h.acceleration_max_mps2, rows=tuple(rows),
        roughest_within_limits_m3=max(ok) if ok else None, elapsed_s=time.perf_counter() - t0)
