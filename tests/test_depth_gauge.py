"""Depth gauge (DIN 18202) known answers, kernels against slow references, and the relation."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from wmds import ParameterError
from wmds.surface import class_roughness, depth_gauge, depth_gauge_relation

METHODS = ("chord", "straightedge")

# ---------------------------------------------------------------------------------------------
# slow references (plain numpy, different algorithms from the kernels)


def _chord_reference(z, m, step=1):
    out = []
    for i in range(0, z.size - m, step):
        w = z[i : i + m + 1]
        if not np.all(np.isfinite(w)):
            out.append(np.nan)
            continue
        line = np.linspace(w[0], w[-1], m + 1)
        out.append(max(0.0, float(np.max(line - w))))
    return np.array(out)


def _straightedge_reference(z, m, step=1):
    """Supporting line at the midpoint from all pairs: O(m^2) per window.

    The hull height H over the midpoint c = m/2 is the largest value at c of a segment between
    two samples p <= c <= q. The lines through (c, H) lying above every sample have slopes
    between max_q (z_q - H)/(q - c) and min_p (H - z_p)/(c - p); the straightedge takes the middle
    of that range (the hull edge itself when the range is a single slope).
    """
    out = []
    for i in range(0, z.size - m, step):
        w = z[i : i + m + 1]
        if not np.all(np.isfinite(w)):
            out.append(np.nan)
            continue
        j = np.arange(m + 1, dtype=float)
        c = m / 2
        left = j <= c
        right = j >= c
        p, q = np.meshgrid(j[left], j[right], indexing="ij")
        zp, zq = np.meshgrid(w[left], w[right], indexing="ij")
        with np.errstate(invalid="ignore", divide="ignore"):
            val = np.where(q > p, zp + (zq - zp) * (c - p) / (q - p), zp)
        h = float(np.max(val))
        sl = j < c
        sr = j > c
        s_hi = float(np.min((h - w[sl]) / (c - j[sl])))
        s_lo = float(np.max((w[sr] - h) / (j[sr] - c)))
        s = 0.5 * (s_lo + s_hi)
        out.append(max(0.0, float(np.max(h + s * (j - c) - w))))
    return np.array(out)


# ---------------------------------------------------------------------------------------------
# known answers


@pytest.mark.parametrize("method", METHODS)
def test_flat_and_tilted_planes_give_zero(method):
    x = np.arange(2000) * 0.01
    for z in (np.zeros_like(x), 0.2 - 0.03 * x):
        res = depth_gauge(z, 0.01, method=method)
        assert res.max_m == pytest.approx(0.0, abs=1e-15)
        assert res.windows == 2000 - 400
        assert res.method == method


@pytest.mark.parametrize("method", METHODS)
def test_bowl_gives_c_l2_over_4_everywhere(method):
    # convex z = c x^2: the chord and the hull line coincide; the largest gap is at the middle,
    # c (L/2)^2, whatever the window position (m even puts a sample on the middle)
    c, dx, length = 0.002, 0.01, 4.0
    x = np.arange(3000) * dx
    res = depth_gauge(c * (x - 12.0) ** 2, dx, length_m=length, method=method)
    assert np.allclose(res.depths_m, c * length**2 / 4, rtol=1e-9)
    assert res.mean_m == pytest.approx(c * length**2 / 4, rel=1e-9)


def test_dome_zero_below_chord_tangent_for_straightedge():
    # concave z = -c x^2: the profile is above every chord; a straightedge balances on the crest
    # at the middle (the tangent there), touching there, with gap c (L/2)^2 at both ends
    c, dx, length = 0.002, 0.01, 4.0
    x = np.arange(3000) * dx
    z = -c * (x - 12.0) ** 2
    chord = depth_gauge(z, dx, length_m=length, method="chord")
    edge = depth_gauge(z, dx, length_m=length, method="straightedge")
    assert chord.max_m == pytest.approx(0.0, abs=1e-15)
    assert np.allclose(edge.depths_m, c * length**2 / 4, rtol=1e-9)


def test_sine_of_wavelength_l_chord():
    # with wavelength L the two measuring points are at equal height z(x0), every window holds
    # the trough -A: depth = z(x0) + A, mean A over whole periods of x0, maximum 2A
    amp, dx, length = 0.003, 0.01, 4.0
    m = 400
    n = m + 3 * m  # window starts cover exactly 3 periods
    x = np.arange(n) * dx
    res = depth_gauge(amp * np.sin(2 * math.pi * x / length), dx, length_m=length)
    assert res.windows == 3 * m
    assert res.mean_m == pytest.approx(amp, rel=1e-9)
    assert res.max_m == pytest.approx(2 * amp, rel=1e-9)


def test_rectangular_dip_window_counts():
    # flat floor with a dip of depth d over q samples, window m samples; counted by hand:
    # chord: depth d where both ends are outside the dip and the window holds it (m - q windows);
    # an end inside the dip tilts the chord: depths d k / m, k = 0 .. q-1, on either side.
    # straightedge (q < m/2): it rests on the flat part, so every window touching the dip
    # (m + q of them) reads d.
    d, dx = 0.005, 0.01
    m, q, p, n = 400, 50, 1000, 2500
    z = np.zeros(n)
    z[p : p + q] = -d
    chord = depth_gauge(z, dx, length_m=m * dx)
    full = np.isclose(chord.depths_m, d, rtol=1e-12)
    assert np.count_nonzero(full) == m - q
    assert chord.max_m == pytest.approx(d)
    assert chord.mean_m == pytest.approx((d * (m - q) + d * q * (q - 1) / m) / (n - m), rel=1e-12)
    edge = depth_gauge(z, dx, length_m=m * dx, method="straightedge")
    assert np.count_nonzero(np.isclose(edge.depths_m, d, rtol=1e-12)) == m + q
    assert np.count_nonzero(edge.depths_m == 0.0) == (n - m) - (m + q)


@pytest.mark.parametrize("method", METHODS)
def test_windows_with_gaps_are_skipped(method):
    rng = np.random.default_rng(0)
    z = np.cumsum(rng.normal(0, 1e-4, 3000))
    z[1500] = np.nan
    res = depth_gauge(z, 0.01, method=method)
    m = 400
    assert res.windows == (3000 - m) - (m + 1)  # every window holding sample 1500
    assert np.count_nonzero(np.isnan(res.depths_m)) == m + 1
    assert np.isfinite(res.mean_m)
    with pytest.raises(ParameterError, match="gap"):
        depth_gauge(np.where(np.arange(3000) % 300 == 0, np.nan, z), 0.01, method=method)


def test_summary_statistics_and_dict():
    rng = np.random.default_rng(1)
    z = np.cumsum(rng.normal(0, 1e-4, 5000))
    res = depth_gauge(z, 0.01, length_m=4.0)
    v = res.depths_m
    assert res.mean_m == pytest.approx(v.mean())
    assert res.max_m == pytest.approx(v.max())
    assert res.p95_m == pytest.approx(np.percentile(v, 95))
    d = res.to_dict()
    assert set(d) == {"depth_gauge_mean_m", "depth_gauge_max_m", "depth_gauge_p95_m", "method", "length_m", "windows"}
    json.dumps(d)
    # the gauge length is rounded to whole samples and reported as used
    assert depth_gauge(z, 0.03, length_m=4.0).length_m == pytest.approx(133 * 0.03)


# ---------------------------------------------------------------------------------------------
# kernels against the references


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("m", [20, 21, 2, 3])
def test_kernels_match_slow_references(method, m):
    rng = np.random.default_rng(m)
    ref = _chord_reference if method == "chord" else _straightedge_reference
    profiles = [
        np.cumsum(rng.normal(0, 1e-3, 600)),  # random walk
        np.round(np.cumsum(rng.normal(0, 1, 600))) * 1e-3,  # quantised: ties and collinear points
        rng.normal(0, 1e-3, 600),  # white
    ]
    profiles[0][300] = np.nan
    for z in profiles:
        got = depth_gauge(z, 0.01, length_m=m * 0.01, method=method).depths_m
        want = ref(z, m)
        assert got.shape == want.shape
        assert np.array_equal(np.isnan(got), np.isnan(want))
        ok = np.isfinite(want)
        assert np.allclose(got[ok], want[ok], rtol=1e-10, atol=1e-15)
        stepped = depth_gauge(z, 0.01, length_m=m * 0.01, method=method, step=7).depths_m
        assert np.allclose(stepped, got[::7], equal_nan=True, rtol=0, atol=0)


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"method": "ruler"}, "'chord' or 'straightedge'"),
        ({"step": 0}, "step"),
        ({"length_m": 100.0}, "not longer than the gauge length"),
        ({"length_m": 0.005}, "at least 2"),
    ],
)
def test_depth_gauge_bad_arguments(kwargs, fragment):
    with pytest.raises(ParameterError) as info:
        depth_gauge(np.zeros(1000), 0.01, **kwargs)
    assert fragment in str(info.value)


# ---------------------------------------------------------------------------------------------
# Monte-Carlo relation


def test_relation_chord_matches_brownian_bridge_theory():
    # For w = 2, E[(z(x+s) - z(x))^2] = 2 int Phi0 Omega^-2 (1 - cos Omega s) dOmega = pi Phi0 s:
    # the profile is a Brownian motion of variance rate pi Phi0 and the deviation from a chord is
    # a Brownian bridge, whose expected maximum over [0, L] is sqrt(pi/8) sqrt(pi Phi0 L).
    # Sampling at dx lowers the expected maximum by about 0.5826 sqrt(pi Phi0 dx) (Asmussen,
    # Glynn and Pitman 1995). What this leaves out (band limit at Nyquist, wavelengths above
    # omega_min) is of the order of 1 %; allow 3 % plus the Monte-Carlo half-width.
    rel = depth_gauge_relation()
    length, dx = rel.length_m, rel.dx_m
    theory = math.sqrt(math.pi / 8) * math.sqrt(math.pi * length) - 0.5826 * math.sqrt(math.pi * dx)
    half = 0.5 * (rel.coefficient_ci95[1] - rel.coefficient_ci95[0])
    assert half < 0.02 * rel.coefficient
    assert rel.coefficient == pytest.approx(theory, abs=0.03 * theory + half)
    assert rel.exponent == 0.5 and rel.exponent_ci95 == (0.5, 0.5)


@pytest.mark.parametrize("method", METHODS)
def test_relation_fitted_exponent_agrees_with_one_half(method):
    rel = depth_gauge_relation(method=method, samples=50)
    lo, hi = rel.fitted_exponent_ci95
    assert lo < 0.5 < hi
    assert hi - lo < 0.02
    assert rel.samples == 50 and rel.method == method
    d = rel.to_dict()
    for key in ("coefficient", "exponent", "coefficient_ci95", "exponent_ci95", "length_m", "dx_m", "method", "samples"):
        assert key in d
    json.dumps(d)
    fitted = depth_gauge_relation(method=method, samples=50, fit_exponent=True)
    assert fitted.exponent == pytest.approx(rel.fitted_exponent)
    # both forms predict the same depth in the middle of the fitted range (class C mean)
    phi_c = class_roughness("C")
    assert fitted.depth_gauge(phi_c) == pytest.approx(rel.depth_gauge(phi_c), rel=0.02)


def test_relation_inverse_round_trip_and_scaling():
    rel = depth_gauge_relation()
    phi = np.array([class_roughness(c) for c in "ABCDE"])
    d = rel.depth_gauge(phi)
    assert np.allclose(rel.roughness(d), phi, rtol=1e-12)
    assert rel.roughness(rel.depth_gauge(2e-6)) == pytest.approx(2e-6, rel=1e-12)
    # class means a factor 4 apart in roughness are a factor 2 apart in depth gauge
    assert np.allclose(d[1:] / d[:-1], 2.0, rtol=1e-12)
    with pytest.raises(ParameterError):
        rel.roughness(-1e-3)


def test_relation_insensitive_to_the_longest_wavelength():
    # a wave of length lambda >> L bends by about A (2 pi / lambda)^2 L^2 / 8 within one window;
    # the variance of the chord deviation from waves longer than lambda_c is a fraction
    # u^3 / (6 pi), u = pi L / lambda_c, of the total: 2e-4 at 20 L, 2e-3 at 10 L
    base = depth_gauge_relation(samples=40)
    short = depth_gauge_relation(samples=40, omega_min=2 * math.pi / (10 * 4.0))
    assert short.coefficient == pytest.approx(base.coefficient, rel=0.01)


def test_relation_bad_arguments():
    with pytest.raises(ParameterError):
        depth_gauge_relation(samples=2)
    with pytest.raises(ParameterError):
        depth_gauge_relation(profile_length_m=100.0, omega_min=0.01)
    with pytest.raises(ParameterError):
        depth_gauge_relation(method="ruler")
