"""Validation of the vertical model against measured trials (05-vertical.md).

- Octave and third-octave band r.m.s. (band edges from the IEC 61260-1 base-10 definition) of
  the vertical, pitch and roll accelerations of a simulated record against the spread (min/max,
  quantiles) of measured trials, with a verdict per band.
- Distribution of the 1-s running total vibration value (ISO 2631-1, z, pitch, roll with the
  multiplying factors) and the comparison of two distributions (two-sample Kolmogorov-Smirnov).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from wmds._errors import ParameterError
from wmds.perception import evaluate_vibration

#: IEC 61260-1 octave ratio, base 10: G = 10^(3/10).
OCTAVE_RATIO = 10.0 ** 0.3
#: Reference frequency of the band series, Hz.
REFERENCE_FREQUENCY_HZ = 1000.0


def band_edges(f_min_hz: float, f_max_hz: float, *, fraction: int = 1) -> NDArray[np.float64]:
    """Fractional-octave bands (IEC 61260-1, base 10) whose mid-band frequency lies in a range.

    Mid-band frequencies f_m = 1000 G^(x/b) for odd b and 1000 G^((2x+1)/(2b)) for even b,
    G = 10^(3/10), x integer; edges f_m G^(-+1/(2b)). For b = 3 (third octaves) this is
    f_m = 1000 10^(x/10) with edges f_m 10^(-+1/20); for b = 1, f_m = 1000 10^(3x/10).

    Parameters
    ----------
    f_min_hz, f_max_hz : float, Hz
        Range of the mid-band frequencies kept (inclusive, 0.1 % slack for rounding).
    fraction : int
        b: 1 octave, 3 third-octave bands (any positive integer).

    Returns
    -------
    ndarray (bands, 3), Hz
        Rows (lower edge, mid-band frequency, upper edge).
    """
    b = int(fraction)
    if b < 1 or b != fraction:
        raise ParameterError(f"fraction = {fraction!r}: use a positive integer (1 octave, 3 third-octave)")
    if not (0 < f_min_hz <= f_max_hz and math.isfinite(f_max_hz)):
        raise ParameterError("need 0 < f_min_hz <= f_max_hz")
    lg = math.log(OCTAVE_RATIO)

    def x_of(f: float) -> float:  # continuous band index of a frequency
        e = b * math.log(f / REFERENCE_FREQUENCY_HZ) / lg
        return e if b % 2 else e - 0.5

    lo, hi = math.ceil(x_of(f_min_hz / 1.001)), math.floor(x_of(f_max_hz * 1.001))
    x = np.arange(lo, hi + 1, dtype=float)
    expo = x / b if b % 2 else (2 * x + 1) / (2 * b)
    fm = REFERENCE_FREQUENCY_HZ * OCTAVE_RATIO ** expo
    half = OCTAVE_RATIO ** (1.0 / (2 * b))
    return np.column_stack([fm / half, fm, fm * half])


def band_rms(x: ArrayLike, fs_hz: float, bands: ArrayLike) -> NDArray[np.float64]:
    """r.m.s. of ``x`` in each band (ideal band-pass via the discrete Fourier transform).

    The one-sided periodogram of the record (mean removed, no window) is summed over the bins
    with lower <= f < upper, so the band mean squares add up to the record's mean square where
    the bands tile the spectrum (Parseval) and a sine with a whole number of periods in the
    record gives amplitude / sqrt(2) in its band. Ideal (brick-wall) bands, not the IEC 61260
    filters' skirts; a sine that does not fit the record leaks a little into the neighbours.

    Parameters
    ----------
    x : ndarray (n,)
    fs_hz : float, Hz
    bands : ndarray (bands, 3) or (bands, 2), Hz
        From :func:`band_edges` (columns lower, [mid,] upper).

    Returns
    -------
    ndarray (bands,)
        In the unit of ``x``.
    """
    x = np.asarray(x, float)
    if x.ndim != 1 or x.size < 4 or not np.all(np.isfinite(x)):
        raise ParameterError("x must be a finite 1-D record of at least 4 samples")
    edges = np.asarray(bands, float)
    lo, hi = edges[:, 0], edges[:, -1]
    n = x.size
    spec = np.fft.rfft(x - x.mean())
    ms = np.abs(spec) ** 2 / n ** 2
    ms[1:] *= 2.0
    if n % 2 == 0:
        ms[-1] /= 2.0  # the Nyquist bin has no mirror
    f = np.fft.rfftfreq(n, 1.0 / fs_hz)
    cum = np.concatenate([[0.0], np.cumsum(ms)])
    i0, i1 = np.searchsorted(f, lo, "left"), np.searchsorted(f, hi, "left")
    return np.sqrt(cum[i1] - cum[i0])


@dataclass(frozen=True)
class BandComparison:
    """Band r.m.s. of a simulated record against the spread of measured trials, one channel.

    Attributes
    ----------
    bands_hz : ndarray (bands, 3), Hz
        Lower edge, mid-band frequency, upper edge.
    simulated : ndarray (bands,)
    measured_min, measured_max, measured_median : ndarray (bands,)
    measured_low, measured_high : ndarray (bands,)
        The ``quantiles`` of the measured trials.
    inside_range : ndarray of bool (bands,)
        min <= simulated <= max.
    inside_quantiles : ndarray of bool (bands,)
        low <= simulated <= high.
    quantiles : (float, float)
    trials : int
    """

    bands_hz: NDArray[np.float64] = field(repr=False)
    simulated: NDArray[np.float64] = field(repr=False)
    measured_min: NDArray[np.float64] = field(repr=False)
    measured_max: NDArray[np.float64] = field(repr=False)
    measured_median: NDArray[np.float64] = field(repr=False)
    measured_low: NDArray[np.float64] = field(repr=False)
    measured_high: NDArray[np.float64] = field(repr=False)
    inside_range: NDArray[np.bool_] = field(repr=False)
    inside_quantiles: NDArray[np.bool_] = field(repr=False)
    quantiles: tuple[float, float]
    trials: int

    @property
    def share_inside_range(self) -> float:
        """Share of bands in which the simulation lies within the measured min ... max."""
        return float(np.mean(self.inside_range))

    def to_dict(self, unit: str) -> dict[str, object]:
        """JSON-ready table, one entry per band; ``unit`` names the r.m.s. keys' unit: ``"mps2"``
        for translational, ``"radps2"`` for rotational accelerations (required, so that pitch and
        roll tables do not carry a wrong unit)."""
        if unit not in ("mps2", "radps2"):
            raise ParameterError(f"unit {unit!r}: use 'mps2' or 'radps2'")
        rows = []
        for j, (lo, fm, hi) in enumerate(self.bands_hz):
            rows.append({"lower_hz": lo, "mid_hz": fm, "upper_hz": hi,
                         f"simulated_rms_{unit}": self.simulated[j], f"measured_min_{unit}": self.measured_min[j],
                         f"measured_max_{unit}": self.measured_max[j],
                         f"measured_median_{unit}": self.measured_median[j],
                         f"measured_low_{unit}": self.measured_low[j], f"measured_high_{unit}": self.measured_high[j],
                         "inside_range": bool(self.inside_range[j]),
                         "inside_quantiles": bool(self.inside_quantiles[j])})
        return {"quantiles": list(self.quantiles), "trials": self.trials,
                "share_inside_range": self.share_inside_range, "bands": rows}


def compare_bands(simulated: ArrayLike, measured: ArrayLike | Sequence[ArrayLike], fs_hz: float, *,
                  f_range_hz: tuple[float, float] = (0.5, 80.0), fraction: int = 1,
                  quantiles: tuple[float, float] = (0.05, 0.95)) -> BandComparison:
    """Compare the band r.m.s. of one simulated record with the spread of measured trials.

    Parameters
    ----------
    simulated : ndarray (n,)
        E.g. the simulated vertical (m/s^2), pitch or roll (rad/s^2) acceleration over the
        measured floor.
    measured : 2-D array (trials, samples) or sequence of 1-D records (lengths may differ)
        The measured trials of the same quantity.
    fs_hz : float, Hz
    f_range_hz : (float, float), Hz
        Range of mid-band frequencies. [chosen] 0.5-80 Hz, the whole-body vibration band of
        ISO 2631-1.
    fraction : int
        1 octave, 3 third-octave bands.
    quantiles : (float, float)
        [chosen] 5 % and 95 %.
    """
    bands = band_edges(*f_range_hz, fraction=fraction)
    if bands.shape[0] == 0:
        raise ParameterError("no band has its mid-band frequency in f_range_hz")
    if bands[-1, 2] > fs_hz / 2:
        raise ParameterError(f"the highest band reaches {bands[-1, 2]:.4g} Hz, above the Nyquist frequency "
                             f"{fs_hz / 2:g} Hz; lower f_range_hz")
    if not 0 <= quantiles[0] <= quantiles[1] <= 1:
        raise ParameterError("quantiles must be two fractions 0 <= low <= high <= 1")
    rows = list(measured) if not (isinstance(measured, np.ndarray) and measured.ndim == 1) else [measured]
    if not rows:
        raise ParameterError("measured: give at least one trial")
    sim = band_rms(simulated, fs_hz, bands)
    m = np.array([band_rms(r, fs_hz, bands) for r in rows])
    q = np.quantile(m, [quantiles[0], 0.5, quantiles[1]], axis=0)
    lo, hi = m.min(axis=0), m.max(axis=0)
    return BandComparison(bands, sim, lo, hi, q[1], q[0], q[2], (sim >= lo) & (sim <= hi),
                          (sim >= q[0]) & (sim <= q[2]), (float(quantiles[0]), float(quantiles[1])), len(rows))


@dataclass(frozen=True)
class TvvDistribution:
    """Distribution of the running total vibration value over a record (or several).

    Attributes
    ----------
    values_mps2 : ndarray, m/s^2
        The running values used (after the first ``skip_s`` of every record).
    quantiles : dict of float to float
        Quantile level -> value, m/s^2.
    mean_mps2 : float, m/s^2
    histogram_edges_mps2, histogram_counts : ndarray
    share_above_threshold : float
        Of ``threshold_mps2``.
    threshold_mps2 : float, m/s^2
    """

    values_mps2: NDArray[np.float64] = field(repr=False)
    quantiles: dict[float, float]
    mean_mps2: float
    histogram_edges_mps2: NDArray[np.float64] = field(repr=False)
    histogram_counts: NDArray[np.int64] = field(repr=False)
    share_above_threshold: float
    threshold_mps2: float

    def to_dict(self) -> dict[str, object]:
        return {"quantiles_mps2": {f"{k:g}": v for k, v in self.quantiles.items()}, "mean_mps2": self.mean_mps2,
                "histogram_edges_mps2": self.histogram_edges_mps2.tolist(),
                "histogram_counts": self.histogram_counts.tolist(),
                "share_above_threshold": self.share_above_threshold, "threshold_mps2": self.threshold_mps2}


def tvv_distribution(fs_hz: float, records: Mapping[str, ArrayLike] | Sequence[Mapping[str, ArrayLike]], *,
                     tau_s: float = 1.0, skip_s: float | None = None, bins: int = 30,
                     levels: Sequence[float] = (0.05, 0.25, 0.5, 0.75, 0.95),
                     threshold_mps2: float = 0.015, weighting_method: str = "iir") -> TvvDistribution:
    """Distribution of the 1-s running total vibration value (ISO 2631-1) of z, pitch and roll.

    Every record is evaluated with :func:`wmds.perception.evaluate_vibration` (Wk on z, We on
    the rotational accelerations, multiplying factors 1, 0.40 m/rad, 0.63 m/rad); the running
    values after the first ``skip_s`` (the filling window) of all records are pooled.

    Parameters
    ----------
    fs_hz : float, Hz
    records : mapping or sequence of mappings
        Channels ``z`` (m/s^2), ``pitch``, ``roll`` (rad/s^2) (any subset, or the other
        directions ``evaluate_vibration`` knows), one mapping per trial.
    tau_s : float, s
        Running window, 1 s.
    skip_s : float, s, optional
        Dropped at the start of every record; default ``tau_s``.
    bins : int
        Histogram bins (between the smallest and largest value).
    levels : sequence of float
        Quantile levels reported.
    threshold_mps2 : float, m/s^2
        0.015 m/s^2 (ISO 2631-1 Annex C, 02-perception.md).
    weighting_method : {"iir", "fft"}
        See :func:`evaluate_vibration`.
    """
    from wmds.design import PerceptionThresholds

    recs = [records] if isinstance(records, Mapping) else list(records)
    if not recs:
        raise ParameterError("records: give at least one record")
    skip = int(round((tau_s if skip_s is None else skip_s) * fs_hz))
    parts = []
    for r in recs:
        chans = {k: np.asarray(v, float) for k, v in r.items()}
        n = next(iter(chans.values())).size
        if n <= skip:
            raise ParameterError(f"a record of {n} samples is not longer than skip_s ({skip} samples)")
        ev = evaluate_vibration(np.arange(n) / fs_hz, chans, tau_s=tau_s, weighting_method=weighting_method,
                                thresholds=PerceptionThresholds(vibration_total_mps2=threshold_mps2))
        parts.append(np.asarray(ev.running_total_vibration_value_mps2)[skip:])
    v = np.concatenate(parts)
    qs = np.quantile(v, list(levels))
    lo, hi = float(v.min()), float(v.max())
    if not hi - lo > 1e-9 * abs(hi):  # (nearly) constant: a narrow range around the value
        lo, hi = lo - 1e-6 * abs(lo) - 1e-12, hi + 1e-6 * abs(hi) + 1e-12
    counts, edges = np.histogram(v, bins=int(bins), range=(lo, hi))
    return TvvDistribution(v, {float(lv): float(q) for lv, q in zip(levels, qs)}, float(v.mean()), edges,
                           counts.astype(np.int64), float(np.mean(v > threshold_mps2)), float(threshold_mps2))


@dataclass(frozen=True)
class DistributionComparison:
    """Two-sample Kolmogorov-Smirnov comparison of two distributions.

    Attributes
    ----------
    ks_statistic : float
        Largest distance between the two empirical distribution functions (0 ... 1).
    p_value : float
        scipy's p-value, which assumes independent samples. Running r.m.s. values 1/fs apart
        are strongly correlated (over tau), so it is far too small for them; judge the
        statistic, or thin the samples to one per tau (``thin``).
    median_ratio : float
        Median of the first over median of the second.
    """

    ks_statistic: float
    p_value: float
    median_ratio: float

    def to_dict(self) -> dict[str, float]:
        return {"ks_statistic": self.ks_statistic, "p_value": self.p_value, "median_ratio": self.median_ratio}


def compare_distributions(a: TvvDistribution | ArrayLike, b: TvvDistribution | ArrayLike, *,
                          thin: int = 1) -> DistributionComparison:
    """Compare two distributions (e.g. simulated and measured running total vibration values).

    Parameters
    ----------
    a, b : TvvDistribution or 1-D arrays of values
    thin : int
        Keep every ``thin``-th value (e.g. ``round(tau_s fs)`` for roughly independent samples).
    """
    if int(thin) != thin or thin < 1:
        raise ParameterError(f"thin = {thin!r}: keep every n-th value with a whole n >= 1")
    va = np.asarray(a.values_mps2 if isinstance(a, TvvDistribution) else a, float).ravel()[::int(thin)]
    vb = np.asarray(b.values_mps2 if isinstance(b, TvvDistribution) else b, float).ravel()[::int(thin)]
    if va.size < 2 or vb.size < 2:
        raise ParameterError("each distribution needs at least two values (after thinning)")
    res = stats.ks_2samp(va, vb)
    mb = float(np.median(vb))
    return DistributionComparison(float(res.statistic), float(res.pvalue),
                                  float(np.median(va)) / mb if mb > 0 else math.inf)


_DIRECTIONS = (("z", "a_z_mps2", "mps2"), ("pitch", "pitch_acc_radps2", "radps2"),
               ("roll", "roll_acc_radps2", "radps2"))


def validate_on_floor(params, floor, measured: Mapping[str, Sequence[ArrayLike]], fs_hz: float, *,
                      speed_mps: float, duration_s: float | None = None, start_m: tuple[float, float] = (0.0, 0.0),
                      heading_rad: float = 0.0, sensor_position_m: tuple[float, float] = (0.0, 0.0),
                      fraction: int = 1, f_range_hz: tuple[float, float] = (0.5, 80.0)) -> dict[str, object]:
    """Simulate a measured floor and compare the result with the measured trials (05-vertical.md,
    "Validation against a measured profile").

    The platform drives straight at ``speed_mps`` from ``start_m`` (E) along ``heading_rad`` over
    ``floor`` (a :class:`wmds.surface.GridSurface` of the measured floor, or any object with
    ``sample``); the floor under the three wheels (:func:`wmds.surface.path_track_heights`)
    drives the nonlinear model from rest on the floor. Per direction present in ``measured``
    the band r.m.s. of the simulation is compared with the spread of the trials
    (:func:`compare_bands`), and the distributions of the running total vibration value of
    simulation and trials (:func:`tvv_distribution`, :func:`compare_distributions`, thinned to
    one value per second) are compared.

    Parameters
    ----------
    params : VerticalParams
    floor : GridSurface or sampler
    measured : mapping
        ``a_z_mps2`` (at the sensor point), optional ``pitch_acc_radps2``, ``roll_acc_radps2``:
        each a sequence of trial records at ``fs_hz``.
    fs_hz : float, Hz
    speed_mps : float, m/s
    duration_s : float, s, optional
        Simulated time; default the median trial length.
    sensor_position_m : (float, float), m
        The vertical sensor's position in P; a_z = z'' - x_s theta'' + y_s phi''.
    fraction, f_range_hz
        Bands (octaves by default), see :func:`compare_bands`.

    Returns
    -------
    dict
        JSON-ready: ``bands`` per direction (``BandComparison.to_dict``), ``tvv`` (simulated and
        measured quantiles, KS statistic, median ratio), ``share_inside_range`` per direction.
    """
    from wmds.surface import path_track_heights
    from wmds.vertical._simulate import floor_state, simulate_vertical

    if "a_z_mps2" not in measured:
        raise ParameterError("measured: give at least the vertical acceleration trials 'a_z_mps2'")
    if not (np.isfinite(speed_mps) and speed_mps > 0):
        raise ParameterError(f"speed_mps = {speed_mps!r}: must be a positive speed")
    trials = {k: [np.asarray(r, float) for r in v] for k, v in measured.items() if len(v)}
    n = int(round(duration_s * fs_hz)) if duration_s else int(np.median([r.size for r in trials["a_z_mps2"]]))
    if n < 16:
        raise ParameterError("the simulated record would be shorter than 16 samples")
    t = np.arange(n) / fs_hz
    x = start_m[0] + speed_mps * t * math.cos(heading_rad)
    y = start_m[1] + speed_mps * t * math.sin(heading_rad)
    psi = np.full(n, float(heading_rad))
    h, hd = path_track_heights(floor, t, x, y, psi, np.asarray(params.wheel_positions_m, float))
    res = simulate_vertical(params, t, h, hd, initial_state=floor_state(params, h[0], hd[0]))
    xs, ys = sensor_position_m
    sim = {"a_z_mps2": res["z_acc_mps2"] - xs * res["pitch_acc_radps2"] + ys * res["roll_acc_radps2"],
           "pitch_acc_radps2": res["pitch_acc_radps2"], "roll_acc_radps2": res["roll_acc_radps2"]}
    bands, shares = {}, {}
    for name, column, unit in _DIRECTIONS:
        if column in trials:
            cmp = compare_bands(sim[column], trials[column], fs_hz, f_range_hz=f_range_hz, fraction=fraction)
            bands[name] = cmp.to_dict(unit)
            shares[name] = cmp.share_inside_range
    rec_sim = {name: sim[column] for name, column, _ in _DIRECTIONS if column in trials}
    n_trials = len(trials["a_z_mps2"])
    rec_meas = [{name: trials[column][i] for name, column, _ in _DIRECTIONS
                 if column in trials and i < len(trials[column])} for i in range(n_trials)]
    d_sim = tvv_distribution(fs_hz, rec_sim)
    d_meas = tvv_distribution(fs_hz, rec_meas)
    ks = compare_distributions(d_sim, d_meas, thin=max(1, int(round(fs_hz))))
    return {"speed_mps": float(speed_mps), "duration_s": n / fs_hz, "trials": n_trials, "bands": bands,
            "share_inside_range": shares, "contact_lost_samples": res.contact_lost,
            "tvv": {"simulated": d_sim.to_dict(), "measured": d_meas.to_dict(), **ks.to_dict()}}
