"""Lazy 2-D surface field, direct FFT generator, .npz files and wheel tracks (01-surface.md).

Statistical tolerances come from Welch/chi-square arguments written next to each test; the
expected values are the isotropic theory (band-limited where the band edges matter), never
numbers taken from the implementation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, signal

from wmds import InputFileError, ParameterError
from wmds.surface import (
    SurfaceField,
    generate_surface_fft,
    load_surface_npz,
    save_surface_npz,
    track_coherence,
    wheel_track_heights,
)
from wmds.surface import _tiled as _field

PHI0 = 1e-6  # m^3, ISO 8608 class A mean
W_MIN = 2 * math.pi / 10.0  # test band: wavelengths 10 m ... 10 cm (7 layers)
W_MAX = 2 * math.pi / 0.1


@pytest.fixture(scope="module")
def field():
    return SurfaceField(PHI0, seed=3, omega_min=W_MIN, omega_max=W_MAX)


def phi_band(omega, kmin=W_MIN, kmax=W_MAX, phi0=PHI0):
    """One-sided PSD of a straight cut through the isotropic w=2 field band-limited in |k|.

    Abel projection of phi0/(4 k^3) over kmin <= k <= kmax:
    Phi = phi0/Omega^2 [sqrt(1 - Omega^2/kmax^2) - sqrt(1 - Omega^2/kmin^2)]  (2nd term only below kmin).
    """
    om = np.asarray(omega, dtype=float)
    upper = np.sqrt(np.clip(1.0 - (om / kmax) ** 2, 0.0, None))
    lower = np.sqrt(np.clip(1.0 - (om / kmin) ** 2, 0.0, None))
    with np.errstate(divide="ignore"):
        return phi0 / om**2 * (upper - lower)


def band_coherence(omega, distance, kmin=W_MIN, kmax=W_MAX):
    """Coherence of two parallel cuts of the band-limited isotropic field (quadrature)."""

    def part(om, b):
        ulo = math.sqrt(max(kmin**2 - om**2, 0.0))
        uhi = math.sqrt(kmax**2 - om**2)
        f = lambda u: math.cos(u * b) / (om**2 + u**2) ** 1.5  # noqa: E731
        return integrate.quad(f, ulo, uhi, limit=400)[0]

    return np.array([part(o, distance) / part(o, 0.0) for o in np.atleast_1d(omega)])


# --------------------------------------------------------------------------------------------
# slow pure-Python reference of the evaluation (tile lattice, windows, cubic B-spline)
# --------------------------------------------------------------------------------------------


def _beta3(t):
    t = abs(t)
    if t < 1.0:
        return 2.0 / 3.0 - t * t + 0.5 * t**3
    if t < 2.0:
        return (2.0 - t) ** 3 / 6.0
    return 0.0


def _dbeta3(t):
    s = math.copysign(1.0, t)
    t = abs(t)
    if t < 1.0:
        return s * (-2.0 * t + 1.5 * t * t)
    if t < 2.0:
        return s * (-0.5 * (2.0 - t) ** 2)
    return 0.0


def _win(u):
    """Window over one tile, u = local coordinate / period, and its derivative d/du."""
    smooth = lambda s: s**3 * (10 - 15 * s + 6 * s * s)  # noqa: E731
    dsmooth = lambda s: 30 * s * s * (1 - s) ** 2  # noqa: E731
    if u < 0.0 or u > 1.0:
        return 0.0, 0.0
    if u <= 0.5:
        th = 0.5 * math.pi * smooth(2 * u)
        return math.sin(th), math.cos(th) * 0.5 * math.pi * dsmooth(2 * u) * 2
    th = 0.5 * math.pi * smooth(2 * u - 1)
    return math.cos(th), -math.sin(th) * 0.5 * math.pi * dsmooth(2 * u - 1) * 2


def reference_sample(fld, x, y):
    z = zx = zy = 0.0
    for layer in fld._state.plan.layers:
        per, half, n, h = layer.period, layer.half, layer.n, layer.h
        for ix in range(math.floor(x / half) - 2, math.floor(x / half) + 1):
            for iy in range(math.floor(y / half) - 2, math.floor(y / half) + 1):
                lx, ly = x - ix * half, y - iy * half
                wx, dwx = _win(lx / per)
                wy, dwy = _win(ly / per)
                if wx == 0.0 or wy == 0.0:
                    continue
                coef = _field.make_tiles(layer, fld.seed, fld.amplitudes, [(ix, iy)])[0]
                s = sx = sy = 0.0
                for mx in range(math.floor(lx / h) - 2, math.floor(lx / h) + 3):
                    for my in range(math.floor(ly / h) - 2, math.floor(ly / h) + 3):
                        c = coef[my % n, mx % n]
                        tx, ty = lx / h - mx, ly / h - my
                        s += c * _beta3(tx) * _beta3(ty)
                        sx += c * _dbeta3(tx) * _beta3(ty) / h
                        sy += c * _beta3(tx) * _dbeta3(ty) / h
                z += wx * wy * s
                zx += dwx / per * wy * s + wx * wy * sx
                zy += wx * dwy / per * s + wx * wy * sy
    r = math.sqrt(fld.roughness_coefficient)
    return r * z, r * zx, r * zy


def test_kernel_matches_slow_reference(field):
    rng = np.random.default_rng(0)
    pts = np.column_stack([rng.uniform(-300, 300, 6), rng.uniform(-300, 300, 6)])
    pts = np.vstack([pts, [[0.0, 0.0], [-1e-9, 7.0]]])
    z, zx, zy = field.sample(pts[:, 0], pts[:, 1])
    for i, (x, y) in enumerate(pts):
        rz, rzx, rzy = reference_sample(field, x, y)
        assert z[i] == pytest.approx(rz, rel=1e-11, abs=1e-15)
        assert zx[i] == pytest.approx(rzx, rel=1e-10, abs=1e-13)
        assert zy[i] == pytest.approx(rzy, rel=1e-10, abs=1e-13)


def test_spline_tile_carries_the_exact_fourier_amplitudes(field):
    """The B-spline with compensated coefficients equals the band-limited Fourier series of the
    tile except for the spline images; their relative power at the top of a layer with
    oversampling 2 (theta = pi/2) is about sum_m (theta/(theta + 2 pi m))^8 < 3e-4 per axis,
    so the r.m.s. difference must stay below sqrt(2 * 3e-4) ~ 2.5 % of the r.m.s. height."""
    layer = field._state.plan.layers[3]
    n, h = layer.n, layer.h
    coef = _field.make_tiles(layer, 5, "deterministic", [(0, 0)])[0]
    c_hat = np.fft.fft2(coef) / n**2
    th = 2 * np.pi * np.fft.fftfreq(n)
    c_hat *= (np.sinc(th / (2 * np.pi)) ** 4)[:, None] * (np.sinc(th / (2 * np.pi)) ** 4)[None, :]
    ky, kx = np.nonzero(np.abs(c_hat) > 1e-14 * np.abs(c_hat).max())
    rng = np.random.default_rng(1)
    x = rng.uniform(0, n * h, 200)
    y = rng.uniform(0, n * h, 200)
    kxs = 2 * np.pi * np.fft.fftfreq(n, h)[kx]
    kys = 2 * np.pi * np.fft.fftfreq(n, h)[ky]
    exact = np.real(np.exp(1j * (np.outer(x, kxs) + np.outer(y, kys))) @ c_hat[ky, kx])
    spline = np.array(
        [
            sum(
                coef[my % n, mx % n] * _beta3(xi / h - mx) * _beta3(yi / h - my)
                for mx in range(math.floor(xi / h) - 1, math.floor(xi / h) + 3)
                for my in range(math.floor(yi / h) - 1, math.floor(yi / h) + 3)
            )
            for xi, yi in zip(x, y)
        ]
    )
    assert np.sqrt(np.mean((spline - exact) ** 2)) < 0.025 * np.sqrt(np.mean(exact**2))


# --------------------------------------------------------------------------------------------
# determinism, continuity, slopes, windows, scaling, cache
# --------------------------------------------------------------------------------------------


@pytest.mark.slow
def test_same_seed_same_heights_in_any_order_and_chunking():
    f1 = SurfaceField(PHI0, seed=11, omega_min=W_MIN, omega_max=W_MAX)
    rng = np.random.default_rng(2)
    x = np.concatenate([rng.uniform(-150, 150, 300), np.linspace(-20, 30, 2000)])
    y = np.concatenate([rng.uniform(-150, 150, 300), 3 * np.cos(np.linspace(0, 9, 2000))])
    z1 = f1.height(x, y)
    f2 = SurfaceField(PHI0, seed=11, omega_min=W_MIN, omega_max=W_MAX, cache_mb=1.0)
    order = rng.permutation(x.size)
    z2 = np.empty_like(z1)
    for part in np.array_split(order, 7):  # other order, other chunks, tiny cache
        z2[part] = f2.height(x[part], y[part])
    np.testing.assert_array_equal(z1, z2)
    z3 = SurfaceField(PHI0, seed=12, omega_min=W_MIN, omega_max=W_MAX).height(x, y)
    # 300 scattered points (~independent): |r| < 4 / sqrt(300) = 0.23 for independent fields
    assert abs(np.corrcoef(z1[:300], z3[:300])[0, 1]) < 0.23


def test_height_agrees_with_window_and_sample(field):
    xg = np.linspace(-3.0, 4.0, 71)
    yg = np.linspace(10.0, 12.5, 26)
    zw = field.window(xg, yg)
    assert zw.shape == (26, 71)
    X, Y = np.meshgrid(xg, yg)
    np.testing.assert_array_equal(field.height(X, Y), zw)
    np.testing.assert_array_equal(field.sample(X, Y)[0], zw)
    # coordinates not increasing: point-by-point path, same heights
    xr = xg[::-1].copy()
    np.testing.assert_array_equal(field.window(xr, yg), zw[:, ::-1])


def test_slopes_are_derivatives_of_heights(field):
    rng = np.random.default_rng(3)
    x = rng.uniform(-50, 50, 400)
    y = rng.uniform(-50, 50, 400)
    _, zx, zy = field.sample(x, y)
    d = 1e-5  # central differences: error ~ d^2 z''' / 6, about 1e-8 of the slope scale
    fx = (field.height(x + d, y) - field.height(x - d, y)) / (2 * d)
    fy = (field.height(x, y + d) - field.height(x, y - d)) / (2 * d)
    scale = np.sqrt(np.mean(zx**2 + zy**2))
    np.testing.assert_allclose(zx, fx, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(zy, fy, rtol=0, atol=1e-6 * scale)


def test_heights_and_slopes_continuous_across_tile_edges(field):
    """At every tile edge of every layer a tile's window reaches zero with zero slope, so z and
    its gradient are continuous: across a step of 2 eps the jump must be of order eps times
    the gradient (resp. the curvature). The bound for the slopes, 2 eps * 20 k_max * slope_rms,
    is far below the jump a sine window (w'(0) = pi/P != 0) would give at the top layer."""
    eps = 1e-7
    _, zx0, zy0 = field.sample(np.linspace(0, 100, 500), 3.3)
    slope_rms = np.sqrt(np.mean(zx0**2 + zy0**2))
    for layer in field._state.plan.layers:
        edges = layer.half * np.arange(-3, 4)
        y = np.full(edges.size, 0.37 * layer.half)
        zl, gxl, gyl = field.sample(edges - eps, y)
        zr, gxr, gyr = field.sample(edges + eps, y)
        assert np.all(np.abs(zr - zl) <= 2 * eps * 10 * slope_rms)
        assert np.all(np.abs(gxr - gxl) <= 2 * eps * 20 * W_MAX * slope_rms)
        assert np.all(np.abs(gyr - gyl) <= 2 * eps * 20 * W_MAX * slope_rms)
        zl, _, _ = field.sample(y, edges - eps)
        zr, _, _ = field.sample(y, edges + eps)
        assert np.all(np.abs(zr - zl) <= 2 * eps * 10 * slope_rms)


def test_scaled_multiplies_heights_by_sqrt_ratio(field):
    x = np.linspace(0, 30, 301)
    z = field.height(x, 1.0)
    g = field.scaled(16e-6)
    assert g.roughness_coefficient == 16e-6 and g.seed == field.seed
    np.testing.assert_allclose(g.height(x, 1.0), 4.0 * z, rtol=1e-12, atol=0)
    assert g.variance_m2 == pytest.approx(16 * field.variance_m2, rel=1e-12)


def test_pickle_keeps_parameters_and_heights(field):
    import pickle

    x = np.linspace(0, 5, 11)
    data = pickle.dumps(field)
    assert len(data) < 10_000  # parameters only, no tiles
    other = pickle.loads(data)
    assert other == field
    np.testing.assert_array_equal(other.height(x, 2.0), field.height(x, 2.0))


def test_cache_stays_bounded_and_results_do_not_depend_on_it():
    small = SurfaceField(PHI0, seed=5, omega_min=W_MIN, omega_max=W_MAX, cache_mb=2.0)
    big = SurfaceField(PHI0, seed=5, omega_min=W_MIN, omega_max=W_MAX)
    x = np.linspace(0, 400, 20000)
    y = 5 * np.sin(x / 30)
    np.testing.assert_array_equal(small.height(x, y), big.height(x, y))
    info = small.cache_info()
    per_layer_floor = sum(16 * 4 * lay["nodes_per_axis"] ** 2 for lay in small.layers())  # float32
    assert info["bytes"] <= 2.0 * 2**20 + per_layer_floor  # budget + at least 16 tiles per layer
    assert info["misses"] > info["tiles"]  # tiles were evicted and regenerated


def test_method_ensemble_spectrum_within_half_percent_of_theory():
    """Semi-analytic ensemble PSD of the method (tile lattices smoothed by the blend kernel)
    against the band-limited isotropic theory, inside [2 omega_min, omega_max / 2]: the
    documented design error of the default parameters is below 0.5 %."""
    f = SurfaceField(PHI0, seed=0)
    om = np.geomspace(2 * f.omega_min, f.omega_max / 2, 300)
    ratio = f.expected_cut_psd(om) / phi_band(om, f.omega_min, f.omega_max)
    assert np.max(np.abs(ratio - 1)) < 0.005
    b = 2.3
    err = f.expected_track_coherence(om, b) - band_coherence(om[::10], b, f.omega_min, f.omega_max).repeat(10)[: om.size]
    assert np.max(np.abs(err[::10])) < 0.005


# --------------------------------------------------------------------------------------------
# statistics of the lazy field: PSD of cuts, variance, coherence
# --------------------------------------------------------------------------------------------

DX = 0.02
LENGTH = 200.0
NPERSEG = 2048
N_CUTS = 12
SPACING = 15.0  # m between parallel cuts: coherence at omega_min ~ 1e-4, independent


def _cuts(field, direction):
    s = np.arange(0.0, LENGTH, DX)
    ux, uy = {"x": (1, 0), "y": (0, 1), "diagonal": (math.sqrt(0.5), math.sqrt(0.5))}[direction]
    vx, vy = -uy, ux  # normal, to offset parallel cuts
    return [field.height(1000 + i * SPACING * vx + ux * s, -700 + i * SPACING * vy + uy * s) for i in range(N_CUTS)]


@pytest.fixture(scope="module")
def cut_data(field):
    return {d: _cuts(field, d) for d in ("x", "y", "diagonal")}


@pytest.mark.slow
@pytest.mark.parametrize("direction", ["x", "y", "diagonal"])
def test_cut_psd_reproduces_phi_h(cut_data, direction):
    """Welch (Hann, 2048 points, 50 % overlap) over 12 cuts of 200 m: K = 12 * 8 = 96 segments,
    i.e. about 90 independent ones; a decade holds ~74 bins, ~50 independent (Hann noise
    bandwidth 1.5 bins), so the decade mean of Phi_est/Phi has sigma ~ 1/sqrt(90 * 50) = 1.5 %.
    Tolerance 4 sigma + 1 % (method error < 0.5 %, Welch smoothing bias corrected to second
    order: sigma_Omega^2 = (4/3) pi^2 / L_seg^2 for the Hann window)."""
    fs = 1.0 / DX
    psd = []
    for z in cut_data[direction]:
        fr, p = signal.welch(z, fs=fs, nperseg=NPERSEG, noverlap=NPERSEG // 2, window="hann", detrend=False)
        psd.append(p)
    om = 2 * np.pi * fr[1:]
    phi_est = np.mean(psd, axis=0)[1:] / (2 * np.pi)  # one-sided per Hz -> per rad/m
    theory = phi_band(om)
    seg = NPERSEG * DX
    var_w = (4.0 / 3.0) * np.pi**2 / seg**2
    d2 = np.gradient(np.gradient(theory, om), om)
    expected = theory + 0.5 * d2 * var_w  # Welch smoothing bias, second order
    tol = 4 / math.sqrt(90 * 50) + 0.01
    for lo, hi in [(2 * W_MIN, 20 * W_MIN), (20 * W_MIN, W_MAX / 2)]:
        sel = (om >= lo) & (om < hi)
        assert np.mean(phi_est[sel] / expected[sel]) == pytest.approx(1.0, abs=tol)
    # slope of log Phi over the interior, where the band limits change Phi by < 4 % (theory
    # slope there is -2.03): per-bin log scatter 1/sqrt(90) -> slope s.e. ~0.015; tolerance 0.08
    sel = (om >= 2 * W_MIN) & (om < W_MAX / 4)
    slope = np.polyfit(np.log(om[sel]), np.log(phi_est[sel]), 1)[0]
    slope_theory = np.polyfit(np.log(om[sel]), np.log(theory[sel]), 1)[0]
    assert slope == pytest.approx(slope_theory, abs=0.08)
    assert slope_theory == pytest.approx(-2.0, abs=0.05)


@pytest.mark.slow
def test_variance_matches_2d_band_integral(field, cut_data):
    """sigma^2 = 2 pi int S_2 k dk over the band = (pi/2) Phi0 (1/kmin - 1/kmax) for w = 2;
    a cut of length L estimates it with relative variance (2/L) 2 pi int S_1^2 dOmega / sigma^4
    (S_1 two-sided cut PSD); the 36 cuts are treated as 12 independent ones (conservative)."""
    sigma2 = math.pi / 2 * PHI0 * (1 / W_MIN - 1 / W_MAX)
    # the method's exact ensemble variance (sum of the lattice powers) is the band integral to
    # within its documented 0.5 % (cell quadrature at the sharp band edges, blend compensation)
    assert field.variance_m2 == pytest.approx(sigma2, rel=5e-3)
    om = np.linspace(1e-4, W_MAX, 200001)
    s1 = 0.5 * phi_band(om)
    int_s1_sq = 2 * np.trapezoid(s1**2, om)
    rel_sd = math.sqrt(2 / LENGTH * 2 * math.pi * int_s1_sq) / sigma2 / math.sqrt(N_CUTS)
    z = np.concatenate([np.concatenate(v) for v in cut_data.values()])
    assert np.mean(z**2) == pytest.approx(sigma2, rel=4 * rel_sd)
    # the 1-D band integral is smaller by ~pi/2: the cut also sees oblique wavevectors
    assert np.mean(z**2) > 1.3 * PHI0 * (1 / W_MIN - 1 / W_MAX)


@pytest.mark.slow
def test_coherence_of_parallel_tracks(field):
    """gamma = Re S_12 / sqrt(S_11 S_22) from 24 track pairs x 8 Welch segments; per bin the
    estimate scatters by ~ (1 - gamma^2) / sqrt(2 K) < 0.05, and a group of >= 10 bins averages
    that down to < 0.02: tolerance 0.06 absolute against the band-limited isotropic theory."""
    s = np.arange(0.0, LENGTH, DX)
    for b in (0.3, 1.0):
        s11 = s22 = s12 = 0.0
        for i in range(24):
            y0 = 2000 + SPACING * i
            z1 = field.height(s, y0)
            z2 = field.height(s, y0 + b)
            fr, a = signal.welch(z1, fs=1 / DX, nperseg=NPERSEG)
            _, c = signal.welch(z2, fs=1 / DX, nperseg=NPERSEG)
            _, x = signal.csd(z1, z2, fs=1 / DX, nperseg=NPERSEG)
            s11, s22, s12 = s11 + a, s22 + c, s12 + x.real
        om = 2 * np.pi * fr
        gamma = s12 / np.sqrt(s11 * s22)
        for lo, hi in [(1.5, 3.0), (3.0, 6.0), (6.0, 12.0), (12.0, 25.0)]:
            sel = (om >= lo) & (om < hi)
            ref = band_coherence(om[sel], b).mean()  # every bin: gamma varies fast
            assert gamma[sel].mean() == pytest.approx(ref, abs=0.06)
        # the band-limited theory is the isotropic closed form where the band edges are far
        om_mid = np.array([2.0, 5.0, 10.0])
        np.testing.assert_allclose(band_coherence(om_mid, b), track_coherence(om_mid, b), atol=0.02)


# --------------------------------------------------------------------------------------------
# direct FFT generator
# --------------------------------------------------------------------------------------------


def test_fft_generator_variance_and_psd():
    """Deterministic amplitudes: by Parseval the grid's mean square is the sum of the lattice
    powers, i.e. the integral of S_2 over the band (Gauss-Legendre cell quadrature: 0.5 %).
    Rows are x-cuts: their PSD averaged over 400 rows (about 40 m / 10 m = 4 independent
    stripes of ~100 correlated rows -> ~4 * 16 segments) is checked per decade to 15 %."""
    x, y, z = generate_surface_fft(40.0, 40.0, 0.02, PHI0, seed=1, omega_min=W_MIN, omega_max=W_MAX)
    assert z.shape == (y.size, x.size) == (2000, 2000)
    assert x[1] - x[0] == pytest.approx(0.02)
    sigma2 = math.pi / 2 * PHI0 * (1 / W_MIN - 1 / W_MAX)
    assert np.mean(z**2) == pytest.approx(sigma2, rel=0.005)
    fr, p = signal.welch(z[::5], fs=50.0, nperseg=1000, axis=1)
    om = 2 * np.pi * fr[1:]
    phi = p.mean(axis=0)[1:] / (2 * np.pi)
    sel = (om >= 2 * W_MIN) & (om < W_MAX / 2)
    assert np.mean(phi[sel] / phi_band(om[sel])) == pytest.approx(1.0, abs=0.15)


def test_fft_generator_arguments():
    with pytest.raises(ParameterError, match="Nyquist"):
        generate_surface_fft(1.0, 1.0, 0.05, PHI0, seed=0, omega_max=100.0)
    with pytest.raises(ParameterError):
        generate_surface_fft(-1.0, 1.0, 0.01, PHI0, seed=0)
    with pytest.raises(ParameterError):
        generate_surface_fft(1.0, 1.0, 0.01, PHI0, seed=-1)


# --------------------------------------------------------------------------------------------
# arguments, files
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(omega_min=2.0, omega_max=1.0),
        dict(omega_min=1.0, omega_max=1.0),
        dict(omega_min=0.0),
        dict(roughness_coefficient=-1e-6),
        dict(roughness_coefficient=float("nan")),
        dict(waviness=0.0),
        dict(waviness=2.5, plateau_alpha=0.01),
        dict(seed=-3),
        dict(seed=1.5),
        dict(amplitudes="uniform"),
        dict(oversampling=1.0),
        dict(cache_mb=0.0),
    ],
)
def test_bad_field_parameters_raise(kwargs):
    args = dict(seed=0) | kwargs
    with pytest.raises(ParameterError):
        SurfaceField(**args)


