"""Frequency weightings of ISO 2631-1:1997 / ISO 8041-1:2017 (analog definition and digital filters).

Every weighting is the analog product ``H(s) = H_h(s) H_l(s) H_t(s) H_s(s)`` of

- ``H_h``: second-order Butterworth high-pass at ``f1`` (band limit),
- ``H_l``: second-order Butterworth low-pass at ``f2`` (band limit),
- ``H_t``: acceleration-velocity transition ``(1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)``
  (for Wf without the numerator: ``1 / (1 + s/(Q4 w4) + s^2/w4^2)``),
- ``H_s``: upward step ``(1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) * (w5/w6)^2``,

with ``w_i = 2 pi f_i`` (rad/s) and ``s = j 2 pi f``. A factor whose parameters are absent in
the table of 02-perception.md is 1.

The digital filter is a cascade of one biquad per factor, each obtained by the bilinear
transform with pre-warping of the section's own characteristic frequencies, so every corner
frequency (and the ``w5/w6`` ratio of the step) sits exactly where the analog definition puts
it whatever the sample rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError

_BUTTERWORTH_Q = 1.0 / math.sqrt(2.0)
_LOWPASS_LIMIT = 0.25
_WARP_LIMIT = 0.45


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one ISO 8041-1 frequency weighting (Table 3 of the standard).

    ``None`` means the factor (or the frequency within it) is absent.

    Attributes
    ----------
    name : str
        Weighting name, e.g. ``"Wk"``.
    use : str
        What the weighting is for.
    f1_hz, f2_hz : float, Hz
        High-pass and low-pass band-limiting corner frequencies (Butterworth, Q = 1/sqrt(2)).
    f3_hz, f4_hz : float or None, Hz
        Acceleration-velocity transition: numerator zero ``f3`` and pole pair ``f4``.
    q4 : float or None, -
        Quality factor of the transition's pole pair.
    f5_hz, q5, f6_hz, q6 : float or None
        Upward step: zero pair ``f5`` (Hz) with quality ``q5`` and pole pair ``f6`` (Hz) with
        quality ``q6``.
    nominal_band_hz : tuple of float, Hz
        Nominal frequency range of the weighting (ISO 8041-1 Table 1).
    transition_hz : tuple of four float, Hz
        Transition frequencies ``ft1 < ft2 < ft3 < ft4`` that key the tolerance regions of
        ISO 8041-1 Table 5 (Table 4 of the standard).
    """

    name: str
    use: str
    f1_hz: float
    f2_hz: float
    f3_hz: float | None
    f4_hz: float | None
    q4: float | None
    f5_hz: float | None
    q5: float | None
    f6_hz: float | None
    q6: float | None
    nominal_band_hz: tuple[float, float]
    transition_hz: tuple[float, float, float, float]


# ISO 8041-1 Table 4: ft_i = 10**(k_i/10) Hz; whole-body weightings share k = (-6, -2, 18, 22)
# (0.251, 0.631, 63.1, 158.5 Hz), Wf uses k = (-13, -9, -4, 0) (0.0501, 0.126, 0.398, 1.0 Hz).
_WHOLE_BODY_FT = tuple(10.0 ** (k / 10.0) for k in (-6, -2, 18, 22))
_WF_FT = tuple(10.0 ** (k / 10.0) for k in (-13, -9, -4, 0))

