"""Identification tools for measured or simulated vertical data (05-vertical.md).

- Static tyre characteristic: least-squares fit of F = c1 d^2 + c2 d (no offset: F(0) = 0).
- Natural frequency from the PSD of a (trial-averaged) response.
- Damping by the Hilbert-envelope method: band-pass around the natural frequency, envelope
  a(t) = |hilbert(x)|; for viscous damping a = a0 exp(-delta t), i.e. da/dt = -delta a, and the
  damping ratio is D = delta / omega_0. delta is taken from a straight-line fit of ln a(t) (the
  integrated form of da/dt = -delta a): the pointwise ratio of da/dt to a is dominated by the
  envelope's ripple at 2 f0 (its derivative is of the order of delta a at D ~ 0.05) and gave
  biases of 10-20 % on exact damped sines, the log fit stays within 1-2 %. A straight line
  (r^2 close to 1) says viscous damping fits.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal

from wmds._errors import ParameterError
from wmds.tyre import VerticalCharacteristic


@dataclass(frozen=True)
class StaticFit:
    """Fit of F = c1 d^2 + c2 d: coefficients (N/m^2, N/m), r^2 and the number of points."""

    c1_npm2: float
    c2_npm: float
    r_squared: float
    points: int

    def linearised_stiffness_npm(self, load_n: float) -> float:
        """dF/dd at the deflection that carries ``load_n``, N/m."""
        return VerticalCharacteristic(self.c1_npm2, self.c2_npm).stiffness_npm(load_n)


def fit_static_characteristic(deflection_m: ArrayLike, force_n: ArrayLike) -> StaticFit:
    """Least-squares fit of the static (shaker) characteristic F = c1 d^2 + c2 d.

    Parameters
    ----------
    deflection_m : ndarray, m
        Tyre deflections (>= 0).
    force_n : ndarray, N
        Measured forces at those deflections.
    """
    d = np.asarray(deflection_m, float).ravel()
    f = np.asarray(force_n, float).ravel()
    if d.size != f.size or d.size < 3:
        raise ParameterError("deflection_m and force_n need the same length, at least 3 points")
    if not (np.all(np.isfinite(d)) and np.all(np.isfinite(f))):
        raise ParameterError("deflection_m and force_n must be finite")
    a = np.column_stack([d * d, d])
    (c1, c2), *_ = np.linalg.lstsq(a, f, rcond=None)
    res = f - a @ np.array([c1, c2])
    ss = float(np.sum((f - f.mean()) ** 2))
    return StaticFit(float(c1), float(c2), 1.0 - float(res @ res) / ss if ss > 0 else 1.0, int(d.size))


def natural_frequency_psd(x: ArrayLike, fs_hz: float, *, band_hz: tuple[float, float] = (1.0, 50.0)) -> float:
    """Frequency of the largest peak of the Welch PSD of ``x`` inside ``band_hz``, Hz.

    The peak is refined by a parabola through the three bins around it (log PSD).
    """
    x = np.asarray(x, float)
    if x.ndim != 1 or x.size < 16:
        raise ParameterError("x must be a 1-D record of at least 16 samples")
    f, p = signal.welch(x - x.mean(), fs=fs_hz, nperseg=min(x.size, 4096))
    sel = np.flatnonzero((f >= band_hz[0]) & (f <= band_hz[1]))
    if sel.size < 3:
        raise ParameterError("the band holds fewer than 3 PSD bins; use a longer record or a wider band")
    k = sel[np.argmax(p[sel])]
    if 0 < k < f.size - 1 and np.all(p[k - 1:k + 2] > 0):
        y0, y1, y2 = np.log(p[k - 1:k + 2])
        den = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        return float(f[k] + shift * (f[1] - f[0]))
    return float(f[k])


@dataclass(frozen=True)
class HilbertDamping:
    """Result of :func:`hilbert_damping`.

    Attributes
    ----------
    decay_rate_per_s : float, 1/s
        delta of a = a0 exp(-delta t).
    damping_ratio : float
        D = delta / omega_0.
    natural_frequency_hz : float
    r_squared : float
        Of the straight line ln a = ln a0 - delta t (close to 1: viscous damping fits).
    """

    decay_rate_per_s: float
    damping_ratio: float
    natural_frequency_hz: float
    r_squared: float


def hilbert_damping(
    x: ArrayLike,
    fs_hz: float,
    natural_frequency_hz: float,
    *,
    bandwidth: float = 1.0,
    envelope_range: tuple[float, float] = (0.05, 0.5),
) -> HilbertDamping:
    """Damping of a decaying (free or step) response by the Hilbert-envelope method.

    Parameters
    ----------
    x : ndarray
        Response, starting at (or before) the largest peak; several synchronised trials may be
        averaged first (random floor responses cancel, the decay stays).
    fs_hz : float, Hz
    natural_frequency_hz : float, Hz
        omega_0 / 2 pi, e.g. from :func:`natural_frequency_psd`.
    bandwidth : float
        Relative width of the zero-phase Butterworth band-pass around f0: the pass band is
        f0 (1 - bandwidth/2) ... f0 (1 + bandwidth/2) (default 1.0, i.e. 0.5 f0 ... 1.5 f0). A
        band narrow against the response's own width 2 D f0 distorts the decay: on exact damped
        sines with D = 0.05, 0.10, 0.15 the default gives 1.00, 0.96, 0.82 of the true D.
    envelope_range : tuple of float
        Part of the envelope used, as fractions of its maximum (leaves out the filter's start
        and the noise floor).
    """
    x = np.asarray(x, float)
    f0 = float(natural_frequency_hz)
    if not (0 < f0 < fs_hz / 2):
        raise ParameterError("natural_frequency_hz must be between 0 and the Nyquist frequency")
    lo, hi = f0 * (1 - bandwidth / 2), f0 * (1 + bandwidth / 2)
    sos = signal.butter(2, [lo, hi], btype="bandpass", fs=fs_hz, output="sos")
    xf = signal.sosfiltfilt(sos, x - x.mean())
    env = np.abs(signal.hilbert(xf))
    t = np.arange(env.size) / fs_hz
    k0 = int(np.argmax(env))
    emax = env[k0]
    edge = int(round(2 * fs_hz / f0))  # two periods of filter/Hilbert edge effects
    sel = np.arange(max(k0, edge), env.size - edge)
    sel = sel[(env[sel] >= envelope_range[0] * emax) & (env[sel] <= envelope_range[1] * emax)]
    if sel.size < 10:
        raise ParameterError("too few envelope samples in the fit range; use a longer record")
    slope, icpt = np.polyfit(t[sel], np.log(env[sel]), 1)
    delta = -float(slope)
    res = np.log(env[sel]) - (slope * t[sel] + icpt)
    ss = float(np.sum((np.log(env[sel]) - np.log(env[sel]).mean()) ** 2))
    return HilbertDamping(delta, delta / (2 * math.pi * f0), f0, 1.0 - float(res @ res) / ss if ss > 0 else 1.0)
