"""Octave-band comparison and total-vibration-value distributions (validation tools)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds.perception import MULTIPLYING_FACTORS, weighting_factor
from wmds.vertical import (
    band_edges,
    band_rms,
    compare_bands,
    compare_distributions,
    tvv_distribution,
)

FS = 1000.0


def test_third_octave_edges_follow_the_base_10_definition():
    b = band_edges(0.5, 80.0, fraction=3)
    k = np.round(10 * np.log10(b[:, 1] / 1000.0))
    assert np.allclose(b[:, 1], 1000.0 * 10 ** (k / 10), rtol=1e-12)  # f_m = 1000 10^(k/10)
    assert np.array_equal(k, np.arange(k[0], k[-1] + 1))  # consecutive, none missing
    assert np.allclose(b[:, 0], b[:, 1] * 10 ** (-1 / 20), rtol=1e-12)
    assert np.allclose(b[:, 2], b[:, 1] * 10 ** (1 / 20), rtol=1e-12)
    assert np.allclose(b[1:, 0], b[:-1, 2], rtol=1e-12)  # bands tile the axis
    # nominal mid-band frequencies of IEC 61260-1 Annex E (rounded labels, within 1.5 %)
    nominal = [0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80]
    assert np.allclose(b[:, 1], nominal, rtol=0.015)


def test_octave_edges():
    b = band_edges(0.5, 80.0, fraction=1)
    k = np.round(10 / 3 * np.log10(b[:, 1] / 1000.0))
    assert np.allclose(b[:, 1], 1000.0 * 10 ** (3 * k / 10), rtol=1e-12)
    assert np.allclose(b[:, 2] / b[:, 0], 10 ** 0.3, rtol=1e-12)  # one octave (base 10) wide
    assert np.allclose(b[:, 1], [0.5, 1, 2, 4, 8, 16, 31.5, 63], rtol=0.015)
    # even fractions: f_m = 1000 G^((2x+1)/(2b)); half-octave bands sit between the octave centres
    h = band_edges(1.0, 10.0, fraction=2)
    assert np.allclose(h[:, 2] / h[:, 0], 10 ** 0.15, rtol=1e-12)
    assert np.allclose(np.log10(h[:, 1] / 1000) / 0.3 * 2 % 1, 0.5, atol=1e-9)


def test_sine_lands_in_its_band_with_amplitude_over_sqrt2():
    t = np.arange(4000) / FS  # 4 s: every frequency below is a whole number of periods
    bands = band_edges(0.5, 80.0, fraction=3)
    for f, amp in ((1.25, 0.3), (6.75, 2.0), (40.0, 0.01)):
        r = band_rms(amp * np.sin(2 * np.pi * f * t + 0.4), FS, bands)
        j = int(np.flatnonzero((bands[:, 0] <= f) & (f < bands[:, 2]))[0])
        assert r[j] == pytest.approx(amp / math.sqrt(2), rel=1e-9)
        assert np.all(np.delete(r, j) < 1e-9 * amp)


def test_parseval_band_mean_squares_add_up():
    rng = np.random.default_rng(1)
    x = rng.standard_normal(8192)
    bands = band_edges(0.5, 400.0, fraction=3)
    # keep only what the bands cover (from the lowest lower edge to the highest upper edge)
    spec = np.fft.rfft(x)
    f = np.fft.rfftfreq(x.size, 1 / FS)
    spec[(f < bands[0, 0]) | (f >= bands[-1, 2])] = 0.0
    y = np.fft.irfft(spec, x.size)
    assert np.sum(band_rms(y, FS, bands) ** 2) == pytest.approx(np.mean((y - y.mean()) ** 2), rel=1e-10)
    # a broadband signal that was not band-limited: the bands hold all but the part outside them
    total = np.sum(band_rms(x, FS, bands) ** 2)
    assert total < np.var(x) and total == pytest.approx(np.var(x) * (bands[-1, 2] - bands[0, 0]) / 500, rel=0.05)


def test_compare_bands_verdicts():
    t = np.arange(2000) / FS
    measured = [a * np.sin(2 * np.pi * 8 * t) + 0.1 * a * np.sin(2 * np.pi * 2 * t) for a in (0.8, 1.0, 1.2, 1.1)]
    inside = compare_bands(0.95 * np.sin(2 * np.pi * 8 * t) + 0.3 * np.sin(2 * np.pi * 2 * t), measured, FS)
    j8 = int(np.argmin(abs(inside.bands_hz[:, 1] - 8)))
    j2 = int(np.argmin(abs(inside.bands_hz[:, 1] - 2)))
    assert inside.measured_min[j8] == pytest.approx(0.8 / math.sqrt(2), rel=1e-9)
    assert inside.measured_max[j8] == pytest.approx(1.2 / math.sqrt(2), rel=1e-9)
    assert inside.inside_range[j8] and inside.inside_quantiles[j8]
    assert not inside.inside_range[j2]  # 0.3 against 0.08 ... 0.12
    d = inside.to_dict("mps2")
    assert d["trials"] == 4 and "simulated_rms_mps2" in d["bands"][0]
    with pytest.raises(Exception, match="Nyquist"):
        compare_bands(t, measured, 100.0)


def test_tvv_distribution_of_a_stationary_signal():
    """z and pitch sines with whole periods in every 1-s window: the running total vibration value is
    constant, sqrt((|Wk| A)^2 / 2 + (k_pitch |We| B)^2 / 2)."""
    t = np.arange(6000) / FS
    az, bp, fz, fp = 0.02, 0.05, 8.0, 4.0
    rec = {"z": az * np.sin(2 * np.pi * fz * t), "pitch": bp * np.sin(2 * np.pi * fp * t)}
    expect = math.sqrt((weighting_factor("Wk", fz) * az) ** 2 / 2
                       + (MULTIPLYING_FACTORS["pitch"] * weighting_factor("We", fp) * bp) ** 2 / 2)
    d = tvv_distribution(FS, rec, weighting_method="fft")  # exact analog weighting, periodic record
    assert d.values_mps2.size == 5000  # first tau dropped
    for q in d.quantiles.values():
        assert q == pytest.approx(expect, rel=1e-6)
    assert d.share_above_threshold == (1.0 if expect > 0.015 else 0.0)
    # the causal IIR weighting is within its 5 % verified band once its start transient has gone
    iir = tvv_distribution(FS, rec, skip_s=3.0)
    assert iir.quantiles[0.5] == pytest.approx(expect, rel=0.05)
    assert sum(d.histogram_counts) == 5000


def test_compare_distributions():
    rng = np.random.default_rng(4)
    recs = [{"z": 0.05 * rng.standard_normal(4000), "roll": 0.05 * rng.standard_normal(4000)} for _ in range(6)]
    a = tvv_distribution(FS, recs[:3])
    b = tvv_distribution(FS, recs[3:])
    louder = tvv_distribution(FS, [{k: 1.5 * v for k, v in r.items()} for r in recs[:3]])
    same = compare_distributions(a, b, thin=1000)
    assert same.ks_statistic < 0.5 and same.median_ratio == pytest.approx(1.0, rel=0.1)
    # linear weighting and r.m.s.: scaling the signals scales every running value exactly
    scaled = compare_distributions(louder, a)
    assert scaled.median_ratio == pytest.approx(1.5, rel=1e-9)
    assert scaled.ks_statistic > 0.9


def test_statistically_identical_simulation_is_inside_the_range_as_often_as_expected():
    """If the simulation and the n measured trials are independent draws of one process, the simulated
    band value lies within the measured min ... max with probability (n - 1)/(n + 1) (it is then
    neither the smallest nor the largest of n + 1 exchangeable values)."""
    rng = np.random.default_rng(11)
    n, reps = 9, 40
    shares = []
    for _ in range(reps):
        recs = rng.standard_normal((n + 1, 2048))
        shares.append(compare_bands(recs[0], recs[1:], FS, f_range_hz=(5.0, 400.0), fraction=3).inside_range)
    share = float(np.mean(shares))
    # 40 x 20 independent band verdicts (white noise: disjoint bins): sigma = sqrt(0.8 0.2 / 800) = 0.014
    assert share == pytest.approx((n - 1) / (n + 1), abs=0.05)
