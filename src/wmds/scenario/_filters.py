"""Zero-phase FIR low-pass and anti-aliased resampling of uniformly sampled signals, and the
linear interpolation of irregularly sampled logs onto a uniform grid (every drive reader)."""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from wmds._errors import InputFileError, ParameterError

#: Stop-band attenuation of the FIR designs, dB [chosen].
STOPBAND_ATTENUATION_DB = 60.0


def fir_lowpass_taps(fs_hz: float, cutoff_hz: float, transition_hz: float | None = None) -> NDArray[np.float64]:
    """Linear-phase FIR low-pass (Kaiser window, ``scipy.signal.firwin``).

    Parameters
    ----------
    fs_hz : float, Hz
        Sample rate.
    cutoff_hz : float, Hz
        Centre of the transition band (-6 dB point).
    transition_hz : float, Hz, optional
        Width of the transition band; default ``cutoff_hz / 2`` [chosen]. The pass band ends at
        ``cutoff - transition/2`` (ripple about 0.1 %), the stop band (60 dB down) starts at
        ``cutoff + transition/2``.

    Returns
    -------
    ndarray
        Odd number of taps (type I, delay an integer number of samples), unit DC gain.
    """
    from scipy import signal

    nyq = 0.5 * fs_hz
    if not 0.0 < cutoff_hz < nyq:
        raise ParameterError(
            f"cutoff_hz = {cutoff_hz!r} must lie between 0 and the Nyquist frequency {nyq:g} Hz."
        )
    width = 0.5 * cutoff_hz if transition_hz is None else float(transition_hz)
    width = min(width, 2.0 * (nyq - cutoff_hz), 2.0 * cutoff_hz)
    numtaps, beta = signal.kaiserord(STOPBAND_ATTENUATION_DB, width / nyq)
    numtaps |= 1
    taps = signal.firwin(numtaps, cutoff_hz, window=("kaiser", beta), fs=fs_hz)
    return taps / taps.sum()


def fir_filter(x: NDArray[np.float64], taps: NDArray[np.float64]) -> NDArray[np.float64]:
    """Apply a type-I FIR filter without delay (zero phase).

    The signal is extended at both ends by odd reflection about its end values
    (``2 x[0] - x[k]``), which keeps a constant level and a constant slope exact up to the ends.
    """
    from scipy import signal

    x = np.asarray(x, dtype=float)
    h = taps.size // 2
    if h == 0:
        return x.copy()
    ext = np.pad(x, h, mode="reflect", reflect_type="odd")
    y = signal.oaconvolve(ext, taps, mode="valid")
    return y


def lowpass(x: NDArray[np.float64], fs_hz: float, cutoff_hz: float) -> NDArray[np.float64]:
    """Zero-phase FIR low-pass of ``x`` sampled at ``fs_hz`` (see :func:`fir_lowpass_taps`)."""
    return fir_filter(x, fir_lowpass_taps(fs_hz, cutoff_hz))


def resample_uniform(
    t: NDArray[np.float64], channels: dict[str, NDArray[np.float64]], rate_hz: float
) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]]]:
    """Resample uniformly sampled channels to ``rate_hz``.

    Down-sampling first low-passes every channel (zero-phase FIR, cutoff 0.4 x the new rate,
    stop band from 0.45 x the new rate, i.e. below the new Nyquist frequency), then interpolates
    linearly; up-sampling interpolates with a cubic spline. The new grid starts at ``t[0]`` and
    does not go past ``t[-1]``.
    """
    from scipy.interpolate import CubicSpline

    if not (np.isfinite(rate_hz) and rate_hz > 0):
        raise ParameterError(f"rate_hz = {rate_hz!r} must be a positive number of samples per second.")
    fs = 1.0 / float(np.median(np.diff(t)))
    n_new = int(np.floor((t[-1] - t[0]) * rate_hz * (1.0 + 1e-12))) + 1
    if n_new < 2:
        raise ParameterError(f"rate_hz = {rate_hz!r} leaves fewer than two samples in {t[-1] - t[0]:g} s.")
    t_new = t[0] + np.arange(n_new) / rate_hz
    if abs(rate_hz - fs) <= 1e-9 * fs:
        return t.copy(), {k: v.copy() for k, v in channels.items()}
    out: dict[str, NDArray[np.float64]] = {}
    if rate_hz < fs:
        taps = fir_lowpass_taps(fs, 0.425 * rate_hz, 0.05 * rate_hz)
        for name, x in channels.items():
            out[name] = np.interp(t_new, t, fir_filter(x, taps))
    else:
        for name, x in channels.items():
            out[name] = CubicSpline(t, x)(t_new)
    return t_new, out