def test_non_finite_points_raise(field):
    with pytest.raises(ParameterError):
        field.height([0.0, np.nan], [0.0, 1.0])
    with pytest.raises(ParameterError):
        field.sample(np.inf, 0.0)
    with pytest.raises(ParameterError):
        field.window(np.array([0.0, 1.0]), np.array([np.nan]))
    with pytest.raises(ParameterError):
        field.height(np.zeros(3), np.zeros(4))


def test_rayleigh_amplitudes_and_plateau_have_the_theoretical_variance():
    # exact (not estimated) variance: lattice-cell quadrature of the 2-D integral
    f = SurfaceField(PHI0, seed=0, omega_min=W_MIN, omega_max=W_MAX, amplitudes="rayleigh", plateau_alpha=0.5)
    expected = math.pi / 2 * PHI0 * (1 / math.hypot(0.5, W_MIN) - 1 / math.hypot(0.5, W_MAX))
    assert f.variance_m2 == pytest.approx(expected, rel=5e-3)
    z = f.height(np.linspace(0, 100, 50), 0.0)
    assert np.all(np.isfinite(z)) and np.std(z) > 0


def test_npz_roundtrip_and_errors(tmp_path, field):
    x = np.linspace(0, 2, 21)
    y = np.linspace(5, 6, 11)
    z = field.window(x, y)
    path = tmp_path / "sub" / "floor.npz"
    save_surface_npz(path, x, y, z)
    assert sorted(p.name for p in path.parent.iterdir()) == ["floor.npz"]  # no temp left
    x2, y2, z2 = load_surface_npz(path)
    np.testing.assert_array_equal(x2, x)
    np.testing.assert_array_equal(y2, y)
    np.testing.assert_array_equal(z2, z)
    with pytest.raises(ParameterError):
        save_surface_npz(tmp_path / "bad.npz", x, y, z.T)
    np.savez(tmp_path / "nokey.npz", x_m=x, z_m=z)
    with pytest.raises(InputFileError, match="y_m"):
        load_surface_npz(tmp_path / "nokey.npz")
    np.savez(tmp_path / "shape.npz", x_m=x, y_m=y, z_m=z.T)
    with pytest.raises(InputFileError, match="shape"):
        load_surface_npz(tmp_path / "shape.npz")
    zn = z.copy()
    zn[3, 4] = np.nan
    np.savez(tmp_path / "nan.npz", x_m=x, y_m=y, z_m=zn)
    with pytest.raises(InputFileError, match="NaN"):
        load_surface_npz(tmp_path / "nan.npz")
    with pytest.raises(InputFileError, match="not found"):
        load_surface_npz(tmp_path / "missing.npz")
    (tmp_path / "junk.npz").write_text("not a zip")
    with pytest.raises(InputFileError):
        load_surface_npz(tmp_path / "junk.npz")


