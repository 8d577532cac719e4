"""Synthetic manoeuvres for identification and latency studies (03-scenario-cueing.md)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from wmds._errors import ParameterError
from wmds.scenario._motion import Event, VehicleMotion
from wmds.scenario._path import Path, PathBuilder, motion_channels

#: Test matrix of the feasibility thesis (Table 6.1): (acceleration m/s^2, target speed m/s).
TABLE_6_1: tuple[tuple[float, float], ...] = (
    (0.2, 6.0), (0.6, 8.0), (1.2, 10.0), (2.0, 12.0),
    (3.0, 12.0), (4.2, 12.0), (5.6, 12.0), (7.2, 12.0),
)


def _positive(name: str, value: float, *, allow_zero: bool = False) -> float:
    value = float(value)
    ok = value >= 0 if allow_zero else value > 0
    if not (math.isfinite(value) and ok):
        raise ParameterError(f"{name} = {value!r} must be {'non-negative' if allow_zero else 'positive'}.")
    return value


def _time(duration_s: float, sample_rate_hz: float) -> NDArray[np.float64]:
    fs = _positive("sample_rate_hz", sample_rate_hz)
    n = int(math.floor(duration_s * fs + 1e-9)) + 1
    return np.arange(max(n, 2)) / fs


def _phases(t: NDArray[np.float64], v0: float, phases: list[tuple[str, float, float]]):
    """Piecewise-constant acceleration: ``phases`` = (name, duration s, acceleration m/s^2).

    Returns exact v(t) (m/s), s(t) (m), a(t) (m/s^2; a sample on a boundary takes the phase
    that starts there) and the phase start times.
    """
    v = np.full(t.size, v0)
    s = v0 * t
    a = np.zeros(t.size)
    t0, vs, ss = 0.0, v0, 0.0
    starts = []
    for name, dur, acc in phases:
        starts.append((name, t0, t0 + dur))
        m = t >= t0
        tau = np.minimum(t[m] - t0, dur)
        v[m] = vs + acc * tau
        s[m] = ss + vs * tau + 0.5 * acc * tau * tau
        a[m] = np.where(t[m] - t0 < dur, acc, 0.0)
        ss += vs * dur + 0.5 * acc * dur * dur
        vs += acc * dur
        t0 += dur
    after = t >= t0
    v[after] = vs
    s[after] = ss + vs * (t[after] - t0)
    a[after] = 0.0
    return np.maximum(v, 0.0), s, a, starts


def _straight_motion(t, v, s, a, events, source) -> VehicleMotion:
    z = np.zeros(t.size)
    return VehicleMotion(t_s=t, v_mps=v, a_x_mps2=a, a_y_mps2=z, yaw_rate_radps=z,
                         x_m=s, y_m=z, psi_rad=z, events=tuple(events), source=source)


def straight_acceleration(
    a_mps2: float,
    target_speed_mps: float,
    *,
    brake_mps2: float | None = None,
    hold_s: float = 2.0,
    lead_s: float = 1.0,
    tail_s: float = 1.0,
    sample_rate_hz: float = 1000.0,
) -> VehicleMotion:
    """Straight-line acceleration: stand ``lead_s``, accelerate at ``a_mps2`` to
    ``target_speed_mps``, hold ``hold_s``, brake at ``brake_mps2`` (default ``a_mps2``) to
    standstill, stand ``tail_s``. Acceleration steps (infinite jerk), as commanded in the
    thesis' identification runs; see :data:`TABLE_6_1`.
    """
    a = _positive("a_mps2", a_mps2)
    vt = _positive("target_speed_mps", target_speed_mps)
    b = a if brake_mps2 is None else _positive("brake_mps2", brake_mps2)
    phases = [("stand", _positive("lead_s", lead_s, allow_zero=True), 0.0),
              ("accelerate", vt / a, a), ("hold", _positive("hold_s", hold_s, allow_zero=True), 0.0),
              ("brake", vt / b, -b), ("stand", _positive("tail_s", tail_s, allow_zero=True), 0.0)]
    t = _time(sum(p[1] for p in phases), sample_rate_hz)
    v, s, acc, starts = _phases(t, 0.0, phases)
    events = [Event(n, t0, t1, value=p[2]) for (n, t0, t1), p in zip(starts, phases)]
    return _straight_motion(t, v, s, acc, events, f"straight acceleration {a:g} m/s^2 to {vt:g} m/s")


@dataclasses.dataclass(frozen=True)
class SingleTrackParams:
    """Linear single-track (bicycle) model of a compact car; all values [chosen] (typical of a
    1.3 t compact car, e.g. vehicle-dynamics textbooks' examples; not from the theses).

    Attributes
    ----------
    mass_kg : float, kg
        1300.
    yaw_inertia_kgm2 : float, kg m^2
        2000 (about m l_f l_r).
    l_f_m, l_r_m : float, m
        Centre of gravity to front / rear axle, 1.1 / 1.5 (wheelbase 2.6).
    c_f_npr, c_r_npr : float, N/rad
        Cornering stiffness per axle, 80 000 / 100 000 (understeering: characteristic speed
        about 26 m/s).
    steering_ratio : float
        Steering-wheel to road-wheel angle, 15.
    """

    mass_kg: float = 1300.0
    yaw_inertia_kgm2: float = 2000.0
    l_f_m: float = 1.1
    l_r_m: float = 1.5
    c_f_npr: float = 80_000.0
    c_r_npr: float = 100_000.0
    steering_ratio: float = 15.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            _positive(f"SingleTrackParams.{f.name}", getattr(self, f.name))

    @property
    def wheelbase_m(self) -> float:
        return self.l_f_m + self.l_r_m

    @property
    def understeer_gradient_rad_per_mps2(self) -> float:
        """K = m (l_r / c_f - l_f / c_r) / l: road-wheel angle delta = l / R + K a_y, rad/(m/s^2)."""
        p = self
        return p.mass_kg * (p.l_r_m / p.c_f_npr - p.l_f_m / p.c_r_npr) / self.wheelbase_m

    def state_matrices(self, speed_mps: float, *, relaxation_length_m: float | None = None,
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """A, B of x' = A x + B delta (road-wheel angle delta, rad).

        Without relaxation x = (side-slip angle beta rad, yaw rate r rad/s). With a relaxation
        length sigma (m) the axle forces build up over the travelled distance,
        sigma F_y' = v (c alpha - F_y), and x = (beta, r, F_yf N, F_yr N) with
        m v (beta' + r) = F_yf + F_yr, J r' = l_f F_yf - l_r F_yr,
        alpha_f = delta - beta - l_f r / v, alpha_r = -beta + l_r r / v. The steady state is the
        same.
        """
        p, v = self, speed_mps
        m, J, lf, lr, cf, cr = p.mass_kg, p.yaw_inertia_kgm2, p.l_f_m, p.l_r_m, p.c_f_npr, p.c_r_npr
        if relaxation_length_m is None:
            A = np.array([
                [-(cf + cr) / (m * v), (cr * lr - cf * lf) / (m * v * v) - 1.0],
                [(cr * lr - cf * lf) / J, -(cf * lf * lf + cr * lr * lr) / (J * v)],
            ])
            B = np.array([cf / (m * v), cf * lf / J])
            return A, B
        k = v / relaxation_length_m
        A = np.array([
            [0.0, -1.0, 1.0 / (m * v), 1.0 / (m * v)],
            [0.0, 0.0, lf / J, -lr / J],
            [-k * cf, -k * cf * lf / v, -k, 0.0],
            [-k * cr, k * cr * lr / v, 0.0, -k],
        ])
        B = np.array([0.0, 0.0, k * cf, 0.0])
        return A, B

    def response(self, speed_mps: float, dt_s: float, delta_rad: NDArray[np.float64], *,
                 relaxation_length_m: float | None = None) -> NDArray[np.float64]:
        """States (n, 2) or (n, 4) of :meth:`state_matrices` from rest under the road-wheel angle
        ``delta_rad`` sampled at ``dt_s``, discretised exactly (zero-order hold, matrix
        exponential of the augmented system)."""
        from wmds._lti import simulate

        A, B = self.state_matrices(speed_mps, relaxation_length_m=relaxation_length_m)
        ns = A.shape[0]
        return simulate((A, B.reshape(ns, 1), np.eye(ns), np.zeros((ns, 1))), dt_s, np.asarray(delta_rad, float),
                        method="zoh")


def steering_step(
    speed_mps: float,
    steering_wheel_angle_rad: float = math.pi / 2,
    *,
    params: SingleTrackParams | None = None,
    step_time_s: float = 1.0,
    duration_s: float = 6.0,
    sample_rate_hz: float = 1000.0,
) -> VehicleMotion:
    """Steering-wheel angle step at constant speed through the linear single-track model.

    The road-wheel angle ``delta = steering_wheel_angle / steering_ratio`` steps at
    ``step_time_s`` (rounded to a sample); the model is discretised exactly (zero-order hold,
    matrix exponential). Outputs: ``a_y = (F_yf + F_yr) / m = v (beta' + r)`` (linear model),
    ``a_x = -beta a_y`` (second order: the velocity turns in the body frame), yaw rate, the
    path ``psi = int r``, ``x, y = int v (cos, sin)(psi + beta)``. Steady state:
    ``r / delta = v / (l + K v^2)``.
    """
    p = SingleTrackParams() if params is None else params
    v = _positive("speed_mps", speed_mps)
    if not math.isfinite(steering_wheel_angle_rad):
        raise ParameterError("steering_wheel_angle_rad must be finite.")
    t = _time(_positive("duration_s", duration_s), sample_rate_hz)
    dt = t[1] - t[0]
    delta = np.where(t >= _positive("step_time_s", step_time_s, allow_zero=True) - 1e-12,
                     steering_wheel_angle_rad / p.steering_ratio, 0.0)
    x = p.response(v, dt, delta)
    beta, r = x[:, 0], x[:, 1]
    alpha_f = delta - beta - p.l_f_m * r / v
    alpha_r = -beta + p.l_r_m * r / v
    a_lat = (p.c_f_npr * alpha_f + p.c_r_npr * alpha_r) / p.mass_kg
    psi = np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * dt)])
    cx, cy = v * np.cos(psi + beta), v * np.sin(psi + beta)
    xm = np.concatenate([[0.0], np.cumsum(0.5 * (cx[1:] + cx[:-1]) * dt)])
    ym = np.concatenate([[0.0], np.cumsum(0.5 * (cy[1:] + cy[:-1]) * dt)])
    events = (Event("steering-step", float(step_time_s), float(t[-1]), steering_wheel_angle_rad),)
    return VehicleMotion(t_s=t, v_mps=np.full(t.size, v), a_x_mps2=-beta * a_lat, a_y_mps2=a_lat,
                         yaw_rate_radps=r, x_m=xm, y_m=ym, psi_rad=psi, events=events,
                         source=f"steering step {math.degrees(steering_wheel_angle_rad):g} deg at {v:g} m/s")


def lateral_step(
    a_y_mps2: float,
    speed_mps: float,
    *,
    heading: str = "fixed",
    step_time_s: float = 1.0,
    duration_s: float = 5.0,
    sample_rate_hz: float = 1000.0,
) -> VehicleMotion:
    """Step of lateral (perpendicular) acceleration at an initial longitudinal speed.

    ``heading="fixed"``: the body does not yaw (pure translation, as a platform test): the
    velocity (v0, a_y tau) turns in the body frame, ``a_x = 0``, speed ``hypot``. Then ``a_x`` is
    not dv/dt. ``heading="path"``: point mass whose heading follows the path, i.e. a circle of
    curvature ``a_y / v0^2`` at constant speed, ``r = a_y / v0``.
    """
    ay = float(a_y_mps2)
    if not math.isfinite(ay):
        raise ParameterError("a_y_mps2 must be finite.")
    v0 = _positive("speed_mps", speed_mps)
    t = _time(_positive("duration_s", duration_s), sample_rate_hz)
    ts = _positive("step_time_s", step_time_s, allow_zero=True)
    on = t >= ts - 1e-12
    tau = np.where(on, t - ts, 0.0)
    events = (Event("lateral-step", ts, float(t[-1]), ay, heading),)
    src = f"lateral step {ay:g} m/s^2 at {v0:g} m/s ({heading} heading)"
    if heading == "fixed":
        z = np.zeros(t.size)
        return VehicleMotion(t_s=t, v_mps=np.hypot(v0, ay * tau), a_x_mps2=z, a_y_mps2=np.where(on, ay, 0.0),
                             yaw_rate_radps=z, x_m=v0 * t, y_m=0.5 * ay * tau**2, psi_rad=z,
                             events=events, source=src)
    if heading == "path":
        b = PathBuilder().hold(v0 * ts)
        length = v0 * t[-1]
        b.ramp(0.0, ay / v0**2).hold(max(length - v0 * ts, 0.0))
        path = Path(*b.knots(), ds_m=min(0.05, v0 * (t[1] - t[0]) * 10))
        ch = motion_channels(path, v0 * t, np.full(t.size, v0), np.zeros(t.size))
        return VehicleMotion(t_s=t, **ch, events=events, source=src)
    raise ParameterError(f"heading = {heading!r}; use 'fixed' or 'path'.")


def turn_90(
    target_speed_mps: float,
    radius_m: float,
    *,
    direction: str = "left",
    accel_mps2: float = 1.5,
    decel_mps2: float = 2.0,
    approach_m: float = 20.0,
    exit_m: float = 20.0,
    clothoid_m: float | None = None,
    lead_s: float = 1.0,
    tail_s: float = 1.0,
    sample_rate_hz: float = 1000.0,
) -> VehicleMotion:
    """Accelerate from standstill to ``target_speed_mps``, cruise ``approach_m``, turn 90 deg
    (``direction`` left/right) on an arc of ``radius_m`` with clothoid entry and exit
    (``clothoid_m`` each, default ``pi R / 4`` [chosen]: a quarter of the heading change per
    clothoid), cruise ``exit_m``, brake to standstill. Speed is constant through the turn,
    so ``a_y = v^2 / R`` on the arc.
    """
    v = _positive("target_speed_mps", target_speed_mps)
    R = _positive("radius_m", radius_m)
    acc = _positive("accel_mps2", accel_mps2)
    dec = _positive("decel_mps2", decel_mps2)
    if direction not in ("left", "right"):
        raise ParameterError(f"direction = {direction!r}; use 'left' or 'right'.")
    lc = math.pi * R / 4.0 if clothoid_m is None else _positive("clothoid_m", clothoid_m, allow_zero=True)
    angle = math.pi / 2 if direction == "left" else -math.pi / 2
    d_acc, d_dec = v * v / (2 * acc), v * v / (2 * dec)
    b = PathBuilder().hold(d_acc + _positive("approach_m", approach_m, allow_zero=True))
    s_turn0 = b.length
    b.turn(angle, R, lc)
    s_turn1 = b.length
    b.hold(_positive("exit_m", exit_m, allow_zero=True) + d_dec)
    cruise = (b.length - d_acc - d_dec) / v
    phases = [("stand", _positive("lead_s", lead_s, allow_zero=True), 0.0), ("accelerate", v / acc, acc),
              ("cruise", cruise, 0.0), ("brake", v / dec, -dec),
              ("stand", _positive("tail_s", tail_s, allow_zero=True), 0.0)]
    t = _time(sum(p[1] for p in phases), sample_rate_hz)
    vv, s, a, starts = _phases(t, 0.0, phases)
    path = Path(*b.knots(), ds_m=0.01)
    ch = motion_channels(path, s, vv, a)
    t_turn0 = lead_s + v / acc + (s_turn0 - d_acc) / v
    events = [Event(n, t0, t1, value=p[2]) for (n, t0, t1), p in zip(starts, phases)]
    events.append(Event(f"turn-{direction}", t_turn0, t_turn0 + (s_turn1 - s_turn0) / v, R))
    return VehicleMotion(t_s=t, **ch, events=tuple(sorted(events, key=lambda e: e.t_start_s)),
                         source=f"90 deg turn {direction}, R = {R:g} m at {v:g} m/s")


def figure_eight(
    radius_m: float,
    speed_mps: float,
    *,
    laps: int = 1,
    clothoid_m: float | None = None,
    sample_rate_hz: float = 1000.0,
) -> VehicleMotion:
    """Figure eight at constant speed, heading following the path: a left loop then a right
    loop of radius ``radius_m`` (each turning by exactly 2 pi), joined by clothoids of
    ``clothoid_m`` (default ``pi R / 4`` [chosen]; the crossing one is twice as long, from +1/R
    to -1/R). With ``clothoid_m = 0`` the two circles touch (closed path, curvature steps);
    with clothoids each lap returns to the start heading but the path is shifted slightly.
    """
    R = _positive("radius_m", radius_m)
    v = _positive("speed_mps", speed_mps)
    if int(laps) != laps or laps < 1:
        raise ParameterError(f"laps = {laps!r} must be a positive integer.")
    lc = math.pi * R / 4.0 if clothoid_m is None else _positive("clothoid_m", clothoid_m, allow_zero=True)
    if lc > 2 * math.pi * R:
        raise ParameterError(f"clothoid_m = {lc:g} m is longer than a loop (2 pi R = {2 * math.pi * R:g} m).")
    k = 1.0 / R
    b = PathBuilder()
    for _ in range(int(laps)):
        b.ramp(lc, k).hold(2 * math.pi * R - lc).ramp(2 * lc, -k).hold(2 * math.pi * R - lc).ramp(lc, 0.0)
    t = _time(b.length / v, sample_rate_hz)
    path = Path(*b.knots(), ds_m=0.01)
    ch = motion_channels(path, np.minimum(v * t, b.length), np.full(t.size, v), np.zeros(t.size))
    events = (Event("figure-eight", 0.0, float(t[-1]), R, f"{int(laps)} lap(s)"),)
    return VehicleMotion(t_s=t, **ch, events=events, source=f"figure eight R = {R:g} m at {v:g} m/s")


def coasting(
    speed_mps: float,
    *,
    k0_mps2: float = 0.15,
    k1_per_s: float = 0.01,
    lead_s: float = 1.0,
    tail_s: float = 1.0,
    sample_rate_hz: float = 1000.0,
) -> VehicleMotion:
    """Coast from ``speed_mps`` with zero drive torque under F = m (k0 + k1 v) until standstill.

    Cruise ``lead_s`` at constant speed, then ``dv/dt = -(k0 + k1 v)``:
    ``v = (v0 + k0/k1) exp(-k1 tau) - k0/k1`` until ``tau_stop = ln(1 + k1 v0 / k0) / k1``.
    Defaults [chosen] placeholders for the platform on solid rubber tyres: ``k0 = 0.15 m/s^2``
    (rolling resistance coefficient about 0.015), ``k1 = 0.01 1/s`` (viscous losses); the
    powertrain stage identifies the real values from measured coasting.
    """
    v0 = _positive("speed_mps", speed_mps)
    k0 = _positive("k0_mps2", k0_mps2)
    k1 = _positive("k1_per_s", k1_per_s, allow_zero=True)
    lead = _positive("lead_s", lead_s, allow_zero=True)
    t_stop = math.log1p(k1 * v0 / k0) / k1 if k1 > 0 else v0 / k0
    t = _time(lead + t_stop + _positive("tail_s", tail_s, allow_zero=True), sample_rate_hz)
    tau = np.clip(t - lead, 0.0, t_stop)
    if k1 > 0:
        c = v0 + k0 / k1
        v = c * np.exp(-k1 * tau) - k0 / k1
        s_c = c * (-np.expm1(-k1 * tau)) / k1 - k0 * tau / k1
    else:
        v = v0 - k0 * tau
        s_c = v0 * tau - 0.5 * k0 * tau * tau
    v = np.maximum(v, 0.0)
    coasting_on = (t >= lead) & (t - lead < t_stop)
    a = np.where(coasting_on, -(k0 + k1 * v), 0.0)
    s = np.where(t < lead, v0 * t, v0 * lead + s_c)
    events = (Event("cruise", 0.0, lead, v0), Event("coast", lead, lead + t_stop, k0, f"k1 = {k1:g} 1/s"),
              Event("stand", lead + t_stop, float(t[-1])))
    return _straight_motion(t, v, s, a, events, f"coasting from {v0:g} m/s")


#: Name -> manoeuvre function (for ``wmds scenario manoeuvre NAME``).
MANOEUVRES: dict[str, Callable[..., VehicleMotion]] = {
    "straight-acceleration": straight_acceleration,
    "steering-step": steering_step,
    "lateral-step": lateral_step,
    "turn-90": turn_90,
    "figure-eight": figure_eight,
    "coasting": coasting,
}
