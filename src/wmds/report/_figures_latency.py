"""Report figure of the acceleration-cue latency study (matplotlib, Agg backend)."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from wmds.design import Design  # noqa: E402


def latency_figure(design: Design, study, params=None):
    """Worst-case step response with its indicator times, and the WMDS against passenger cars.

    Parameters
    ----------
    design : Design
        The design the study ran on (the worst condition is simulated again, a few ms).
    study : LatencyStudy or LatencySummary
        Result of :func:`wmds.latency.latency_study` (or ``latency_summary_for_report``).
    params : LatencyParams, optional
        The parameters of the study (default: ``study.params``, so the worst condition is
        redrawn with the settings it ran with).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from wmds.latency import indicator_times, run_condition

    p = study.params if params is None else params
    run = run_condition(design, study.worst_condition, p)
    e = run.entry
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11.5, 4.4), gridspec_kw={"width_ratios": [1.25, 1]})
    t_ms = run.t_s * 1e3
    keep = t_ms <= 250.0
    target = e["amplitude_mps2"] if e["kind"] == "step" else None
    sense = 1.0 if target is None or target > 0 else -1.0
    ax.plot(t_ms[keep], sense * run.demand_mps2[keep], color="0.3", lw=1.2, ls="--", label="demand")
    ax.plot(t_ms[keep], sense * run.measured_mps2[keep], color="C0", lw=0.7, alpha=0.6,
            label="measured (noise + filter)")
    ax.plot(t_ms[keep], sense * run.clean_mps2[keep], color="C0", lw=1.6, label="at the driver (filtered)")
    ind = indicator_times(run.t_s, run.measured_mps2, 0.0, target_mps2=target,
                          gain_threshold_mps2=study.gain_threshold_mps2)
    for t_ind, level, name, col in ((ind.iacl50_s, ind.level50_mps2, "IACL_50%", "C3"),
                                    (ind.iaclgain_s, study.gain_threshold_mps2, "IACL_gain", "C2")):
        ax.axhline(level, color=col, lw=0.8, ls=":")
        if math.isfinite(t_ind):
            ax.axvline(t_ind * 1e3, color=col, lw=1.0)
            ax.text(t_ind * 1e3, level, f" {name} {t_ind * 1e3:.0f} ms", color=col, fontsize=8, va="bottom")
    ax2 = ax.twinx()
    ax2.plot(t_ms[keep], np.degrees(run.wheel_angle_rad[keep]), color="C1", lw=1.0, label="wheel 1 angle")
    ax2.set_ylabel("wheel 1 steering angle, deg", color="C1")
    ax.set_xlabel("time after the step, ms")
    ax.set_ylabel(f"{e['direction']} acceleration along the demand, m/s^2")
    ax.set_title(f"worst case {e['case']}: {e['direction']} step at {e['speed_mps']:g} m/s, "
                 f"wheels {e['misalignment_deg']:.0f} deg off", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")

    rows = study.comparison.rows
    labels = [r.condition + ("" if i == 0 or rows[i - 1].condition != r.condition else " (2)")
              for i, r in enumerate(rows)]
    x = np.arange(len(rows))
    w = 0.27
    bx.bar(x - w, [r.electric_iacl50_s * 1e3 for r in rows], w, color="C2", label="electric car")
    bx.bar(x, [r.combustion_iacl50_s * 1e3 for r in rows], w, color="0.6", label="combustion car")
    wmds_ms = [math.nan if r.wmds_iacl50_s is None else r.wmds_iacl50_s * 1e3 for r in rows]
    bx.bar(x + w, wmds_ms, w, color="C0", label="WMDS (longitudinal)")
    xl = len(rows)
    # the car's own dynamics (yaw rate to steering), not like-for-like with the simulator's part
    bx.bar(xl - w / 2, study.comparison.car_lateral_response_s * 1e3, w, color="C1",
           label="car's own lateral dynamics (yaw rate to steering)")
    worst = study.worst_iacl50_s
    lim = study.verdict.iacl50_limit_s * 1e3
    if worst is None:  # not reached: no finite bar; mark it above the limit
        bx.text(xl + w / 2, 1.3 * lim, f"WMDS {study.worst_case}: not reached", color="C3", fontsize=7,
                rotation=90, ha="center", va="bottom")
    else:
        bx.bar(xl + w / 2, worst * 1e3, w, color="C3",
               label=f"WMDS worst case {study.worst_case} (simulator's part)")
    bx.axhline(lim, color="k", lw=0.8, ls="--")
    bx.text(xl + 0.5, lim, f"limit {lim:.0f} ms", fontsize=7, ha="right", va="bottom")
    bx.set_xticks(list(x) + [xl], labels + ["lateral / worst"], rotation=25, ha="right", fontsize=7)
    bx.set_ylabel("IACL_50%, ms")
    bx.grid(True, axis="y", alpha=0.3)
    bx.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig
