"""Lazily evaluated isotropic Gaussian surfaces of unbounded extent, and wheel-track sampling.

Method (details, derivations and measured errors in docs/surface-2d.md)
-----------------------------------------------------------------------
The band ``omega_min <= k <= omega_max`` of the isotropic 2-D spectrum ``S_2(k)``
(:func:`isotropic_psd_2d`) is split into layers by a smooth partition of unity in ``log k``
(weights ``W_j(k) >= 0``, ``sum_j W_j = 1`` on the band; outer band edges sharp). Layer j has
its own periodic tile: a square grid of ``n_j x n_j`` nodes whose spacing ``h_j`` puts the grid's
Nyquist wavenumber ``oversampling`` times above the layer's highest wavenumber and whose period
``P_j = n_j h_j`` is ``tile_wavelengths`` times the layer's longest wavelength. A tile holds the
coefficients of a periodic cubic B-spline; its Fourier coefficients are
``sqrt(p_l) e^{i phi_l} / (B(k_x h) B(k_y h))``, where ``p_l`` is the integral of
``W_j S_2`` over the lattice cell around wavevector ``k_l`` (Gauss-Legendre), multiplied by a
radial compensation factor that cancels, to second order, the spectral smoothing caused by
the tile blending (below), ``phi_l`` are uniform random phases (or complex Gaussian coefficients), and dividing by the
B-spline's Fourier transform ``B(theta) = sinc^4(theta/2)`` makes the continuous spline carry
exactly the wanted amplitude at every ``k_l`` (the only interpolation error is the spline's
images above ``(2 oversampling - 1)`` times the layer's top wavenumber).

Tiles of one layer sit on a lattice with origins ``(i P/2, j P/2)``; every point is covered by
four of them, blended with separable windows ``w(x) w(y)`` where
``w = sin(pi/2 S(2x/P))`` on ``[0, P/2]`` and ``cos(pi/2 S(2x/P - 1))`` on ``[P/2, P]``,
``S`` the quintic smoothstep; the squares of the two windows covering a point sum to 1, so
the variance is exact everywhere, and the field is twice continuously differentiable
(slopes are continuous across tile edges). Each tile's random numbers come from a SplitMix64
stream whose start is a hash of (seed, layer, i, j) only: any region, evaluated in any order,
in any chunks, gives the same heights. Tiles live in per-layer LRU pools whose total size is
bounded by ``cache_mb``. Heights at points: four tiles x 16 B-spline coefficients per layer
(numba kernel ``accumulate_layer``); rectangular windows: a separable block kernel.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
from collections import OrderedDict
from dataclasses import KW_ONLY, dataclass, field
from typing import Literal, Protocol

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike

from wmds._errors import InputFileError, ParameterError
from wmds._io import atomic_path
from wmds.surface import _field_kernels as _k
from wmds.surface._isotropic import _check_shape_parameters, isotropic_psd_2d

__all__ = [
    "SurfaceField",
    "generate_surface_fft",
    "load_surface_npz",
    "save_surface_npz",
    "wheel_track_heights",
]

DEFAULT_OMEGA_MIN_RAD_M = 2.0 * math.pi / 100.0
"""[chosen] Lowest wavenumber of generated surfaces: wavelength 100 m, rad/m."""
DEFAULT_OMEGA_MAX_RAD_M = 2.0 * math.pi / 0.02
"""[chosen] Highest wavenumber of generated surfaces: wavelength 2 cm, rad/m."""
DEFAULT_LAYER_RATIO = 2.0
"""[chosen] Wavenumber ratio spanned by one layer (one octave)."""
DEFAULT_TILE_WAVELENGTHS = 8.0
"""[chosen] Tile period / longest wavelength of the layer."""
DEFAULT_OVERSAMPLING = 2.0
"""[chosen] Grid Nyquist wavenumber / highest wavenumber of the layer."""
DEFAULT_TRANSITION = 0.5
"""[chosen] Fraction of a layer's log-width used for the smooth cross-over to the next layer."""
DEFAULT_CACHE_MB = 256.0
"""[chosen] Bound on the memory of the tile cache, MiB."""
DEFAULT_CONTACT_SPACING_M = 0.005
"""[chosen] Spacing of the sample points of the contact-length moving average, m."""

_STREAM = 0x2D5F  # spawn-key word reserved for the 2-D surface tiles
_CHUNK = 1 << 16  # points per evaluation chunk
_GRID_CHUNK = 1 << 20  # grid points per block of rows in window()
_GAUSS_NODES = 6  # Gauss-Legendre nodes per axis for the lattice-cell integrals
_MAX_COORD_M = 1e9
_TILE_DTYPE = np.float32  # tile coefficients (relative rounding 6e-8; sums are float64)
_TILE_BYTES = 4


# --------------------------------------------------------------------------------------------
# layer plan
# --------------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------------
# tile cache
# --------------------------------------------------------------------------------------------


def _zigzag(i: int) -> int:
    return 2 * i if i >= 0 else -2 * i - 1


