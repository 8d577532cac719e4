"""Human perception of motion and vibration: ISO 2631-1 weightings and metrics, thresholds,
Weber ratio (02-perception.md).

- Frequency weightings (ISO 2631-1:1997 / ISO 8041-1:2017): :func:`weighting_response`,
  :func:`weighting_factor`, :func:`weighting_sos`, :func:`weight`, :class:`WeightingFilter`.
- Metrics on weighted signals: :func:`rms`, :func:`running_rms`, :func:`mtvv`, :func:`vdv`,
  :func:`crest_factor`, :func:`total_vibration_value`.
- Evaluation at the driver: :func:`evaluate_vibration`, :func:`load_vibration_file`.
- Horizontal cues: :func:`weber_ratio`, :func:`direction_deviation`.

See ``docs/perception.md``.
"""

from wmds.design import PerceptionThresholds
from wmds.perception._evaluation import (
    DIRECTION_WEIGHTINGS,
    MULTIPLYING_FACTORS,
    VibrationEvaluation,
    evaluate_vibration,
    total_vibration_value,
)
from wmds.perception._filter import WeightingFilter, weight
from wmds.perception._metrics import crest_factor, mtvv, rms, running_rms, vdv
from wmds.perception._reader import load_vibration_file
from wmds.perception._weber import direction_deviation, weber_ratio
from wmds.perception._weighting import (
    WEIGHTINGS,
    WeightingParameters,
    iso8041_tolerance,
    weighting_band,
    weighting_factor,
    weighting_parameters,
    weighting_response,
    weighting_sos,
)

__all__ = [
    "DIRECTION_WEIGHTINGS",
    "MULTIPLYING_FACTORS",
    "PerceptionThresholds",
    "VibrationEvaluation",
    "WEIGHTINGS",
    "WeightingFilter",
    "WeightingParameters",
    "crest_factor",
    "direction_deviation",
    "evaluate_vibration",
    "iso8041_tolerance",
    "load_vibration_file",
    "mtvv",
    "rms",
    "running_rms",
    "total_vibration_value",
    "vdv",
    "weber_ratio",
    "weight",
    "weighting_band",
    "weighting_factor",
    "weighting_parameters",
    "weighting_response",
    "weighting_sos",
]
