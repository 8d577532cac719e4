"""The tiled 2-D random field: :class:`SurfaceField`, an isotropic Gaussian surface of unbounded
extent, evaluated lazily where it is asked for, with bounded memory.

This module holds the field, the generation of its tiles and the tile cache; the layer plan
(partition of the band, lattice powers, blend-window spectra) is in ``_tiled_plan.py``, the
numba kernels in ``_tiled_kernels.py``. The whole-area FFT generator is ``_fft2d.py``.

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
import math
import os
from collections import OrderedDict
from dataclasses import KW_ONLY, dataclass, field
from typing import Literal

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike

from wmds._errors import ParameterError
from wmds.surface import _tiled_kernels as _k
from wmds.surface._isotropic import _check_shape_parameters
from wmds.surface._tiled_plan import _build_plan, _ktilde, _Layer, _Plan, _rho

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

_STREAM = 0x2D5F  # spawn-key word reserved for the 2-D surface tiles
_CHUNK = 1 << 16  # points per evaluation chunk
_GRID_CHUNK = 1 << 20  # grid points per block of rows in window()
_MAX_COORD_M = 1e9
_TILE_DTYPE = np.float32  # tile coefficients (relative rounding 6e-8; sums are float64)
_TILE_BYTES = 4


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
        _check_amplitudes(self.amplitudes)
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


def _check_amplitudes(amplitudes: str) -> None:
    if amplitudes not in ("deterministic", "rayleigh"):
        raise ParameterError(f"amplitudes = {amplitudes!r}: use 'deterministic' or 'rayleigh'.")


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
