"""Depth gauge (Stichmass, DIN 18202) of profiles and its relation to the roughness coefficient."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from wmds._errors import ParameterError
from wmds.surface._depth_gauge_kernels import chord_depths, straightedge_depths
from wmds.surface._iso8608 import _check_roughness, _check_waviness, class_roughness
from wmds.surface._profile import _positive, generate_profile

DEPTH_GAUGE_METHODS = ("chord", "straightedge")

RELATION_WAVELENGTH_FACTOR = 20.0
"""Longest wavelength of the Monte-Carlo profiles as a multiple of the gauge length [chosen]:
``omega_min = 2 pi / (20 L)``, 0.0785 rad/m (80 m) for L = 4 m."""

RELATION_PROFILE_LENGTH_M = 200.0
"""Length of each Monte-Carlo profile, m [chosen]."""

RELATION_SAMPLES = 100
"""Number of independent Monte-Carlo profiles [chosen]."""

RELATION_WINDOW_STEP_M = 0.05
"""Spacing of the window starts in the Monte-Carlo evaluation, m [chosen]; neighbouring windows
share almost all samples, so a spacing far below L loses no information."""

RELATION_CLASSES = ("A", "B", "C", "D", "E")
"""Classes whose mean roughness the Monte-Carlo profiles cycle through (for the exponent fit)."""


def _check_method(method: str) -> str:
    if method not in DEPTH_GAUGE_METHODS:
        raise ParameterError(f"method must be 'chord' or 'straightedge'; got {method!r}.")
    return method


def _window_samples(length_m: float, dx_m: float) -> int:
    length = _positive(length_m, "length_m", "m")
    dx = _positive(dx_m, "dx_m", "m")
    m = int(round(length / dx))
    if m < 2:
        raise ParameterError(
            f"the gauge length {length:g} m spans {length / dx:.3g} sample spacings; at least 2 are "
            "needed (use a finer dx_m)."
        )
    return m


@dataclass(frozen=True, eq=False)
class DepthGaugeResult:
    """Depth gauge of a profile over all windows of length L.

    Attributes
    ----------
    mean_m, max_m, p95_m : float, m
        Mean, maximum and 95th percentile (linear interpolation) of the window depths; windows
        holding a gap (NaN) are left out.
    method : str
        "chord" or "straightedge".
    length_m : float, m
        Gauge length actually used, ``m * dx`` with ``m = round(L / dx)`` samples.
    windows : int
        Number of windows evaluated (gaps excluded).
    depths_m : ndarray, m
        Depth of every window; window w starts at sample ``w * step``; NaN where skipped.
    step : int
        Samples between window starts.
    """

    mean_m: float
    max_m: float
    p95_m: float
    method: str
    length_m: float
    windows: int
    depths_m: NDArray[np.float64] = field(repr=False)
    step: int = 1

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (without the per-window array)."""
        return {
            "depth_gauge_mean_m": self.mean_m,
            "depth_gauge_max_m": self.max_m,
            "depth_gauge_p95_m": self.p95_m,
            "method": self.method,
            "length_m": self.length_m,
            "windows": self.windows,
        }


def window_depths(z_m: ArrayLike, dx_m: float, *, length_m: float = 4.0, method: str = "chord",
                  step: int = 1) -> NDArray[np.float64]:
    """Per-window depth gauge, NaN for windows with a gap (see :func:`depth_gauge`)."""
    _check_method(method)
    z = np.ascontiguousarray(np.asarray(z_m, dtype=float))
    if z.ndim != 1:
        raise ParameterError(f"z_m must be a 1-D array; got shape {z.shape}.")
    if isinstance(step, bool) or int(step) != step or step < 1:
        raise ParameterError(f"step must be an integer >= 1 (samples); got {step!r}.")
    m = _window_samples(length_m, dx_m)
    if z.size <= m:
        raise ParameterError(
            f"the profile ({z.size} samples, {(z.size - 1) * float(dx_m):.4g} m) is not longer than "
            f"the gauge length {m * float(dx_m):.4g} m; it needs at least {m + 1} samples."
        )
    kernel = chord_depths if method == "chord" else straightedge_depths
    return kernel(z, m, int(step))