# --------------------------------------------------------------------------------------------
# wheel tracks
# --------------------------------------------------------------------------------------------

WHEELS = np.array([[1.328, 0.0], [-0.664, 1.15], [-0.664, -1.15]])  # triangle side 2.3 m


def test_rotation_in_place(field):
    t = np.linspace(0.0, 2.0, 2001)
    yaw_rate = 0.8
    psi = 0.3 + yaw_rate * t
    x0, y0 = 12.0, -4.0
    h, dh = wheel_track_heights(field, t, np.full_like(t, x0), np.full_like(t, y0), psi, WHEELS)
    assert h.shape == dh.shape == (t.size, 3)
    radius = np.hypot(WHEELS[:, 0], WHEELS[:, 1])
    phase = np.arctan2(WHEELS[:, 1], WHEELS[:, 0])
    cx = x0 + radius * np.cos(psi[:, None] + phase)
    cy = y0 + radius * np.sin(psi[:, None] + phase)
    np.testing.assert_allclose(h, field.height(cx, cy), rtol=0, atol=1e-15)
    # dh/dt = grad z . (yaw_rate e_z x r): velocity tangential, magnitude yaw_rate * radius
    _, zx, zy = field.sample(cx, cy)
    vx = -yaw_rate * radius * np.sin(psi[:, None] + phase)
    vy = yaw_rate * radius * np.cos(psi[:, None] + phase)
    scale = np.max(np.abs(dh))
    np.testing.assert_allclose(dh, zx * vx + zy * vy, rtol=0, atol=1e-6 * scale)  # np.gradient of psi
    # and the time derivative of h itself (central differences, dt = 1 ms)
    fd = np.gradient(h, t, axis=0)
    np.testing.assert_allclose(dh[5:-5], fd[5:-5], rtol=0, atol=5e-3 * scale)


