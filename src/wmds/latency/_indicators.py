"""Latency indicators on a measured (or simulated) acceleration, with measurement-like
filtering and noise (07-power-latency.md, "Acceleration-cue latency").

- :func:`indicator_times`: IACL_50% and IACL_gain of one signal read along the demand;
- :func:`measurement_filter`: the causal Butterworth low-pass applied to every signal before
  the indicators (as a measured signal would be), :func:`filter_group_delay_s` its delay;
- :func:`measurement_noise`: white Gaussian sensor noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._validate import increasing, signal


@dataclass(frozen=True)
class Indicators:
    """Indicator times of one step response.

    Attributes
    ----------
    iacl50_s : float, s
        Time from the step to the first instant the signal reaches 50 % of the level
        (``level50_mps2``); NaN if it never does.
    iaclgain_s : float, s
        Time from the step to the first instant the signal exceeds the gain threshold; NaN if
        it never does.
    level50_mps2 : float, m/s^2
        The 50 % level: half the target, or half the largest value reached (steering steps).
    peak_mps2 : float, m/s^2
        Largest value reached after the step, in the demand's sense.
    """

    iacl50_s: float
    iaclgain_s: float
    level50_mps2: float
    peak_mps2: float


def _first_crossing(t: NDArray[np.float64], x: NDArray[np.float64], k0: int, level: float) -> float:
    """First time at or after sample k0 where x reaches ``level`` (linear interpolation between
    samples, never before t[k0]); NaN if never."""
    above = np.flatnonzero(x[k0:] >= level)
    if above.size == 0:
        return math.nan
    k = k0 + int(above[0])
    if k == k0:
        return float(t[k0])
    x0, x1 = x[k - 1], x[k]
    frac = (level - x0) / (x1 - x0) if x1 != x0 else 1.0
    return max(float(t[k - 1] + frac * (t[k] - t[k - 1])), float(t[k0]))


def indicator_times(
    t_s: ArrayLike,
    a_mps2: ArrayLike,
    t_step_s: float,
    *,
    target_mps2: float | None = None,
    gain_threshold_mps2: float = 0.2,
    baseline_s: float = 0.0,
) -> Indicators:
    """IACL_50% and IACL_gain of an acceleration read along the demanded direction.

    Parameters
    ----------
    t_s : ndarray, s
        Increasing sample times.
    a_mps2 : ndarray, m/s^2
        The acceleration along the demand (e.g. the lateral one for a lateral step).
    t_step_s : float, s
        Instant of the driver's input step (initiation).
    target_mps2 : float, optional, m/s^2
        Signed target of the step: the 50 % level is ``target/2`` and the signal is read in the
        target's sense (a negative step counts negative accelerations). ``None`` (steering
        steps): 50 % of the largest magnitude reached after the step, in that extreme's sense.
    gain_threshold_mps2 : float, m/s^2
        IACL_gain threshold (0.2 m/s^2 in the theses), in the same sense.
    baseline_s : float, s
        If positive, the mean of the signal over this window before the step is subtracted
        first (an offset-free reading, as for a measured signal).

    Returns
    -------
    Indicators
    """
    t = increasing(t_s, name="t_s")
    a = signal(a_mps2, name="a_mps2", n=t.size)
    if not (t[0] <= t_step_s <= t[-1]):
        raise ParameterError(f"t_step_s = {t_step_s} lies outside the record [{t[0]}, {t[-1]}] s")
    if not (gain_threshold_mps2 > 0 and math.isfinite(gain_threshold_mps2)):
        raise ParameterError("gain_threshold_mps2 must be positive")
    k0 = int(np.searchsorted(t, t_step_s - 1e-9 * (t[1] - t[0])))
    if baseline_s > 0:
        pre = (t >= t_step_s - baseline_s) & (t < t_step_s)
        if np.any(pre):
            a = a - a[pre].mean()
    after = a[k0:]
    if target_mps2 is None:
        j = int(np.argmax(np.abs(after)))
        sense = 1.0 if after[j] >= 0 else -1.0
        level = 0.5 * abs(float(after[j]))
    else:
        if not (math.isfinite(target_mps2) and target_mps2 != 0):
            raise ParameterError("target_mps2 must be finite and non-zero (or None for steering steps)")
        sense = math.copysign(1.0, target_mps2)
        level = 0.5 * abs(target_mps2)
    x = sense * a
    peak = float(x[k0:].max())
    t50 = _first_crossing(t, x, k0, level) if level > 0 else math.nan
    tg = _first_crossing(t, x, k0, gain_threshold_mps2)
    return Indicators(t50 - t_step_s, tg - t_step_s, level, peak)


def measurement_filter(a_mps2: ArrayLike, dt_s: float, cutoff_hz: float, order: int = 2) -> NDArray[np.float64]:
    """Causal Butterworth low-pass (digital, bilinear with pre-warping, second-order sections)
    as applied to a measured acceleration; starts in steady state at the first sample.

    Parameters
    ----------
    a_mps2 : ndarray, m/s^2
    dt_s : float, s
        Sample interval.
    cutoff_hz : float, Hz
        -3 dB frequency; must lie below the Nyquist frequency.
    order : int
        Filter order (>= 1).
    """
    from scipy.signal import butter, sosfilt, sosfilt_zi

    a = np.asarray(a_mps2, float)
    fs = 1.0 / dt_s
    if not (0 < cutoff_hz < 0.5 * fs):
        raise ParameterError(f"filter cut-off {cutoff_hz} Hz must lie in (0, {0.5 * fs:g}) Hz (Nyquist)")
    if int(order) != order or order < 1:
        raise ParameterError(f"filter order {order!r} must be a positive integer")
    sos = butter(int(order), cutoff_hz, btype="low", fs=fs, output="sos")
    y, _ = sosfilt(sos, a, zi=sosfilt_zi(sos) * a[0])
    return y


def filter_group_delay_s(cutoff_hz: float, order: int = 2) -> float:
    """Low-frequency group delay of an analogue Butterworth low-pass, s:
    tau = 1 / (omega_c sin(pi / (2 n))) (sum over the poles of -Re(1/p); sqrt(2)/omega_c for
    n = 2). A ramp lags by exactly this in steady state."""
    return 1.0 / (2.0 * math.pi * cutoff_hz * math.sin(math.pi / (2 * order)))


def measurement_noise(n: int, rms_mps2: float, rng: np.random.Generator) -> NDArray[np.float64]:
    """White Gaussian sensor noise of r.m.s. ``rms_mps2`` at the sample rate (before filtering)."""
    return rng.normal(0.0, rms_mps2, n) if rms_mps2 > 0 else np.zeros(n)
