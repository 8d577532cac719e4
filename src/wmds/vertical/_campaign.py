"""Step-over-a-bar identification campaign (05-vertical.md, "Identification tools").

The platform drives straight along +x at constant speed v over a bar lying across the lane, on a
random floor that is new in every trial. Wheel i (platform position (x_i, y_i), wheel 1 on +x)
reaches the bar's leading edge at t_i = t_0 - x_i / v, so wheel 1 meets it first and wheels 2 and
3 together (x_2 = x_3) a time (R + r)/v later. The floor heights under the wheels drive the
nonlinear tyre-sprung model (:func:`simulate_vertical`); the "measured" signals are the vertical
acceleration at a sensor point, a_z = z'' - x_s theta'' + y_s phi'', and the pitch and roll
accelerations, with optional white sensor noise.

Identification (works the same on measured trials):

1. :func:`synchronise_trials`: cut every trial around its largest vertical-acceleration peak;
2. average the aligned trials: the floor responses are independent between trials and cancel
   (their residual falls as 1/sqrt(N)), the bar response is the same in every trial and stays;
3. :func:`identify_decay`: natural frequency from the PSD of the averaged response after the
   peak (:func:`natural_frequency_psd`), damping by the Hilbert-envelope method
   (:func:`hilbert_damping`) and the line dA/dt = -delta A + c through the trial-averaged
   envelope (:func:`envelope_line`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

from wmds._errors import ParameterError
from wmds.surface import SurfaceField, generate_profile
from wmds.vertical._identify import hilbert_damping, natural_frequency_psd
from wmds.vertical._model import Mode, VerticalParams, modes
from wmds.vertical._simulate import floor_state, simulate_vertical

_FLOOR_OMEGA_MAX_RAD_M = 2.0 * math.pi / 0.02  # as the SurfaceField default band


@dataclass(frozen=True)
class Bar:
    """A bar lying across the lane (05-vertical.md: a 30 mm metal bar).

    Parameters
    ----------
    height_m : float, m
        30 mm (spec).
    width_m : float, m
        Extent along the direction of travel. [chosen] 0.03 m: a square 30 mm bar.
    shape : {"rectangular", "cosine"}
        Cross-section. ``"rectangular"`` [chosen]: a flat-topped bar; ``"cosine"``: a smooth
        bump h = H (1 - cos(2 pi s / w)) / 2 over 0 <= s <= w, used as is (point contact).
    rim_radius_m : float, m
        The rectangular bar is seen through a rigid rim of this radius: the contact point rises
        as the wheel centre does when the rim rolls over the bar's edges,
        h = H - rho + sqrt(rho^2 - d^2) (d: distance of the wheel centre from the bar's top,
        along x), i.e. over sqrt(2 rho H - H^2) before and after the bar. [chosen] 0.15 m, the
        MORPHEUS tyre radius (the solid tyre's own enveloping is not modelled). 0: point
        contact, a sharp step up and down.
    """

    height_m: float = 0.03
    width_m: float = 0.03
    shape: Literal["rectangular", "cosine"] = "rectangular"
    rim_radius_m: float = 0.15

    def __post_init__(self) -> None:
        if not (math.isfinite(self.height_m) and self.height_m >= 0):
            raise ParameterError(f"bar height_m = {self.height_m!r}: must be finite and >= 0")
        if not (math.isfinite(self.width_m) and self.width_m > 0):
            raise ParameterError(f"bar width_m = {self.width_m!r}: must be finite and > 0")
        if self.shape not in ("rectangular", "cosine"):
            raise ParameterError(f"bar shape = {self.shape!r}: use 'rectangular' or 'cosine'")
        if not (math.isfinite(self.rim_radius_m) and (self.rim_radius_m == 0 or self.rim_radius_m > self.height_m)):
            raise ParameterError(f"bar rim_radius_m = {self.rim_radius_m!r}: must be 0 (point contact) or larger "
                                 "than the bar height (a smaller rim cannot climb the bar)")

    @property
    def extent_m(self) -> tuple[float, float]:
        """Stretch of wheel-centre positions (from the leading edge) over which h > 0, m."""
        if self.shape == "cosine" or self.rim_radius_m == 0:
            return 0.0, self.width_m
        run = math.sqrt(2 * self.rim_radius_m * self.height_m - self.height_m ** 2)
        return -run, self.width_m + run

    def height(self, s_m: ArrayLike) -> NDArray[np.float64]:
        """Height under a wheel whose centre is ``s_m`` past the bar's leading edge, m."""
        s = np.asarray(s_m, float)
        h, w, rho = self.height_m, self.width_m, self.rim_radius_m
        if self.shape == "cosine":
            inside = (s >= 0) & (s <= w)
            return np.where(inside, 0.5 * h * (1 - np.cos(2 * np.pi * s / w)), 0.0)
        if rho == 0:
            return np.where((s >= 0) & (s <= w), h, 0.0)
        d = np.maximum(0.0, np.maximum(-s, s - w))
        lift = h - rho + np.sqrt(np.maximum(rho * rho - d * d, 0.0))
        return np.where(d < rho, np.maximum(lift, 0.0), 0.0)


@dataclass(frozen=True)
class BarSetup:
    """How a step-over-a-bar trial is run on the virtual prototype.

    Parameters
    ----------
    bar : Bar
    floor_roughness_m3 : float, m^3
        Roughness coefficient Phi_h(Omega0) of the random floor (w = ``floor_waviness``); 0: no
        floor. [chosen] 1e-6 m^3 (ISO 8608 class A mean, the project's default floor).
    floor_waviness : float
        w, 2 (ISO 8608).
    floor : {"surface", "tracks"}
        ``"surface"`` [chosen]: an isotropic 2-D :class:`~wmds.surface.SurfaceField` (new seed per
        trial), sampled along the three wheel tracks. ``"tracks"``: three independent 1-D ISO 8608
        profiles (:func:`~wmds.surface.generate_profile`, 2 mm spacing, band 2 pi / lane length
        ... 2 pi / 0.02 m) about 50 times faster; it neglects the coherence between the tracks
        (at least 1.15 m apart; isotropic w = 2 coherence Omega B K1(Omega B) < 0.1 for
        wavelengths below 2.25 m, i.e. above 0.44 Hz per m/s of speed, far below the modes).
    sample_rate_hz : float, Hz
        1000 (spec: 1 kHz).
    lead_in_s : float, s
        [chosen] 0.5: run-up before wheel 1 reaches the bar (the body starts resting on the floor
        plane under the wheels, :func:`floor_state`).
    tail_s : float, s
        [chosen] 2.0: run after wheels 2 and 3 reach the bar (8.7 heave decay times
        1 / (D omega_0) at D = 0.1, room for the 1.5 s analysis window after the peak).
    sensor_position_m : (x, y), m
        Accelerometer position relative to the CoG in the platform frame. [chosen] (0, 0): at the
        CoG, where a_z is the heave acceleration alone.
    noise_mps2, noise_radps2 : float
        Standard deviation of white sensor noise added to a_z (m/s^2) and to the pitch and roll
        accelerations (rad/s^2). [chosen] 0: none.
    """

    bar: Bar = field(default_factory=Bar)
    floor_roughness_m3: float = 1e-6
    floor_waviness: float = 2.0
    floor: Literal["surface", "tracks"] = "surface"
    sample_rate_hz: float = 1000.0
    lead_in_s: float = 0.5
    tail_s: float = 2.0
    sensor_position_m: tuple[float, float] = (0.0, 0.0)
    noise_mps2: float = 0.0
    noise_radps2: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.floor_roughness_m3) and self.floor_roughness_m3 >= 0):
            raise ParameterError(f"floor_roughness_m3 = {self.floor_roughness_m3!r}: must be finite and >= 0")
        if self.floor not in ("surface", "tracks"):
            raise ParameterError(f"floor = {self.floor!r}: use 'surface' or 'tracks'")
        for name in ("sample_rate_hz", "lead_in_s", "tail_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ParameterError(f"{name} = {v!r}: must be finite and > 0")
        if min(self.noise_mps2, self.noise_radps2) < 0:
            raise ParameterError("noise_mps2 and noise_radps2 must be >= 0")


@dataclass(frozen=True, eq=False)
class BarTrials:
    """Measured-like signals of the trials at one speed; arrays (trials, samples).

    Attributes
    ----------
    speed_mps : float, m/s
    sample_rate_hz : float, Hz
    t_s : ndarray (n,), s
    a_z_mps2, pitch_acc_radps2, roll_acc_radps2 : ndarray (trials, n)
        Vertical acceleration at the sensor point, pitch and roll acceleration.
    bar_time_s : ndarray (3,), s
        When each wheel's centre reaches the bar's leading edge.
    contact_lost : ndarray (trials,), int
        Samples with a tyre off the floor, per trial.
    """

    speed_mps: float
    sample_rate_hz: float
    t_s: NDArray[np.float64] = field(repr=False)
    a_z_mps2: NDArray[np.float64] = field(repr=False)
    pitch_acc_radps2: NDArray[np.float64] = field(repr=False)
    roll_acc_radps2: NDArray[np.float64] = field(repr=False)
    bar_time_s: NDArray[np.float64] = field(repr=False)
    contact_lost: NDArray[np.int64] = field(repr=False)


def _floor_heights(setup: BarSetup, wx: NDArray, wy: NDArray, seed: int) -> NDArray[np.float64]:
    """Random floor under the wheels at the contact points wx, wy (n, 3) in E, m."""
    if setup.floor_roughness_m3 == 0:
        return np.zeros_like(wx)
    if setup.floor == "surface":
        f = SurfaceField(setup.floor_roughness_m3, setup.floor_waviness, seed=seed)
        return np.asarray(f.height(wx, wy))
    rng = np.random.default_rng(seed)
    x0, x1 = float(wx.min()), float(wx.max())
    length = max(x1 - x0, 1.0) + 0.01
    h = np.empty_like(wx)
    for i in range(wx.shape[1]):
        xp, zp = generate_profile(length, 0.002, setup.floor_roughness_m3, setup.floor_waviness,
                                  seed=rng, omega_max=_FLOOR_OMEGA_MAX_RAD_M)
        h[:, i] = np.interp(wx[:, i] - x0, xp, zp)
    return h


def simulate_bar_trials(params: VerticalParams, speed_mps: float, trials: int, *,
                        setup: BarSetup | None = None, seed: int = 0) -> BarTrials:
    """Drive the virtual prototype over the bar ``trials`` times at ``speed_mps``.

    Every trial has its own floor realisation and noise (seeded from ``seed`` and the trial
    number, so a run is reproducible). The bar's leading edge is at x = 0 in E; the platform's
    reference point (CoG) moves along y = 0 with x(t) = v t - x_1 - v t_lead.

    Parameters
    ----------
    params : VerticalParams
    speed_mps : float, m/s
    trials : int
    setup : BarSetup, optional
    seed : int
    """
    setup = setup or BarSetup()
    v = float(speed_mps)
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"speed_mps = {speed_mps!r}: must be finite and > 0")
    if int(trials) < 1:
        raise ParameterError(f"trials = {trials!r}: need at least one trial")
    w = np.asarray(params.wheel_positions_m, float)
    fs = float(setup.sample_rate_hz)
    span = float(w[:, 0].max() - w[:, 0].min())
    duration = setup.lead_in_s + (span + setup.bar.extent_m[1]) / v + setup.tail_s
    t = np.arange(int(round(duration * fs))) / fs
    xc = v * t - w[:, 0].max() - v * setup.lead_in_s
    wx = xc[:, None] + w[None, :, 0]
    wy = np.broadcast_to(w[None, :, 1], wx.shape)
    h_bar = setup.bar.height(wx)
    xs, ys = setup.sensor_position_m
    n = int(trials)
    out = {k: np.empty((n, t.size)) for k in ("z", "pitch", "roll")}
    lost = np.zeros(n, np.int64)
    for k, child in enumerate(np.random.SeedSequence(int(seed)).spawn(n)):
        floor_seed, noise_seed = (int(s) >> 1 for s in child.generate_state(2, np.uint64))
        h = h_bar + _floor_heights(setup, wx, wy, floor_seed)
        hd = np.gradient(h, 1.0 / fs, axis=0)
        res = simulate_vertical(params, t, h, hd, initial_state=floor_state(params, h[0], hd[0]))
        rng = np.random.default_rng(noise_seed)
        th, ph = res["pitch_acc_radps2"], res["roll_acc_radps2"]
        out["z"][k] = res["z_acc_mps2"] - xs * th + ys * ph + setup.noise_mps2 * rng.standard_normal(t.size)
        out["pitch"][k] = th + setup.noise_radps2 * rng.standard_normal(t.size)
        out["roll"][k] = ph + setup.noise_radps2 * rng.standard_normal(t.size)
        lost[k] = res.contact_lost
    bar_time = setup.lead_in_s + (w[:, 0].max() - w[:, 0]) / v
    return BarTrials(v, fs, t, out["z"], out["pitch"], out["roll"], bar_time, lost)


