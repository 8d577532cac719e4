"""Whole-area 2-D surface generator: one periodic grid by a single inverse FFT (small areas).

:func:`generate_surface_fft` is the direct method and the baseline of the tiled field
(:class:`SurfaceField`, ``_tiled.py``): the same isotropic spectrum, band defaults and
cell-integrated lattice powers, but its memory grows with the area, and wavelengths longer
than the area are absent (the surface is periodic).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import scipy.fft

from wmds._errors import ParameterError
from wmds.surface._isotropic import _check_shape_parameters, isotropic_psd_2d
from wmds.surface._tiled import (
    DEFAULT_OMEGA_MAX_RAD_M,
    DEFAULT_OMEGA_MIN_RAD_M,
    _STREAM,
    _check_amplitudes,
    _check_band,
    _workers,
)

_FFT_STREAM = _STREAM + 1  # spawn-key word of this generator (the tiles use _STREAM)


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
    _check_amplitudes(amplitudes)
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
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(_FFT_STREAM,))))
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
