"""Total vibration value and the evaluation of whole-body vibration at the driver."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import InputFileError, ParameterError
from wmds._io import check_time_vector
from wmds.design import PerceptionThresholds
from wmds.perception._filter import WeightingFilter, weight
from wmds.perception._metrics import _as_signal, running_rms

#: Frequency weighting per direction at the seat surface (ISO 2631-1 clause 8.2.2, comfort):
#: Wd for horizontal x, y; Wk for vertical z; We for the rotations, applied to rotational
#: acceleration in rad/s^2.
DIRECTION_WEIGHTINGS: Mapping[str, str] = MappingProxyType(
    {"x": "Wd", "y": "Wd", "z": "Wk", "roll": "We", "pitch": "We", "yaw": "We"}
)

#: Multiplying factors k_j of ISO 2631-1 clause 8.2.3 for comfort at the seat surface:
#: 1 (dimensionless) for x, y, z; 0.63, 0.40, 0.20 m/rad for roll (r_x), pitch (r_y), yaw (r_z).
MULTIPLYING_FACTORS: Mapping[str, float] = MappingProxyType(
    {"x": 1.0, "y": 1.0, "z": 1.0, "roll": 0.63, "pitch": 0.40, "yaw": 0.20}
)

_UNITS = {
    "x": "m/s^2", "y": "m/s^2", "z": "m/s^2", "roll": "rad/s^2", "pitch": "rad/s^2", "yaw": "rad/s^2"
}


def total_vibration_value(
    weighted: Mapping[str, float | ArrayLike], factors: Mapping[str, float] | None = None
) -> float | NDArray[np.float64]:
    """Total vibration value ``a_v = sqrt(sum_j k_j^2 a_wj^2)`` (ISO 2631-1 eq. (9)).

    Parameters
    ----------
    weighted : mapping of str to float or array_like
        Weighted r.m.s. value per direction: ``x``, ``y``, ``z`` in m/s^2, ``roll``, ``pitch``,
        ``yaw`` in rad/s^2 (any other name needs a factor in ``factors``). Values may be overall
        values (floats) or running values over time (arrays of one common shape).
    factors : mapping of str to float, optional
        Multiplying factors overriding :data:`MULTIPLYING_FACTORS` for the directions given
        (1 for translations; m/rad for rotations, so that ``k a_w`` is in m/s^2).

    Returns
    -------
    float or ndarray, m/s^2
        Total vibration value (array if any input was an array).

    Raises
    ------
    ParameterError
        Empty mapping, a direction without a factor, negative factor, non-finite or mismatched
        values.
    """
    if not isinstance(weighted, Mapping) or not weighted:
        raise ParameterError(
            "weighted: give a non-empty mapping of direction to weighted r.m.s., "
            "e.g. {'z': 0.02, 'pitch': 0.01}."
        )
    k_all = dict(MULTIPLYING_FACTORS)
    if factors is not None:
        k_all.update({str(d): float(v) for d, v in factors.items()})
    total: float | NDArray[np.float64] = 0.0
    shape = None
    for direction, value in weighted.items():
        if direction not in k_all:
            raise ParameterError(
                f"weighted: no multiplying factor for direction {direction!r}; use one of "
                f"{', '.join(MULTIPLYING_FACTORS)} or pass factors={{{direction!r}: k}}."
            )
        k = k_all[direction]
        if not math.isfinite(k) or k < 0.0:
            raise ParameterError(
                f"factors: factor for {direction!r} must be finite and >= 0, got {k!r}."
            )
        v = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(v)):
            raise ParameterError(f"weighted: value(s) for {direction!r} are not finite.")
        if v.ndim:
            if shape is not None and v.shape != shape:
                raise ParameterError(
                    f"weighted: running values must share one shape; {direction!r} has {v.shape}, "
                    f"another direction {shape}."
                )
            shape = v.shape
        total = total + (k * v) ** 2
    result = np.sqrt(total)
    return float(result) if np.ndim(result) == 0 else result


@dataclass(frozen=True)
class VibrationEvaluation:
    """Result of :func:`evaluate_vibration` (direct disturbance: floor-induced vibration).

    Attributes
    ----------
    weighted_rms_mps2 : dict of str to float
        Overall weighted r.m.s. per given direction; m/s^2 for x, y, z and, despite the key
        suffix, rad/s^2 for roll, pitch, yaw (multiply by :data:`MULTIPLYING_FACTORS` for the
        m/s^2 contribution).
    running_total_vibration_value_mps2 : ndarray, m/s^2
        Running total vibration value over time (one value per sample, read-only), from the
        running r.m.s. of every direction.
    total_vibration_value_max_mps2 : float, m/s^2
        Maximum of the running total vibration value.
    total_vibration_value_mps2 : float, m/s^2
        Total vibration value from the overall weighted r.m.s. values.
    share_above_threshold : float, -
        Fraction of samples at which the running total vibration value exceeds the threshold
        (0 to 1).
    threshold_mps2 : float, m/s^2
        Threshold used, ``PerceptionThresholds.vibration_total_mps2``.
    """

    weighted_rms_mps2: dict[str, float]
    running_total_vibration_value_mps2: NDArray[np.float64] = field(repr=False)
    total_vibration_value_max_mps2: float
    total_vibration_value_mps2: float
    share_above_threshold: float
    threshold_mps2: float

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary (plain floats; the running array is left out)."""
        return {
            "weighted_rms_mps2": {k: float(v) for k, v in self.weighted_rms_mps2.items()},
            "total_vibration_value_max_mps2": float(self.total_vibration_value_max_mps2),
            "total_vibration_value_mps2": float(self.total_vibration_value_mps2),
            "share_above_threshold": float(self.share_above_threshold),
            "threshold_mps2": float(self.threshold_mps2),
        }