def test_translation_with_explicit_velocities(field):
    t = np.linspace(0.0, 1.0, 501)
    v, heading = 5.0, 0.4
    x = -3.0 + v * math.cos(heading) * t
    y = 7.0 + v * math.sin(heading) * t
    psi = np.full_like(t, heading)
    h, dh = wheel_track_heights(field, t, x, y, psi, WHEELS)
    h2, dh2 = wheel_track_heights(
        field, t, x, y, psi, WHEELS, v_x_mps=np.full_like(t, v * math.cos(heading)),
        v_y_mps=np.full_like(t, v * math.sin(heading)), yaw_rate_radps=np.zeros_like(t),
    )
    np.testing.assert_array_equal(h, h2)
    np.testing.assert_allclose(dh, dh2, rtol=1e-9, atol=1e-12)  # linear motion: gradient is exact
    c, s = math.cos(heading), math.sin(heading)
    cx = x[:, None] + c * WHEELS[:, 0] - s * WHEELS[:, 1]
    cy = y[:, None] + s * WHEELS[:, 0] + c * WHEELS[:, 1]
    _, zx, zy = field.sample(cx, cy)
    np.testing.assert_allclose(h, field.height(cx, cy), rtol=0, atol=1e-15)  # rounding of p_i
    np.testing.assert_allclose(dh, v * (c * zx + s * zy), rtol=1e-9, atol=1e-15)


