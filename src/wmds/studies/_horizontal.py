"""The horizontal virtual prototype: scenario -> motion cueing -> motion control -> platform."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from wmds._errors import ParameterError
from wmds._results import Result
from wmds.cueing import IdealMcaParams, McaResult, head_specific_force, ideal_mca
from wmds.design import Design
from wmds.platform import PlatformResult, simulate_platform


@dataclass(frozen=True)
class HorizontalSummary(Result):
    """Headline numbers of :func:`horizontal_run` (``to_dict()``: the ``wmds simulate`` summary).

    Attributes
    ----------
    design : str
        Design name.
    scale : float
        Motion scaling factor s.
    duration_s, dt_s : float, s
        Length and time step of the scenario.
    wall_time_s : float, s
        Wall time of MCA + platform.
    realtime_factor : float
        Simulated time / wall time.
    tracking_rms_mps2 : float, m/s^2
        R.m.s. of the perceived horizontal specific force at the head minus the scaled demand.
    mca_tracking_rms_mps2 : float, m/s^2
        The same for the kinematic MCA alone.
    max_speed_mps : float, m/s
        Top platform speed.
    max_distance_from_origin_m : float, m
        Farthest distance from the origin.
    max_friction_utilisation : float
        Largest |F| / (mu Fz) of any wheel.
    left_driving_area : bool
        Whether the platform left the design's driving area.
    beyond_friction_s, lift_off_s : float, s
        Time with the demand beyond friction, and with a wheel lifted off.
    max_position_error_m : float, m
        Largest position error against the MCA reference.
    max_tilt_rad : float, rad
        Largest tilt of the MCA.
    threshold_violations : mapping
        The MCA's threshold violations (``tilt_rate``, ``tilt_acceleration``,
        ``washout_acceleration``, each with ``count`` and ``duration_s``), as the MCA reports them.
    """

    design: str
    scale: float
    duration_s: float
    dt_s: float
    wall_time_s: float
    realtime_factor: float
    tracking_rms_mps2: float
    mca_tracking_rms_mps2: float
    max_speed_mps: float
    max_distance_from_origin_m: float
    max_friction_utilisation: float
    left_driving_area: bool
    beyond_friction_s: float
    lift_off_s: float
    max_position_error_m: float
    max_tilt_rad: float
    threshold_violations: Mapping[str, Any]


@dataclass(frozen=True, eq=False)
class HorizontalRun:
    """Result of :func:`horizontal_run`.

    Attributes
    ----------
    mca : McaResult
        The motion-cueing output (kinematic reference, tilt).
    platform : PlatformResult
        The simulated platform, sampled every ``record_every`` steps.
    perceived_x_mps2, perceived_y_mps2 : ndarray, m/s^2
        Horizontal specific force at the driver's head in the cockpit frame: the simulated
        platform's specific force at the head combined with the MCA's cockpit tilt (the hexapod
        assumed ideal), at the recorded instants.
    demand_x_mps2, demand_y_mps2 : ndarray, m/s^2
        The scaled demand s a^V at the same instants.
    summary : HorizontalSummary
        Headline numbers (see :func:`horizontal_run`).
    """

    mca: McaResult
    platform: PlatformResult
    perceived_x_mps2: np.ndarray
    perceived_y_mps2: np.ndarray
    demand_x_mps2: np.ndarray
    demand_y_mps2: np.ndarray
    summary: HorizontalSummary


def horizontal_run(
    design: Design,
    motion,
    *,
    scale: float = 0.7,
    mca_params: IdealMcaParams | None = None,
    record_every: int = 1,
) -> HorizontalRun:
    """Run the horizontal chain on a virtual-vehicle motion at the motion's time step.

    Parameters
    ----------
    design : Design
    motion : wmds.scenario.VehicleMotion
        What the virtual car does (uniform time step; 1 kHz for the default accuracy).
    scale : float
        Motion scaling factor s (ignored when ``mca_params`` is given).
    mca_params : IdealMcaParams, optional
    record_every : int
        Keep every n-th platform step in the output (hour-long runs).

    Returns
    -------
    HorizontalRun
        ``summary`` holds ``realtime_factor`` (simulated time / wall time of MCA + platform),
        ``tracking_rms_mps2`` (r.m.s. of the perceived horizontal specific force at the head minus
        the scaled demand), ``max_speed_mps``, ``max_distance_from_origin_m``,
        ``max_friction_utilisation``, ``left_driving_area``, ``threshold_violations`` (of the
        MCA), ``beyond_friction_s``, ``lift_off_s`` and ``max_position_error_m``.
    """
    params = mca_params or IdealMcaParams(scale=scale)
    if motion.t_s.size < 2:
        raise ParameterError("the scenario needs at least two samples")
    wall0 = time.perf_counter()
    mca = ideal_mca(motion.t_s, motion.a_x_mps2, motion.a_y_mps2, motion.yaw_rate_radps,
                    params=params, thresholds=design.perception, driving_area=design.driving_area)
    plat = simulate_platform(design, motion.t_s, mca.channels, record_every=record_every)
    wall = time.perf_counter() - wall0
    idx = np.arange(record_every - 1, motion.t_s.size, record_every)[: plat.t_s.size]
    ch = plat.channels
    px, py = head_specific_force(ch["f_head_x_mps2"], ch["f_head_y_mps2"], 0.0, 0.0, 0.0,
                                 mca["tilt_x_rad"][idx], mca["tilt_y_rad"][idx])
    dx, dy = mca["a_ref_x_mps2"][idx], mca["a_ref_y_mps2"][idx]
    speed = np.hypot(ch["v_x_mps"], ch["v_y_mps"])
    dist = np.hypot(ch["x_m"], ch["y_m"])
    mu = np.column_stack([ch[f"mu_use{i}"] for i in (1, 2, 3)])
    dt = float(motion.t_s[1] - motion.t_s[0])
    duration = float(motion.t_s[-1] - motion.t_s[0])
    summary = HorizontalSummary(
        design=design.name,
        scale=params.scale,
        duration_s=duration,
        dt_s=dt,
        wall_time_s=wall,
        realtime_factor=duration / wall if wall > 0 else float("inf"),
        tracking_rms_mps2=float(np.sqrt(np.mean((px - dx) ** 2 + (py - dy) ** 2))),
        mca_tracking_rms_mps2=mca.summary["tracking_rms_mps2"],
        max_speed_mps=float(speed.max()),
        max_distance_from_origin_m=float(dist.max()),
        max_friction_utilisation=float(mu.max()),
        left_driving_area=bool(not design.driving_area.contains(ch["x_m"], ch["y_m"]).all()),
        beyond_friction_s=plat.summary["beyond_friction_steps"] * dt,
        lift_off_s=plat.summary["lift_off_steps"] * dt,
        max_position_error_m=plat.summary["max_position_error_m"],
        max_tilt_rad=mca.summary["max_tilt_rad"],
        threshold_violations=mca.summary["threshold_violations"],
    )
    return HorizontalRun(mca, plat, px, py, dx, dy, summary)
