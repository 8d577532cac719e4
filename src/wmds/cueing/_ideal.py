"""The WMDS "ideal" motion-cueing algorithm (Betz 2015, used on MORPHEUS; 03-scenario-cueing.md).

Like the classical washout MCA but without a translational high-pass: the unbounded horizontal
workspace lets the platform produce sustained accelerations as real accelerations.

1. Scaling: a_ref = s a^V (horizontal, vehicle body frame); yaw rate scaled by ``yaw_scale``
   (default 1: unscaled, the conservative choice of the theses).
2. Tilt channel, per axis: first-order low-pass LP(a_ref) with time constant T, tilt angle
   asin(a_LP / g), clipped to the maximum tilt, then a second-order rate limiter keeping the tilt
   rate and tilt acceleration within the rotational perception thresholds. The hexapod realises
   the tilt. Tilt angles here are signed so that a positive ``tilt_x`` produces a positive
   specific force along x: cockpit pitch = -tilt_x (nose up, ISO 8855), roll = +tilt_y (roll
   applied after pitch, so the roll target is asin(a_LP,y / (g cos tilt_x))).
3. Translational channel: the part of a_ref not produced by tilt, commanded to the platform in
   its body frame P. The spec writes it in the small-angle form a_ref - g sin(tilt); here it is
   solved exactly from the head's specific force (:func:`head_specific_force`), so the cue at the
   head equals a_ref whenever the platform follows, at any tilt.
4. Washout (earth frame E): a_wo = -k_p p - k_d v, magnitude limited below the translational
   perception threshold and jerk limited, pulls the platform back towards the centre of the
   driving area without the driver noticing.
5. Bookkeeping: specific force at the driver's head (computed from the platform acceleration and
   the cockpit tilt), tracking error against the scaled demand, threshold violations, distance
   from the origin, speed, whether the driving area was left.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._signals import Signals
from wmds.cueing._kernels import ideal_mca_kernel
from wmds.design import G, DrivingArea, PerceptionThresholds

#: Tilt low-pass time constants tuned in the theses for four urban drives (axis 1 = x,
#: axis 2 = y; ranges over the drives, s), by scaling factor. The defaults use the mid-range
#: values, interpolated linearly in s and held constant outside 0.5 ... 1.0.
TILT_TIME_CONSTANTS_S: dict[float, tuple[tuple[float, float], tuple[float, float]]] = {
    0.5: ((0.86, 0.94), (1.05, 1.15)),
    0.7: ((1.07, 1.18), (1.22, 1.34)),
    1.0: ((1.34, 1.49), (1.44, 1.60)),
}

COLUMNS = (
    "a_ref_x_mps2", "a_ref_y_mps2", "tilt_x_rad", "tilt_y_rad", "tilt_rate_x_radps",
    "tilt_rate_y_radps", "tilt_acc_x_radps2", "tilt_acc_y_radps2", "a_cmd_x_mps2", "a_cmd_y_mps2",
    "a_washout_x_mps2", "a_washout_y_mps2", "v_x_mps", "v_y_mps", "x_m", "y_m", "psi_rad",
)


def tilt_time_constants(scale: float) -> tuple[float, float]:
    """Default tilt low-pass time constants (T_x, T_y) for a scaling factor, s.

    Mid-range values of :data:`TILT_TIME_CONSTANTS_S`, linear in ``scale`` between the tuned
    scales and constant outside 0.5 ... 1.0.
    """
    scales = sorted(TILT_TIME_CONSTANTS_S)
    tx = [float(np.mean(TILT_TIME_CONSTANTS_S[s][0])) for s in scales]
    ty = [float(np.mean(TILT_TIME_CONSTANTS_S[s][1])) for s in scales]
    return float(np.interp(scale, scales, tx)), float(np.interp(scale, scales, ty))


@dataclass(frozen=True)
class IdealMcaParams:
    """Parameters of the WMDS ideal MCA (tilt limits come from the design's thresholds).

    Attributes
    ----------
    scale : float, -
        Scaling factor s of the horizontal accelerations (0.7 is the theses' reference).
    yaw_scale : float, -
        Scaling of the yaw rate (default 1: unscaled).
    tilt_time_constant_x_s, tilt_time_constant_y_s : float or None, s
        Tilt low-pass time constants; None takes :func:`tilt_time_constants` of ``scale``.
    washout_acceleration_max_mps2 : float, m/s^2
        Largest washout acceleration, [chosen] 0.15 (0.88 of the 0.17 m/s^2 threshold). With
        0.1 the 60-min urban parcours (seed 0) at s = 0.7 drifts about 200 m from the origin;
        with 0.15 it stays within about 95 m.
    washout_jerk_max_mps3 : float, m/s^3
        Largest rate of change of the washout acceleration, [chosen] 0.1.
    washout_natural_frequency_radps : float, rad/s
        Natural frequency of the washout's position loop, [chosen] 0.05.
    washout_damping_ratio : float, -
        Damping ratio of the washout's position loop, [chosen] 1.0.
    """

    scale: float = 0.7
    yaw_scale: float = 1.0
    tilt_time_constant_x_s: float | None = None
    tilt_time_constant_y_s: float | None = None
    washout_acceleration_max_mps2: float = 0.15
    washout_jerk_max_mps3: float = 0.1
    washout_natural_frequency_radps: float = 0.05
    washout_damping_ratio: float = 1.0

    def __post_init__(self) -> None:
        checks = {
            "scale": (self.scale, 0.0, 2.0),
            "yaw_scale": (self.yaw_scale, 0.0, 2.0),
            "washout_acceleration_max_mps2": (self.washout_acceleration_max_mps2, 0.0, 5.0),
            "washout_jerk_max_mps3": (self.washout_jerk_max_mps3, 0.0, 50.0),
            "washout_natural_frequency_radps": (self.washout_natural_frequency_radps, 0.0, 10.0),
            "washout_damping_ratio": (self.washout_damping_ratio, 0.0, 10.0),
        }
        for name in ("tilt_time_constant_x_s", "tilt_time_constant_y_s"):
            value = getattr(self, name)
            if value is not None:
                checks[name] = (value, 0.0, 60.0)
        for name, (value, lo, hi) in checks.items():
            if not (math.isfinite(value) and lo < value <= hi):
                raise ParameterError(f"{name} = {value!r}: must be in ({lo:g}, {hi:g}]")

    def time_constants(self) -> tuple[float, float]:
        """The tilt low-pass time constants in use (T_x, T_y), s."""
        tx, ty = tilt_time_constants(self.scale)
        return (self.tilt_time_constant_x_s or tx, self.tilt_time_constant_y_s or ty)


@dataclass(frozen=True, eq=False)
class McaResult(Signals):
    """Output of an MCA run: named channels over time and the bookkeeping summary.

    Attributes
    ----------
    t_s : ndarray, s
    channels : dict of str to ndarray
        :data:`COLUMNS` (platform command in P, washout, velocity and position in E, platform
        yaw), plus the specific force at the driver's head in the cockpit frame
        ``f_head_x_mps2``, ``f_head_y_mps2`` and the tracking error ``f_error_x_mps2``,
        ``f_error_y_mps2`` (head specific force minus scaled demand).
    summary : dict
        JSON-ready bookkeeping, keys with units.
    """

    summary: dict


def head_specific_force(a_cmd_x, a_cmd_y, a_wo_x, a_wo_y, psi, tilt_x, tilt_y, g: float = G):
    """Horizontal specific force at the driver (cockpit frame), m/s^2.

    The platform's horizontal acceleration in its frame P (command plus the washout rotated
    from E into P), plus gravity, seen from the cockpit tilted by pitch = -tilt_x and
    roll = tilt_y: f_C = R_x(roll)^T R_y(pitch)^T (a_P + g e_z).
    """
    c, s = np.cos(psi), np.sin(psi)
    ax = a_cmd_x + c * a_wo_x + s * a_wo_y
    ay = a_cmd_y - s * a_wo_x + c * a_wo_y
    ct, st = np.cos(tilt_x), np.sin(tilt_x)  # pitch = -tilt_x
    f1x = ct * ax + st * g
    f1z = -st * ax + ct * g
    cr, sr = np.cos(tilt_y), np.sin(tilt_y)
    return f1x, cr * ay + sr * f1z


def _events(mask: NDArray[np.bool_], dt: float) -> dict[str, float]:
    starts = int(np.count_nonzero(mask[1:] & ~mask[:-1]) + bool(mask[0])) if mask.size else 0
    return {"count": starts, "duration_s": float(np.count_nonzero(mask) * dt)}


def _check_inputs(t_s, a_x, a_y, yaw_rate) -> tuple[np.ndarray, ...]:
    arrays = [np.asarray(v, dtype=np.float64) for v in (t_s, a_x, a_y, yaw_rate)]
    names = ("t_s", "a_x_mps2", "a_y_mps2", "yaw_rate_radps")
    n = arrays[0].size
    for name, arr in zip(names, arrays):
        if arr.ndim != 1 or arr.size != n:
            raise ParameterError(f"{name}: must be a 1-D array of the same length as t_s ({n})")
        if not np.all(np.isfinite(arr)):
            raise ParameterError(f"{name}: contains NaN or inf; clean the scenario first")
    if n < 2:
        raise ParameterError("the scenario needs at least two samples")
    dt = np.diff(arrays[0])
    if np.any(dt <= 0) or np.ptp(dt) > 1e-6 * dt.mean():
        raise ParameterError("t_s must increase uniformly; resample the scenario first")
    return tuple(arrays)


def ideal_mca(
    t_s: ArrayLike,
    a_x_mps2: ArrayLike,
    a_y_mps2: ArrayLike,
    yaw_rate_radps: ArrayLike,
    *,
    params: IdealMcaParams | None = None,
    thresholds: PerceptionThresholds | None = None,
    driving_area: DrivingArea | None = None,
) -> McaResult:
    """Run the WMDS ideal MCA on a virtual-vehicle motion.

    Parameters
    ----------
    t_s : ndarray, s
        Uniform time vector.
    a_x_mps2, a_y_mps2 : ndarray, m/s^2
        Virtual vehicle's horizontal accelerations in its body frame.
    yaw_rate_radps : ndarray, rad/s
        Virtual vehicle's yaw rate.
    params : IdealMcaParams, optional
        Scaling, tilt time constants, washout.
    thresholds : PerceptionThresholds, optional
        Tilt limits (maximum tilt, tilt rate, tilt acceleration) and the translational threshold
        the washout must stay below; defaults to the theses' values.
    driving_area : DrivingArea, optional
        Area whose leaving is reported (default: a circle of 150 m).

    Returns
    -------
    McaResult
    """
    params = params or IdealMcaParams()
    th = thresholds or PerceptionThresholds()
    area = driving_area or DrivingArea(shape="circle", radius_m=150.0)
    t, ax, ay, r = _check_inputs(t_s, a_x_mps2, a_y_mps2, yaw_rate_radps)
    dt = float(t[1] - t[0])
    tx, ty = params.time_constants()
    w = params.washout_natural_frequency_radps
    out = np.empty((t.size, len(COLUMNS)))
    ideal_mca_kernel(
        ax, ay, r, dt, params.scale, params.yaw_scale, -math.expm1(-dt / tx), -math.expm1(-dt / ty), G,
        th.tilt_max_rad, th.tilt_rate_radps, th.tilt_acceleration_radps2,
        params.washout_acceleration_max_mps2, params.washout_jerk_max_mps3, w * w,
        2.0 * params.washout_damping_ratio * w, out,
    )
    ch = {name: out[:, i] for i, name in enumerate(COLUMNS)}
    fx, fy = head_specific_force(ch["a_cmd_x_mps2"], ch["a_cmd_y_mps2"], ch["a_washout_x_mps2"],
                                 ch["a_washout_y_mps2"], ch["psi_rad"], ch["tilt_x_rad"], ch["tilt_y_rad"])
    ch["f_head_x_mps2"], ch["f_head_y_mps2"] = fx, fy
    ch["f_error_x_mps2"] = fx - ch["a_ref_x_mps2"]
    ch["f_error_y_mps2"] = fy - ch["a_ref_y_mps2"]
    return McaResult(t, ch, _summary(ch, dt, params, th, area))


def _summary(ch, dt, params, th, area) -> dict:
    eps = 1e-9
    # the limits act per axis (pitch and roll), so violations are counted per axis
    tilt_rate = np.maximum(np.abs(ch["tilt_rate_x_radps"]), np.abs(ch["tilt_rate_y_radps"]))
    tilt_acc = np.maximum(np.abs(ch["tilt_acc_x_radps2"]), np.abs(ch["tilt_acc_y_radps2"]))
    wo = np.hypot(ch["a_washout_x_mps2"], ch["a_washout_y_mps2"])
    dist = np.hypot(ch["x_m"], ch["y_m"])
    speed = np.hypot(ch["v_x_mps"], ch["v_y_mps"])
    inside = area.contains(ch["x_m"], ch["y_m"])
    err = np.hypot(ch["f_error_x_mps2"], ch["f_error_y_mps2"])
    tilt = np.hypot(ch["tilt_x_rad"], ch["tilt_y_rad"])
    return {
        "scale": params.scale,
        "tilt_time_constants_s": list(params.time_constants()),
        "tracking_rms_mps2": float(np.sqrt(np.mean(err**2))),
        "tracking_max_mps2": float(err.max()),
        "max_tilt_rad": float(tilt.max()),
        "max_tilt_rate_radps": float(tilt_rate.max()),
        "max_washout_mps2": float(wo.max()),
        "max_speed_mps": float(speed.max()),
        "max_distance_from_origin_m": float(dist.max()),
        "left_driving_area": bool(not inside.all()),
        "threshold_violations": {
            "tilt_rate": _events(tilt_rate > th.tilt_rate_radps * (1 + 1e-6) + eps, dt),
            "tilt_acceleration": _events(tilt_acc > th.tilt_acceleration_radps2 * (1 + 1e-6) + eps, dt),
            "washout_acceleration": _events(wo > th.translational_acceleration_mps2, dt),
        },
    }
