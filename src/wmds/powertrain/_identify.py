"""Identification experiments of the powertrain, on the virtual prototype or on measured logs.

Three experiments (07-power-latency.md), each as ``run_*`` (simulate it on the virtual
prototype, returning the log a measurement would give) and ``identify_*`` (fit the log):

- **coasting**: roll out from a set speed with the drives off; fit F_R = m (k0 + k1 v);
- **holding torque**: the steering position is held while an external tangential force is
  raised step-wise; fit P_hold = p2 T^2 + p1 T + p0;
- **constant acceleration** (Table 6.1 matrix): straight runs; the efficiency map of motor +
  controller, eta = P_mech / P_el per grid cell.

CSV logs (one header row, SI units; ``read_log`` checks them):

- coasting: ``t_s``, ``v_mps`` (speed over ground); optional ``coast`` (1 while coasting);
- holding: ``t_s``, ``torque_nm`` (steering-axis torque), ``p_el_w`` (electric power of the
  steering drive); optional ``force_n`` (the applied force, marks the steps);
- acceleration: ``t_s``, ``speed_radps`` (motor speed), ``torque_nm`` (motor torque), ``p_el_w``
  (electric power of that motor + controller); optional ``p_mech_w`` (else speed x torque).
  Several drives may be stacked in one file.
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

from wmds._errors import InputFileError, ParameterError
from wmds.design import Design
from wmds.powertrain._efficiency import EfficiencyMap, MotorLossModel
from wmds.powertrain._energy import holding_coefficients, holding_power_w

LOG_COLUMNS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "coasting": (("t_s", "v_mps"), ("coast",)),
    "holding": (("t_s", "torque_nm", "p_el_w"), ("force_n",)),
    "acceleration": (("t_s", "speed_radps", "torque_nm", "p_el_w"), ("p_mech_w",)),
}
"""Required and optional CSV columns per experiment."""


def read_log(path: str | Path, experiment: str) -> dict[str, np.ndarray]:
    """Read a measured CSV log of an experiment (columns :data:`LOG_COLUMNS`)."""
    if experiment not in LOG_COLUMNS:
        raise ParameterError(f"unknown experiment {experiment!r}; choose one of {', '.join(LOG_COLUMNS)}")
    need, opt = LOG_COLUMNS[experiment]
    p = Path(path)
    try:
        with p.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise InputFileError(f"cannot read {p}: {exc.strerror}") from None
    if len(rows) < 3:
        raise InputFileError(f"{p}: needs a header row and at least two data rows")
    head = [h.strip() for h in rows[0]]
    missing = [c for c in need if c not in head]
    if missing:
        raise InputFileError(f"{p}: missing column(s) {', '.join(missing)}; a {experiment} log needs "
                             f"{', '.join(need)} (optional {', '.join(opt)})")
    out = {}
    for c in need + tuple(o for o in opt if o in head):
        j = head.index(c)
        try:
            out[c] = np.array([float(r[j]) for r in rows[1:] if r])
        except (ValueError, IndexError):
            raise InputFileError(f"{p}: column {c!r} holds a non-numeric or missing value") from None
        if not np.all(np.isfinite(out[c])):
            raise InputFileError(f"{p}: column {c!r} contains NaN or inf")
    if experiment != "acceleration" and np.any(np.diff(out["t_s"]) <= 0):
        raise InputFileError(f"{p}: t_s must increase strictly")
    return out


def rotating_mass_kg(design: Design, wheel_inertia_kgm2: float | None = None, radius_m: float | None = None) -> float:
    """Mass equivalent of the three wheels' rotational inertia, 3 J_w / R^2, kg (default J_w:
    the platform's, :class:`wmds.platform.WheelDrive`; default R: the design's tyre radius)."""
    from wmds.platform import WheelDrive

    jw = WheelDrive.from_design(design).inertia_kgm2 if wheel_inertia_kgm2 is None else wheel_inertia_kgm2
    r = design.wheel_unit.tyre.radius_m if radius_m is None else radius_m
    return 3.0 * jw / r ** 2


def virtual_rotating_mass_kg(design: Design) -> float:
    """:func:`rotating_mass_kg` of the virtual prototype: its wheels roll on the Magic Formula
    tyre that ``simulate_platform`` uses by default (``MagicFormula.for_tyre``, the design's
    unloaded radius)."""
    from wmds.tyre import MagicFormula

    return rotating_mass_kg(design, radius_m=float(MagicFormula.for_tyre(design.wheel_unit.tyre)["UNLOADED_RADIUS"]))


# ----------------------------------------------------------------------------- coasting
def run_coasting(design: Design, *, speed_mps: float = 8.0, duration_s: float | None = None,
                 dt_s: float = 1e-3, record_every: int = 10) -> dict[str, np.ndarray]:
    """Coast the virtual prototype from ``speed_mps`` along x with the drives off
    (``PlatformParams(coast=True)``, feedback gains zero so that the growing distance to the
    constant-speed reference does not steer the wheels); returns the log ``t_s``, ``v_mps``, ``coast``.
    Default duration: until the analytic F_R roll-out (with the rotating mass) would stop."""
    from wmds.platform import PlatformParams, simulate_platform

    if not speed_mps > 0:
        raise ParameterError("speed_mps must be positive")
    pt = design.powertrain
    m = design.platform.mass_kg
    c = m / (m + virtual_rotating_mass_kg(design))
    k0, k1 = c * pt.resistance_k0_mps2, c * pt.resistance_k1_per_s
    if duration_s is None:
        if k0 <= 0 and k1 <= 0:
            raise ParameterError("the design has no driving resistance; give duration_s")
        duration_s = (math.log1p(k1 * speed_mps / k0) / k1 if k1 > 0 else speed_mps / k0) if k0 > 0 else 5.0 / k1
    n = int(round(duration_s / dt_s))
    t = np.arange(1, n + 1) * dt_s
    z = np.zeros(n)
    res = simulate_platform(design, t, {"a_cmd_x_mps2": z, "a_cmd_y_mps2": z}, initial={"v_x_mps": speed_mps},
                            params=PlatformParams(coast=True, k_v_1ps=0.0, k_p_1ps2=0.0, k_r_1ps=0.0,
                                                  k_psi_1ps2=0.0), record_every=record_every)
    v = np.hypot(res["v_x_mps"], res["v_y_mps"])
    return {"t_s": np.concatenate([[0.0], res.t_s]), "v_mps": np.concatenate([[speed_mps], v]),
            "coast": np.ones(res.t_s.size + 1)}


def identify_coasting(log: dict[str, np.ndarray], *, mass_kg: float, rotating_mass_kg: float = 0.0,
                      v_min_mps: float = 0.3) -> dict:
    """Fit k0, k1 of F_R = m (k0 + k1 v) to a roll-out.

    The roll-out obeys (m + m_rot) dv/dt = -m (k0 + k1 v); integrated from the first coasting
    sample, v_k - v_0 = -c0 (t_k - t_0) - c1 int_0^t v dt with c = k m / (m + m_rot), linear least
    squares without differentiating the (noisy) speed. Samples below ``v_min_mps`` are left out
    (near standstill the wheel-speed sign is smoothed) [chosen 0.3 m/s].

    Returns ``k0_mps2``, ``k1_per_s``, ``rms_residual_mps``, ``samples``, ``speed_range_mps``.
    """
    t, v = np.asarray(log["t_s"], float), np.asarray(log["v_mps"], float)
    use = np.ones(t.size, bool) if "coast" not in log else np.asarray(log["coast"]) > 0.5
    k_start = int(np.argmax(np.where(use, v, -np.inf)))  # coasting starts at the highest speed
    idx = np.arange(t.size)
    use &= (idx >= k_start) & (v >= v_min_mps)
    # the first contiguous stretch only
    sel = idx[use]
    if sel.size < 10:
        raise InputFileError(f"coasting: only {sel.size} samples above {v_min_mps} m/s while coasting; need >= 10")
    gaps = np.flatnonzero(np.diff(sel) > 1)
    if gaps.size:
        sel = sel[: gaps[0] + 1]
    tt, vv = t[sel], v[sel]
    integ = np.concatenate([[0.0], np.cumsum(0.5 * (vv[1:] + vv[:-1]) * np.diff(tt))])
    a = np.column_stack([-(tt - tt[0]), -integ])
    coef, *_ = np.linalg.lstsq(a, vv - vv[0], rcond=None)
    scale = (mass_kg + rotating_mass_kg) / mass_kg
    resid = vv - vv[0] - a @ coef
    return {"k0_mps2": float(coef[0] * scale), "k1_per_s": float(coef[1] * scale),
            "rms_residual_mps": float(np.sqrt(np.mean(resid ** 2))), "samples": int(sel.size),
            "speed_range_mps": [float(vv.min()), float(vv.max())], "mass_kg": mass_kg,
            "rotating_mass_kg": rotating_mass_kg}


# ----------------------------------------------------------------------------- holding torque
def run_holding(design: Design, *, lever_m: float = 0.3, force_steps_n: tuple[float, ...] | None = None,
                step_s: float = 1.0, dt_s: float = 1e-3, noise_w: float = 0.0, seed: int = 0,
                loss: MotorLossModel | None = None) -> dict[str, np.ndarray]:
    """Holding-torque test on the virtual prototype's steering drive.

    The wheel unit is lifted (no tyre moments); its steering drive (the rig of
    :class:`wmds.platform.SteeringDrive`) holds delta = 0 while an external tangential force F at
    lever ``lever_m`` [chosen 0.3 m] is raised step-wise (default 0 ... 80 % of the drive's torque
    limit in 9 steps; 0 ... ``powertrain.steering_hold_torque_max_nm`` where the design sets the
    range of its holding experiment, as the MORPHEUS presets do). The electric power of the steering drive is the energy model's
    (:func:`wmds.powertrain.evaluate_energy`): P_el = T delta_dot + P_hold(|T|) with the design's
    holding coefficients (:func:`holding_coefficients`), so that the test recovers what the energy
    model uses, also where the design sets them explicitly (MORPHEUS: p1 from the thesis's
    holding experiment); with ``loss`` given, the loss model's instead (motor side: T / i_s,
    w i_s). Plus optional Gaussian measurement noise. Returns ``t_s``, ``force_n``,
    ``torque_nm`` (drive torque at the axis, opposing the external one), ``p_el_w``, ``delta_rad``.
    """
    from wmds.platform import SteeringDrive

    drive = SteeringDrive.from_design(design)
    if force_steps_n is None:
        t_top = design.powertrain.steering_hold_torque_max_nm
        t_top = 0.8 * drive.torque_max_nm if t_top is None else min(t_top, 0.8 * drive.torque_max_nm)
        force_steps_n = tuple(np.linspace(0.0, t_top / lever_m, 9))
    i_s = design.wheel_unit.steering.gear_ratio
    n_step = int(round(step_s / dt_s))
    n = n_step * len(force_steps_n)
    force = np.repeat(np.asarray(force_steps_n, float), n_step)
    t = np.arange(1, n + 1) * dt_s
    rig = drive.simulate(t, {"delta_ref_rad": np.zeros(n), "external_torque_nm": force * lever_m}, dt_s=dt_s)
    torque, delta, p_mech_rate = rig["torque_nm"], rig["delta_rad"], rig["delta_rate_radps"]
    if loss is None:
        p_el = torque * p_mech_rate + holding_power_w(design, torque)
    else:
        p_el = loss.electric_power_w(p_mech_rate * i_s, torque / i_s)
    if noise_w > 0:
        p_el = p_el + np.random.default_rng(seed).normal(0.0, noise_w, n)
    return {"t_s": t, "force_n": force, "torque_nm": torque, "p_el_w": p_el,
            "delta_rad": delta}


def identify_holding(log: dict[str, np.ndarray], *, settle_s: float = 0.3) -> dict:
    """Fit P_hold = p2 T^2 + p1 |T| + p0 (least squares).

    With a ``force_n`` column the fit uses one mean per force step, leaving out the first
    ``settle_s`` after each change [chosen 0.3 s: the position loop settles in about 0.1 s];
    without it every sample. Returns ``p2_w_per_nm2``, ``p1_w_per_nm``, ``p0_w``,
    ``rms_residual_w``, ``points``.
    """
    t = np.asarray(log["t_s"], float)
    tq = np.abs(np.asarray(log["torque_nm"], float))
    p = np.asarray(log["p_el_w"], float)
    if "force_n" in log:
        f = np.asarray(log["force_n"], float)
        edges = np.concatenate([[0], np.flatnonzero(np.diff(f) != 0) + 1, [f.size]])
        xs, ys = [], []
        for a, b in zip(edges[:-1], edges[1:]):
            keep = np.arange(a, b)[t[a:b] >= t[a] + settle_s]
            if keep.size:
                xs.append(tq[keep].mean())
                ys.append(p[keep].mean())
        x, y = np.array(xs), np.array(ys)
    else:
        x, y = tq, p
    if x.size < 3:
        raise InputFileError(f"holding: {x.size} torque levels; need at least 3 for a quadratic fit")
    c = np.polyfit(x, y, 2)
    resid = y - np.polyval(c, x)
    return {"p2_w_per_nm2": float(c[0]), "p1_w_per_nm": float(c[1]), "p0_w": float(c[2]),
            "rms_residual_w": float(np.sqrt(np.mean(resid ** 2))), "points": int(x.size),
            "torque_range_nm": [float(x.min()), float(x.max())]}


# ----------------------------------------------------------------------------- efficiency map
def run_acceleration(design: Design, *, matrix: tuple[tuple[float, float], ...] | None = None,
                     dt_s: float = 1e-3, record_every: int = 10, noise_w: float = 0.0, seed: int = 0,
                     loss: MotorLossModel | None = None) -> dict[str, np.ndarray]:
    """Constant-acceleration runs (default :data:`wmds.scenario.TABLE_6_1`) of the virtual
    prototype, straight along x without motion cueing; target speeds above the design's
    ``operation.max_speed_mps`` are capped to it. Every drive's motor speed and torque with
    the loss model's electric power (optional noise), all runs and drives stacked: ``t_s``,
    ``speed_radps``, ``torque_nm``, ``p_mech_w``, ``p_el_w``."""
    from wmds.platform import simulate_platform
    from wmds.scenario import TABLE_6_1, straight_acceleration

    loss = loss or MotorLossModel.from_design(design)
    gear = design.wheel_unit.drive.gear_ratio
    cols: dict[str, list] = {k: [] for k in ("t_s", "speed_radps", "torque_nm", "p_mech_w", "p_el_w")}
    for a, v in (matrix or TABLE_6_1):
        m = straight_acceleration(a, min(v, design.operation.max_speed_mps), sample_rate_hz=1.0 / dt_s)
        res = simulate_platform(design, m.t_s, {"a_cmd_x_mps2": m.a_x_mps2, "a_cmd_y_mps2": m.a_y_mps2},
                                record_every=record_every)
        for i in (1, 2, 3):
            w = res[f"omega{i}_radps"] * gear
            tq = res[f"torque{i}_nm"] / gear
            cols["t_s"].append(res.t_s)
            cols["speed_radps"].append(w)
            cols["torque_nm"].append(tq)
            cols["p_mech_w"].append(w * tq)
            cols["p_el_w"].append(loss.electric_power_w(w, tq))
    out = {k: np.concatenate(v) for k, v in cols.items()}
    if noise_w > 0:
        out["p_el_w"] = out["p_el_w"] + np.random.default_rng(seed).normal(0.0, noise_w, out["p_el_w"].size)
    return out


def identify_efficiency_map(log: dict[str, np.ndarray], speed_radps, torque_nm, *, min_samples: int = 5,
                            p_min_w: float = 50.0, idle_w: float = 0.0) -> tuple[EfficiencyMap, np.ndarray]:
    """Efficiency map eta = sum w P_mech / sum w (P_el - P_idle) of the motoring samples around
    each grid point.

    Each sample (P_mech > ``p_min_w`` [chosen 50 W: below it the ratio is noise]) is spread over
    the four grid points of its cell with bilinear weights w (the weights the map's
    interpolation uses, so a sample counts most at its nearest grid point and the light-load
    cells are not biased towards one side); grid points with a weight sum below
    ``min_samples`` are not identified and take the value of the nearest identified point (grid
    distance) so that the map is complete. ``idle_w``: the controller's constant idle power
    (measured at standstill), subtracted from P_el because the energy model books it apart
    (an idle loss is no efficiency; ``powertrain.controller_loss_w``). Generating operation is
    assumed symmetric.

    Returns ``(map, identified)``, ``identified`` a boolean (ns, nt) mask.
    """
    s_ax, t_ax = np.asarray(speed_radps, float), np.asarray(torque_nm, float)
    w = np.abs(np.asarray(log["speed_radps"], float))
    tq = np.abs(np.asarray(log["torque_nm"], float))
    pe = np.asarray(log["p_el_w"], float) - idle_w
    pm = np.asarray(log["p_mech_w"], float) if "p_mech_w" in log else w * tq * np.sign(
        np.asarray(log["speed_radps"], float) * np.asarray(log["torque_nm"], float))
    ok = (pm > p_min_w) & (pe > 0)

    def cell(ax, x):  # lower grid index and fraction within the cell (clamped to the grid)
        x = np.clip(x, ax[0], ax[-1])
        k = np.clip(np.searchsorted(ax, x, side="right") - 1, 0, ax.size - 2)
        return k, (x - ax[k]) / (ax[k + 1] - ax[k])

    (i, fi), (j, fj) = cell(s_ax, w[ok]), cell(t_ax, tq[ok])
    shape = (s_ax.size, t_ax.size)
    num = np.zeros(shape)
    den = np.zeros(shape)
    cnt = np.zeros(shape)
    for di, wi in ((0, 1.0 - fi), (1, fi)):
        for dj, wj in ((0, 1.0 - fj), (1, fj)):
            wt = wi * wj
            np.add.at(num, (i + di, j + dj), wt * pm[ok])
            np.add.at(den, (i + di, j + dj), wt * pe[ok])
            np.add.at(cnt, (i + di, j + dj), wt)
    identified = cnt >= min_samples
    if not identified.any():
        raise InputFileError("acceleration: no grid cell has enough motoring samples; check the log's units "
                             "(motor speed rad/s, motor torque N m, power W)")
    eta = np.where(identified, num / np.where(den > 0, den, 1.0), np.nan)
    eta = np.clip(eta, 0.0, 1.0)
    known = np.argwhere(identified)
    for a, b in np.argwhere(~identified):
        k = np.argmin((known[:, 0] - a) ** 2 + (known[:, 1] - b) ** 2)
        eta[a, b] = eta[tuple(known[k])]
    return EfficiencyMap(s_ax, t_ax, eta), identified


# ----------------------------------------------------------------------------- one experiment, end to end
EXPERIMENTS = ("coasting", "holding", "acceleration")
"""The identification experiments of :func:`identify_experiment`."""


def identify_experiment(design: Design, experiment: str, *, file: str | os.PathLike | None = None,
                        virtual: bool = False, map_out: str | os.PathLike | None = None) -> dict:
    """Run one identification experiment of the feasibility thesis on a measured log (``file``) or
    on the virtual prototype (``virtual``), and identify its parameters; a JSON-ready dict.

    ``experiment``: ``"coasting"`` (driving resistance k0, k1; :func:`identify_coasting`),
    ``"holding"`` (steering holding power p2, p1, p0; :func:`identify_holding`) or
    ``"acceleration"`` (efficiency map; :func:`identify_efficiency_map`, written as CSV to
    ``map_out`` if given). With ``virtual`` the design's true values come along (``true_*``).

    Raises
    ------
    ParameterError
        Unknown experiment, or neither or both of ``file`` and ``virtual``.
    InputFileError
        A log that cannot be read.
    """

    if experiment not in EXPERIMENTS:
        raise ParameterError(f"--experiment {experiment!r}: choose one of {', '.join(EXPERIMENTS)}")
    if (file is None) == (not virtual):
        raise ParameterError("give either a measured CSV FILE or --virtual (simulate the experiment)")
    log = read_log(Path(file), experiment) if file is not None else None
    source = str(file) if file is not None else f"virtual prototype ({design.name})"
    pt = design.powertrain
    res: dict = {"experiment": experiment, "source": source, "design": design.name}
    if experiment == "coasting":
        log = log if log is not None else run_coasting(design)
        m_rot = virtual_rotating_mass_kg(design) if virtual else rotating_mass_kg(design)
        fit = identify_coasting(log, mass_kg=design.platform.mass_kg, rotating_mass_kg=m_rot)
        res.update(fit)
        if virtual:
            res["true_k0_mps2"], res["true_k1_per_s"] = pt.resistance_k0_mps2, pt.resistance_k1_per_s
    elif experiment == "holding":
        log = log if log is not None else run_holding(design)
        res.update(identify_holding(log))
        if virtual:
            res["true_p2_w_per_nm2"], res["true_p1_w_per_nm"], res["true_p0_w"] = holding_coefficients(design)
    else:
        log = log if log is not None else run_acceleration(design)
        # the grid of the design's loss-model map (for --virtual also the reference: the loss model is the truth)
        grid = EfficiencyMap.for_design(design.model_copy(
            update={"powertrain": pt.model_copy(update={"efficiency_map": "loss-model"})}))
        # the controller's idle power is booked apart from the map (no efficiency): subtract it
        emap, ok = identify_efficiency_map(log, grid.speed_radps, grid.torque_nm, idle_w=pt.controller_loss_w)
        res.update({"grid_points": int(ok.size), "identified_points": int(ok.sum()),
                    "speed_radps": emap.speed_radps.tolist(), "torque_nm": emap.torque_nm.tolist(),
                    "efficiency": emap.efficiency.tolist(), "identified": ok.tolist(),
                    "max_efficiency": float(emap.efficiency[ok].max())})
        if virtual:
            err = np.abs(emap.efficiency - grid.efficiency)[ok & (grid.torque_nm[None, :] >= 0.05 * grid.torque_nm[-1])]
            res["max_abs_error_vs_loss_model_map_above_5pct_torque"] = float(err.max()) if err.size else None
        if map_out is not None:
            emap.write_csv(map_out)
            res["map_file"] = str(map_out)
    return res