def _check_time(t_s: ArrayLike) -> tuple[NDArray[np.float64], float]:
    try:
        t = np.asarray(t_s, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError("t_s: expected a 1-D array of times in s.") from None
    if t.ndim != 1:
        raise ParameterError(f"t_s: expected a 1-D time vector, got shape {t.shape}.")
    if not np.all(np.isfinite(t)):
        raise ParameterError("t_s: time values must be finite; remove NaN/inf rows first.")
    try:
        dt = check_time_vector(t, source="t_s")
    except InputFileError as exc:
        raise ParameterError(str(exc)) from None
    return t, dt


def evaluate_vibration(
    t_s: ArrayLike,
    channels: Mapping[str, ArrayLike],
    *,
    thresholds: PerceptionThresholds | None = None,
    tau_s: float = 1.0,
    running_method: str = "linear",
    weighting_method: str = "iir",
) -> VibrationEvaluation:
    """Evaluate whole-body vibration at the driver against the perception threshold.

    Each channel is frequency-weighted with :data:`DIRECTION_WEIGHTINGS`, its overall and
    running r.m.s. are taken, and they are combined into the total vibration value with
    :data:`MULTIPLYING_FACTORS`. With the default IIR weighting the filter memory starts at the
    steady state of the first sample, so a constant offset such as gravity in ``z`` causes no
    start-up transient.

    Parameters
    ----------
    t_s : array_like, shape (n,), s
        Time, strictly increasing and uniformly sampled.
    channels : mapping of str to array_like, shape (n,)
        Unweighted signals at the seat surface: any of ``x``, ``y``, ``z`` (translational
        acceleration, m/s^2) and ``roll``, ``pitch``, ``yaw`` (rotational acceleration,
        rad/s^2). The theses evaluate ``z``, ``pitch`` and ``roll``.
    thresholds : PerceptionThresholds, optional
        Source of the threshold ``vibration_total_mps2`` (default 0.015 m/s^2).
    tau_s : float, s
        Integration time of the running r.m.s. (1 s).
    running_method : {"linear", "exponential"}
        Running r.m.s. window (see :func:`running_rms`).
    weighting_method : {"iir", "fft"}
        ``"iir"``: causal digital filter, inside the ISO 8041-1 tolerances up to ``fs/10``
        (:func:`weighting_band`). ``"fft"``: exact analog response at every frequency, but the
        record is treated as periodic (see :func:`weight`).

    Returns
    -------
    VibrationEvaluation

    Raises
    ------
    ParameterError
        Bad time vector, no or unknown channels, lengths differing from ``t_s``, non-finite
        samples, a sample rate too low for a weighting.
    """
    t, dt = _check_time(t_s)
    if not isinstance(channels, Mapping) or not channels:
        raise ParameterError(
            "channels: give at least one signal, e.g. {'z': a_z_mps2}; directions are "
            f"{', '.join(DIRECTION_WEIGHTINGS)}."
        )
    unknown = [c for c in channels if c not in DIRECTION_WEIGHTINGS]
    if unknown:
        raise ParameterError(
            f"channels: unknown direction(s) {', '.join(map(repr, unknown))}; use "
            f"{', '.join(f'{d} ({u})' for d, u in _UNITS.items())}."
        )
    th = PerceptionThresholds() if thresholds is None else thresholds
    if not isinstance(th, PerceptionThresholds):
        raise ParameterError("thresholds: expected a wmds.perception.PerceptionThresholds object.")
    fs = 1.0 / dt

    overall: dict[str, float] = {}
    running: dict[str, NDArray[np.float64]] = {}
    for direction, values in channels.items():
        x = _as_signal(values, f"channels[{direction!r}]")
        if x.size != t.size:
            raise ParameterError(
                f"channels[{direction!r}]: has {x.size} samples but t_s has {t.size}; every channel "
                "needs one value per time sample."
            )
        if weighting_method == "iir":
            filt = WeightingFilter(DIRECTION_WEIGHTINGS[direction], fs)
            filt.reset(x[0])
            aw = filt.step(x)
        elif weighting_method == "fft":
            aw = weight(x, fs, DIRECTION_WEIGHTINGS[direction], method="fft")
        else:
            raise ParameterError(
                f"weighting_method: unknown method {weighting_method!r}; use 'iir' or 'fft'."
            )
        overall[direction] = float(np.sqrt(np.mean(aw * aw)))
        running[direction] = running_rms(aw, fs, tau_s, running_method)

    a_v_running = np.asarray(total_vibration_value(running), dtype=float)
    a_v_running.setflags(write=False)
    threshold = float(th.vibration_total_mps2)
    return VibrationEvaluation(
        weighted_rms_mps2=overall,
        running_total_vibration_value_mps2=a_v_running,
        total_vibration_value_max_mps2=float(np.max(a_v_running)),
        total_vibration_value_mps2=float(total_vibration_value(overall)),
        share_above_threshold=float(np.mean(a_v_running > threshold)),
        threshold_mps2=threshold,
    )
