"""Metrics on frequency-weighted signals (ISO 2631-1:1997 clause 6): r.m.s., running r.m.s.,
MTVV, VDV, crest factor."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from wmds._errors import ParameterError
from wmds.perception._kernels import running_mean_square_linear
from wmds.perception._weighting import _check_fs

RUNNING_METHODS: tuple[str, ...] = ("linear", "exponential")


def _as_signal(a: ArrayLike, name: str = "a") -> NDArray[np.float64]:
    try:
        x = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected a 1-D array of numbers.") from None
    if x.ndim != 1:
        raise ParameterError(f"{name}: expected a 1-D signal, got an array of shape {x.shape}.")
    if x.size == 0:
        raise ParameterError(f"{name}: the signal is empty; pass at least one sample.")
    if not np.all(np.isfinite(x)):
        i = int(np.flatnonzero(~np.isfinite(x))[0])
        raise ParameterError(
            f"{name}: sample {i} is {x[i]!r}; all samples must be finite (fill or cut gaps first)."
        )
    return x


def _check_tau(tau_s: float, fs: float) -> int:
    try:
        tau = float(tau_s)
    except (TypeError, ValueError):
        raise ParameterError(f"tau_s: expected a time in s, got {tau_s!r}.") from None
    if not math.isfinite(tau) or tau <= 0.0:
        raise ParameterError(f"tau_s: the integration time must be positive (s), got {tau_s!r}.")
    n = int(round(tau * fs))
    if n < 1:
        raise ParameterError(
            f"tau_s: {tau:g} s is shorter than one sample at {fs:g} Hz; "
            f"use tau_s >= {1.0 / fs:g} s."
        )
    return n


def rms(a: ArrayLike) -> float:
    """Overall root-mean-square value, ``sqrt(mean(a^2))`` (ISO 2631-1 eq. (1)).

    Parameters
    ----------
    a : array_like, shape (n,)
        Weighted signal, e.g. m/s^2 or rad/s^2.

    Returns
    -------
    float
        r.m.s. value in the unit of ``a``.
    """
    x = _as_signal(a)
    return float(np.sqrt(np.mean(x * x)))


def running_rms(
    a: ArrayLike, fs_hz: float, tau_s: float = 1.0, method: str = "linear"
) -> NDArray[np.float64]:
    """Running r.m.s. value (ISO 2631-1 clause 6.3.1) at every sample.

    - ``"linear"`` (eq. (2)): ``a_w(t0) = sqrt((1/tau) int_{t0-tau}^{t0} a^2 dt)``, a moving
      window of ``N = round(tau fs)`` samples (mean of the last ``N`` squared samples).
    - ``"exponential"`` (eq. (3)):
      ``a_w(t0) = sqrt((1/tau) int_{-inf}^{t0} a^2 e^{(t-t0)/tau} dt)``,
      computed as the exact discrete first-order low-pass of ``a^2``,
      ``y_i = e^{-dt/tau} y_{i-1} + (1 - e^{-dt/tau}) a_i^2`` (unit gain for a constant).

    The signal is taken as zero before its first sample (an instrument switched on at t = 0),
    so the running value rises during the first ``tau``.

    Parameters
    ----------
    a : array_like, shape (n,)
        Weighted signal (m/s^2, rad/s^2, ...).
    fs_hz : float, Hz
        Sample rate.
    tau_s : float, s
        Integration time; 1 s as recommended by ISO 2631-1 and used by the theses.
    method : {"linear", "exponential"}
        Window shape.

    Returns
    -------
    ndarray, shape (n,)
        Running r.m.s. in the unit of ``a``.
    """
    x = _as_signal(a)
    fs = _check_fs(fs_hz)
    n = _check_tau(tau_s, fs)
    if method == "linear":
        ms = running_mean_square_linear(x, n)
    elif method == "exponential":
        alpha = math.exp(-1.0 / (float(tau_s) * fs))
        ms = signal.lfilter([1.0 - alpha], [1.0, -alpha], x * x)
        np.maximum(ms, 0.0, out=ms)
    else:
        raise ParameterError(
            f"method: unknown running r.m.s. method {method!r}; use one of {RUNNING_METHODS}."
        )
    return np.sqrt(ms)


def mtvv(a: ArrayLike, fs_hz: float, tau_s: float = 1.0, method: str = "linear") -> float:
    """Maximum transient vibration value, the largest running r.m.s. (ISO 2631-1 eq. (4)).

    Parameters
    ----------
    a : array_like, shape (n,)
        Weighted signal.
    fs_hz : float, Hz
        Sample rate.
    tau_s : float, s
        Integration time of the running r.m.s. (1 s).
    method : {"linear", "exponential"}
        Running r.m.s. window.

    Returns
    -------
    float
        MTVV in the unit of ``a``.
    """
    return float(np.max(running_rms(a, fs_hz, tau_s, method)))


def vdv(a: ArrayLike, fs_hz: float) -> float:
    """Fourth-power vibration dose value, ``(int a^4 dt)^(1/4)`` (ISO 2631-1 eq. (5)).

    Parameters
    ----------
    a : array_like, shape (n,)
        Weighted acceleration, m/s^2.
    fs_hz : float, Hz
        Sample rate; the integral is the rectangle sum ``sum(a^4) / fs``.

    Returns
    -------
    float, m/s^1.75
        Vibration dose value.
    """
    x = _as_signal(a)
    fs = _check_fs(fs_hz)
    return float(np.sum(x**4) / fs) ** 0.25


def crest_factor(a: ArrayLike) -> float:
    """Crest factor, peak over r.m.s., ``max|a| / rms(a)`` (ISO 2631-1 clause 6.2.1).

    Parameters
    ----------
    a : array_like, shape (n,)
        Weighted signal.

    Returns
    -------
    float, -
        Crest factor (``nan`` for an all-zero signal).
    """
    x = _as_signal(a)
    r = math.sqrt(float(np.mean(x * x)))
    return float(np.max(np.abs(x)) / r) if r > 0.0 else math.nan