_TABLE: dict[str, WeightingParameters] = {
    p.name: p
    for p in (
        WeightingParameters("Wk", "seat z", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91,
                            (0.5, 80.0), _WHOLE_BODY_FT),
        WeightingParameters("Wd", "seat x, y", 0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None,
                            (0.5, 80.0), _WHOLE_BODY_FT),
        WeightingParameters("We", "rotations (rotational acceleration)", 0.4, 100.0, 1.0, 1.0, 0.63,
                            None, None, None, None, (0.5, 80.0), _WHOLE_BODY_FT),
        WeightingParameters("Wc", "backrest x", 0.4, 100.0, 8.0, 8.0, 0.63, None, None, None, None,
                            (0.5, 80.0), _WHOLE_BODY_FT),
        WeightingParameters("Wj", "head (recumbent)", 0.4, 100.0, None, None, None, 3.75, 0.91, 5.32,
                            0.91, (0.5, 80.0), _WHOLE_BODY_FT),
        WeightingParameters("Wf", "motion sickness", 0.08, 0.63, None, 0.25, 0.86, 0.0625, 0.80, 0.10,
                            0.80, (0.1, 0.5), _WF_FT),
    )
}

#: Names of the available frequency weightings.
WEIGHTINGS: tuple[str, ...] = tuple(_TABLE)

_BY_LOWER = {name.lower(): name for name in _TABLE}


def _canonical(name: str) -> str:
    if not isinstance(name, str) or name.strip().lower() not in _BY_LOWER:
        raise ParameterError(
            f"unknown frequency weighting {name!r}; use one of {', '.join(WEIGHTINGS)} "
            "(case does not matter)."
        )
    return _BY_LOWER[name.strip().lower()]


def weighting_parameters(name: str) -> WeightingParameters:
    """Return the parameters of a frequency weighting.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`, case-insensitive.

    Returns
    -------
    WeightingParameters
        Frozen parameter record (frequencies in Hz).

    Raises
    ------
    ParameterError
        If the name is unknown.
    """
    return _TABLE[_canonical(name)]


# --------------------------------------------------------------------------------------------
# Analog sections as polynomials in s (coefficients in ascending powers: c0 + c1 s + c2 s^2)
# --------------------------------------------------------------------------------------------
# Each section is built from its own characteristic angular frequencies passed through
# ``warp``, so the digital design can pre-warp exactly those (identity for the analog response).

_Section = tuple[tuple[float, float, float], tuple[float, float, float]]


def _highpass(w1: float) -> _Section:
    # H_h = s^2/w1^2 / (1 + s/(Q w1) + s^2/w1^2)
    return (0.0, 0.0, 1.0 / w1**2), (1.0, 1.0 / (_BUTTERWORTH_Q * w1), 1.0 / w1**2)


def _lowpass(w2: float) -> _Section:
    # H_l = 1 / (1 + s/(Q w2) + s^2/w2^2)
    return (1.0, 0.0, 0.0), (1.0, 1.0 / (_BUTTERWORTH_Q * w2), 1.0 / w2**2)


def _transition(w3: float | None, w4: float, q4: float) -> _Section:
    num = (1.0, 0.0, 0.0) if w3 is None else (1.0, 1.0 / w3, 0.0)
    return num, (1.0, 1.0 / (q4 * w4), 1.0 / w4**2)


def _step(w5: float, q5: float, w6: float, q6: float, gain: float) -> _Section:
    return ((gain, gain / (q5 * w5), gain / w5**2), (1.0, 1.0 / (q6 * w6), 1.0 / w6**2))


def _w(f_hz: float | None) -> float | None:
    return None if f_hz is None else 2.0 * math.pi * f_hz


def _identity(w: float) -> float:
    return w


def _analog_sections(
    p: WeightingParameters, warp=_identity, *, include_lowpass: bool = True
) -> list[_Section]:
    """Sections of the weighting; ``warp`` maps each characteristic angular frequency."""
    sections = [_highpass(warp(_w(p.f1_hz)))]
    if include_lowpass:
        sections.append(_lowpass(warp(_w(p.f2_hz))))
    if p.f4_hz is not None:
        w3 = None if p.f3_hz is None else warp(_w(p.f3_hz))
        sections.append(_transition(w3, warp(_w(p.f4_hz)), p.q4))
    if p.f5_hz is not None:
        # The constant (w5/w6)^2 keeps its analog value: it sets the low-frequency plateau.
        gain = (p.f5_hz / p.f6_hz) ** 2
        sections.append(_step(warp(_w(p.f5_hz)), p.q5, warp(_w(p.f6_hz)), p.q6, gain))
    return sections


