"""Statistics summary of a :class:`VehicleMotion` (JSON-ready)."""

from __future__ import annotations

from collections import Counter

import numpy as np

from wmds.scenario._motion import VehicleMotion

QUANTILES = (0.5, 0.9, 0.99)


def _quantiles(prefix: str, x: np.ndarray) -> dict[str, float]:
    q = np.quantile(x, QUANTILES)  # linear interpolation between order statistics (numpy default)
    out = {f"{prefix}_q{round(100 * p):d}_mps2": float(v) for p, v in zip(QUANTILES, q)}
    out[f"{prefix}_max_mps2"] = float(np.max(x))
    return out


def scenario_stats(motion: VehicleMotion, *, standstill_mps: float = 0.1) -> dict:
    """Summary statistics of a drive; keys carry their unit.

    Parameters
    ----------
    motion : VehicleMotion
    standstill_mps : float, m/s
        A sample with ``v < standstill_mps`` counts as standstill, 0.1 [chosen].

    Returns
    -------
    dict
        ``duration_s``, ``distance_m`` (trapezoidal integral of v), ``mean_speed_mps``
        (distance / duration), ``mean_moving_speed_mps``, ``max_speed_mps``,
        ``standstill_share`` (fraction of samples), ``standstill_periods`` (runs of standstill
        samples, from the signal), quantiles q50/q90/q99 and max of ``a_abs`` (sqrt(a_x^2 +
        a_y^2)), ``a_x_abs``, ``a_y_abs`` (numpy's linear quantiles over all samples),
        ``a_x_min_mps2``/``a_x_max_mps2``, ``yaw_rate_abs_max_radps``, a speed histogram
        (``speed_histogram``: bin edges in m/s and time shares), and, when the motion has a
        manoeuvre log, ``counts`` per event kind (``stop``, ``turn-left``, ...).
    """
    t, v = motion.t_s, motion.v_mps
    ax, ay = motion.a_x_mps2, motion.a_y_mps2
    duration = motion.duration_s
    distance = float(np.trapezoid(v, t)) if hasattr(np, "trapezoid") else float(np.trapz(v, t))
    still = v < standstill_mps
    runs = int(np.count_nonzero(np.diff(still.astype(np.int8)) == 1) + (1 if still[0] else 0))
    moving = ~still
    out: dict = {
        "duration_s": duration,
        "distance_m": distance,
        "mean_speed_mps": distance / duration,
        "mean_moving_speed_mps": float(v[moving].mean()) if moving.any() else 0.0,
        "max_speed_mps": float(v.max()),
        "standstill_share": float(still.mean()),
        "standstill_periods": runs,
    }
    out.update(_quantiles("a_abs", np.hypot(ax, ay)))
    out.update(_quantiles("a_x_abs", np.abs(ax)))
    out.update(_quantiles("a_y_abs", np.abs(ay)))
    out["a_x_min_mps2"] = float(ax.min())
    out["a_x_max_mps2"] = float(ax.max())
    out["yaw_rate_abs_max_radps"] = float(np.abs(motion.yaw_rate_radps).max())
    edges = np.arange(0.0, max(float(v.max()), 1.0) + 2.0, 2.0)
    hist, _ = np.histogram(v, bins=edges)
    out["speed_histogram"] = {"edges_mps": edges.tolist(), "share": (hist / v.size).tolist()}
    if motion.events is not None:
        counts = Counter(e.kind for e in motion.events if e.kind != "speed-limit")
        out["counts"] = {k: int(counts[k]) for k in sorted(counts)}
    return out
