"""Numba kernel of the accumulator (equivalent circuit with limits), one pass over a power record.

``par`` (index map :data:`ACC`): capacity (A s), internal resistance (ohm), nominal (continuous)
and peak current (A), peak duration (s), recovery rate of the overload timer (-), power limit
(W), initial state of charge, ideal flag, nominal voltage (V), nominal energy (J).
Checked against the plain-Python ``_accumulator.accumulator_reference``.
"""

from __future__ import annotations

import math

from numba import njit

_ACC_NAMES = ("capacity_as", "r_ohm", "i_nom", "i_peak", "t_peak", "recovery", "p_max", "soc0", "ideal",
              "v_nom", "e_nom_j")
ACC: dict[str, int] = {n: i for i, n in enumerate(_ACC_NAMES)}
N_ACC = len(_ACC_NAMES)


@njit(cache=True)
def ocv_at(soc, soc_tab, v_tab):  # pragma: no cover - jitted
    """Open-circuit voltage by linear interpolation (clamped), V."""
    n = soc_tab.size
    if soc <= soc_tab[0]:
        return v_tab[0]
    if soc >= soc_tab[n - 1]:
        return v_tab[n - 1]
    k = 0
    while soc_tab[k + 1] < soc:
        k += 1
    f = (soc - soc_tab[k]) / (soc_tab[k + 1] - soc_tab[k])
    return v_tab[k] + f * (v_tab[k + 1] - v_tab[k])


@njit(cache=True)
def accumulator_run(par, soc_tab, v_tab, p_dem, dt, soc, volt, cur, p_out, limited):  # pragma: no cover
    """Serve the terminal power demand ``p_dem`` (W, > 0 discharging) step by step.

    Per step: OCV(SoC); |P| <= P_max; current from P = (OCV - R I) I (the smaller root; a demand
    above OCV^2/4R is cut to it); |I| <= I_peak while the overload timer (time spent above
    I_nom, counting down at ``recovery`` x dt below it) is under t_peak, else <= I_nom until it has
    run down to zero; an empty accumulator (SoC <= 0) delivers nothing and a full one takes no
    charge. SoC -= I dt / capacity. Ideal: V = V_nom, no resistance, no limits, SoC from energy.
    Writes the state of charge after the step, terminal voltage, current, delivered power and a
    limit flag (1 where the demand was not served in full).
    """
    cap = par[0]
    r = par[1]
    i_nom = par[2]
    i_peak = par[3]
    t_peak = par[4]
    rec = par[5]
    p_max = par[6]
    s = par[7]
    ideal = par[8] > 0.5
    timer = 0.0
    locked = False
    for k in range(p_dem.size):
        p = p_dem[k]
        lim = 0.0
        if ideal:
            v = par[9]
            i = p / v
            s_new = s - p * dt / par[10]
        else:
            ocv = ocv_at(s, soc_tab, v_tab)
            if p > p_max:
                p = p_max
                lim = 1.0
            elif p < -p_max:
                p = -p_max
                lim = 1.0
            if (s <= 0.0 and p > 0.0) or (s >= 1.0 and p < 0.0):
                p = 0.0
                lim = 1.0
            if r > 0.0:
                disc = ocv * ocv - 4.0 * r * p
                if disc < 0.0:
                    disc = 0.0
                    lim = 1.0
                i = (ocv - math.sqrt(disc)) / (2.0 * r)
            else:
                i = p / ocv
            imax = i_nom if locked else i_peak
            if abs(i) > imax:
                i = imax if i > 0.0 else -imax
                lim = 1.0
            if abs(i) > i_nom:
                timer += dt
                if timer >= t_peak:
                    locked = True
            else:
                timer = max(0.0, timer - rec * dt)
                if timer <= 0.0:
                    locked = False
            v = ocv - r * i
            s_new = s - i * dt / cap
        s = s_new
        soc[k] = s
        volt[k] = v
        cur[k] = i
        p_out[k] = v * i
        limited[k] = lim
    return 0
