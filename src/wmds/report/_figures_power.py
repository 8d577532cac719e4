"""Figures of the energy study (matplotlib, Agg backend): power over time, energy by consumer,
state of charge."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

_CONSUMERS = (("p_drive_el_w", "drives"), ("p_steering_el_w", "steering"), ("p_hexapod_el_w", "hexapod"),
              ("p_auxiliary_w", "auxiliaries"))


def _smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving average over n samples (for readability of hour-long power traces);
    near the ends it averages over the samples there are (no zero padding, no dip)."""
    if n <= 1 or x.size <= n:
        return x
    k = np.ones(n)
    return np.convolve(x, k, mode="same") / np.convolve(np.ones(x.size), k, mode="same")


def energy_figure(energy, *, smooth_s: float = 1.0):
    """Power over time (total and per consumer, ``smooth_s`` moving average; the peak is
    marked), energy by consumer (net bars that add up to the total; the drive bar is already
    net of recuperation, which is stated in the title, not drawn again), state of charge over
    time. ``energy`` is ``wmds.powertrain.evaluate_energy``'s result. Returns the Figure."""
    t = energy.t_s
    dt = float(t[1] - t[0]) if t.size > 1 else 1.0
    n = max(1, int(round(smooth_s / dt)))
    minutes = t / 60.0
    s = energy.summary
    fig, (ax_p, ax_e, ax_s) = plt.subplots(3, 1, figsize=(8.0, 9.0), gridspec_kw={"height_ratios": [2, 1.2, 1.2]})
    ax_p.plot(minutes, _smooth(energy["p_total_w"], n) / 1e3, color="k", lw=0.9, label="total")
    for j, (key, label) in enumerate(_CONSUMERS):
        ax_p.plot(minutes, _smooth(energy[key], n) / 1e3, lw=0.7, color=f"C{j}", label=label)
    k = int(np.argmax(energy["p_total_w"]))
    ax_p.plot(minutes[k], energy["p_total_w"][k] / 1e3, "rv", ms=6,
              label=f"peak {s['peak_power_w'] / 1e3:.1f} kW (unsmoothed)")
    ax_p.set_xlabel("time / min")
    ax_p.set_ylabel(f"electric power / kW ({smooth_s:g} s mean)")
    ax_p.legend(fontsize=7, ncol=3)
    ax_p.grid(alpha=0.3)
    by = s["energy_by_consumer_kwh"]
    names = list(by)
    vals = [by[k_] * 1e3 for k_ in by]
    ax_e.bar(names, vals, color=[f"C{j}" for j in range(len(by))])
    for x, v in enumerate(vals):
        ax_e.text(x, v, f"{v:.0f}", ha="center", va="bottom" if v >= 0 else "top", fontsize=7)
    ax_e.axhline(0, color="k", lw=0.6)
    ax_e.set_ylabel("energy / Wh")
    ax_e.set_title(f"{s['energy_kwh']:.3f} kWh in {s['duration_s'] / 60:.1f} min = "
                   f"{s['energy_per_hour_kwh']:.2f} kWh/h (net; {s['recuperated_kwh'] * 1e3:.0f} Wh recuperated)",
                   fontsize=9)
    ax_s.plot(minutes, energy["soc"] * 100, color="C0")
    ax_s.set_xlabel("time / min")
    ax_s.set_ylabel("state of charge / %")
    rt = s["run_time_h"]
    ax_s.set_title(f"{s['accumulator_model']} accumulator, min voltage {s['min_voltage_v']:.0f} V"
                   + (f", run time full to empty {rt:.2f} h" if rt is not None else ""), fontsize=9)
    ax_s.grid(alpha=0.3)
    fig.tight_layout()
    return fig
