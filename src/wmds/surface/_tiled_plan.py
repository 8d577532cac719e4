"""Layer plan of the tiled surface field (:class:`SurfaceField` in ``_tiled.py``).

What each layer's periodic tile carries, computed once per set of field parameters (cached):

* the smooth partition of unity in ``log k`` that splits the band into layers
  (:func:`_layer_weight`);
* per layer the tile grid (nodes ``n``, spacing ``h``, period ``P = n h``), the lattice-cell
  powers of ``W_j S_2`` (Gauss-Legendre cell integrals), the compensation of the smoothing by
  the tile blending, and the amplitudes of the B-spline coefficients (:func:`_build_plan`);
* the blend window over one tile and its spectral kernel, from which the method's expected
  spectra are computed (:func:`_window`, :func:`_rho`, :func:`_ktilde`).

The method is described in the docstring of ``_tiled.py`` and in docs/surface-2d.md.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import scipy.fft

from wmds.surface._isotropic import isotropic_psd_2d

_GAUSS_NODES = 6  # Gauss-Legendre nodes per axis for the lattice-cell integrals


def _smooth_step(t: np.ndarray) -> np.ndarray:
    """C-infinity step from 0 (t <= 0) to 1 (t >= 1)."""
    t = np.asarray(t, dtype=float)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        a = np.where(t > 0.0, np.exp(-1.0 / np.where(t > 0.0, t, 1.0)), 0.0)
        b = np.where(t < 1.0, np.exp(-1.0 / np.where(t < 1.0, 1.0 - t, 1.0)), 0.0)
    return a / (a + b)


@dataclass(frozen=True)
class _Layer:
    index: int
    k_lo: float  # rad/m, lowest wavenumber with non-zero weight
    k_hi: float  # rad/m, highest wavenumber with non-zero weight
    n: int  # nodes per tile axis (even)
    h: float  # m, node spacing
    period: float  # m, tile period n*h
    half: float  # m, (n//2)*h
    power: np.ndarray  # (n, n//2+1) cell power p_l at unit roughness, m^2 (half plane, rfft layout)
    amp_flat: np.ndarray  # amplitudes of the independent coefficients (with spline compensation)
    idx_flat: np.ndarray  # their flat indices in the (n, n_cols) array
    n_cols: int  # columns lx = 0..n_cols-1 that can be non-zero
    col0_pos: np.ndarray  # rows ly in 1..n/2-1 of column 0 (mirrored onto n - ly)
    variance: float  # full-plane sum of p_l at unit roughness, m^2


@dataclass(frozen=True)
class _Plan:
    layers: tuple[_Layer, ...]
    variance: float


def _layer_weight(k: np.ndarray, j: int, u_edges: np.ndarray, delta: float) -> np.ndarray:
    """Partition weight W_j(k) (squared amplitude weight) of layer j; sum over j is the band."""
    u = np.log(np.where(k > 0.0, k, 1e-300))
    n_layers = u_edges.size - 1

    def rise(i: int) -> np.ndarray:  # G_i: 0 below boundary i, 1 above it
        if i == 0:
            return (u >= u_edges[0]).astype(float)
        if i == n_layers:
            return (u > u_edges[-1]).astype(float)
        if delta <= 0.0:
            return (u >= u_edges[i]).astype(float)
        return _smooth_step((u - u_edges[i] + delta) / (2.0 * delta))

    return rise(j) - rise(j + 1)


def _even_fast_len(n: int) -> int:
    m = max(8, int(n))
    while True:
        m = scipy.fft.next_fast_len(m, real=True)
        if m % 2 == 0:
            return m
        m += 1


def _bspline_ft(theta: np.ndarray) -> np.ndarray:
    """Fourier transform of the centred cubic B-spline (unit node spacing): sinc^4(theta/2)."""
    return np.sinc(theta / (2.0 * np.pi)) ** 4


@functools.lru_cache(maxsize=32)
def _build_plan(
    omega_min: float,
    omega_max: float,
    waviness: float,
    plateau_alpha: float | None,
    layer_ratio: float,
    tile_wavelengths: float,
    oversampling: float,
    transition: float,
    compensate: bool = True,
) -> _Plan:
    u0, u1 = math.log(omega_min), math.log(omega_max)
    n_layers = max(1, math.ceil((u1 - u0) / math.log(layer_ratio) - 1e-9))
    u_edges = np.linspace(u0, u1, n_layers + 1)
    du = (u1 - u0) / n_layers
    delta = 0.5 * transition * du if n_layers > 1 else 0.0
    xg, wg = np.polynomial.legendre.leggauss(_GAUSS_NODES)
    xg = 0.5 * xg  # nodes on [-1/2, 1/2]
    wg = 0.5 * wg
    geo = []
    for j in range(n_layers):
        k_lo = omega_min if j == 0 else math.exp(u_edges[j] - delta)
        k_hi = omega_max if j == n_layers - 1 else math.exp(u_edges[j + 1] + delta)
        h = math.pi / (oversampling * k_hi)
        n = _even_fast_len(math.ceil(tile_wavelengths * 2.0 * math.pi / k_lo / h))
        period = n * h
        dk = 2.0 * math.pi / period
        ly = np.fft.fftfreq(n, 1.0 / n)  # integers, fft order
        lx = np.arange(n // 2 + 1, dtype=float)
        # cell integrals of W_j S_2 by Gauss-Legendre in each cell (exact layer variance)
        kx = (lx[None, :, None, None] + xg[None, None, :, None]) * dk
        ky = (ly[:, None, None, None] + xg[None, None, None, :]) * dk
        kk = np.hypot(kx, ky)
        inside = (kk >= k_lo) & (kk <= k_hi)
        s2 = np.zeros_like(kk)
        s2[inside] = isotropic_psd_2d(kk[inside], 1.0, waviness, plateau_alpha=plateau_alpha)
        s2 *= _layer_weight(kk, j, u_edges, delta)
        power = np.einsum("yxab,a,b->yx", s2, wg, wg) * dk * dk
        power[n // 2, :] = 0.0  # Nyquist row and column carry nothing (k there >> k_hi)
        power[:, n // 2] = 0.0
        power[0, 0] = 0.0
        geo.append((k_lo, k_hi, n, h, period, power))

    if compensate and n_layers > 1:
        # Blending tiles smooths each layer's line spectrum with the window kernel K(kx)K(ky),
        # whose width scales with 1/P_j; where the partition hands over from one layer to the
        # next the smoothing changes and the sum ripples (about 2 % for the defaults). Divide
        # the lattice powers by the ratio expected/target along the k_x axis (twice: fixed point).
        n_edge = 4.0 / tile_wavelengths
        k_a = omega_min * (1.0 + n_edge)
        k_b = omega_max * (1.0 - n_edge * geo[-1][0] / geo[-1][1])
        kr = np.geomspace(k_a, k_b, 1024) if k_b > k_a else np.zeros(0)
        target = isotropic_psd_2d(kr, 1.0, waviness, plateau_alpha=plateau_alpha)
        for _ in range(2):
            expected = sum(_expected_axis_psd2(n, period, power, kr) for (_, _, n, _, period, power) in geo)
            ratio = target / expected
            new = []
            for k_lo, k_hi, n, h, period, power in geo:
                dk = 2.0 * math.pi / period
                kl = np.hypot(np.arange(n // 2 + 1)[None, :], np.fft.fftfreq(n, 1.0 / n)[:, None]) * dk
                corr = np.interp(np.log(np.maximum(kl, 1e-300)), np.log(kr), ratio, left=1.0, right=1.0)
                corr = np.where((kl < k_a) | (kl > k_b), 1.0, corr)
                new.append((k_lo, k_hi, n, h, period, power * corr))
            geo = new

    layers = []
    total = 0.0
    for j, (k_lo, k_hi, n, h, period, power) in enumerate(geo):
        dk = 2.0 * math.pi / period
        # full-plane variance: columns 1..n/2-1 appear twice (Hermitian partners), column 0 once
        variance = float(2.0 * power[:, 1:].sum() + power[:, 0].sum())
        total += variance
        theta_x = np.arange(n // 2 + 1) * dk * h
        theta_y = np.fft.fftfreq(n, 1.0 / n) * dk * h
        comp = _bspline_ft(theta_y)[:, None] * _bspline_ft(theta_x)[None, :]
        amp = np.sqrt(power) / comp
        n_cols = int(np.flatnonzero(amp.any(axis=0)).max(initial=0)) + 1
        amp = amp[:, :n_cols]  # the columns above the band are zero: pruned inverse FFT
        indep = amp > 0.0
        indep[n // 2 + 1 :, 0] = False  # column 0, negative ly: conjugates of positive ly
        idx = np.flatnonzero(indep.ravel())
        layers.append(
            _Layer(
                index=j,
                k_lo=k_lo,
                k_hi=k_hi,
                n=n,
                h=h,
                period=period,
                half=(n // 2) * h,
                power=power,
                amp_flat=amp.ravel()[idx].copy(),
                idx_flat=idx,
                n_cols=n_cols,
                col0_pos=np.arange(1, n // 2),
                variance=variance,
            )
        )
    return _Plan(layers=tuple(layers), variance=total)


def _expected_axis_psd2(n: int, period: float, power: np.ndarray, kr: np.ndarray) -> np.ndarray:
    """Ensemble 2-D PSD at (kr, 0) of one blended layer with lattice powers ``power``, m^4."""
    ly = np.fft.fftfreq(n, 1.0 / n)
    wy = period * _ktilde(2.0 * math.pi * ly)
    marg = (power * wy[:, None]).sum(axis=0)
    lx = np.arange(-(n // 2), n // 2 + 1)
    q = kr[:, None] * period - 2.0 * math.pi * lx[None, :]
    return period * (_ktilde(q) * marg[np.abs(lx)][None, :]).sum(axis=1)


# --------------------------------------------------------------------------------------------
# blend window and its spectral kernel (for the expected spectra of the method)
# --------------------------------------------------------------------------------------------


def _window(t: np.ndarray) -> np.ndarray:
    """Blend window over one tile, t = local coordinate / period in [0, 1]."""
    t = np.asarray(t, dtype=float)

    def smooth(s: np.ndarray) -> np.ndarray:
        s = np.clip(s, 0.0, 1.0)
        return s**3 * (10.0 + s * (-15.0 + 6.0 * s))

    first = np.sin(0.5 * np.pi * smooth(2.0 * t))
    second = np.cos(0.5 * np.pi * smooth(2.0 * t - 1.0))
    return np.where((t < 0.0) | (t > 1.0), 0.0, np.where(t <= 0.5, first, second))


@functools.lru_cache(maxsize=1)
def _window_tables() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """rho(s) (mean window overlap at lag s*P) and its cosine transform Ktilde(q)."""
    m = 4096
    t = (np.arange(2 * m) + 0.5) / m  # midpoints over [0, 2)
    w = _window(t)
    w[m:] = 0.0
    spec = np.fft.rfft(w, 4 * m)
    ac = np.fft.irfft(np.abs(spec) ** 2, 4 * m)[: m + 1]  # sum_t w(t) w(t+s)
    rho = 2.0 * ac / m
    rho /= rho[0]  # exactly 1 at lag 0 (sum of squared windows is 1)
    s = np.arange(m + 1) / m
    q = np.linspace(0.0, 2.0 * np.pi * 48.0, 48 * 64 + 1)
    wts = np.full(m + 1, 1.0 / m)
    wts[0] = wts[-1] = 0.5 / m
    ktab = (np.cos(np.outer(q, s)) * (rho * wts)[None, :]).sum(axis=1) / np.pi
    return s, rho, q, ktab


def _rho(s: np.ndarray) -> np.ndarray:
    ss, rho, _, _ = _window_tables()
    return np.interp(np.abs(s), ss, rho, right=0.0)


def _ktilde(q: np.ndarray) -> np.ndarray:
    _, _, qq, ktab = _window_tables()
    return np.interp(np.abs(q), qq, ktab, right=0.0)