def check_max_gap(max_gap_s) -> None:
    """Refuse a ``max_gap_s`` that is neither ``None`` nor a positive finite number (ParameterError)."""
    if max_gap_s is None:
        return
    number = isinstance(max_gap_s, numbers.Real) and not isinstance(max_gap_s, bool)
    if not (number and math.isfinite(max_gap_s) and max_gap_s > 0):
        raise ParameterError(f"max_gap_s = {max_gap_s!r}: must be a positive number of seconds (None: no limit).")


def interpolate_to_grid(
    signals: Mapping[str, tuple[NDArray[np.float64], NDArray[np.float64]]],
    *,
    labels: Mapping[str, tuple[str, str]],
    source: str,
    max_gap_s: float | None,
    gap_hint: str,
) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]]]:
    """Interpolate irregularly sampled channels linearly onto one uniform grid.

    The grid runs from the latest channel start to the earliest channel end at the step of the
    fastest channel (the smallest median step): ``t0 + k * step``, in the log's own time. Linear
    interpolation overshoots nothing and its error is at most ``h^2 / 8 * max|x''|`` over a
    step ``h`` of the log. Shared by :meth:`VehicleMotion.read` (one time column for all
    channels, ``resample_irregular=True``) and :func:`read_mdf` (a time base per channel).

    Parameters
    ----------
    signals : mapping
        Channel name -> (time, s; samples) of that channel.
    labels : mapping
        Channel name -> how a message names (its time, its samples): e.g. ``("column t_s",
        "column v_mps")``, ``("time of channel VehSpd", "channel VehSpd")``.
    source : str
        The file, first word of every message.
    max_gap_s : float or None, s
        Longest time step that may be bridged; a longer one raises ``InputFileError`` naming
        its time and length. ``None``: no check.
    gap_hint : str
        How to fix a gap, the end of that message (e.g. which option raises the limit).

    Raises
    ------
    InputFileError
        Channels that do not overlap in time, time not strictly increasing, NaN or infinite
        samples, a step longer than ``max_gap_s``.
    ParameterError
        ``max_gap_s`` not a positive number.
    """
    check_max_gap(max_gap_s)
    t0 = max(float(ts[0]) for ts, _ in signals.values())
    t1 = min(float(ts[-1]) for ts, _ in signals.values())
    step = min(float(np.median(np.diff(ts))) for ts, _ in signals.values())
    if not (t1 > t0 and step > 0):
        raise InputFileError(f"{source}: the mapped channels do not overlap in time.")
    t = t0 + np.arange(int(np.floor((t1 - t0) / step)) + 1) * step
    channels: dict[str, NDArray[np.float64]] = {}
    checked: list[NDArray[np.float64]] = []  # time bases already checked (one column: all channels)
    for name, (ts, xs) in signals.items():
        if not any(ts is c for c in checked):
            dts = np.diff(ts)
            if np.any(dts <= 0):
                raise InputFileError(f"{source}: {labels[name][0]} does not increase strictly.")
            if max_gap_s is not None and np.any(dts > max_gap_s):
                long = np.flatnonzero(dts > max_gap_s)
                i = int(long[0])
                more = f" (and {long.size - 1} more)" if long.size > 1 else ""
                raise InputFileError(
                    f"{source}: {labels[name][0]} has a gap of {dts[i]:.6g} s at t = {ts[i]:.6g} s{more}, "
                    f"longer than max_gap_s = {max_gap_s:g} s; {gap_hint}"
                )
            checked.append(ts)
        if not np.all(np.isfinite(xs)):
            raise InputFileError(f"{source}: {labels[name][1]} holds NaN or infinite values.")
        channels[name] = np.interp(t, ts, xs)
    return t, channels
