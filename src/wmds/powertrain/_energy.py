"""Power and energy of the virtual prototype (07-power-latency.md; docs/powertrain.md).

:func:`evaluate_energy` turns a simulated platform run (and optionally the MCA's tilt) into
electric power per consumer — drives (efficiency map), steering (mechanical power plus holding
power), hexapod (tilt of the moved mass plus standby), low-voltage auxiliaries — and serves the
sum from the accumulator (ideal or equivalent circuit).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wmds._errors import ParameterError
from wmds._signals import Signals
from wmds.design import G, Design
from wmds.platform import WheelDrive
from wmds.powertrain._accumulator import Accumulator, AccumulatorResult, simulate_accumulator
from wmds.powertrain._efficiency import EfficiencyMap

_J_TO_KWH = 1.0 / 3.6e6


@dataclass(frozen=True)
class PowertrainParams:
    """Evaluation choices that are not properties of the design (those are in the design's
    ``[powertrain]`` section, :class:`wmds.design.Powertrain`).

    Attributes
    ----------
    efficiency_map : EfficiencyMap or None
        Overrides the design's ``efficiency_map`` choice (e.g. an identified map).
    accumulator : Accumulator or None
        Overrides ``Accumulator.from_design(design)``.
    wheel_inertia_kgm2 : float or None, kg m^2
        Rotational inertia reduced to the wheel, for the split of the hub power [chosen None:
        the one the platform run used, ``platform.summary["wheel_inertia_kgm2"]``, else
        :class:`wmds.platform.WheelDrive`'s ``inertia_kgm2``].
    soc_empty : float
        State of charge counted as empty for the run time [chosen 0: full to empty, as the
        criterion asks; a real pack would keep a reserve].
    """

    efficiency_map: EfficiencyMap | None = None
    accumulator: Accumulator | None = None
    wheel_inertia_kgm2: float | None = None
    soc_empty: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.soc_empty < 1.0:
            raise ParameterError("PowertrainParams.soc_empty must be within 0 ... 1 (exclusive)")
        if self.wheel_inertia_kgm2 is not None and not self.wheel_inertia_kgm2 > 0:
            raise ParameterError("PowertrainParams.wheel_inertia_kgm2 must be positive")


def holding_coefficients(design: Design) -> tuple[float, float, float]:
    """(p2, p1, p0) of P_hold = p2 T^2 + p1 |T| + p0 for one steering drive, T at the steering
    axis: the design's values, or derived from the loss model (copper loss at the motor torque
    T / i_s, constant controller loss; no speed terms at standstill). The derived defaults use
    the **drive** motor's coefficients ``motor_copper_loss_w_per_nm2`` and ``controller_loss_w``
    for the steering motor [chosen: right for MORPHEUS, whose steering motor is also an EMRAX
    228; a design with a different steering motor should give identified holding coefficients
    (``wmds powertrain identify --experiment holding``)]. The copper-loss derivation gives only
    about 60 W at 60 N m where the thesis's holding experiment spans up to about 1 kW; the
    MORPHEUS presets therefore set ``steering_hold_p1_w_per_nm`` (a linear term, [F/C] 15.7 W/(N m))
    and keep p2, p0 derived, valid up to ``steering_hold_torque_max_nm`` = 60 N m
    (:func:`holding_power_w`; docs/powertrain.md)."""
    pt = design.powertrain
    i_s = design.wheel_unit.steering.gear_ratio
    p2 = pt.steering_hold_p2_w_per_nm2
    p1 = pt.steering_hold_p1_w_per_nm
    p0 = pt.steering_hold_p0_w
    return (pt.motor_copper_loss_w_per_nm2 / i_s ** 2 if p2 is None else p2,
            0.0 if p1 is None else p1,
            pt.controller_loss_w if p0 is None else p0)


def holding_power_w(design: Design, torque_nm) -> np.ndarray:
    """Electric holding power of one steering drive at axis torque T, W.

    P_hold = p2 T^2 + p1 |T| + p0 (:func:`holding_coefficients`). With
    ``powertrain.steering_hold_torque_max_nm`` = T_r set, the regression is used only over the
    range it was identified on: above T_r, P_hold(T_r) + c_cu / i_s^2 (T^2 - T_r^2) (only the
    loss model's copper loss keeps growing)."""
    p2, p1, p0 = holding_coefficients(design)
    t = np.abs(np.asarray(torque_nm, float))
    t_r = design.powertrain.steering_hold_torque_max_nm
    if t_r is None:
        return p2 * t * t + p1 * t + p0
    tc = np.minimum(t, t_r)
    cu = design.powertrain.motor_copper_loss_w_per_nm2 / design.wheel_unit.steering.gear_ratio ** 2
    return p2 * tc * tc + p1 * tc + p0 + cu * (t * t - tc * tc)


def hexapod_power_w(design: Design, t_s, tilt_x_rad, tilt_y_rad) -> tuple[np.ndarray, np.ndarray]:
    """Hexapod estimate: the moved mass m_h (``hexapod.top_plate_mass_kg``) as a point at lever
    l above the centre of tilt; P_mech = d/dt (1/2 m_h l^2 (wx^2 + wy^2) + m_h g l cos tx cos ty);
    electric P = standby + max(P_mech, 0) / eta (no recuperation). Returns (P_el, P_mech), W."""
    pt = design.powertrain
    m, lev = design.hexapod.top_plate_mass_kg, pt.hexapod_lever_m
    tx, ty = np.asarray(tilt_x_rad, float), np.asarray(tilt_y_rad, float)
    if tx.size < 2:
        return np.full(tx.shape, pt.hexapod_standby_w), np.zeros(tx.shape)
    wx, wy = np.gradient(tx, t_s), np.gradient(ty, t_s)
    energy = 0.5 * m * lev * lev * (wx * wx + wy * wy) + m * G * lev * np.cos(tx) * np.cos(ty)
    p_mech = np.gradient(energy, t_s)
    return pt.hexapod_standby_w + np.maximum(p_mech, 0.0) / pt.hexapod_efficiency, p_mech


@dataclass(frozen=True, eq=False)
class EnergyResult(Signals):
    """Output of :func:`evaluate_energy` at the platform's recorded instants.

    Channels (W): ``p_total_w`` (terminal demand), ``p_drive_el_w``, ``p_steering_el_w``,
    ``p_hexapod_el_w``, ``p_auxiliary_w``; per wheel ``p_drive{i}_el_w`` (efficiency map plus
    the controller's constant ``controller_loss_w``), ``p_drive{i}_mech_w``,
    ``p_steer{i}_mech_w``; mechanical split of the drive (hub) power ``p_drive_mech_w`` =
    ``p_wheel_inertia_w`` + ``p_resistance_w`` + ``p_long_slip_w`` + translational power, and
    ``p_body_w`` (sum of tyre force times contact velocity = rate of the body's kinetic energy),
    ``p_lat_slip_w``; steering ``p_steering_mech_w``, ``p_steering_inertia_w``,
    ``p_steering_aligning_w``; ``p_hexapod_mech_w``; accumulator ``soc``, ``v_terminal_v``,
    ``current_a``, ``p_terminal_w``, ``p_internal_loss_w``, ``limited``.

    summary : dict
        ``energy_kwh``, ``energy_per_hour_kwh`` (kWh per hour of the run, i.e. the mean power
        in kW), ``mean_power_w``, ``peak_power_w``, ``min_soc``, ``run_time_h`` (from the
        initial SoC to ``soc_empty``), ``energy_by_consumer_kwh`` {drive, steering, hexapod,
        auxiliaries}, ``peak_power_by_consumer_w``, ``recuperated_kwh``, ``losses_kwh``
        (conversion losses of drives, steering and hexapod plus the accumulator's internal
        loss), ``losses_by_kind_kwh``, ``mechanical_kwh`` (with the steering split
        ``steering_inertia``, ``steering_aligning`` and ``steering_bore_remainder``: the rest,
        bore torque plus split error, as there is no bore-torque channel), ``duration_s``,
        accumulator figures.
    accumulator : AccumulatorResult
    """

    summary: dict
    accumulator: AccumulatorResult = field(repr=False)


def evaluate_energy(design: Design, platform, *, mca=None, params: PowertrainParams | None = None) -> EnergyResult:
    """Electric power and energy of a simulated platform run.

    Parameters
    ----------
    design : Design
        The design the platform was simulated with (powertrain, accumulator, hexapod).
    platform : PlatformResult
        ``simulate_platform``'s result (any ``record_every``; energies are integrated over the
        recorded samples, so keep them at 100 Hz or faster).
    mca : McaResult, optional
        Its ``tilt_x_rad``, ``tilt_y_rad`` drive the hexapod estimate (without: standby only).
    params : PowertrainParams, optional

    Returns
    -------
    EnergyResult
    """
    params = params or PowertrainParams()
    ch = platform.channels
    t = np.asarray(platform.t_s, float)
    if t.size < 2:
        raise ParameterError("evaluate_energy needs a platform run with at least two recorded samples")
    dt = float(t[1] - t[0])
    dur = dt * t.size
    dr = design.wheel_unit.drive
    gear = dr.gear_ratio
    emap = params.efficiency_map or EfficiencyMap.for_design(design)
    jw = params.wheel_inertia_kgm2
    if jw is None:
        jw = getattr(platform, "summary", {}).get("wheel_inertia_kgm2") or WheelDrive.from_design(design).inertia_kgm2
    p_idle = design.powertrain.controller_loss_w  # drive controller in operation: no efficiency, booked apart
    js = design.wheel_unit.steering.inertia_kgm2
    wpos = design.platform.wheel_positions_m()
    vpx, vpy, r = ch["v_p_x_mps"], ch["v_p_y_mps"], ch["yaw_rate_radps"]
    rdot = ch["yaw_acc_radps2"]
    out: dict[str, np.ndarray] = {}
    z = np.zeros(t.size)
    tot = {k: z.copy() for k in ("drive_el", "drive_mech", "steer_el", "steer_mech", "inertia", "res", "long",
                                 "lat", "body", "steer_inertia", "steer_align", "recup")}
    for i in (1, 2, 3):
        torque, omega = ch[f"torque{i}_nm"], ch[f"omega{i}_radps"]
        p_mech = torque * omega
        p_el = emap.electric_power_w(omega * gear, torque / gear) + p_idle
        ts, rate = ch[f"steer_torque{i}_nm"], ch[f"delta_rate{i}_radps"]
        ps_mech = ts * rate
        ps_el = ps_mech + holding_power_w(design, ts)
        out[f"p_drive{i}_el_w"], out[f"p_drive{i}_mech_w"], out[f"p_steer{i}_mech_w"] = p_el, p_mech, ps_mech
        # hub power split: T w = d/dt(J w^2/2) + (-M_R w) + F_x w R_e, and F_x w R_e = F_x v_x + slip
        p_inertia = np.gradient(0.5 * jw * omega * omega, t)
        p_res = -ch[f"resist{i}_nm"] * omega
        d = ch[f"delta{i}_rad"]
        wx, wy = wpos[i - 1]
        cvx, cvy = vpx - r * wy, vpy + r * wx
        vxw = np.cos(d) * cvx + np.sin(d) * cvy
        vyw = -np.sin(d) * cvx + np.cos(d) * cvy
        fx, fy = ch[f"fx{i}_n"], ch[f"fy{i}_n"]
        tot["drive_el"] += p_el
        tot["drive_mech"] += p_mech
        tot["steer_el"] += ps_el
        tot["steer_mech"] += ps_mech
        tot["inertia"] += p_inertia
        tot["res"] += p_res
        tot["long"] += p_mech - p_inertia - p_res - fx * vxw
        tot["lat"] += -fy * vyw
        tot["body"] += fx * vxw + fy * vyw
        tot["steer_inertia"] += js * (np.gradient(rate, t) + rdot) * rate
        tot["steer_align"] += -ch[f"mz{i}_nm"] * rate
        tot["recup"] += np.minimum(p_el, 0.0) + np.minimum(ps_el, 0.0)
    pt = design.powertrain
    if mca is not None:
        tx = np.interp(t, mca.t_s, mca["tilt_x_rad"])
        ty = np.interp(t, mca.t_s, mca["tilt_y_rad"])
        p_hex, p_hex_mech = hexapod_power_w(design, t, tx, ty)
    else:
        p_hex, p_hex_mech = np.full(t.size, pt.hexapod_standby_w), z.copy()
    p_aux = np.full(t.size, pt.auxiliary_power_w)
    p_total = tot["drive_el"] + tot["steer_el"] + p_hex + p_aux
    acc = params.accumulator or Accumulator.from_design(design)
    accr = simulate_accumulator(p_total, dt, acc, t)
    out.update({
        "p_total_w": p_total, "p_drive_el_w": tot["drive_el"], "p_steering_el_w": tot["steer_el"],
        "p_hexapod_el_w": p_hex, "p_auxiliary_w": p_aux, "p_drive_mech_w": tot["drive_mech"],
        "p_wheel_inertia_w": tot["inertia"], "p_resistance_w": tot["res"], "p_long_slip_w": tot["long"],
        "p_lat_slip_w": tot["lat"], "p_body_w": tot["body"], "p_steering_mech_w": tot["steer_mech"],
        "p_steering_inertia_w": tot["steer_inertia"], "p_steering_aligning_w": tot["steer_align"],
        "p_hexapod_mech_w": p_hex_mech,
    })
    for k in ("soc", "v_terminal_v", "current_a", "p_terminal_w", "p_internal_loss_w", "limited"):
        out[k] = accr[k]

    def kwh(p):
        return float(np.sum(p) * dt * _J_TO_KWH)

    energy = kwh(p_total)
    s_acc = accr.summary
    # run time from the initial SoC down to soc_empty: the first crossing if the run gets there,
    # else (the run repeated) the usable nominal energy over the mean power drawn from the cells
    # (terminal power plus internal loss)
    chem_kw = (energy + s_acc["internal_loss_kwh"]) / (dur / 3600.0)
    crossed = np.flatnonzero(accr["soc"] <= params.soc_empty)
    usable = acc.soc_initial - params.soc_empty
    if crossed.size:
        run_time_h = float(t[crossed[0]]) / 3600.0
    elif chem_kw > 0 and usable > 0:
        run_time_h = acc.energy_wh / 1000.0 * usable / chem_kw
    else:
        run_time_h = None  # the run did not discharge the accumulator (or it starts below soc_empty)
    by = {"drive": kwh(tot["drive_el"]), "steering": kwh(tot["steer_el"]), "hexapod": kwh(p_hex),
          "auxiliaries": kwh(p_aux)}
    losses = {
        "drive_conversion": kwh(tot["drive_el"] - tot["drive_mech"]),
        "steering_conversion": kwh(tot["steer_el"] - tot["steer_mech"]),
        "hexapod_conversion": kwh(p_hex - p_hex_mech),
        "accumulator_internal": s_acc["internal_loss_kwh"],
        "driving_resistance": kwh(tot["res"]),
        "longitudinal_slip": kwh(tot["long"]),
        "lateral_slip": kwh(tot["lat"]),
    }
    summary = {
        "design": design.name,
        "duration_s": dur,
        "dt_s": dt,
        "energy_kwh": energy,
        "energy_per_hour_kwh": energy / (dur / 3600.0),
        "mean_power_w": energy / _J_TO_KWH / dur,
        "peak_power_w": float(p_total.max()),
        "min_power_w": float(p_total.min()),
        "peak_drive_power_w": float(max(np.abs(out[f"p_drive{i}_el_w"]).max() for i in (1, 2, 3))),
        "min_soc": s_acc["min_soc"],
        "final_soc": s_acc["final_soc"],
        "run_time_h": run_time_h,
        "energy_by_consumer_kwh": by,
        "peak_power_by_consumer_w": {"drive": float(tot["drive_el"].max()), "steering": float(tot["steer_el"].max()),
                                     "hexapod": float(p_hex.max()), "auxiliaries": float(pt.auxiliary_power_w)},
        "recuperated_kwh": -kwh(tot["recup"]),
        "losses_kwh": (losses["drive_conversion"] + losses["steering_conversion"] + losses["hexapod_conversion"]
                       + losses["accumulator_internal"]),
        "losses_by_kind_kwh": losses,
        "mechanical_kwh": {"drive": kwh(tot["drive_mech"]), "drive_motoring": kwh(np.maximum(tot["drive_mech"], 0)),
                           "drive_generating": kwh(np.minimum(tot["drive_mech"], 0)),
                           "steering": kwh(tot["steer_mech"]), "steering_inertia": kwh(tot["steer_inertia"]),
                           "steering_aligning": kwh(tot["steer_align"]),
                           # no bore-torque channel: what the inertia and aligning parts leave
                           "steering_bore_remainder": kwh(tot["steer_mech"] - tot["steer_inertia"]
                                                          - tot["steer_align"]),
                           "hexapod": kwh(p_hex_mech)},
        "accumulator_model": "ideal" if acc.ideal else "circuit",
        "min_voltage_v": s_acc["min_voltage_v"],
        "max_current_a": s_acc["max_current_a"],
        "accumulator_limited_s": s_acc["limited_s"],
        "unserved_kwh": s_acc["unserved_kwh"],
    }
    return EnergyResult(t, out, summary, accr)