class _LayerCache:
    """LRU pool of one layer's tiles: ``pool[slot]`` holds the tile with key (ix, iy).

    The pool is allocated at its full capacity on first use, with ``np.empty`` (pages become
    resident only as slots get used).
    """

    _BATCH = 128  # tiles generated per batch (bounds the temporaries)

    def __init__(self, n: int, capacity: int) -> None:
        self.n = n
        self.capacity = capacity
        self.pool = np.empty((0, n, n), dtype=_TILE_DTYPE)
        self.lru: OrderedDict[tuple[int, int], int] = OrderedDict()
        self.next_free = 0
        self.hits = 0
        self.misses = 0

    def slots(self, keys: list[tuple[int, int]], make) -> np.ndarray:
        """Slots of the tiles ``keys`` (at most ``capacity``), generating the missing ones."""
        out = np.empty(len(keys), dtype=np.int64)
        missing = []
        for i, key in enumerate(keys):
            slot = self.lru.get(key)
            if slot is None:
                missing.append(i)
            else:
                self.lru.move_to_end(key)
                out[i] = slot
        self.hits += len(keys) - len(missing)
        self.misses += len(missing)
        if missing and self.pool.shape[0] == 0:
            self.pool = np.empty((self.capacity, self.n, self.n), dtype=_TILE_DTYPE)
        for i in missing:
            if self.next_free < self.capacity:
                slot = self.next_free
                self.next_free += 1
            else:
                _, slot = self.lru.popitem(last=False)  # least recently used, not needed now
            self.lru[keys[i]] = slot
            out[i] = slot
        for a in range(0, len(missing), self._BATCH):
            sel = missing[a : a + self._BATCH]
            self.pool[out[sel]] = make([keys[i] for i in sel])
        return out

    @property
    def nbytes(self) -> int:
        """Bytes of the slots in use (the pool's resident part)."""
        return int(self.next_free * self.n * self.n * _TILE_BYTES)


