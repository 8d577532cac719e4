"""Driving scenarios: the virtual vehicle's motion (03-scenario-cueing.md).

- :class:`VehicleMotion` (a named-signal container like every model result): time, speed,
  body-frame accelerations and rates, optional earth-frame path and manoeuvre log
  (:class:`Event`); CSV/Parquet I/O (irregular logs resampled on request, ``MAX_GAP_S``),
  resampling, FIR low-pass;
  :func:`read_mdf` for ASAM MDF4 (optional extra ``wmds[mdf]``).
- :func:`urban_parcours` with :class:`UrbanParams`: synthetic representative urban parcours;
  :func:`scenario_stats`: its statistics summary.
- Synthetic manoeuvres (:data:`MANOEUVRES`): :func:`straight_acceleration` (:data:`TABLE_6_1`),
  :func:`steering_step` (:class:`SingleTrackParams`: the linear single-track car, with or
  without tyre relaxation, exactly discretised), :func:`lateral_step`, :func:`turn_90`,
  :func:`figure_eight`, :func:`coasting`.

See ``docs/scenario.md``.
"""

from wmds.scenario._manoeuvres import (
    MANOEUVRES,
    TABLE_6_1,
    SingleTrackParams,
    coasting,
    figure_eight,
    lateral_step,
    steering_step,
    straight_acceleration,
    turn_90,
)
from wmds.scenario._motion import CHANNELS, MAX_GAP_S, Event, VehicleMotion, read_mdf
from wmds.scenario._stats import scenario_stats
from wmds.scenario._urban import UrbanParams, urban_parcours

__all__ = [
    "CHANNELS",
    "Event",
    "MANOEUVRES",
    "MAX_GAP_S",
    "SingleTrackParams",
    "TABLE_6_1",
    "UrbanParams",
    "VehicleMotion",
    "coasting",
    "figure_eight",
    "lateral_step",
    "read_mdf",
    "scenario_stats",
    "steering_step",
    "straight_acceleration",
    "turn_90",
    "urban_parcours",
]
