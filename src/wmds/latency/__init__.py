"""Acceleration-cue latency of the WMDS (07-power-latency.md, "Acceleration-cue latency").

- Indicators: :func:`indicator_times` (IACL_50%, IACL_gain), the measurement model
  :func:`measurement_filter` (causal Butterworth), :func:`filter_group_delay_s`,
  :func:`measurement_noise`;
- the case analysis: :func:`classify_case` (the seven cases 1.1.1, 1.1.2, 1.2, 2.1.1, 2.1.2, 2.2.1, 2.2.2);
- the campaigns on the virtual prototype: :class:`LatencyParams`, :class:`LatencyCondition`,
  :func:`run_condition`, :func:`campaign_conditions`, :func:`latency_study` (verdict against
  the limits, comparison with passenger cars :data:`PASSENGER_CARS`), returning a
  :class:`LatencyStudy`, and :func:`latency_summary_for_report` (:class:`LatencySummary`).

See docs/latency.md.
"""

from wmds.latency._cases import CASE_DESCRIPTIONS, CASES, LatencyCase, classify_case
from wmds.latency._indicators import (
    Indicators,
    filter_group_delay_s,
    indicator_times,
    measurement_filter,
    measurement_noise,
)
from wmds.latency._study import (
    CAR_LATERAL_RESPONSE_S,
    PASSENGER_CARS,
    STEER_90DEG_REQUIREMENT_S,
    CarComparison,
    CarComparisonRow,
    CaseSummary,
    ConditionRun,
    LatencyCaseResult,
    LatencyCondition,
    LatencyParams,
    LatencyStudy,
    LatencySummary,
    LatencyVerdict,
    LowerLimit,
    MeasurementFilterInfo,
    NotReached,
    campaign_conditions,
    latency_study,
    latency_summary_for_report,
    run_condition,
)

__all__ = [
    # indicators and the measurement model
    "Indicators",
    "filter_group_delay_s",
    "indicator_times",
    "measurement_filter",
    "measurement_noise",
    # cases
    "CASES",
    "CASE_DESCRIPTIONS",
    "LatencyCase",
    "classify_case",
    # campaigns on the virtual prototype
    "CAR_LATERAL_RESPONSE_S",
    "PASSENGER_CARS",
    "STEER_90DEG_REQUIREMENT_S",
    "ConditionRun",
    "LatencyCondition",
    "LatencyParams",
    "campaign_conditions",
    "run_condition",
    # the study and its results
    "latency_study",
    "latency_summary_for_report",
    "CarComparison",
    "CarComparisonRow",
    "CaseSummary",
    "LatencyCaseResult",
    "LatencyStudy",
    "LatencySummary",
    "LatencyVerdict",
    "LowerLimit",
    "MeasurementFilterInfo",
    "NotReached",
]
