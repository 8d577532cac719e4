"""1-D profiles: random-phase generation, reading and writing ``x_m,z_m`` tables."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import InputFileError, ParameterError
from wmds._io import atomic_path, check_time_vector, read_table
from wmds.surface._iso8608 import _check_roughness, _check_waviness, roughness_psd

SeedLike = int | np.random.SeedSequence | np.random.Generator | None


def _positive(value: float, name: str, unit: str) -> float:
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ParameterError(f"{name} must be a finite number > 0 {unit}; got {value!r}.")
    return v


def profile_harmonics(
    length_m: float,
    dx_m: float,
    roughness_coefficient: float,
    waviness: float = 2.0,
    *,
    omega_min: float | None = None,
    omega_max: float | None = None,
    plateau_alpha: float | None = None,
) -> tuple[int, NDArray[np.float64], NDArray[np.float64]]:
    """Harmonic grid and PSD values used by :func:`generate_profile`.

    Returns
    -------
    n_samples : int
        Number of samples N = round(length_m / dx_m).
    omega : ndarray, rad/m
        Harmonics Omega_k = k dOmega, k = 0 ... N // 2, dOmega = 2 pi / (N dx).
    phi : ndarray, m^3
        Phi_h(Omega_k) inside [omega_min, omega_max], 0 outside (and at k = 0).
    """
    length = _positive(length_m, "length_m", "m")
    dx = _positive(dx_m, "dx_m", "m")
    phi0 = float(_check_roughness(roughness_coefficient))
    w = _check_waviness(waviness)
    n = int(round(length / dx))
    if n < 4:
        raise ParameterError(
            f"length_m / dx_m = {length / dx:.3g} samples; at least 4 are needed (choose a longer "
            "profile or a finer dx_m)."
        )
    d_omega = 2.0 * math.pi / (n * dx)
    nyquist = math.pi / dx
    lo = d_omega if omega_min is None else float(omega_min)
    hi = nyquist if omega_max is None else float(omega_max)
    if not (math.isfinite(lo) and lo > 0.0):
        raise ParameterError(f"omega_min must be > 0 rad/m; got {omega_min!r}.")
    if not math.isfinite(hi) or hi > nyquist * (1.0 + 1e-12):
        raise ParameterError(
            f"omega_max must be <= the Nyquist frequency pi/dx_m = {nyquist:.6g} rad/m; got {omega_max!r}."
        )
    if lo > hi:
        raise ParameterError(f"omega_min ({lo:.6g} rad/m) must not exceed omega_max ({hi:.6g} rad/m).")
    k = np.arange(n // 2 + 1)
    omega = k * d_omega
    # a relative tolerance keeps a limit given as an exact harmonic inside the band
    inside = (omega >= lo * (1.0 - 1e-9)) & (omega <= hi * (1.0 + 1e-9)) & (k > 0)
    if not np.any(inside):
        raise ParameterError(
            f"no harmonic of the profile lies in [{lo:.6g}, {hi:.6g}] rad/m (harmonic spacing "
            f"2 pi / length = {d_omega:.6g} rad/m); widen the band or lengthen the profile."
        )
    phi = np.zeros_like(omega)
    phi[inside] = roughness_psd(omega[inside], phi0, w, plateau_alpha=plateau_alpha)
    return n, omega, phi


def generate_profile(
    length_m: float,
    dx_m: float,
    roughness_coefficient: float,
    waviness: float = 2.0,
    *,
    seed: SeedLike,
    omega_min: float | None = None,
    omega_max: float | None = None,
    plateau_alpha: float | None = None,
    rayleigh: bool = False,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Generate a random profile with the ISO 8608 PSD by random-phase inverse FFT.

    The profile is the sum of harmonics
    ``z(x) = sum_k A_k cos(Omega_k x + phi_k)``, ``Omega_k = k dOmega``,
    ``dOmega = 2 pi / (N dx)``, with ``A_k = sqrt(2 Phi_h(Omega_k) dOmega)`` and phases
    ``phi_k`` uniform on [0, 2 pi), evaluated with one inverse real FFT. It is periodic with
    period ``N dx`` and has zero mean; its variance is exactly ``sum_k Phi_h(Omega_k) dOmega``
    (deterministic amplitudes). With an even N the Nyquist harmonic cannot carry a phase; it gets
    amplitude ``sqrt(Phi_h dOmega)`` and a random sign, so it carries exactly its share of variance.

    Parameters
    ----------
    length_m : float, m
        Profile length; N = round(length_m / dx_m) samples are returned.
    dx_m : float, m
        Sample spacing.
    roughness_coefficient : float, m^3
        Phi_h(Omega0), Omega0 = 1 rad/m.
    waviness : float
        w (default 2).
    seed : int, SeedSequence, Generator or None
        Seed for ``numpy.random.default_rng`` (required, so that runs are reproducible; None
        draws fresh entropy).
    omega_min, omega_max : float or None, rad/m
        Band of harmonics that get energy (inclusive). Defaults: the lowest harmonic
        2 pi / (N dx) and the Nyquist frequency pi / dx_m.
    plateau_alpha : float or None, rad/m
        Use the plateau form of :func:`roughness_psd` (w = 2 only).
    rayleigh : bool
        Draw amplitudes from a Rayleigh distribution with mean square ``2 Phi_h dOmega``
        (a Gaussian process) instead of the deterministic amplitudes.

    Returns
    -------
    x_m : ndarray, m
        ``arange(N) * dx_m``.
    z_m : ndarray, m
        Profile height.
    """
    n, omega, phi = profile_harmonics(
        length_m,
        dx_m,
        roughness_coefficient,
        waviness,
        omega_min=omega_min,
        omega_max=omega_max,
        plateau_alpha=plateau_alpha,
    )
    dx = float(dx_m)
    d_omega = omega[1] - omega[0]
    rng = np.random.default_rng(seed)
    phases = rng.uniform(0.0, 2.0 * math.pi, size=omega.size)
    mean_square = 2.0 * phi * d_omega  # E[A_k^2]
    if rayleigh:
        # Rayleigh with E[A^2] = 2 s^2 = mean_square
        amplitude = rng.rayleigh(scale=np.sqrt(mean_square / 2.0))
    else:
        amplitude = np.sqrt(mean_square)
    spectrum = amplitude * np.exp(1j * phases) * (n / 2.0)
    spectrum[0] = 0.0
    if n % 2 == 0:
        # Nyquist bin: the term is c_N/2 (-1)^j / N, real.
        if rayleigh:
            spectrum[-1] = n * amplitude[-1] * math.cos(phases[-1])
        else:
            sign = 1.0 if phases[-1] < math.pi else -1.0
            spectrum[-1] = n * sign * math.sqrt(phi[-1] * d_omega)
    z = np.fft.irfft(spectrum, n=n)
    x = np.arange(n) * dx
    return x, z


