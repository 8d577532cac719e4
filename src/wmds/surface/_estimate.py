"""Estimate the ISO 8608 roughness coefficient and waviness of a measured profile.

Method (docs/surface.md):

1. Split the profile at gaps (non-finite z) into gap-free stretches; keep those at least one
   Welch segment long.
2. Welch PSD of every stretch: Hann window, 50 % overlap, a linear trend removed from every
   segment, one-sided density G(n) (m^3 over cycles/m); stretches are averaged with weights equal
   to their number of segments. Phi_h(Omega) = G(n) / (2 pi) at Omega = 2 pi n.
3. Fit band: the requested band clipped to what the record resolves, from bin
   ``MIN_BIN`` = 5 of the segment (lower bins carry window leakage and the detrend) up to
   ``nyquist_fraction`` (default 0.5) of the Nyquist frequency (aliasing, sensor filters).
4. Weighted least squares of ln Phi against ln Omega with weights 1/n, so that every
   log-frequency interval counts equally (Welch bins are uniform in n). Before the fit every bin
   is divided by the Hann window's smoothing of a power law, ``1 + w (w + 1) / (6 j^2)`` at bin j
   (the window's spectral second moment is 1/3 bin^2), iterated with the fitted w. The slope
   gives w. The level is then matched in mean power, ``Phi0 = weighted mean of Phi_k Omega_k^w``,
   which is unbiased whatever the distribution of the estimate (the mean of the log of a
   chi-square estimate with nu degrees of freedom is biased by psi(nu/2) - ln(nu/2), -7 % at
   nu = 14, and differently for non-Gaussian profiles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal, special

from wmds._errors import ParameterError
from wmds._io import check_time_vector
from wmds.surface._iso8608 import ISO8608_BAND_CYCLES_PER_M, iso8608_class
from wmds.surface._profile import _as_profile

WINDOW = "hann"
OVERLAP = 0.5
MIN_BIN = 5
"""Lowest Welch bin used in the fit [chosen]; the Hann smoothing bias there is 4 % before and
below 0.5 % after the correction."""
MIN_BAND_RATIO = 4.0
"""The resolved fit band must span at least this ratio (two octaves) [chosen]."""
MIN_POINTS = 16
"""Fewest Welch bins in the fit band [chosen]."""
NYQUIST_FRACTION = 0.5
"""Default upper end of the fit as a fraction of the Nyquist frequency [chosen]."""
MIN_WINDOWS = 3
"""A default segment is at most 1/2 of the longest gap-free stretch (3 segments at 50 % overlap)."""


@dataclass(frozen=True, eq=False)
class ProfileAnalysis:
    """Result of :func:`analyze_profile`.

    Attributes
    ----------
    roughness_coefficient_m3 : float, m^3
        Fitted Phi_h(Omega0), Omega0 = 1 rad/m.
    waviness : float
        Fitted (or fixed) w.
    iso8608_class : str
        ISO 8608 class of the fitted roughness (by G_d(n0)).
    rms_m : float, m
        r.m.s. of the profile after removing a linear trend from every gap-free stretch used.
    band_rms_m : float, m
        r.m.s. within the fit band, integrated from the Welch PSD.
    fit : dict
        Fit details, JSON-ready: band used (cycles/m and rad/m), number of points, r^2,
        standard errors, segment length, window, overlap, number of segments and their degrees
        of freedom, stretches and fraction of samples used.
    omega : ndarray, rad/m
        Frequencies of the estimated PSD (all Welch bins above 0).
    phi : ndarray, m^3
        Estimated Phi_h(omega) (Welch, uncorrected), for plotting.
    """

    roughness_coefficient_m3: float
    waviness: float
    iso8608_class: str
    rms_m: float
    band_rms_m: float
    fit: dict[str, Any]
    omega: NDArray[np.float64] = field(repr=False)
    phi: NDArray[np.float64] = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (without the PSD arrays)."""
        return {
            "roughness_coefficient_m3": self.roughness_coefficient_m3,
            "waviness": self.waviness,
            "iso8608_class": self.iso8608_class,
            "rms_m": self.rms_m,
            "band_rms_m": self.band_rms_m,
            "fit": dict(self.fit),
        }