def _polyval_ascending(c: tuple[float, float, float], s: NDArray[np.complex128]) -> NDArray:
    return c[0] + s * (c[1] + s * c[2])


def weighting_response(name: str, f_hz: ArrayLike) -> NDArray[np.complex128]:
    """Analog frequency response ``H(j 2 pi f)`` of an ISO 8041-1 weighting.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS` (``"Wk"``, ``"Wd"``, ``"We"``, ``"Wc"``, ``"Wj"``, ``"Wf"``),
        case-insensitive.
    f_hz : array_like, Hz
        Frequencies (any shape; negative values give the complex conjugate).

    Returns
    -------
    ndarray of complex, -
        Complex response, same shape as ``f_hz``. Its modulus is the weighting factor, its
        argument the phase (rad).

    Raises
    ------
    ParameterError
        If the name is unknown or a frequency is not finite.
    """
    p = weighting_parameters(name)
    f = np.asarray(f_hz, dtype=float)
    if not np.all(np.isfinite(f)):
        raise ParameterError("f_hz: frequencies must be finite numbers (Hz).")
    s = 2j * np.pi * f
    h = np.ones(f.shape, dtype=complex)
    for num, den in _analog_sections(p):
        h = h * (_polyval_ascending(num, s) / _polyval_ascending(den, s))
    return h


def weighting_factor(name: str, f_hz: ArrayLike) -> NDArray[np.float64]:
    """Weighting factor ``|W(f)| = |H(j 2 pi f)|`` of an ISO 8041-1 weighting.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`, case-insensitive.
    f_hz : array_like, Hz
        Frequencies.

    Returns
    -------
    ndarray, -
        Weighting factor (ISO 2631-1 Table 3 lists it multiplied by 1000).
    """
    return np.abs(weighting_response(name, f_hz))


# --------------------------------------------------------------------------------------------
# Digital filter
# --------------------------------------------------------------------------------------------
def _check_fs(fs_hz: float) -> float:
    try:
        fs = float(fs_hz)
    except (TypeError, ValueError):
        raise ParameterError(f"fs_hz: sample rate must be a number in Hz, got {fs_hz!r}.") from None
    if not math.isfinite(fs) or fs <= 0.0:
        raise ParameterError(f"fs_hz: sample rate must be positive and finite (Hz), got {fs_hz!r}.")
    return fs


def _bilinear_biquad(num: tuple[float, float, float], den: tuple[float, float, float], k: float):
    """Bilinear transform of one second-order section, ``s = k (1 - z^-1) / (1 + z^-1)``."""

    def sub(c):
        c0, c1, c2 = c
        return np.array([c0 + c1 * k + c2 * k * k, 2.0 * (c0 - c2 * k * k), c0 - c1 * k + c2 * k * k])

    b, a = sub(num), sub(den)
    return np.concatenate([b / a[0], a / a[0]])


