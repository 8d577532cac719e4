"""Numba kernels of the tiled 2-D surface field (see ``_tiled.py`` for the method).

Each kernel works on plain arrays. ``accumulate_layer`` adds one layer's contribution (heights
and, optionally, slopes) at arbitrary points: four overlapping periodic tiles per point,
blended with variance-preserving windows, each tile evaluated as a periodic cubic B-spline.
Tests compare it with a slow pure-Python reference (tests/test_surface_field.py).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

_HALF_PI = 0.5 * math.pi


@njit(cache=True, inline="always")
def _window_angle(t):
    """Blend angle theta(t) = pi/2 * S(t), S the quintic smoothstep, and dtheta/dt; t in [0, 1]."""
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    t2 = t * t
    s = t2 * t * (10.0 + t * (-15.0 + 6.0 * t))
    ds = 30.0 * t2 * (1.0 - t) * (1.0 - t)
    return _HALF_PI * s, _HALF_PI * ds


@njit(cache=True, inline="always")
def _bspline_weights(f):
    """Cubic B-spline weights of nodes i-1, i, i+1, i+2 at fraction f in [0, 1) after node i."""
    g = 1.0 - f
    f2 = f * f
    f3 = f2 * f
    b0 = g * g * g / 6.0
    b1 = (3.0 * f3 - 6.0 * f2 + 4.0) / 6.0
    b2 = (-3.0 * f3 + 3.0 * f2 + 3.0 * f + 1.0) / 6.0
    b3 = f3 / 6.0
    return b0, b1, b2, b3


@njit(cache=True, inline="always")
def _bspline_dweights(f):
    """Derivatives d/df of the cubic B-spline weights of ``_bspline_weights``."""
    g = 1.0 - f
    f2 = f * f
    return -0.5 * g * g, 1.5 * f2 - 2.0 * f, -1.5 * f2 + f + 0.5, 0.5 * f2


@njit(cache=True, parallel=True)
def accumulate_layer(px, py, cell, cell_ix, cell_iy, slots, pool, h, half, n, scale, with_slopes, z, zx, zy):
    """Add ``scale`` times one layer's blended field (and slopes) at the points into z, zx, zy.

    Parameters
    ----------
    px, py : float64[:], m
        Point coordinates.
    cell : int64[:]
        Index of each point's blend cell (into ``cell_ix``, ``cell_iy``, ``slots``).
    cell_ix, cell_iy : int64[:]
        Cell lattice indices: cell (i, j) covers [i*half, (i+1)*half) x [j*half, (j+1)*half).
    slots : int64[:, 4]
        Pool slots of the tiles with origins ((i-1)h', (j-1)h'), (i h', (j-1)h'),
        ((i-1)h', j h'), (i h', j h') (h' = half) in that order.
    pool : float64[:, n, n]
        Tile B-spline coefficients, ``pool[slot, iy, ix]``, periodic with period n.
    h : float, m
        Node spacing. half : float, m: half the tile period, ``(n // 2) * h``.
    n : int
        Nodes per tile axis (even).
    scale : float
        Factor applied to the contribution.
    with_slopes : bool
        Also accumulate dz/dx and dz/dy.
    z, zx, zy : float64[:]
        Accumulators (zx, zy untouched when ``with_slopes`` is False).
    """
    nh = n // 2
    inv_h = 1.0 / h
    inv_half = 1.0 / half
    for p in prange(px.shape[0]):
        c = cell[p]
        fx = px[p] - (cell_ix[c] - 1) * half  # coordinate in the tile starting one cell lower
        fy = py[p] - (cell_iy[c] - 1) * half
        thx, dthx = _window_angle(fx * inv_half - 1.0)
        thy, dthy = _window_angle(fy * inv_half - 1.0)
        # Tile "a" (lower origin) is in its falling half: cos; tile "b" in its rising half: sin.
        wxa = math.cos(thx)
        wxb = math.sin(thx)
        wya = math.cos(thy)
        wyb = math.sin(thy)
        ux = fx * inv_h
        uy = fy * inv_h
        ix0 = int(math.floor(ux))
        iy0 = int(math.floor(uy))
        frx = ux - ix0
        fry = uy - iy0
        bx0, bx1, bx2, bx3 = _bspline_weights(frx)
        by0, by1, by2, by3 = _bspline_weights(fry)
        dx0, dx1, dx2, dx3 = _bspline_dweights(frx)
        dy0, dy1, dy2, dy3 = _bspline_dweights(fry)
        acc = 0.0
        accx = 0.0
        accy = 0.0
        for b in range(2):  # tile row: 0 -> a (origin (iy-1) half), 1 -> b (origin iy half)
            wy = wya if b == 0 else wyb
            if with_slopes:
                dwy = (-wyb if b == 0 else wya) * dthy * inv_half
            else:
                dwy = 0.0
            ybase = iy0 - 1 - b * nh + 2 * n
            for a in range(2):
                wx = wxa if a == 0 else wxb
                tile = pool[slots[c, 2 * b + a]]
                xbase = ix0 - 1 - a * nh + 2 * n
                c0 = (xbase) % n
                c1 = (xbase + 1) % n
                c2 = (xbase + 2) % n
                c3 = (xbase + 3) % n
                s = 0.0
                sx = 0.0
                sy = 0.0
                for j in range(4):
                    row = (ybase + j) % n
                    v0 = tile[row, c0]
                    v1 = tile[row, c1]
                    v2 = tile[row, c2]
                    v3 = tile[row, c3]
                    r = bx0 * v0 + bx1 * v1 + bx2 * v2 + bx3 * v3
                    if j == 0:
                        byj = by0
                        dyj = dy0
                    elif j == 1:
                        byj = by1
                        dyj = dy1
                    elif j == 2:
                        byj = by2
                        dyj = dy2
                    else:
                        byj = by3
                        dyj = dy3
                    s += byj * r
                    if with_slopes:
                        rx = dx0 * v0 + dx1 * v1 + dx2 * v2 + dx3 * v3
                        sx += byj * rx
                        sy += dyj * r
                acc += wx * wy * s
                if with_slopes:
                    dwx = (-wxb if a == 0 else wxa) * dthx * inv_half
                    accx += dwx * wy * s + wx * wy * sx * inv_h
                    accy += wx * dwy * s + wx * wy * sy * inv_h
        z[p] += scale * acc
        if with_slopes:
            zx[p] += scale * accx
            zy[p] += scale * accy


# --------------------------------------------------------------------------------------------
# tile spectra: counter-based random numbers (SplitMix64 streams keyed by the tile)
# --------------------------------------------------------------------------------------------

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_TWO_M53 = 1.0 / 9007199254740992.0


@njit(cache=True, inline="always")
def _mix64(z):
    """SplitMix64 output function (a bijective 64-bit mixer)."""
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


@njit(cache=True)
def tile_key(seed, stream, layer, ix, iy):
    """64-bit stream key of tile (ix, iy) of ``layer``: a hash chain over its integer labels."""
    k = _mix64(np.uint64(seed) ^ _mix64(np.uint64(stream)))
    k = _mix64(k + _GOLDEN * np.uint64(layer + 1))
    k = _mix64(k ^ (np.uint64(ix) * _GOLDEN + np.uint64(0x632BE59BD9B4E019)))
    k = _mix64(k ^ (np.uint64(iy) * _M1 + np.uint64(0x8CB92BA72F3D8DD7)))
    return k


_TABLE_BITS = 10
_ANGLES = 2.0 * np.pi * np.arange(1 << _TABLE_BITS) / (1 << _TABLE_BITS)
_COS_TABLE = np.cos(_ANGLES)
_SIN_TABLE = np.sin(_ANGLES)
_LOW_MASK = np.uint64((1 << (53 - _TABLE_BITS)) - 1)


@njit(cache=True, inline="always")
def _bits53(key, i):
    """The i-th 53-bit integer of the SplitMix64 stream started at ``key``."""
    return _mix64(key + _GOLDEN * np.uint64(i + 1)) >> np.uint64(11)


@njit(cache=True, inline="always")
def _uniform(key, i):
    """The i-th double in [0, 1) of the SplitMix64 stream started at ``key``."""
    return _bits53(key, i) * _TWO_M53


@njit(cache=True, inline="always")
def _unit_phasor(bits):
    """(cos, sin) of 2 pi u, u = bits / 2^53: table of 1024 angles and a 5th-order remainder
    (|remainder| < 2 pi / 1024, truncation error < 1e-16)."""
    k = np.int64(bits >> np.uint64(53 - _TABLE_BITS))
    x = (2.0 * math.pi * _TWO_M53) * np.float64(bits & _LOW_MASK)
    x2 = x * x
    cx = 1.0 - x2 * (0.5 - x2 / 24.0)
    sx = x * (1.0 - x2 * (1.0 / 6.0 - x2 / 120.0))
    ck = _COS_TABLE[k]
    sk = _SIN_TABLE[k]
    return ck * cx - sk * sx, sk * cx + ck * sx


@njit(cache=True)
def fill_tile_spectra(keys, amp, idx, n, n_cols, rayleigh, out):
    """Random tile spectra ``out[b]`` (n, n_cols) for the stream keys ``keys[b]``.

    ``amp[m]`` is the amplitude of the independent coefficient at flat index ``idx[m]``;
    deterministic amplitudes get a uniform phase (one draw each), Rayleigh amplitudes a
    complex Gaussian of variance amp^2 (two draws, Box-Muller). Column 0 is then completed
    with the Hermitian partners (row n - ly gets conj of row ly) so that the inverse real FFT
    keeps every coefficient's power.
    """
    half_n = n // 2
    for b in range(keys.shape[0]):
        key = keys[b]
        flat = out[b].ravel()
        for m in range(idx.shape[0]):
            if rayleigh:
                u1 = 1.0 - _uniform(key, 2 * m)
                r = amp[m] * math.sqrt(-math.log(u1))  # |g| with E|g|^2 = amp^2
                c, s = _unit_phasor(_bits53(key, 2 * m + 1))
            else:
                r = amp[m]
                c, s = _unit_phasor(_bits53(key, m))
            flat[idx[m]] = complex(r * c, r * s)
        for ly in range(1, half_n):
            out[b, n - ly, 0] = out[b, ly, 0].conjugate()


@njit(cache=True, parallel=True)
def accumulate_layer_grid(xv, yv, col_start, cell_ix, row_start, cell_iy, slots, pool, h, half, n, scale, z):
    """Add ``scale`` times one layer's blended field on the grid ``xv`` x ``yv`` into ``z``.

    Same field as :func:`accumulate_layer`, evaluated block by block: grid columns
    ``col_start[k] .. col_start[k+1]-1`` lie in blend cell ``cell_ix[k]`` (rows likewise), and
    ``slots[ky, kx]`` are the pool slots of the four tiles of cell (kx, ky) in the order of
    :func:`accumulate_layer`. Within a block the B-spline is contracted along x once per
    node row, then along y per grid row (separable), which is cheaper than per point.
    ``z[i, j]`` is at ``(xv[j], yv[i])``; xv and yv increase.
    """
    nh = n // 2
    inv_h = 1.0 / h
    inv_half = 1.0 / half
    ncx = cell_ix.shape[0]
    ncy = cell_iy.shape[0]
    for kc in prange(ncx * ncy):
        ky = kc // ncx
        kx = kc - ky * ncx
        c0 = col_start[kx]
        nc = col_start[kx + 1] - c0
        r0 = row_start[ky]
        nr = row_start[ky + 1] - r0
        if nc <= 0 or nr <= 0:
            continue
        ox = (cell_ix[kx] - 1) * half
        oy = (cell_iy[ky] - 1) * half
        cols = np.empty((2, nc, 4), dtype=np.int64)
        bx = np.empty((nc, 4))
        wx = np.empty((2, nc))
        for j in range(nc):
            fx = xv[c0 + j] - ox
            th, _ = _window_angle(fx * inv_half - 1.0)
            wx[0, j] = math.cos(th)
            wx[1, j] = math.sin(th)
            u = fx * inv_h
            i0 = int(math.floor(u))
            b0, b1, b2, b3 = _bspline_weights(u - i0)
            bx[j, 0] = b0
            bx[j, 1] = b1
            bx[j, 2] = b2
            bx[j, 3] = b3
            for a in range(2):
                base = i0 - 1 - a * nh + 2 * n
                for q in range(4):
                    cols[a, j, q] = (base + q) % n
        iy0 = np.empty(nr, dtype=np.int64)
        by = np.empty((nr, 4))
        wy = np.empty((2, nr))
        for i in range(nr):
            fy = yv[r0 + i] - oy
            th, _ = _window_angle(fy * inv_half - 1.0)
            wy[0, i] = math.cos(th)
            wy[1, i] = math.sin(th)
            u = fy * inv_h
            i0 = int(math.floor(u))
            iy0[i] = i0
            b0, b1, b2, b3 = _bspline_weights(u - i0)
            by[i, 0] = b0
            by[i, 1] = b1
            by[i, 2] = b2
            by[i, 3] = b3
        lo = iy0[0] - 1
        m = iy0[nr - 1] + 2 - lo + 1
        needed = np.zeros(m, dtype=np.bool_)
        for i in range(nr):
            for q in range(4):
                needed[iy0[i] - 1 - lo + q] = True
        acc = np.zeros((nr, nc))
        t = np.empty((m, nc))
        for b in range(2):
            for a in range(2):
                tile = pool[slots[ky, kx, 2 * b + a]]
                for rr in range(m):
                    if not needed[rr]:
                        continue
                    row = (lo + rr - b * nh + 2 * n) % n
                    for j in range(nc):
                        t[rr, j] = (
                            bx[j, 0] * tile[row, cols[a, j, 0]]
                            + bx[j, 1] * tile[row, cols[a, j, 1]]
                            + bx[j, 2] * tile[row, cols[a, j, 2]]
                            + bx[j, 3] * tile[row, cols[a, j, 3]]
                        )
                for i in range(nr):
                    base = iy0[i] - 1 - lo
                    w_row = wy[b, i]
                    for j in range(nc):
                        s = (
                            by[i, 0] * t[base, j]
                            + by[i, 1] * t[base + 1, j]
                            + by[i, 2] * t[base + 2, j]
                            + by[i, 3] * t[base + 3, j]
                        )
                        acc[i, j] += w_row * wx[a, j] * s
        for i in range(nr):
            for j in range(nc):
                z[r0 + i, c0 + j] += scale * acc[i, j]