def _as_profile(x_m: ArrayLike, z_m: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    x = np.asarray(x_m, dtype=float)
    z = np.asarray(z_m, dtype=float)
    if x.ndim != 1 or z.shape != x.shape:
        raise ParameterError(
            f"x_m and z_m must be 1-D arrays of equal length; got shapes {x.shape} and {z.shape}."
        )
    return x, z


def read_profile(path: str | os.PathLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Read a measured or generated profile from CSV or Parquet.

    The table needs the columns ``x_m`` (position, m, strictly increasing with a uniform step,
    within 1 %) and ``z_m`` (height, m). Empty cells or NaN in ``z_m`` are gaps and are kept as
    NaN (:func:`analyze_profile` and :func:`depth_gauge` handle them); ``x_m`` must be complete.

    Parameters
    ----------
    path : path-like
        ``.csv`` (header row, comma separated, ``#`` comments) or ``.parquet``.

    Returns
    -------
    x_m, z_m : ndarray, m

    Raises
    ------
    InputFileError
        Unreadable or ragged file, missing column, non-numeric cells, infinite heights,
        non-uniform or non-increasing x.
    """
    table = read_table(path, required=["x_m", "z_m"], allow_nan=["z_m"])
    x = table["x_m"]
    z = table["z_m"]
    if np.any(np.isinf(z)):
        row = int(np.flatnonzero(np.isinf(z))[0])
        raise InputFileError(
            f"{Path(path)}: column 'z_m' has an infinite value in data row {row + 1}; "
            "leave the cell empty (a gap) or fix it."
        )
    check_time_vector(x, source=f"{Path(path)}: column x_m")
    return x, z


def write_profile(path: str | os.PathLike, x_m: ArrayLike, z_m: ArrayLike) -> Path:
    """Write a profile as a table with columns ``x_m,z_m`` (atomically).

    CSV by default (17 significant digits, so that reading gives back the same numbers; NaN gaps
    as empty cells); a ``.parquet`` suffix writes Parquet.

    Parameters
    ----------
    path : path-like
        Destination (``.csv`` or ``.parquet``).
    x_m, z_m : array_like, m
        Positions and heights, 1-D and of equal length.

    Returns
    -------
    Path
        The path written.
    """
    import pandas as pd

    x, z = _as_profile(x_m, z_m)
    path = Path(path)
    frame = pd.DataFrame({"x_m": x, "z_m": z})
    with atomic_path(path) as tmp:
        if path.suffix.lower() in (".parquet", ".pq"):
            frame.to_parquet(tmp, index=False)
        else:
            frame.to_csv(tmp, index=False, float_format="%.17g")
    return path
