"""The case analysis of the acceleration-cue latency of a WMDS (07-power-latency.md).

Why a WMDS is special: the platform's heading need not match the virtual vehicle's (washout),
so the wheel units may have to turn before they can push. :func:`classify_case` maps the state
at the step to the spec's cases:

- (1) same heading: (1.1) lateral demand, (1.1.1) at speed, (1.1.2) near standstill;
  (1.2) longitudinal demand (the drives only overcome friction and inertia, at any speed);
- (2) different heading (washout active): (2.1) lateral demand, (2.1.1) at speed (re-orient by
  less than 90 deg, then slip), (2.1.2) near standstill (the worst case, wheels up to 90 deg off
  the demand); (2.2) longitudinal demand, "same as 2.1" in the source, so split the same way:
  (2.2.1) at speed, (2.2.2) near standstill.

Seven cases. The limits between them are [chosen]: "near standstill" is below
``standstill_speed_mps`` = 0.1 m/s (the motion controller's ``v_blend``), "same heading" within
``heading_tolerance_rad`` = 0.1 rad, and "lateral" is a demand more lateral than longitudinal in
the driver's frame (|sin| > |cos| of its direction; a tie counts as longitudinal).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wmds._errors import ParameterError

#: The seven cases in the spec's order of severity (ties of the worst case go to the later one):
#: no re-orientation (1.2), slip at speed (1.1.1, then 2.2.1 and 2.1.1 with the heading off),
#: re-orientation near standstill (1.1.2, 2.2.2) and the spec's worst case 2.1.2 last.
CASES: tuple[str, ...] = ("1.2", "1.1.1", "2.2.1", "2.1.1", "1.1.2", "2.2.2", "2.1.2")

CASE_DESCRIPTIONS: dict[str, str] = {
    "1.1.1": "same heading, lateral demand at speed: slip angle builds up as in a car",
    "1.1.2": "same heading, lateral demand near standstill: wheels re-orient, then the drives push",
    "1.2": "same heading, longitudinal demand: drives overcome friction and inertia",
    "2.1.1": "different heading, lateral demand at speed: re-orient by less than 90 deg, then slip",
    "2.1.2": "different heading, lateral demand near standstill: wheels up to 90 deg off (worst case)",
    "2.2.1": "different heading, longitudinal demand at speed: as 2.1.1, re-orient by less than 90 deg, then slip",
    "2.2.2": "different heading, longitudinal demand near standstill: as 2.1.2, wheels up to 90 deg off",
}


@dataclass(frozen=True)
class LatencyCase:
    """Result of :func:`classify_case`.

    Attributes
    ----------
    case : str
        One of :data:`CASES`: ``"1.1.1"``, ``"1.1.2"``, ``"1.2"``, ``"2.1.1"``, ``"2.1.2"``,
        ``"2.2.1"`` or ``"2.2.2"``.
    same_heading : bool
        Platform heading within the tolerance of the virtual vehicle's.
    lateral : bool
        The demand is more lateral than longitudinal in the driver's (= virtual vehicle's) frame.
    moving : bool
        Platform speed at or above the standstill limit.
    misalignment_rad : float, rad
        The largest angle between a wheel and the demanded direction, folded into [0, pi/2]:
        near standstill the wheel must turn by this much before its drive pushes along the
        demand (the controller takes the nearer of the two headings and reverses the drive
        rather than turning by more than 90 deg, so 90 deg is the worst); at speed the wheels
        keep rolling along the velocity and the misaligned part of the force comes from slip.
    """

    case: str
    same_heading: bool
    lateral: bool
    moving: bool
    misalignment_rad: float

    @property
    def description(self) -> str:
        return CASE_DESCRIPTIONS[self.case]


def wrap_angle(a: ArrayLike) -> np.ndarray:
    """Angle wrapped into [-pi, pi)."""
    return (np.asarray(a, float) + math.pi) % (2.0 * math.pi) - math.pi


def classify_case(
    speed_mps: float,
    demand_angle_rad: float,
    wheel_angles_rad: ArrayLike,
    heading_offset_rad: float,
    *,
    standstill_speed_mps: float = 0.1,
    heading_tolerance_rad: float = 0.1,
) -> LatencyCase:
    """Classify the state at an acceleration step into the spec's latency cases.

    Parameters
    ----------
    speed_mps : float, m/s
        Platform speed at the step.
    demand_angle_rad : float, rad
        Direction of the demanded acceleration in the platform (driver's) frame, from x_P:
        0 or pi longitudinal, +-pi/2 lateral.
    wheel_angles_rad : float or array, rad
        Steering angles of the wheel units in the platform frame.
    heading_offset_rad : float, rad
        Platform heading minus the virtual vehicle's heading (the washout's doing).
    standstill_speed_mps : float, m/s
        Below this speed the platform is "near standstill" [chosen 0.1 m/s: the motion
        controller's ``v_blend``, below which the wheels are steered towards the wanted force
        instead of rolling along the velocity — the re-orientation regime].
    heading_tolerance_rad : float, rad
        Heading offsets up to this count as "same heading" [chosen 0.1 rad, about the 6 deg
        direction JND of the perception thresholds].

    Returns
    -------
    LatencyCase
    """
    vals = (speed_mps, demand_angle_rad, heading_offset_rad, standstill_speed_mps, heading_tolerance_rad)
    if not all(math.isfinite(v) for v in vals) or speed_mps < 0:
        raise ParameterError("classify_case: speed (>= 0), angles and tolerances must be finite")
    wheels = np.atleast_1d(np.asarray(wheel_angles_rad, float))
    if wheels.size == 0 or not np.all(np.isfinite(wheels)):
        raise ParameterError("classify_case: wheel_angles_rad must hold finite angles")
    same = abs(float(wrap_angle(heading_offset_rad))) <= heading_tolerance_rad
    lateral = abs(math.sin(demand_angle_rad)) > abs(math.cos(demand_angle_rad))
    moving = speed_mps >= standstill_speed_mps
    off = np.abs(wrap_angle(wheels - demand_angle_rad))
    mis = float(np.max(np.minimum(off, math.pi - off)))
    if lateral:
        case = ("1.1.1" if moving else "1.1.2") if same else ("2.1.1" if moving else "2.1.2")
    else:
        case = "1.2" if same else ("2.2.1" if moving else "2.2.2")
    return LatencyCase(case, same, lateral, moving, mis)