def _finite_runs(z: NDArray[np.float64]) -> list[tuple[int, int]]:
    """Start (inclusive) and stop (exclusive) indices of the gap-free stretches of z."""
    ok = np.isfinite(z).astype(np.int8)
    edges = np.diff(np.concatenate(([0], ok, [0])))
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1)
    return list(zip(starts.tolist(), stops.tolist()))


def welch_dof(n_segments: int, nperseg: int) -> float:
    """Equivalent degrees of freedom of a Welch average of ``n_segments`` Hann segments, 50 % overlap.

    ``nu = 2 K / (1 + 2 sum_l (1 - l/K) rho_l)`` with ``rho_l`` the squared normalised overlap
    correlation of the window at shift ``l * step`` (Welch 1967).
    """
    win = signal.get_window(WINDOW, nperseg)
    step = nperseg - int(nperseg * OVERLAP)
    energy = float(np.sum(win**2))
    total = 1.0
    k = n_segments
    lag = 1
    while lag < k and lag * step < nperseg:
        rho = (float(np.sum(win[lag * step :] * win[: nperseg - lag * step])) / energy) ** 2
        total += 2.0 * (1.0 - lag / k) * rho
        lag += 1
    return 2.0 * k / total


def analyze_profile(
    x_m: ArrayLike,
    z_m: ArrayLike,
    *,
    band_cycles_per_m: tuple[float, float] = ISO8608_BAND_CYCLES_PER_M,
    segment_length_m: float | None = None,
    nyquist_fraction: float = NYQUIST_FRACTION,
    fixed_waviness: float | None = None,
) -> ProfileAnalysis:
    """Estimate roughness coefficient, waviness and ISO 8608 class of a measured profile.

    Parameters
    ----------
    x_m : array_like, m
        Positions, strictly increasing with a uniform step (within 1 %).
    z_m : array_like, m
        Heights; NaN marks gaps. Gap-free stretches shorter than one Welch segment are left out.
    band_cycles_per_m : (float, float), cycles/m
        Fit band before clipping; default the ISO 8608 band 0.011-2.83 cycles/m.
    segment_length_m : float or None, m
        Welch segment length. Default: long enough to reach the band's lower limit at bin 5
        (5 / 0.011 = 455 m), but at most half the longest gap-free stretch (3 segments).
    nyquist_fraction : float
        Upper end of the fit as a fraction of the Nyquist frequency 1/(2 dx) [chosen] 0.5.
    fixed_waviness : float or None
        Fix w (e.g. 2 for an ISO 8608 classification at the standard's slope) and fit the level only.

    Returns
    -------
    ProfileAnalysis

    Raises
    ------
    InputFileError
        x not increasing or not uniform.
    ParameterError
        Bad band or options; a record too short or too coarse for a fit over at least two octaves
        with 16 bins (the message says what length or spacing is needed).
    """
    x, z = _as_profile(x_m, z_m)
    if not np.all(np.isfinite(x)):
        raise ParameterError("x_m must be finite everywhere; gaps belong in z_m (as NaN).")
    dx = check_time_vector(x, source="x_m (profile positions)")
    lo_req, hi_req = (float(v) for v in band_cycles_per_m)
    if not (0.0 < lo_req < hi_req and math.isfinite(hi_req)):
        raise ParameterError(
            f"band_cycles_per_m must be (low, high) with 0 < low < high; got {band_cycles_per_m!r}."
        )
    if not (0.0 < nyquist_fraction <= 1.0):
        raise ParameterError(f"nyquist_fraction must be in (0, 1]; got {nyquist_fraction!r}.")
    if fixed_waviness is not None and not (math.isfinite(fixed_waviness) and fixed_waviness > 0.0):
        raise ParameterError(f"fixed_waviness must be > 0 or None; got {fixed_waviness!r}.")

    runs = _finite_runs(z)
    longest = max((b - a for a, b in runs), default=0)
    n_hi_res = nyquist_fraction / (2.0 * dx)
    hi = min(hi_req, n_hi_res)
    # the shortest segment that still gives a fit band of MIN_BAND_RATIO below `hi`
    seg_needed_m = MIN_BIN * MIN_BAND_RATIO / hi
    stretch_needed_m = seg_needed_m * (MIN_WINDOWS + 1) * (1.0 - OVERLAP)
    dx_needed = nyquist_fraction / (2.0 * MIN_BAND_RATIO * lo_req)

    if segment_length_m is None:
        need = int(math.ceil(MIN_BIN / (lo_req * dx)))
        nperseg = min(need, longest // 2)
    else:
        if not (math.isfinite(segment_length_m) and segment_length_m > 0):
            raise ParameterError(f"segment_length_m must be > 0 m or None; got {segment_length_m!r}.")
        nperseg = int(round(segment_length_m / dx))
        if nperseg > longest:
            raise ParameterError(
                f"segment_length_m = {segment_length_m:g} m is longer than the longest gap-free "
                f"stretch ({longest * dx:.4g} m); choose a shorter segment or fill the gaps."
            )
    lo = max(lo_req, MIN_BIN / (max(nperseg, 1) * dx))
    if nperseg < 8 or hi < MIN_BAND_RATIO * lo:
        if hi < MIN_BAND_RATIO * lo_req:
            raise ParameterError(
                f"the profile is too coarse: sample spacing {dx:.4g} m resolves up to {n_hi_res:.4g} "
                f"cycles/m ({nyquist_fraction:g} x Nyquist), which leaves less than a factor "
                f"{MIN_BAND_RATIO:g} above the band's lower limit {lo_req:g} cycles/m; use a spacing "
                f"of at most {dx_needed:.4g} m or a band starting lower."
            )
        raise ParameterError(
            f"the profile is too short: its longest gap-free stretch is {longest * dx:.4g} m, which "
            f"resolves down to {lo:.4g} cycles/m; a fit up to {hi:.4g} cycles/m over a factor "
            f"{MIN_BAND_RATIO:g} needs a gap-free stretch of at least {stretch_needed_m:.4g} m "
            f"(Welch segments of {seg_needed_m:.4g} m)."
        )

    noverlap = int(nperseg * OVERLAP)
    step = nperseg - noverlap
    psd_sum = None
    n_windows = 0
    used_runs = []
    resid_sq = 0.0
    resid_n = 0
    for a, b in runs:
        n = b - a
        if n < nperseg:
            continue
        seg = z[a:b]
        k = 1 + (n - nperseg) // step
        freq, g = signal.welch(
            seg,
            fs=1.0 / dx,
            window=WINDOW,
            nperseg=nperseg,
            noverlap=noverlap,
            detrend="linear",
            scaling="density",
        )
        psd_sum = g * k if psd_sum is None else psd_sum + g * k
        n_windows += k
        used_runs.append(n)
        r = signal.detrend(seg, type="linear")
        resid_sq += float(np.sum(r**2))
        resid_n += n
    assert psd_sum is not None
    g_mean = psd_sum / n_windows
    omega_all = 2.0 * math.pi * freq
    phi_all = g_mean / (2.0 * math.pi)

    # equivalent degrees of freedom over all stretches (independent between stretches)
    # (stretch averages weighted by their segment counts K_i: var = sum K_i^2 (2/nu_i) / K^2)
    counts = [1 + (n - nperseg) // step for n in used_runs]
    rel_var = sum(k_i**2 * 2.0 / welch_dof(k_i, nperseg) for k_i in counts) / n_windows**2
    dof = 2.0 / rel_var

    bins = np.arange(freq.size)
    sel = (freq >= lo * (1 - 1e-12)) & (freq <= hi * (1 + 1e-12)) & (bins >= MIN_BIN)
    n_points = int(np.count_nonzero(sel))
    if n_points < MIN_POINTS:
        raise ParameterError(
            f"only {n_points} spectral bins fall in the fit band {lo:.4g}-{hi:.4g} cycles/m; at least "
            f"{MIN_POINTS} are needed: use a longer gap-free stretch (at least {stretch_needed_m:.4g} m) "
            "or a longer segment_length_m."
        )
    f_fit = freq[sel]
    j_fit = bins[sel].astype(float)
    xs = np.log(2.0 * math.pi * f_fit)
    ys_raw = np.log(phi_all[sel])
    weights = 1.0 / f_fit
    log_bias = float(special.digamma(dof / 2.0) - math.log(dof / 2.0))

    w_est = 2.0 if fixed_waviness is None else float(fixed_waviness)
    for _ in range(3):
        smoothing = np.log1p(w_est * (w_est + 1.0) / (6.0 * j_fit**2))
        ys = ys_raw - log_bias - smoothing
        if fixed_waviness is None:
            design = np.column_stack([np.ones_like(xs), xs])
        else:
            design = np.ones((xs.size, 1))
            ys = ys + w_est * xs
        wd = design * weights[:, None]
        normal = design.T @ wd
        beta = np.linalg.solve(normal, wd.T @ ys)
        if fixed_waviness is None:
            w_est = float(-beta[1])
    resid = ys - design @ beta
    y_mean = float(np.sum(weights * ys) / np.sum(weights))
    ss_res = float(np.sum(weights * resid**2))
    ss_tot = float(np.sum(weights * (ys - y_mean) ** 2))
    r_squared = 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0
    # standard errors: sandwich estimate with the residual variance, inflated by the correlation
    # of neighbouring Hann bins (power correlation (2/3)^2 and (1/6)^2 at lags 1 and 2)
    p = design.shape[1]
    sigma2 = float(np.sum(weights * resid**2) / np.sum(weights)) * n_points / max(n_points - p, 1)
    inflation = 1.0 + 2.0 * ((2.0 / 3.0) ** 2 + (1.0 / 6.0) ** 2)
    inv = np.linalg.inv(normal)
    cov = inv @ (wd.T @ wd) @ inv * sigma2 * inflation
    log_phi0_se = float(math.sqrt(cov[0, 0]))
    waviness_se = float(math.sqrt(cov[1, 1])) if fixed_waviness is None else 0.0

    if w_est <= 0.0:
        raise ParameterError(
            f"the estimated PSD does not fall with frequency (fitted waviness {w_est:.3g}); this is "
            "not a road-like profile. Check the units of z_m, or pass fixed_waviness=2.0."
        )
    # level: mean-power match of the corrected estimate to the fitted shape (unbiased whatever
    # the distribution of the estimate, unlike the mean of its logarithm)
    ratio = np.exp(ys_raw - smoothing + w_est * xs)
    phi0 = float(np.sum(weights * ratio) / np.sum(weights))
    d_omega = 2.0 * math.pi / (nperseg * dx)
    band_rms = float(math.sqrt(np.sum(phi_all[sel]) * d_omega))
    fit = {
        "band_cycles_per_m": [float(f_fit[0]), float(f_fit[-1])],
        "band_rad_per_m": [float(2 * math.pi * f_fit[0]), float(2 * math.pi * f_fit[-1])],
        "n_points": n_points,
        "r_squared": float(r_squared),
        "log_roughness_se": log_phi0_se,
        "waviness_se": waviness_se,
        "waviness_fixed": fixed_waviness is not None,
        "segment_length_m": float(nperseg * dx),
        "window": WINDOW,
        "overlap": OVERLAP,
        "detrend": "linear per segment",
        "weighting": "1/n (equal weight per log-frequency interval)",
        "n_segments": int(n_windows),
        "dof": float(dof),
        "stretches_used": len(used_runs),
        "samples_used_fraction": float(resid_n / z.size),
        "dx_m": float(dx),
    }
    keep = freq > 0
    return ProfileAnalysis(
        roughness_coefficient_m3=phi0,
        waviness=float(w_est),
        iso8608_class=iso8608_class(phi0, w_est),
        rms_m=float(math.sqrt(resid_sq / resid_n)),
        band_rms_m=band_rms,
        fit=fit,
        omega=omega_all[keep],
        phi=phi_all[keep],
    )