def _as_trials(trials: ArrayLike | Sequence[ArrayLike], name: str = "trials") -> list[NDArray[np.float64]]:
    if isinstance(trials, np.ndarray) and trials.ndim == 2:
        rows = list(np.asarray(trials, float))
    else:
        try:
            rows = [np.asarray(x, float) for x in trials]  # type: ignore[union-attr]
        except (TypeError, ValueError):
            raise ParameterError(f"{name}: give a 2-D array (trials, samples) or a list of 1-D records") from None
    if not rows:
        raise ParameterError(f"{name}: no trials given")
    for i, x in enumerate(rows):
        if x.ndim != 1 or not np.all(np.isfinite(x)):
            raise ParameterError(f"{name}: trial {i} must be a 1-D record of finite values")
    return rows


def synchronise_trials(trials: ArrayLike | Sequence[ArrayLike], fs_hz: float, *, pre_s: float = 0.1,
                       post_s: float = 1.5, peaks: ArrayLike | None = None,
                       sign: float = 1.0) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Cut every trial around its largest peak so that the peaks coincide.

    Parameters
    ----------
    trials : 2-D array (trials, samples) or sequence of 1-D arrays (lengths may differ)
        E.g. vertical acceleration, m/s^2.
    fs_hz : float, Hz
    pre_s, post_s : float, s
        Window kept before and after the peak; the peak lands at sample round(pre_s fs).
    peaks : array of int, optional
        Sample index of the peak in each trial (e.g. those found on a_z, to cut the pitch and
        roll channels of the same trials at the same instants); default the largest sample of
        ``sign * trial``.
    sign : float
        +1 (default): align on the largest positive peak (the bar pushes the body up first);
        -1: on the most negative one.

    Returns
    -------
    aligned : ndarray (trials, round(pre_s fs) + round(post_s fs))
    peaks : ndarray (trials,) of int

    Raises
    ------
    ParameterError
        A trial whose peak lies too close to its start or end for the window (the message names
        the trial and what to shorten).
    """
    rows = _as_trials(trials)
    if not (fs_hz > 0 and math.isfinite(fs_hz)):
        raise ParameterError("fs_hz must be a positive sample rate")
    pre, post = int(round(pre_s * fs_hz)), int(round(post_s * fs_hz))
    if pre < 0 or post < 1:
        raise ParameterError("pre_s must be >= 0 and post_s > 0")
    if peaks is None:
        idx = np.array([int(np.argmax(np.sign(sign) * x)) for x in rows], np.int64)
    else:
        idx = np.asarray(peaks, np.int64).ravel()
        if idx.size != len(rows):
            raise ParameterError(f"peaks has {idx.size} entries for {len(rows)} trials")
    aligned = np.empty((len(rows), pre + post))
    for i, (x, k) in enumerate(zip(rows, idx)):
        if k - pre < 0 or k + post > x.size:
            raise ParameterError(
                f"trial {i}: its peak at sample {k} of {x.size} leaves less than pre_s = {pre_s:g} s "
                f"before or post_s = {post_s:g} s after it; shorten the window or drop the trial")
        aligned[i] = x[k - pre:k + post]
    return aligned, idx


@dataclass(frozen=True)
class EnvelopeLine:
    """Line dA/dt = -delta A through the trial-averaged Hilbert envelope (viscous check).

    Attributes
    ----------
    decay_rate_per_s : float, 1/s
        delta (minus the slope) over the whole fit range.
    damping_ratio : float
        delta / omega_0.
    r_squared : float
        Of the line (through the origin) against the scatter of dA/dt about its mean.
    decay_rate_upper_per_s, decay_rate_lower_per_s : float, 1/s
        delta from the upper and lower half of the envelope range (split at their geometric
        mean): equal within the scatter for viscous damping; Coulomb friction (dA/dt constant)
        gives a slope that grows towards small amplitudes, quadratic damping one that shrinks.
    points : int
    """

    decay_rate_per_s: float
    damping_ratio: float
    r_squared: float
    decay_rate_upper_per_s: float
    decay_rate_lower_per_s: float
    points: int


def _envelope(x: NDArray, fs_hz: float, f0: float, bandwidth: float) -> NDArray:
    lo, hi = f0 * (1 - bandwidth / 2), f0 * (1 + bandwidth / 2)
    sos = signal.butter(2, [lo, hi], btype="bandpass", fs=fs_hz, output="sos")
    return np.abs(signal.hilbert(signal.sosfiltfilt(sos, x - x.mean(axis=-1, keepdims=True), axis=-1), axis=-1))


def envelope_line(trials: ArrayLike, fs_hz: float, natural_frequency_hz: float, *, bandwidth: float = 1.0,
                  envelope_range: tuple[float, float] = (0.05, 0.5)) -> EnvelopeLine:
    """Fit dA/dt = -delta A to the Hilbert envelope averaged over synchronised trials.

    Every trial (rows, starting at the synchronisation peak) is band-passed around f0 like
    :func:`hilbert_damping` (zero-phase Butterworth, f0 (1 -+ bandwidth/2)) and its envelope
    A_k = |hilbert| taken; the envelopes are averaged over trials, smoothed with a moving mean
    over two periods (a moving mean keeps dA/dt / A of an exponential exactly and removes the
    envelope's ripple, whose derivative is otherwise as large as delta A), differentiated
    (central differences), and the line through the origin fitted where A lies within
    ``envelope_range`` of its maximum (after the maximum, two periods clear of the ends).
    On exact damped sines (f0 = 6.9 Hz, 1 kHz, 1.1 s) it reads 0.99, 0.99, 1.09 of
    D = 0.05, 0.10, 0.15 (the band-pass distorts broad responses, see :func:`hilbert_damping`).

    Averaging envelopes (not signals) keeps the floor's contribution as a positive offset in A;
    the line then flattens at small A (``decay_rate_lower_per_s`` drops). Use enough trials or
    a range above the noise floor.
    """
    x = np.atleast_2d(np.asarray(trials, float))
    f0 = float(natural_frequency_hz)
    if not (0 < f0 < fs_hz / 2):
        raise ParameterError("natural_frequency_hz must be between 0 and the Nyquist frequency")
    env = _envelope(x, fs_hz, f0, bandwidth).mean(axis=0)
    m = max(1, int(round(2 * fs_hz / f0)))
    env = np.convolve(env, np.ones(m) / m, mode="same")
    dadt = np.gradient(env, 1.0 / fs_hz)
    k0 = int(np.argmax(env))
    emax = env[k0]
    edge = int(round(2 * fs_hz / f0))  # two periods of filter and smoothing edge effects
    sel = np.arange(max(k0, edge), env.size - edge)
    sel = sel[(env[sel] >= envelope_range[0] * emax) & (env[sel] <= envelope_range[1] * emax)]
    if sel.size < 10:
        raise ParameterError("too few envelope samples in the fit range; use a longer record (post_s)")
    a, b = env[sel], dadt[sel]

    def fit(mask):
        if np.count_nonzero(mask) < 5:
            return math.nan, math.nan
        aa, bb = a[mask], b[mask]
        slope = float(aa @ bb) / float(aa @ aa)
        res = bb - slope * aa
        ss = float(np.sum((bb - bb.mean()) ** 2))
        return -slope, 1.0 - float(res @ res) / ss if ss > 0 else 1.0

    delta, r2 = fit(np.ones(a.size, bool))
    split = math.sqrt(envelope_range[0] * envelope_range[1]) * emax
    upper, _ = fit(a >= split)
    lower, _ = fit(a < split)
    return EnvelopeLine(delta, delta / (2 * math.pi * f0), r2, upper, lower, int(sel.size))


@dataclass(frozen=True, eq=False)
class DecayIdentification:
    """Natural frequency and damping identified from synchronised, averaged trials.

    Attributes
    ----------
    natural_frequency_hz : float, Hz
        Peak of the PSD of the averaged response after the peak.
    damping_ratio : float
        Hilbert-envelope method on the averaged response (:func:`hilbert_damping`).
    decay_rate_per_s : float, 1/s
    hilbert_r_squared : float
        Of the straight line ln A(t) (close to 1: viscous damping fits).
    line : EnvelopeLine
        dA/dt versus A through the trial-averaged envelope.
    trials : int
    t_s : ndarray, s
        Time of the window relative to the synchronisation peak.
    average : ndarray
        The averaged response over the window.
    """

    natural_frequency_hz: float
    damping_ratio: float
    decay_rate_per_s: float
    hilbert_r_squared: float
    line: EnvelopeLine
    trials: int
    t_s: NDArray[np.float64] = field(repr=False)
    average: NDArray[np.float64] = field(repr=False)

    def to_dict(self) -> dict[str, float | int | None]:
        """JSON-ready scalars (units in the keys; None where a fit had too few points)."""
        ln = self.line
        d = {
            "natural_frequency_hz": self.natural_frequency_hz,
            "damping_ratio": self.damping_ratio,
            "decay_rate_per_s": self.decay_rate_per_s,
            "hilbert_r_squared": self.hilbert_r_squared,
            "line_decay_rate_per_s": ln.decay_rate_per_s,
            "line_damping_ratio": ln.damping_ratio,
            "line_r_squared": ln.r_squared,
            "line_decay_rate_upper_per_s": ln.decay_rate_upper_per_s,
            "line_decay_rate_lower_per_s": ln.decay_rate_lower_per_s,
            "trials": self.trials,
        }
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


def identify_decay(aligned: ArrayLike, fs_hz: float, *, start_index: int = 0,
                   band_hz: tuple[float, float] = (1.0, 50.0), natural_frequency_hz: float | None = None,
                   bandwidth: float = 1.0,
                   envelope_range: tuple[float, float] = (0.05, 0.5)) -> DecayIdentification:
    """Identify natural frequency and damping from synchronised trials (rows of ``aligned``).

    Parameters
    ----------
    aligned : ndarray (trials, samples)
        From :func:`synchronise_trials` (or one averaged record, 1-D).
    fs_hz : float, Hz
    start_index : int
        Sample of the synchronisation peak (``round(pre_s * fs_hz)``); the analysis uses the
        record from there on (the free decay after the excitation).
    band_hz : (float, float), Hz
        Where the PSD peak is searched.
    natural_frequency_hz : float, optional
        Skip the PSD and use this f0 (e.g. for a channel whose PSD peak is not the mode).
    bandwidth, envelope_range
        As :func:`hilbert_damping`.
    """
    x = np.atleast_2d(np.asarray(aligned, float))
    if x.ndim != 2 or not np.all(np.isfinite(x)):
        raise ParameterError("aligned must be a finite 2-D array (trials, samples)")
    if not 0 <= start_index < x.shape[1] - 16:
        raise ParameterError("start_index must leave at least 16 samples after it")
    avg = x.mean(axis=0)
    seg = avg[start_index:]
    f0 = natural_frequency_psd(seg, fs_hz, band_hz=band_hz) if natural_frequency_hz is None else float(natural_frequency_hz)
    hd = hilbert_damping(seg, fs_hz, f0, bandwidth=bandwidth, envelope_range=envelope_range)
    line = envelope_line(x[:, start_index:], fs_hz, f0, bandwidth=bandwidth, envelope_range=envelope_range)
    t = (np.arange(x.shape[1]) - start_index) / fs_hz
    return DecayIdentification(f0, hd.damping_ratio, hd.decay_rate_per_s, hd.r_squared, line, x.shape[0], t, avg)


@dataclass(frozen=True, eq=False)
class SpeedIdentification:
    """Bar campaign result at one speed.

    Attributes
    ----------
    speed_mps : float, m/s
    heave : DecayIdentification
        From the vertical acceleration at the sensor point.
    pitch : DecayIdentification or None
        From the pitch acceleration cut at the a_z peaks (None where its envelope does not decay
        inside the window, e.g. when the floor's pitch response swamps the bar's).
    residual_rms_mps2 : float, m/s^2
        r.m.s. over the window of (averaged a_z - a_z of the same run without floor and noise):
        what the random floor leaves after averaging (falls as 1/sqrt(trials) for a linear
        response; a nonlinear tyre keeps a bias).
    contact_lost_share : float
        Share of trials in which a tyre left the floor (the response is then not linear).
    trials : BarTrials
    """

    speed_mps: float
    heave: DecayIdentification
    pitch: DecayIdentification | None
    residual_rms_mps2: float
    contact_lost_share: float
    trials: BarTrials = field(repr=False)

    def to_dict(self) -> dict[str, object]:
        return {"speed_mps": self.speed_mps, "heave": self.heave.to_dict(), "pitch": None if self.pitch is None else self.pitch.to_dict(),
                "residual_rms_mps2": self.residual_rms_mps2, "contact_lost_share": self.contact_lost_share}


@dataclass(frozen=True, eq=False)
class BarCampaign:
    """Result of :func:`bar_campaign`: per speed, plus the linearised model's modes to compare."""

    speeds: tuple[SpeedIdentification, ...]
    modes: tuple[Mode, ...]
    setup: BarSetup

    def to_dict(self) -> dict[str, object]:
        return {
            "bar_height_m": self.setup.bar.height_m,
            "bar_width_m": self.setup.bar.width_m,
            "floor_roughness_m3": self.setup.floor_roughness_m3,
            "sample_rate_hz": self.setup.sample_rate_hz,
            "model_modes": [{"name": m.name, "frequency_hz": float(m.frequency_hz),
                             "damping_ratio": float(m.damping_ratio)} for m in self.modes],
            "speeds": [s.to_dict() for s in self.speeds],
        }


def bar_campaign(params: VerticalParams, speeds_mps: Sequence[float] = (1.0, 2.0, 3.0), trials: int = 20,
                 seed: int = 0, *, setup: BarSetup | None = None, pre_s: float = 0.1, post_s: float = 1.5,
                 band_hz: tuple[float, float] = (1.0, 50.0),
                 progress: Callable[[int, int], None] | None = None) -> BarCampaign:
    """Step-over-a-bar campaign on the virtual prototype: simulate, synchronise, average, identify.

    Parameters
    ----------
    params : VerticalParams
    speeds_mps : sequence of float, m/s
        [chosen] 1, 2, 3 m/s.
    trials : int
        Trials per speed, each on its own floor. [chosen] 20.
    seed : int
    setup : BarSetup, optional
    pre_s, post_s : float, s
        Window around the synchronisation peak. [chosen] 0.1 s and 1.5 s (the heave envelope
        falls to 5 % in ln 20 / (D omega_0) = 0.69 s at 6.9 Hz, D = 0.1; the last two periods
        are left out of the fits as filter edge).
    band_hz : (float, float), Hz
        PSD peak search band.
    progress : callable(done, total), optional
        Called after every speed.
    """
    setup = setup or BarSetup()
    speeds = [float(v) for v in speeds_mps]
    if not speeds:
        raise ParameterError("speeds_mps: give at least one speed")
    quiet = replace(setup, floor_roughness_m3=0.0, noise_mps2=0.0, noise_radps2=0.0)
    start = int(round(pre_s * setup.sample_rate_hz))
    out = []
    # independent floors per speed: seeds spawned from ``seed`` (seed + j would reuse the floors of
    # speed j + 1 of the campaign with seed + 1)
    speed_seeds = np.random.SeedSequence(int(seed)).generate_state(len(speeds))
    for j, v in enumerate(speeds):
        tr = simulate_bar_trials(params, v, trials, setup=setup, seed=int(speed_seeds[j]))
        fs = tr.sample_rate_hz
        az, peaks = synchronise_trials(tr.a_z_mps2, fs, pre_s=pre_s, post_s=post_s)
        pitch, _ = synchronise_trials(tr.pitch_acc_radps2, fs, pre_s=pre_s, post_s=post_s, peaks=peaks)
        ref = simulate_bar_trials(params, v, 1, setup=quiet)
        ref_az, _ = synchronise_trials(ref.a_z_mps2, fs, pre_s=pre_s, post_s=post_s)
        residual = float(np.sqrt(np.mean((az.mean(axis=0) - ref_az[0]) ** 2)))
        try:
            pitch_id: DecayIdentification | None = identify_decay(pitch, fs, start_index=start, band_hz=band_hz)
        except ParameterError:  # no decay of the pitch response inside the window
            pitch_id = None
        out.append(SpeedIdentification(v, identify_decay(az, fs, start_index=start, band_hz=band_hz), pitch_id,
                                       residual, float(np.mean(tr.contact_lost > 0)), tr))
        if progress is not None:
            progress(j + 1, len(speeds))
    return BarCampaign(tuple(out), tuple(modes(params)), setup)