def test_contact_length_is_a_moving_average_along_the_track(field):
    t = np.linspace(0.0, 1.0, 1001)
    v = 2.0
    x = v * t
    y = np.full_like(t, 3.0)
    lc = 0.04
    h, dh = wheel_track_heights(field, t, x, y, np.zeros_like(t), [[0.0, 0.0]], contact_length_m=lc)
    n_c = math.ceil(lc / 0.005)
    offs = (np.arange(n_c) + 0.5) / n_c * lc - lc / 2
    expected = field.height(x[:, None] + offs, 3.0).mean(axis=1)
    np.testing.assert_allclose(h[:, 0], expected, rtol=0, atol=1e-15)
    fd = np.gradient(h[:, 0], t)
    np.testing.assert_allclose(dh[2:-2, 0], fd[2:-2], rtol=0, atol=5e-3 * np.max(np.abs(dh)))
    # a short average of a band-limited surface smooths: variance does not increase
    hp, _ = wheel_track_heights(field, t, x, y, np.zeros_like(t), [[0.0, 0.0]])
    assert np.var(np.diff(h[:, 0])) < np.var(np.diff(hp[:, 0]))


def test_contact_length_rotating_in_place_derivative(field):
    t = np.linspace(0.0, 1.0, 2001)
    psi = 1.1 * t
    h, dh = wheel_track_heights(
        field, t, np.zeros_like(t), np.zeros_like(t), psi, WHEELS[:1], contact_length_m=0.05
    )
    fd = np.gradient(h[:, 0], t)
    np.testing.assert_allclose(dh[3:-3, 0], fd[3:-3], rtol=0, atol=5e-3 * np.max(np.abs(dh)))


def test_wheel_track_arguments(field):
    t = np.linspace(0, 1, 11)
    z = np.zeros_like(t)
    with pytest.raises(ParameterError):
        wheel_track_heights(field, t, z, z, z, np.zeros((3, 3)))
    with pytest.raises(ParameterError):
        wheel_track_heights(field, t[::-1], z, z, z, WHEELS)
    with pytest.raises(ParameterError):
        wheel_track_heights(field, t, z[:5], z, z, WHEELS)
    bad = z.copy()
    bad[2] = np.nan
    with pytest.raises(ParameterError):
        wheel_track_heights(field, t, bad, z, z, WHEELS)
    with pytest.raises(ParameterError):
        wheel_track_heights(field, t, z, z, z, WHEELS, contact_length_m=-0.1)