def depth_gauge(
    z_m: ArrayLike,
    dx_m: float,
    *,
    length_m: float = 4.0,
    method: str = "chord",
    step: int = 1,
) -> DepthGaugeResult:
    """Depth gauge (Stichmass, DIN 18202) of a uniformly sampled profile.

    For every window [x, x + L] (every ``step``-th sample as start):

    * ``"chord"``: the line through the profile at the two measuring points x and x + L; the
      window's depth is the largest amount by which the profile lies below it (>= 0).
    * ``"straightedge"``: the line rests on the window's upper convex hull where it passes over
      the window's midpoint (a straightedge laid on the floor balances there); the depth is the
      largest gap below it.

    Parameters
    ----------
    z_m : array_like, m
        Heights at spacing ``dx_m``; NaN marks gaps (windows touching one are skipped).
    dx_m : float, m
        Sample spacing.
    length_m : float, m
        Gauge length L (4 m in the theses); rounded to a whole number of samples.
    method : {"chord", "straightedge"}
    step : int
        Samples between window starts (1 evaluates every window).

    Returns
    -------
    DepthGaugeResult

    Raises
    ------
    ParameterError
        Bad arguments, a profile not longer than L, or no window free of gaps.
    """
    depths = window_depths(z_m, dx_m, length_m=length_m, method=method, step=step)
    valid = depths[np.isfinite(depths)]
    if valid.size == 0:
        raise ParameterError(
            f"every {length_m:g}-m window of the profile contains a gap (NaN); the depth gauge needs "
            "at least one gap-free stretch longer than the gauge length."
        )
    m = _window_samples(length_m, dx_m)
    return DepthGaugeResult(
        mean_m=float(valid.mean()),
        max_m=float(valid.max()),
        p95_m=float(np.percentile(valid, 95.0)),
        method=method,
        length_m=m * float(dx_m),
        windows=int(valid.size),
        depths_m=depths,
        step=int(step),
    )


