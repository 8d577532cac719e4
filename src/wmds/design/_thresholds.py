"""Perception thresholds of the driver (02-perception.md), part of every design."""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field


class PerceptionThresholds(BaseModel):
    """Thresholds of human motion perception used for the verdicts.

    All values are SI (rad, not degrees). Sources: ISO 2631-1:1997 Annex C for the vibration
    threshold; the theses (Betz 2015 MCA tuning) for the rotational thresholds and the Weber
    and direction just-noticeable differences; [chosen] marks estimates.

    Attributes
    ----------
    vibration_total_mps2 : float, m/s^2
        Total vibration value (1-s running, weighted) below which vibration is not perceived:
        0.015 (ISO 2631-1 Annex C).
    tilt_rate_radps : float, rad/s
        Rotational-velocity threshold, 6 deg/s (theses).
    tilt_acceleration_radps2 : float, rad/s^2
        Rotational-acceleration threshold, 6 deg/s^2 (theses).
    translational_acceleration_mps2 : float, m/s^2
        Translational-acceleration threshold, [chosen] 0.17 (literature value; the theses' value is
        illegible).
    tilt_max_rad : float, rad
        Largest tilt angle used for tilt coordination, [chosen] 15 deg.
    weber_coefficient : float, -
        Weber fraction k of the JND of horizontal acceleration magnitude, 0.1 (theses).
    direction_jnd_rad : float, rad
        JND of the direction of horizontal acceleration, 6 deg (theses).
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    vibration_total_mps2: float = Field(0.015, gt=0.0, le=1.0)
    tilt_rate_radps: float = Field(math.radians(6.0), gt=0.0, le=1.0)
    tilt_acceleration_radps2: float = Field(math.radians(6.0), gt=0.0, le=2.0)
    translational_acceleration_mps2: float = Field(0.17, gt=0.0, le=2.0)
    tilt_max_rad: float = Field(math.radians(15.0), gt=0.0, le=math.radians(45.0))
    weber_coefficient: float = Field(0.1, gt=0.0, le=1.0)
    direction_jnd_rad: float = Field(math.radians(6.0), gt=0.0, le=math.radians(45.0))