def _runs(c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Values and start indices (plus the end) of the runs of a non-decreasing int array."""
    starts = np.flatnonzero(np.diff(c)) + 1
    starts = np.concatenate([[0], starts])
    return c[starts], np.concatenate([starts, [c.size]]).astype(np.int64)


def _unique_pairs(ix: np.ndarray, iy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unique (ix, iy) pairs and the inverse index (a dense look-up when the box is small)."""
    x0, y0 = int(ix.min()), int(iy.min())
    wx = int(ix.max()) - x0 + 1
    wy = int(iy.max()) - y0 + 1
    key = (iy - y0) * wx + (ix - x0)
    if wx * wy <= 4 * ix.size + 4096:
        present = np.zeros(wx * wy, dtype=bool)
        present[key] = True
        uk = np.flatnonzero(present)
        lut = np.empty(wx * wy, dtype=np.int64)
        lut[uk] = np.arange(uk.size)
        inv = lut[key]
    else:
        uk, inv = np.unique(key, return_inverse=True)
    return uk % wx + x0, uk // wx + y0, inv.astype(np.int64).ravel()


# --------------------------------------------------------------------------------------------
# the field
# --------------------------------------------------------------------------------------------


class _State:
    """Mutable internals of a SurfaceField (plan and tile caches), shared by scaled copies."""

    def __init__(self, plan: _Plan, cache_mb: float) -> None:
        self.plan = plan
        # Split the budget so that every layer holds tiles for the same length of track:
        # a track needs ~4 / P_j tiles of n_j^2 nodes per metre in layer j, i.e. ~ n_j / h_j.
        weights = np.array([layer.n / layer.h for layer in plan.layers])
        budgets = cache_mb * 2**20 * weights / weights.sum()
        self.caches = [
            _LayerCache(layer.n, max(16, int(b // (_TILE_BYTES * layer.n * layer.n))))
            for layer, b in zip(plan.layers, budgets)
        ]


@dataclass(frozen=True)
class SurfaceField:
    """Statistically exact, lazily evaluated isotropic Gaussian surface z(x, y) of any extent.

    Every straight cut has the 1-D one-sided PSD ``Phi_h(Omega) = Phi0 (Omega/Omega0)^-w``
    (or the plateau form) for ``omega_min <= Omega`` away from ``omega_max``; the 2-D spectrum
    is :func:`isotropic_psd_2d` restricted to ``omega_min <= k <= omega_max``. Heights are
    computed where asked (multi-scale tiled spectral synthesis, see the module docstring and
    docs/surface-2d.md) with memory bounded by ``cache_mb``; the same seed gives the same
    heights whatever the region, order or chunking of the queries. Coordinates are in the
    earth frame E, m (ISO 8855: x forward, y left, z up).

    Parameters
    ----------
    roughness_coefficient : float, m^3
        Phi_h(Omega0), Omega0 = 1 rad/m (ISO 8608 class A mean: 1e-6 m^3 = 1 cm^3).
    waviness : float
        w (2 for most floors).
    seed : int
        Non-negative integer that fixes the realisation (keyword only, required).
    omega_min, omega_max : float, rad/m
        Band of the surface; [chosen] defaults 2 pi / 100 m and 2 pi / 0.02 m.
    plateau_alpha : float or None, rad/m
        Corner of the plateau form (w = 2 only); None: pure power law.
    amplitudes : {"deterministic", "rayleigh"}
        Deterministic amplitudes with uniform random phases (default, as the 1-D generator), or
        complex Gaussian coefficients (Rayleigh amplitudes: an exactly Gaussian field).
    layer_ratio : float
        [chosen] 2: wavenumber ratio covered by one layer.
    tile_wavelengths : float
        [chosen] 8: tile period in units of the layer's longest wavelength.
    oversampling : float
        [chosen] 2: tile-grid Nyquist wavenumber / layer's highest wavenumber.
    transition : float
        [chosen] 0.5: fraction of a layer's log-width used for the smooth cross-over.
    cache_mb : float, MiB
        [chosen] 256: bound on the tile cache, split over the layers so that each holds the
        tiles of the same length of track; every layer keeps at least 16 tiles even if that
        exceeds the bound (a few MiB).

    Notes
    -----
    The object is immutable; its tile cache is internal state (not thread-safe: use one
    field per thread, or a process pool). ``scaled`` copies share the cache.
    """

    roughness_coefficient: float = 1e-6
    waviness: float = 2.0
    _: KW_ONLY
    seed: int
    omega_min: float = DEFAULT_OMEGA_MIN_RAD_M
    omega_max: float = DEFAULT_OMEGA_MAX_RAD_M
    plateau_alpha: float | None = None
    amplitudes: Literal["deterministic", "rayleigh"] = "deterministic"
    layer_ratio: float = DEFAULT_LAYER_RATIO
    tile_wavelengths: float = DEFAULT_TILE_WAVELENGTHS
    oversampling: float = DEFAULT_OVERSAMPLING
    transition: float = DEFAULT_TRANSITION
    cache_mb: float = DEFAULT_CACHE_MB
    _state: _State = field(init=False, repr=False, compare=False, default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        _check_shape_parameters(self.roughness_coefficient, self.waviness, self.plateau_alpha)
        if (
            isinstance(self.seed, bool)
            or not isinstance(self.seed, (int, np.integer))
            or not 0 <= self.seed < 2**63
        ):
            raise ParameterError(f"seed = {self.seed!r}: must be an integer in [0, 2**63).")
        _check_band(self.omega_min, self.omega_max)
        if self.amplitudes not in ("deterministic", "rayleigh"):
            raise ParameterError(
                f"amplitudes = {self.amplitudes!r}: use 'deterministic' or 'rayleigh'."
            )
        checks = [
            ("layer_ratio", self.layer_ratio, 1.2, 16.0),
            ("tile_wavelengths", self.tile_wavelengths, 2.0, 256.0),
            ("oversampling", self.oversampling, 1.25, 16.0),
            ("transition", self.transition, 0.0, 1.0),
            ("cache_mb", self.cache_mb, 1.0, 1e7),
        ]
        for name, value, lo, hi in checks:
            if not np.isfinite(value) or not lo <= value <= hi:
                raise ParameterError(f"{name} = {value!r}: must be within [{lo}, {hi}].")
        plan = _build_plan(
            float(self.omega_min),
            float(self.omega_max),
            float(self.waviness),
            None if self.plateau_alpha is None else float(self.plateau_alpha),
            float(self.layer_ratio),
            float(self.tile_wavelengths),
            float(self.oversampling),
            float(self.transition),
        )
        object.__setattr__(self, "_state", _State(plan, float(self.cache_mb)))

    def __reduce__(self):
        # pickle the parameters only (the tile cache is rebuilt on demand, heights are the same)
        params = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.init}
        return (_rebuild_field, (params,))

    # ---- derived quantities ------------------------------------------------------------------

    @property
    def variance_m2(self) -> float:
        """Height variance of the surface, m^2: integral of S_2 over the 2-D band.

        Note that this is larger than ``integral Phi_h dOmega`` over the same band (by pi/2
        for w = 2 when omega_max >> omega_min): a straight cut also sees the power of the
        wavevectors that cross it obliquely, i.e. its PSD does not vanish below omega_min.
        """
        return float(self.roughness_coefficient * self._state.plan.variance)

    def layers(self) -> list[dict[str, float]]:
        """Summary of the layers: band (rad/m), node spacing and tile period (m), nodes."""
        return [
            {
                "layer": layer.index,
                "k_lo_rad_m": layer.k_lo,
                "k_hi_rad_m": layer.k_hi,
                "node_spacing_m": layer.h,
                "tile_period_m": layer.period,
                "nodes_per_axis": layer.n,
                "variance_m2": layer.variance * self.roughness_coefficient,
            }
            for layer in self._state.plan.layers
        ]

    def cache_info(self) -> dict[str, int]:
        """Tiles held, bytes allocated by the pools, hits and misses (tile look-ups)."""
        caches = self._state.caches
        return {
            "tiles": sum(len(c.lru) for c in caches),
            "bytes": sum(c.nbytes for c in caches),
            "capacity_tiles": sum(c.capacity for c in caches),
            "hits": sum(c.hits for c in caches),
            "misses": sum(c.misses for c in caches),
        }

    def clear_cache(self) -> None:
        """Drop all cached tiles (heights stay the same: tiles are regenerated on demand)."""
        object.__setattr__(self, "_state", _State(self._state.plan, float(self.cache_mb)))

    def scaled(self, roughness_coefficient: float) -> SurfaceField:
        """The same realisation with another roughness coefficient (heights x sqrt(ratio)).

        Parameters
        ----------
        roughness_coefficient : float, m^3
            New Phi_h(Omega0).
        """
        new = dataclasses.replace(self, roughness_coefficient=roughness_coefficient)
        object.__setattr__(new, "_state", self._state)
        return new

    def expected_cut_psd(self, omega: ArrayLike) -> np.ndarray:
        """Ensemble one-sided PSD of a long straight cut along x (or y) of this method, m^3.

        Computed from the tile spectra and the blend-window kernel (spline images, relative
        power below 1e-3, neglected); compare with ``Phi_h`` to see the method's error.

        Parameters
        ----------
        omega : array_like, rad/m
            Spatial circular frequency along the cut.
        """
        return 2.0 * self._expected_cross(np.asarray(omega, dtype=float), 0.0)

    def expected_track_coherence(self, omega: ArrayLike, distance_m: float) -> np.ndarray:
        """Ensemble coherence function gamma (not squared) of two parallel x-cuts of this method.

        Parameters
        ----------
        omega : array_like, rad/m
            Spatial circular frequency along the tracks.
        distance_m : float, m
            Distance between the tracks.
        """
        om = np.asarray(omega, dtype=float)
        return self._expected_cross(om, float(distance_m)) / self._expected_cross(om, 0.0)

    def _expected_cross(self, omega: np.ndarray, distance: float) -> np.ndarray:
        out = np.zeros(omega.shape)
        flat = omega.ravel()
        acc = np.zeros(flat.size)
        for layer in self._state.plan.layers:
            n = layer.n
            dk = 2.0 * math.pi / layer.period
            ly = np.fft.fftfreq(n, 1.0 / n)
            weight = np.cos(ly * dk * distance)[:, None] if distance else 1.0
            marg = (layer.power * weight).sum(axis=0)  # over ly, for lx = 0..n/2
            rho_b = float(_rho(np.array(distance / layer.period)))
            if rho_b == 0.0:
                continue
            lx = np.arange(-(n // 2), n // 2 + 1)
            m_full = marg[np.abs(lx)]
            q = flat[:, None] * layer.period - 2.0 * math.pi * lx[None, :]
            acc += rho_b * layer.period * (_ktilde(q) * m_full[None, :]).sum(axis=1)
        out[...] = (acc * self.roughness_coefficient).reshape(omega.shape)
        return out

    # ---- evaluation --------------------------------------------------------------------------

    def height(self, x_m: ArrayLike, y_m: ArrayLike) -> np.ndarray:
        """Surface height z at points (x, y) of the earth frame, m.

        Parameters
        ----------
        x_m, y_m : array_like, m
            Coordinates (broadcast against each other; any shape).

        Returns
        -------
        ndarray, m
            z, of the broadcast shape.
        """
        x, y, shape = _points(x_m, y_m)
        z, _, _ = self._evaluate(x, y, with_slopes=False)
        return z.reshape(shape)

    def sample(self, x_m: ArrayLike, y_m: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Heights and slopes at points (x, y) of the earth frame.

        Returns
        -------
        z : ndarray, m
        dz_dx, dz_dy : ndarray, m/m
            Exact derivatives of the evaluated (twice continuously differentiable) surface.
        """
        x, y, shape = _points(x_m, y_m)
        z, zx, zy = self._evaluate(x, y, with_slopes=True)
        return z.reshape(shape), zx.reshape(shape), zy.reshape(shape)

    def window(self, x_m: ArrayLike, y_m: ArrayLike) -> np.ndarray:
        """Heights on the rectangular grid ``x_m`` x ``y_m``.

        Parameters
        ----------
        x_m : array_like (nx,), m
        y_m : array_like (ny,), m

        Returns
        -------
        ndarray (ny, nx), m
            ``z[i, j]`` is the height at ``(x_m[j], y_m[i])`` (the layout of
            :func:`save_surface_npz`).
        """
        xv = np.asarray(x_m, dtype=float)
        yv = np.asarray(y_m, dtype=float)
        if xv.ndim != 1 or yv.ndim != 1 or xv.size == 0 or yv.size == 0:
            raise ParameterError("window: x_m and y_m must be non-empty 1-D coordinate vectors.")
        _check_finite_coords(xv, yv)
        nx = xv.size
        out = np.zeros((yv.size, nx))
        if yv.size > 1 and np.any(np.diff(yv) <= 0.0) or nx > 1 and np.any(np.diff(xv) <= 0.0):
            # not a monotonic grid: evaluate point by point
            rows = max(1, _CHUNK // nx)
            for r0 in range(0, yv.size, rows):
                yb = yv[r0 : r0 + rows]
                z, _, _ = self._evaluate(np.tile(xv, yb.size), np.repeat(yb, nx), with_slopes=False)
                out[r0 : r0 + yb.size] = z.reshape(yb.size, nx)
            return out
        scale = math.sqrt(self.roughness_coefficient)
        if scale == 0.0:
            return out
        rows = max(1, _GRID_CHUNK // nx)
        for r0 in range(0, yv.size, rows):
            r1 = min(yv.size, r0 + rows)
            for layer, cache in zip(self._state.plan.layers, self._state.caches):
                self._accumulate_grid(layer, cache, xv, yv[r0:r1], scale, out[r0:r1])
        return out

    def _accumulate_grid(self, layer, cache, xv, yv, scale, out) -> None:
        cx = np.floor(xv / layer.half).astype(np.int64)
        cy = np.floor(yv / layer.half).astype(np.int64)
        ux, col_start = _runs(cx)
        uy, row_start = _runs(cy)
        tx = np.union1d(ux - 1, ux)
        ty = np.union1d(uy - 1, uy)
        if tx.size * ty.size > cache.capacity:
            if yv.size > 1:
                m = yv.size // 2
                self._accumulate_grid(layer, cache, xv, yv[:m], scale, out[:m])
                self._accumulate_grid(layer, cache, xv, yv[m:], scale, out[m:])
                return
            if xv.size > 1:
                m = xv.size // 2
                self._accumulate_grid(layer, cache, xv[:m], yv, scale, out[:, :m])
                self._accumulate_grid(layer, cache, xv[m:], yv, scale, out[:, m:])
                return
        keys = [(int(a), int(b)) for b in ty for a in tx]
        slot_of = cache.slots(keys, lambda ks: self._make_tiles(layer, ks)).reshape(ty.size, tx.size)
        ia = np.searchsorted(tx, ux - 1)
        ja = np.searchsorted(ty, uy - 1)
        slots = np.empty((uy.size, ux.size, 4), dtype=np.int64)
        slots[:, :, 0] = slot_of[ja[:, None], ia[None, :]]
        slots[:, :, 1] = slot_of[ja[:, None], ia[None, :] + 1]
        slots[:, :, 2] = slot_of[ja[:, None] + 1, ia[None, :]]
        slots[:, :, 3] = slot_of[ja[:, None] + 1, ia[None, :] + 1]
        _k.accumulate_layer_grid(
            xv, yv, col_start, ux, row_start, uy, slots, cache.pool, layer.h, layer.half, layer.n,
            scale, out,
        )

    def _evaluate(self, x: np.ndarray, y: np.ndarray, *, with_slopes: bool):
        z = np.zeros(x.size)
        zx = np.zeros(x.size if with_slopes else 1)
        zy = np.zeros(x.size if with_slopes else 1)
        scale = math.sqrt(self.roughness_coefficient)
        if x.size == 0 or scale == 0.0:
            return z, np.zeros(x.size), np.zeros(x.size)
        for a in range(0, x.size, _CHUNK):
            b = min(x.size, a + _CHUNK)
            for layer, cache in zip(self._state.plan.layers, self._state.caches):
                self._accumulate(
                    layer, cache, x[a:b], y[a:b], scale, with_slopes,
                    z[a:b], zx[a:b] if with_slopes else zx, zy[a:b] if with_slopes else zy,
                )
        if not with_slopes:
            return z, None, None
        return z, zx, zy

    def _accumulate(self, layer, cache, x, y, scale, with_slopes, z, zx, zy) -> None:
        cx = np.floor(x / layer.half).astype(np.int64)
        cy = np.floor(y / layer.half).astype(np.int64)
        ucx, ucy, inv = _unique_pairs(cx, cy)
        tx = np.stack([ucx - 1, ucx, ucx - 1, ucx], axis=1).ravel()
        ty = np.stack([ucy - 1, ucy - 1, ucy, ucy], axis=1).ravel()
        kx, ky, tinv = _unique_pairs(tx, ty)
        if kx.size > cache.capacity and x.size > 1:
            m = x.size // 2
            self._accumulate(layer, cache, x[:m], y[:m], scale, with_slopes, z[:m],
                             zx[:m] if with_slopes else zx, zy[:m] if with_slopes else zy)
            self._accumulate(layer, cache, x[m:], y[m:], scale, with_slopes, z[m:],
                             zx[m:] if with_slopes else zx, zy[m:] if with_slopes else zy)
            return
        keys = list(zip(kx.tolist(), ky.tolist()))
        slot_of_key = cache.slots(keys, lambda ks: self._make_tiles(layer, ks))
        slots = np.ascontiguousarray(slot_of_key[tinv].reshape(-1, 4))
        _k.accumulate_layer(
            x, y, inv, ucx, ucy, slots, cache.pool, layer.h, layer.half, layer.n,
            scale, with_slopes, z, zx, zy,
        )

    def _make_tiles(self, layer: _Layer, keys: list[tuple[int, int]]) -> np.ndarray:
        """B-spline coefficients of the tiles ``keys`` of ``layer`` at unit roughness."""
        return make_tiles(layer, int(self.seed), self.amplitudes, keys)


def _rebuild_field(params: dict) -> SurfaceField:
    return SurfaceField(**params)


def make_tiles(layer: _Layer, seed: int, amplitudes: str, keys: list[tuple[int, int]]) -> np.ndarray:
    """Tile coefficient arrays (len(keys), n, n) of one layer at unit roughness.

    Tile (ix, iy) of layer j draws its random numbers from a SplitMix64 stream whose start is
    a hash of (seed, stream word, j, ix, iy) only, so it is the same whenever and wherever it
    is generated (numpy's SeedSequence would cost more than the tile's FFT).
    """
    n = layer.n
    nb = len(keys)
    stream_keys = np.array(
        [_k.tile_key(seed, _STREAM, layer.index, _zigzag(ix), _zigzag(iy)) for ix, iy in keys],
        dtype=np.uint64,
    )
    spec = np.zeros((nb, n, layer.n_cols), dtype=np.complex64)  # single precision: 2x faster
    _k.fill_tile_spectra(
        stream_keys, layer.amp_flat, layer.idx_flat, n, layer.n_cols, amplitudes == "rayleigh", spec
    )
    # inverse FFT along y on the non-zero columns only, then complex-to-real along x
    # (irfft pads the missing columns lx = n_cols..n/2 with zeros)
    work = _workers()
    cols = scipy.fft.ifft(spec, axis=1, norm="forward", workers=work, overwrite_x=True)
    return scipy.fft.irfft(cols, n=n, axis=2, norm="forward", workers=work)


def _workers() -> int:
    return max(1, min(4, os.cpu_count() or 1))


def _check_band(omega_min: float, omega_max: float) -> None:
    if not (np.isfinite(omega_min) and np.isfinite(omega_max)) or omega_min <= 0.0:
        raise ParameterError(
            f"omega_min = {omega_min!r}, omega_max = {omega_max!r} rad/m: both must be finite and "
            "omega_min > 0."
        )
    if omega_min >= omega_max:
        raise ParameterError(
            f"omega_min = {omega_min!r} rad/m must be below omega_max = {omega_max!r} rad/m."
        )


def _check_finite_coords(*arrays: np.ndarray) -> None:
    for a in arrays:
        if not np.all(np.isfinite(a)):
            raise ParameterError("surface coordinates must be finite (found NaN or inf).")
        if a.size and np.max(np.abs(a)) > _MAX_COORD_M:
            raise ParameterError(f"surface coordinates must lie within +-{_MAX_COORD_M:g} m.")


def _points(x_m: ArrayLike, y_m: ArrayLike) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    try:
        xb, yb = np.broadcast_arrays(np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float))
    except ValueError:
        raise ParameterError(
            f"x_m and y_m do not broadcast: shapes {np.shape(x_m)} and {np.shape(y_m)}."
        ) from None
    x = np.ascontiguousarray(xb.ravel())
    y = np.ascontiguousarray(yb.ravel())
    _check_finite_coords(x, y)
    return x, y, xb.shape


# --------------------------------------------------------------------------------------------
# direct single-FFT generator (small areas, baseline)
# --------------------------------------------------------------------------------------------


def generate_surface_fft(
    size_x_m: float,
    size_y_m: float,
    dx_m: float,
    roughness_coefficient: float,
    waviness: float = 2.0,
    *,
    seed: int,
    omega_min: float = DEFAULT_OMEGA_MIN_RAD_M,
    omega_max: float | None = None,
    plateau_alpha: float | None = None,
    amplitudes: Literal["deterministic", "rayleigh"] = "deterministic",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Periodic isotropic surface on one grid by a single 2-D inverse FFT (small areas).

    The lattice powers are the integrals of :func:`isotropic_psd_2d` over each lattice cell
    inside ``omega_min <= k <= omega_max``; wavelengths longer than the area are not
    represented (the surface is periodic with the area's size). Whole-area memory grows with
    ``size_x * size_y / dx^2``; use :class:`SurfaceField` for large areas.

    Parameters
    ----------
    size_x_m, size_y_m : float, m
        Area (period) of the surface.
    dx_m : float, m
        Grid spacing (same in x and y).
    roughness_coefficient : float, m^3
        Phi_h(Omega0).
    waviness : float
        w.
    seed : int
        Non-negative integer (keyword only, required).
    omega_min : float, rad/m
        Lowest wavenumber, [chosen] default 2 pi / 100 m.
    omega_max : float or None, rad/m
        Highest wavenumber; default min(2 pi / 0.02 m, pi / dx_m) (the grid's Nyquist).
    plateau_alpha : float or None, rad/m
        Plateau corner (w = 2 only).
    amplitudes : {"deterministic", "rayleigh"}
        As in :class:`SurfaceField`.

    Returns
    -------
    x_m : ndarray (nx,), m
    y_m : ndarray (ny,), m
    z_m : ndarray (ny, nx), m
    """
    _check_shape_parameters(roughness_coefficient, waviness, plateau_alpha)
    for name, value in (("size_x_m", size_x_m), ("size_y_m", size_y_m), ("dx_m", dx_m)):
        if not np.isfinite(value) or value <= 0.0:
            raise ParameterError(f"{name} = {value!r} m: must be finite and > 0.")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ParameterError(f"seed = {seed!r}: must be a non-negative integer.")
    if amplitudes not in ("deterministic", "rayleigh"):
        raise ParameterError(f"amplitudes = {amplitudes!r}: use 'deterministic' or 'rayleigh'.")
    nyquist = math.pi / dx_m
    if omega_max is None:
        omega_max = min(DEFAULT_OMEGA_MAX_RAD_M, nyquist)
    _check_band(omega_min, omega_max)
    if omega_max > nyquist * (1.0 + 1e-12):
        raise ParameterError(
            f"omega_max = {omega_max:.6g} rad/m is above the grid's Nyquist wavenumber "
            f"pi/dx = {nyquist:.6g} rad/m; refine dx_m or lower omega_max."
        )
    nx = max(2, int(round(size_x_m / dx_m)))
    ny = max(2, int(round(size_y_m / dx_m)))
    nx += nx % 2
    ny += ny % 2
    dkx = 2.0 * math.pi / (nx * dx_m)
    dky = 2.0 * math.pi / (ny * dx_m)
    xg, wg = np.polynomial.legendre.leggauss(4)
    xg, wg = 0.5 * xg, 0.5 * wg
    ly = np.fft.fftfreq(ny, 1.0 / ny)
    lx = np.arange(nx // 2 + 1, dtype=float)
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(_STREAM + 1,))))
    spec = np.zeros((ny, nx // 2 + 1), dtype=np.complex128)
    # cell integrals, row block by row block to keep the temporaries small
    block = max(1, 2**20 // (lx.size * 16))
    for r0 in range(0, ny, block):
        lyb = ly[r0 : r0 + block]
        power = np.zeros((lyb.size, lx.size))
        for a in range(xg.size):
            kxa = (lx + xg[a]) * dkx
            for b in range(xg.size):
                kyb = (lyb + xg[b]) * dky
                kk = np.hypot(kxa[None, :], kyb[:, None])
                inside = (kk >= omega_min) & (kk <= omega_max)
                s2 = np.zeros_like(kk)
                s2[inside] = isotropic_psd_2d(
                    kk[inside], roughness_coefficient, waviness, plateau_alpha=plateau_alpha
                )
                power += wg[a] * wg[b] * s2
        power *= dkx * dky
        if amplitudes == "deterministic":
            coef = np.exp(2j * np.pi * rng.random(power.shape))
        else:
            g = rng.standard_normal((2,) + power.shape)
            coef = (g[0] + 1j * g[1]) * math.sqrt(0.5)
        spec[r0 : r0 + lyb.size] = np.sqrt(power) * coef
    spec[ny // 2, :] = 0.0
    spec[:, nx // 2] = 0.0
    spec[0, 0] = 0.0
    pos = np.arange(1, ny // 2)
    spec[ny - pos, 0] = np.conj(spec[pos, 0])
    z = scipy.fft.irfft2(spec, s=(ny, nx), norm="forward", workers=_workers())
    del spec
    return np.arange(nx) * dx_m, np.arange(ny) * dx_m, z


# --------------------------------------------------------------------------------------------
# files
# --------------------------------------------------------------------------------------------


def save_surface_npz(path: str | os.PathLike, x_m: ArrayLike, y_m: ArrayLike, z_m: ArrayLike) -> None:
    """Write a rectangular surface window to ``.npz`` atomically.

    Keys: ``x_m`` (nx,), ``y_m`` (ny,), ``z_m`` (ny, nx), all float64, m;
    ``z_m[i, j]`` is the height at ``(x_m[j], y_m[i])``.

    Raises
    ------
    ParameterError
        Wrong shapes, non-increasing or non-finite coordinates, non-finite heights.
    """
    x, y, z = _check_surface_arrays(x_m, y_m, z_m, ParameterError, "save_surface_npz")
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, x_m=x, y_m=y, z_m=z)


def load_surface_npz(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a surface window written by :func:`save_surface_npz`.

    Returns
    -------
    x_m : ndarray (nx,), m
    y_m : ndarray (ny,), m
    z_m : ndarray (ny, nx), m

    Raises
    ------
    InputFileError
        Missing file or keys, unreadable file, wrong shapes, NaNs or non-increasing axes.
    """
    p = os.fspath(path)
    if not os.path.exists(p):
        raise InputFileError(f"{p}: file not found; check the path.")
    try:
        with np.load(p, allow_pickle=False) as data:
            missing = [k for k in ("x_m", "y_m", "z_m") if k not in data.files]
            if missing:
                raise InputFileError(
                    f"{p}: missing key(s) {', '.join(missing)}; a surface file needs x_m (nx,), "
                    f"y_m (ny,) and z_m (ny, nx); found {', '.join(data.files) or 'none'}."
                )
            arrays = [np.asarray(data[k]) for k in ("x_m", "y_m", "z_m")]
    except InputFileError:
        raise
    except (OSError, ValueError, EOFError) as exc:
        raise InputFileError(f"{p}: cannot read as .npz ({exc}).") from None
    for name, a in zip(("x_m", "y_m", "z_m"), arrays):
        if not np.issubdtype(a.dtype, np.number):
            raise InputFileError(f"{p}: '{name}' holds {a.dtype} values; numbers (m) are needed.")
    return _check_surface_arrays(*arrays, InputFileError, p)


def _check_surface_arrays(x_m, y_m, z_m, error, source):
    x = np.asarray(x_m, dtype=float)
    y = np.asarray(y_m, dtype=float)
    z = np.asarray(z_m, dtype=float)
    if x.ndim != 1 or y.ndim != 1 or x.size < 2 or y.size < 2:
        raise error(
            f"{source}: x_m and y_m must be 1-D with at least 2 values (got shapes {x.shape}, {y.shape})."
        )
    if z.shape != (y.size, x.size):
        raise error(
            f"{source}: z_m has shape {z.shape}, expected (ny, nx) = ({y.size}, {x.size}) from y_m and x_m."
        )
    for name, a in (("x_m", x), ("y_m", y), ("z_m", z)):
        bad = np.count_nonzero(~np.isfinite(a))
        if bad:
            raise error(f"{source}: '{name}' has {bad} NaN or infinite value(s); fill or crop them.")
    for name, a in (("x_m", x), ("y_m", y)):
        if np.any(np.diff(a) <= 0.0):
            raise error(f"{source}: '{name}' must increase strictly.")
    return x, y, z


# --------------------------------------------------------------------------------------------
# wheel tracks
# --------------------------------------------------------------------------------------------


class _Sampler(Protocol):
    def sample(self, x_m: ArrayLike, y_m: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


def wheel_track_heights(
    field: _Sampler,
    t_s: ArrayLike,
    x_m: ArrayLike,
    y_m: ArrayLike,
    psi_rad: ArrayLike,
    wheel_positions_m: ArrayLike,
    *,
    contact_length_m: float = 0.0,
    contact_spacing_m: float = DEFAULT_CONTACT_SPACING_M,
    vx_m_s: ArrayLike | None = None,
    vy_m_s: ArrayLike | None = None,
    yaw_rate_rad_s: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Vertical excitation h_i(t) under each wheel and its time derivative.

    The contact point of wheel i is ``p_i = (x, y) + R(psi) r_i`` in the earth frame E, with
    ``r_i`` its position in the platform frame P (ISO 8855: x forward, y left, psi about z up,
    counter-clockwise positive). Its velocity is ``v_i = (vx, vy) + psi_dot e_z x R(psi) r_i``
    and ``dh_i/dt = grad z(p_i) . v_i``, which also covers rotation in place.

    Parameters
    ----------
    field : SurfaceField or any object with ``sample(x, y) -> (z, dz_dx, dz_dy)``
        The driving surface.
    t_s : array_like (n_t,), s
        Strictly increasing time.
    x_m, y_m : array_like (n_t,), m
        Platform reference point in E.
    psi_rad : array_like (n_t,), rad
        Platform yaw (may be wrapped; it is unwrapped for the yaw rate).
    wheel_positions_m : array_like (n_wheels, 2), m
        Contact points in the platform frame P.
    contact_length_m : float, m
        0 (default): point contact, as in the theses. > 0: moving average of the heights over
        this length along the direction of travel of each contact point (for sensitivity
        studies); when a contact point stands still the platform's x axis is used.
    contact_spacing_m : float, m
        [chosen] 0.005: spacing of the averaging points (at least two are used).
    vx_m_s, vy_m_s, yaw_rate_rad_s : array_like (n_t,), optional
        Velocities of the reference point in E (m/s) and yaw rate (rad/s); by default
        second-order finite differences of the pose over ``t_s``.

    Returns
    -------
    h : ndarray (n_t, n_wheels), m
        Heights under the wheels.
    dh_dt : ndarray (n_t, n_wheels), m/s
        Their time derivatives.

    Raises
    ------
    ParameterError
        Wrong shapes, non-finite values, non-increasing time, negative contact length.
    """
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ParameterError("t_s must be 1-D with at least two samples.")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0):
        raise ParameterError("t_s must be finite and strictly increasing.")
    pose = []
    for name, a in (("x_m", x_m), ("y_m", y_m), ("psi_rad", psi_rad)):
        arr = np.asarray(a, dtype=float)
        if arr.shape != t.shape:
            raise ParameterError(f"{name} has shape {arr.shape}; expected {t.shape} like t_s.")
        if not np.all(np.isfinite(arr)):
            raise ParameterError(f"{name} has NaN or infinite values.")
        pose.append(arr)
    px, py, psi = pose
    wheels = np.asarray(wheel_positions_m, dtype=float)
    if wheels.ndim != 2 or wheels.shape[1] != 2 or wheels.shape[0] < 1:
        raise ParameterError(
            f"wheel_positions_m has shape {wheels.shape}; expected (n_wheels, 2) in the platform frame."
        )
    if not np.all(np.isfinite(wheels)):
        raise ParameterError("wheel_positions_m has NaN or infinite values.")
    if not np.isfinite(contact_length_m) or contact_length_m < 0.0:
        raise ParameterError(f"contact_length_m = {contact_length_m!r}: must be finite and >= 0.")
    if not np.isfinite(contact_spacing_m) or contact_spacing_m <= 0.0:
        raise ParameterError(f"contact_spacing_m = {contact_spacing_m!r}: must be finite and > 0.")

    edge = 2 if t.size >= 3 else 1

    def rate(given: ArrayLike | None, name: str, signal: np.ndarray) -> np.ndarray:
        if given is None:  # second-order finite differences of the pose
            return np.gradient(signal, t, edge_order=edge)
        arr = np.asarray(given, dtype=float)
        if arr.shape != t.shape or not np.all(np.isfinite(arr)):
            raise ParameterError(f"{name} must be finite and shaped like t_s {t.shape}.")
        return arr

    vx = rate(vx_m_s, "vx_m_s", px)
    vy = rate(vy_m_s, "vy_m_s", py)
    r = rate(yaw_rate_rad_s, "yaw_rate_rad_s", np.unwrap(psi))

    c, s = np.cos(psi)[:, None], np.sin(psi)[:, None]
    rx = c * wheels[None, :, 0] - s * wheels[None, :, 1]  # R(psi) r_i in E, (n_t, n_w)
    ry = s * wheels[None, :, 0] + c * wheels[None, :, 1]
    cx = px[:, None] + rx
    cy = py[:, None] + ry
    vcx = vx[:, None] - r[:, None] * ry
    vcy = vy[:, None] + r[:, None] * rx
    if contact_length_m == 0.0:
        z, zx, zy = field.sample(cx, cy)
        return np.asarray(z), np.asarray(zx) * vcx + np.asarray(zy) * vcy

    # moving average along the direction of travel of each contact point
    speed = np.hypot(vcx, vcy)
    still = speed < 1e-9
    chi = np.where(still, np.broadcast_to(psi[:, None], speed.shape), np.arctan2(vcy, vcx))
    chi = np.unwrap(chi, axis=0)
    chi_dot = np.gradient(chi, t, axis=0, edge_order=edge)
    ex, ey = np.cos(chi), np.sin(chi)
    n_c = max(2, math.ceil(contact_length_m / contact_spacing_m))
    offs = (np.arange(n_c) + 0.5) / n_c * contact_length_m - 0.5 * contact_length_m  # (n_c,)
    sx = cx[..., None] + offs * ex[..., None]
    sy = cy[..., None] + offs * ey[..., None]
    z, zx, zy = field.sample(sx, sy)
    # velocity of each averaging point: v_i + s chi_dot e_z x e
    wx = vcx[..., None] - offs * chi_dot[..., None] * ey[..., None]
    wy = vcy[..., None] + offs * chi_dot[..., None] * ex[..., None]
    h = np.asarray(z).mean(axis=-1)
    dh = (np.asarray(zx) * wx + np.asarray(zy) * wy).mean(axis=-1)
    return h, dh
