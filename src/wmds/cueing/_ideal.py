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
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._model import ModelState, one_sample, run_times, step_time
from wmds._signals import Signals
from wmds._validate import signal, time_vector
from wmds.cueing._kernels import OUT, PAR, STATE, ideal_mca_kernel
from wmds.design import G, Design, DrivingArea, PerceptionThresholds

#: Tilt low-pass time constants tuned in the theses for four urban drives (axis 1 = x,
#: axis 2 = y; ranges over the drives, s), by scaling factor. The defaults use the mid-range
#: values, interpolated linearly in s and held constant outside 0.5 ... 1.0.
TILT_TIME_CONSTANTS_S: dict[float, tuple[tuple[float, float], tuple[float, float]]] = {
    0.5: ((0.86, 0.94), (1.05, 1.15)),
    0.7: ((1.07, 1.18), (1.22, 1.34)),
    1.0: ((1.34, 1.49), (1.44, 1.60)),
}

COLUMNS = OUT.names
"""Kernel channels of the ideal MCA (then ``f_head_*`` and ``f_error_*``)."""

INPUTS = ("a_x_mps2", "a_y_mps2", "yaw_rate_radps")
"""Input channels of the MCA: the virtual vehicle's body-frame accelerations and yaw rate."""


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
    state : IdealMcaState or None
        The ideal MCA's state after the last sample (None for the classical MCA).
    """

    summary: dict
    state: IdealMcaState | None = field(default=None, repr=False)


@dataclass(frozen=True, eq=False)
class IdealMcaState(ModelState):
    """State of :class:`IdealMca`: tilt low-pass outputs ``lp_x_mps2, lp_y_mps2``, cockpit tilt and
    tilt rate per axis, the platform's yaw ``psi_rad``, position ``x_m, y_m`` and velocity
    ``v_x_mps, v_y_mps`` (E) and the washout acceleration (E)."""

    LAYOUT = STATE


@dataclass(frozen=True)
class IdealMca:
    """The WMDS ideal MCA as a stepped model (contract of ``wmds._model``).

    Attributes
    ----------
    params : IdealMcaParams
    thresholds : PerceptionThresholds
        Tilt limits and the translational threshold the washout stays below.
    driving_area : DrivingArea
        Area whose leaving the summary reports.
    """

    params: IdealMcaParams = field(default_factory=IdealMcaParams)
    thresholds: PerceptionThresholds = field(default_factory=PerceptionThresholds)
    driving_area: DrivingArea = field(default_factory=lambda: DrivingArea(shape="circle", radius_m=150.0))

    @classmethod
    def from_design(cls, design: Design, params: IdealMcaParams | None = None, *, scale: float | None = None) -> IdealMca:
        """The MCA with the design's perception thresholds and driving area (``scale`` sets the
        scaling factor of default parameters)."""
        if params is None:
            params = IdealMcaParams() if scale is None else IdealMcaParams(scale=scale)
        return cls(params, design.perception, design.driving_area)

    def parameter_array(self, dt_s: float) -> NDArray[np.float64]:
        """The kernel's parameters at the time step ``dt_s`` (layout ``_kernels.PAR``)."""
        p, th = self.params, self.thresholds
        tx, ty = p.time_constants()
        w = p.washout_natural_frequency_radps
        return PAR.pack(
            scale=p.scale, yaw_scale=p.yaw_scale, alpha_x=-math.expm1(-dt_s / tx), alpha_y=-math.expm1(-dt_s / ty),
            g_mps2=G, tilt_max_rad=th.tilt_max_rad, tilt_rate_max_radps=th.tilt_rate_radps,
            tilt_acc_max_radps2=th.tilt_acceleration_radps2, washout_acc_max_mps2=p.washout_acceleration_max_mps2,
            washout_jerk_max_mps3=p.washout_jerk_max_mps3, washout_kp_1ps2=w * w,
            washout_kd_1ps=2.0 * p.washout_damping_ratio * w,
        )

    def initial_state(self, *, a_x_mps2: float = 0.0, a_y_mps2: float = 0.0) -> IdealMcaState:
        """At rest at the origin, untilted, with the tilt low-passes settled on the (scaled) vehicle
        acceleration ``a_x_mps2, a_y_mps2`` (a run without a state starts from its first sample)."""
        vals = STATE.empty()
        vals[STATE.lp_x_mps2] = self.params.scale * float(a_x_mps2)
        vals[STATE.lp_y_mps2] = self.params.scale * float(a_y_mps2)
        if not np.all(np.isfinite(vals)):
            raise ParameterError("initial_state: accelerations must be finite")
        return IdealMcaState(vals)

    def step(self, state: IdealMcaState, inputs: Mapping[str, ArrayLike], dt_s: float) -> McaResult:
        """Consume one input sample ``dt_s`` after ``state``."""
        return self.simulate(step_time(state, dt_s), one_sample(inputs, INPUTS), state, dt_s=dt_s)

    def simulate(self, t_s: ArrayLike, inputs: Mapping[str, ArrayLike], state: IdealMcaState | None = None,
                 *, dt_s: float | None = None) -> McaResult:
        """Consume the samples of ``t_s`` with inputs ``a_x_mps2, a_y_mps2, yaw_rate_radps`` (virtual
        vehicle, body frame); the summary covers these samples.

        Returns
        -------
        McaResult
            With ``state`` after the last sample (resuming from it equals one pass).
        """
        t, dt = run_times(t_s, state, dt_s)
        missing = [c for c in INPUTS if c not in inputs]
        if missing:
            raise ParameterError(f"inputs need {', '.join(INPUTS)}; missing {', '.join(missing)}")
        ax, ay, r = (signal(inputs[c], name=c, n=t.size) for c in INPUTS)
        if state is None:
            state = self.initial_state(a_x_mps2=ax[0], a_y_mps2=ay[0])
        st = state.writable()
        out = np.empty((t.size, OUT.size))
        ideal_mca_kernel(self.parameter_array(dt), st, ax, ay, r, dt, out)
        ch = {name: out[:, i] for i, name in enumerate(COLUMNS)}
        fx, fy = head_specific_force(ch["a_cmd_x_mps2"], ch["a_cmd_y_mps2"], ch["a_washout_x_mps2"],
                                     ch["a_washout_y_mps2"], ch["psi_rad"], ch["tilt_x_rad"], ch["tilt_y_rad"])
        ch["f_head_x_mps2"], ch["f_head_y_mps2"] = fx, fy
        ch["f_error_x_mps2"] = fx - ch["a_ref_x_mps2"]
        ch["f_error_y_mps2"] = fy - ch["a_ref_y_mps2"]
        summary = _summary(ch, dt, self.params, self.thresholds, self.driving_area)
        return McaResult(t, ch, summary, state.after(st, t[-1], dt, t.size))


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
    t, _ = time_vector(t_s)
    names = ("a_x_mps2", "a_y_mps2", "yaw_rate_radps")
    return (t, *(signal(v, name=nm, n=t.size) for nm, v in zip(names, (a_x, a_y, yaw_rate))))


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
    area = driving_area or DrivingArea(shape="circle", radius_m=150.0)
    model = IdealMca(params or IdealMcaParams(), thresholds or PerceptionThresholds(), area)
    return model.simulate(t_s, {"a_x_mps2": a_x_mps2, "a_y_mps2": a_y_mps2, "yaw_rate_radps": yaw_rate_radps})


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