@dataclass(frozen=True, eq=False)
class DepthGaugeRelation:
    """Mean depth gauge over L as a power of the roughness coefficient: ``D = a * Phi0**b``.

    Attributes
    ----------
    coefficient : float, m^(1 - 3b)
        a (m^-1/2 for b = 0.5: D in m with Phi0 in m^3).
    exponent : float
        b used by the relation: 0.5 (exact, from linearity) unless the fitted value was asked for.
    coefficient_ci95, exponent_ci95 : tuple of float
        95 % confidence bounds (t interval over the independent profiles; for b = 0.5 the exponent
        bounds are (0.5, 0.5)).
    fitted_exponent : float
        b fitted by least squares of log D against log Phi0 over independent profiles at the
        class means A-E (a check of the scaling law).
    fitted_exponent_ci95 : tuple of float
        Its 95 % confidence bounds.
    length_m, dx_m : float, m
        Gauge length and sample spacing of the profiles.
    method : str
        "chord" or "straightedge".
    samples : int
        Number of independent profiles.
    waviness : float
    profile_length_m : float, m
    omega_min : float, rad/m
        Lowest harmonic given energy in the profiles.
    seed : int
    """

    coefficient: float
    exponent: float
    coefficient_ci95: tuple[float, float]
    exponent_ci95: tuple[float, float]
    fitted_exponent: float
    fitted_exponent_ci95: tuple[float, float]
    length_m: float
    dx_m: float
    method: str
    samples: int
    waviness: float
    profile_length_m: float
    omega_min: float
    seed: int

    def depth_gauge(self, phi0: ArrayLike) -> float | NDArray[np.float64]:
        """Mean depth gauge (m) of a surface with roughness coefficient ``phi0`` (m^3)."""
        phi = _check_roughness(phi0, "phi0")
        out = self.coefficient * phi**self.exponent
        return float(out) if out.ndim == 0 else out

    def roughness(self, depth_gauge_m: ArrayLike) -> float | NDArray[np.float64]:
        """Roughness coefficient (m^3) whose mean depth gauge is ``depth_gauge_m`` (m)."""
        d = np.asarray(depth_gauge_m, dtype=float)
        if not np.all(np.isfinite(d)) or np.any(d < 0.0):
            raise ParameterError(f"depth_gauge_m must be finite and >= 0 (m); got {depth_gauge_m!r}.")
        out = (d / self.coefficient) ** (1.0 / self.exponent)
        return float(out) if out.ndim == 0 else out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary."""
        return {
            "coefficient": self.coefficient,
            "exponent": self.exponent,
            "coefficient_ci95": list(self.coefficient_ci95),
            "exponent_ci95": list(self.exponent_ci95),
            "length_m": self.length_m,
            "dx_m": self.dx_m,
            "method": self.method,
            "samples": self.samples,
            "fitted_exponent": self.fitted_exponent,
            "fitted_exponent_ci95": list(self.fitted_exponent_ci95),
            "waviness": self.waviness,
            "profile_length_m": self.profile_length_m,
            "omega_min": self.omega_min,
            "seed": self.seed,
        }


def depth_gauge_relation(
    *,
    length_m: float = 4.0,
    waviness: float = 2.0,
    dx_m: float = 0.01,
    profile_length_m: float = RELATION_PROFILE_LENGTH_M,
    samples: int = RELATION_SAMPLES,
    seed: int = 0,
    method: str = "chord",
    omega_min: float | None = None,
    fit_exponent: bool = False,
) -> DepthGaugeRelation:
    """Monte-Carlo relation between the mean depth gauge over L and the roughness coefficient.

    ``samples`` independent profiles (:func:`generate_profile`, deterministic amplitudes, seeds
    spawned from ``seed``) are generated with the mean roughness of classes A, B, C, D, E in turn;
    each gives its mean depth gauge D_i. Because a profile scales with sqrt(Phi0) and both gauge
    methods are scale-equivariant, ``D = a * Phi0**0.5`` holds exactly in expectation; a is the
    mean of ``D_i / sqrt(Phi0_i)`` with a t interval over the profiles. The exponent is also fitted
    (least squares of log D_i against log Phi0_i) as a check; ``fit_exponent=True`` makes the
    relation use the fitted a and b instead.

    Parameters
    ----------
    length_m : float, m
        Gauge length L.
    waviness : float
        w of the profiles.
    dx_m : float, m
        Sample spacing of the profiles [chosen] 0.01 (the depth is a maximum over the samples, so
        it grows slowly as dx shrinks).
    profile_length_m : float, m
        Length of each profile [chosen] 200.
    samples : int
        Number of independent profiles [chosen] 100 (>= 3). Window starts are
        ``RELATION_WINDOW_STEP_M`` = 0.05 m [chosen] apart.
    seed : int
        Root seed.
    method : {"chord", "straightedge"}
    omega_min : float or None, rad/m
        Lowest harmonic with energy; default ``2 pi / (20 L)`` [chosen] (wavelengths up to 20 L;
        longer waves hardly bend within one gauge length).
    fit_exponent : bool
        Use the fitted exponent (and its coefficient) instead of b = 0.5.

    Returns
    -------
    DepthGaugeRelation
    """
    _check_method(method)
    w = _check_waviness(waviness)
    length = _positive(length_m, "length_m", "m")
    dx = _positive(dx_m, "dx_m", "m")
    plen = _positive(profile_length_m, "profile_length_m", "m")
    if isinstance(samples, bool) or int(samples) != samples or samples < 3:
        raise ParameterError(f"samples must be an integer >= 3; got {samples!r}.")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ParameterError(f"seed must be an integer >= 0; got {seed!r}.")
    if plen < 2.0 * length:
        raise ParameterError(
            f"profile_length_m ({plen:g} m) must be at least twice the gauge length ({length:g} m)."
        )
    om_min = 2.0 * math.pi / (RELATION_WAVELENGTH_FACTOR * length) if omega_min is None else float(omega_min)
    if not math.isfinite(om_min) or om_min < 2.0 * math.pi / plen * (1.0 - 1e-9):
        raise ParameterError(
            f"omega_min ({om_min:.4g} rad/m) must be >= 2 pi / profile_length_m = "
            f"{2.0 * math.pi / plen:.4g} rad/m; lengthen profile_length_m or raise omega_min."
        )
    samples = int(samples)
    seed = int(seed)
    phi, depth = _relation_samples(length, w, dx, plen, samples, seed, method, om_min)
    t975 = float(stats.t.ppf(0.975, samples - 1))
    ratio = depth / np.sqrt(phi)
    a_mean = float(ratio.mean())
    a_half = t975 * float(ratio.std(ddof=1)) / math.sqrt(samples)
    # log-log fit of the exponent
    xs = np.log(phi)
    ys = np.log(depth)
    fit = stats.linregress(xs, ys)
    t_fit = float(stats.t.ppf(0.975, samples - 2))
    b_fit = float(fit.slope)
    b_half = t_fit * float(fit.stderr)
    if fit_exponent:
        coefficient = float(math.exp(fit.intercept))
        c_half = t_fit * float(fit.intercept_stderr)
        coefficient_ci = (float(math.exp(fit.intercept - c_half)), float(math.exp(fit.intercept + c_half)))
        exponent, exponent_ci = b_fit, (b_fit - b_half, b_fit + b_half)
    else:
        coefficient = a_mean
        coefficient_ci = (a_mean - a_half, a_mean + a_half)
        exponent, exponent_ci = 0.5, (0.5, 0.5)
    return DepthGaugeRelation(
        coefficient=coefficient,
        exponent=exponent,
        coefficient_ci95=coefficient_ci,
        exponent_ci95=exponent_ci,
        fitted_exponent=b_fit,
        fitted_exponent_ci95=(b_fit - b_half, b_fit + b_half),
        length_m=round(length / dx) * dx,
        dx_m=dx,
        method=method,
        samples=samples,
        waviness=w,
        profile_length_m=plen,
        omega_min=om_min,
        seed=seed,
    )


@functools.lru_cache(maxsize=32)
def _relation_samples(
    length: float, w: float, dx: float, plen: float, samples: int, seed: int, method: str, om_min: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Roughness and mean depth gauge of every Monte-Carlo profile (cached; read-only arrays)."""
    levels = np.array([class_roughness(c, "mean", w) for c in RELATION_CLASSES])
    phi = levels[np.arange(samples) % levels.size]
    children = np.random.SeedSequence(seed).spawn(samples)
    step = max(1, int(round(RELATION_WINDOW_STEP_M / dx)))
    depth = np.empty(samples)
    for i in range(samples):
        _, z = generate_profile(plen, dx, phi[i], w, seed=children[i], omega_min=om_min)
        depth[i] = float(np.mean(window_depths(z, dx, length_m=length, method=method, step=step)))
    phi.flags.writeable = False
    depth.flags.writeable = False
    return phi, depth