def weighting_sos(name: str, fs_hz: float) -> NDArray[np.float64]:
    """Digital filter of a weighting as second-order sections, for sample rate ``fs_hz``.

    One biquad per analog factor (band-limiting high-pass, low-pass, transition, step), each
    from the bilinear transform ``s = 2 fs (1 - z^-1)/(1 + z^-1)`` after pre-warping every
    characteristic angular frequency of that factor, ``w -> 2 fs tan(w / (2 fs))``, so that the
    corner frequencies of the digital filter are those of the analog definition.

    A band-limiting low-pass whose corner ``f2`` is at or above a quarter of the sample rate is
    left out: the bilinear transform would put its zero at the Nyquist frequency, pulling the
    response down where the analog low-pass is still near 1, while omitting it changes the
    response below ``fs/2`` by at most ``sqrt(1 + (f/f2)^4) - 1`` (+7.6 % at 63 Hz, +19 % at
    80 Hz for ``f2 = 100 Hz``), inside the ISO 8041-1 tolerances. :func:`weighting_band` gives
    the band in which the design is checked against those tolerances.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`, case-insensitive.
    fs_hz : float, Hz
        Sample rate.

    Returns
    -------
    ndarray, shape (n_sections, 6)
        ``[b0, b1, b2, 1, a1, a2]`` rows as used by :func:`scipy.signal.sosfilt`.

    Raises
    ------
    ParameterError
        Unknown name, non-positive sample rate, or a sample rate so low that a characteristic
        frequency other than ``f2`` reaches 0.45 ``fs`` (pre-warping needs it below ``fs/2``).
    """
    p = weighting_parameters(name)
    fs = _check_fs(fs_hz)
    needed = max(f for f in (p.f1_hz, p.f3_hz, p.f4_hz, p.f5_hz, p.f6_hz) if f is not None)
    if needed >= _WARP_LIMIT * fs:
        raise ParameterError(
            f"fs_hz: a sample rate of {fs:g} Hz is too low for weighting {p.name}: its "
            f"characteristic frequencies reach {needed:g} Hz, so fs_hz must exceed "
            f"{needed / _WARP_LIMIT:.4g} Hz (use at least {10.0 * p.nominal_band_hz[1]:g} Hz to "
            "cover the whole nominal band)."
        )
    k = 2.0 * fs

    def warp(w: float) -> float:
        return k * math.tan(w / k)

    sections = _analog_sections(p, warp, include_lowpass=p.f2_hz < _LOWPASS_LIMIT * fs)
    return np.vstack([_bilinear_biquad(num, den, k) for num, den in sections])


def weighting_band(name: str, fs_hz: float) -> tuple[float, float]:
    """Frequency band in which :func:`weighting_sos` meets the ISO 8041-1 tolerances.

    The band is the weighting's nominal range (ISO 8041-1 Table 1: 0.5-80 Hz for the whole-body
    weightings, 0.1-0.5 Hz for Wf) cut at ``fs/10`` above: there the bilinear frequency warping
    ``tan(pi f/fs)/(pi f/fs) - 1`` stays below 3.4 %, well inside the +12 %/-11 % central
    tolerance, for the sections that fall off as ``1/f`` at high frequency.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`.
    fs_hz : float, Hz
        Sample rate.

    Returns
    -------
    (f_low, f_high) : tuple of float, Hz
        ``f_high < f_low`` if the sample rate supports none of the nominal band.
    """
    p = weighting_parameters(name)
    fs = _check_fs(fs_hz)
    return p.nominal_band_hz[0], min(p.nominal_band_hz[1], fs / 10.0)


def iso8041_tolerance(name: str, f_hz: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """ISO 8041-1:2017 Table 5 magnitude tolerance band of a weighting, as factor ratios.

    Between the transition frequencies ``ft2 <= f <= ft3`` the measured weighting factor may
    deviate from the design goal by +12 % / -11 %; in the skirts ``ft1 < f < ft2`` and
    ``ft3 < f < ft4`` by +26 % / -21 %; outside by at most +26 % with no lower limit.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`.
    f_hz : array_like, Hz
        Frequencies.

    Returns
    -------
    (lower, upper) : tuple of ndarray, -
        Allowed ratio ``|H_measured| / |H_design|`` at each frequency (lower 0 where unlimited).
    """
    p = weighting_parameters(name)
    f = np.asarray(f_hz, dtype=float)
    ft1, ft2, ft3, ft4 = p.transition_hz
    upper = np.full(f.shape, 1.26)
    lower = np.zeros(f.shape)
    skirt = ((f > ft1) & (f < ft2)) | ((f > ft3) & (f < ft4))
    central = (f >= ft2) & (f <= ft3)
    lower[skirt] = 0.79
    upper[central], lower[central] = 1.12, 0.89
    return lower, upper
