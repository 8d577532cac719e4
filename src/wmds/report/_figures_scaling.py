"""Figure of the scaling study (matplotlib, Agg backend)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter  # noqa: E402

_PANELS = (
    ("acceleration |a|, m/s^2", (("accel_max", "accel_max_mps2", "max"), ("accel_q90", "accel_q90_mps2", "q90"),
                                 ("accel_mean", "accel_mean_mps2", "mean"))),
    ("speed |v|, m/s", (("speed_max", "speed_max_mps", "max"), ("speed_q90", "speed_q90_mps", "q90"),
                        ("speed_mean", "speed_mean_mps", "mean"))),
)


def _fit_label(fit) -> str:
    if fit.slope is None:
        return "no fit"
    if fit.ci95_low is None:
        return f"p = {fit.slope:.3f}"
    return f"p = {fit.slope:.3f} [{fit.ci95_low:.3f}, {fit.ci95_high:.3f}]"


def scaling_figure(result):
    """Log-log plot of the platform's acceleration and speed statistics versus s with the
    fitted power laws, and peak power and energy per hour versus s (when computed).

    Parameters
    ----------
    result : wmds.studies.ScalingStudy
        Output of :func:`wmds.studies.scaling_study`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = np.asarray(result.scales, dtype=float)
    power = result.power
    ncols = 3 if power else 2
    fig, axes = plt.subplots(1, ncols, figsize=(5.0 * ncols, 4.4))
    s_line = np.geomspace(s.min(), s.max(), 50) if s.size else s
    for ax, (ylabel, rows) in zip(axes, _PANELS):
        for i, (name, key, label) in enumerate(rows):
            color = f"C{i}"
            agg = getattr(result, key)
            for values in agg.per_drive.values():
                v = np.array([np.nan if x is None else x for x in values], dtype=float)
                ax.plot(s, v, ".", color=color, alpha=0.35, ms=5)
            med = np.array([np.nan if x is None else x for x in agg.median], dtype=float)
            ax.plot(s, med, "o", color=color, ms=5, label=f"{label} (median of drives)")
            fit = result.slopes[name]
            if fit.slope is not None:
                ax.plot(s_line, fit.at_s1 * s_line ** fit.slope, "-", color=color, lw=1.2,
                        label=f"{label}: {_fit_label(fit)}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(s)
        ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("scaling factor s")
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    if power:
        ax = axes[2]
        pk = np.array([np.nan if x is None else x for x in power.peak_power_w.median], dtype=float)
        en = np.array([np.nan if x is None else x for x in power.energy_per_hour_kwh.median], dtype=float)
        ax.plot(s, pk / 1e3, "o-", color="C3",
                label=f"peak power (median): {_fit_label(power.slopes['peak_power'])}")
        ax.set_xlabel("scaling factor s")
        ax.set_ylabel("peak power, kW", color="C3")
        ax.grid(True, alpha=0.3)
        ax2 = ax.twinx()
        ax2.plot(s, en, "s--", color="C4",
                 label=f"energy per hour (median): {_fit_label(power.slopes['energy_per_hour'])}")
        ax2.set_ylabel("energy per hour, kWh/h", color="C4")
        lines = ax.get_lines() + ax2.get_lines()
        ax.legend(lines, [ln.get_label() for ln in lines], fontsize=7, loc="upper left")
    fig.suptitle(f"Scaling study: {result.design}, {len(result.drives)} drive(s)", fontsize=10)
    fig.tight_layout()
    return fig


def write_scaling_figure(result, path) -> None:
    """Draw :func:`scaling_figure` of a :class:`wmds.studies.ScalingStudy` and write it
    atomically as a PNG to ``path`` (``scaling.png`` of ``wmds scaling --out``)."""
    from wmds._io import atomic_path

    fig = scaling_figure(result)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=110)
    finally:
        plt.close(fig)
