"""The wheel unit's drives as objects of their own: the steering drive and the wheel drive.

Both are built from the design (``design.wheel_unit.steering`` / ``.drive``, every tuning value a
documented schema field) and pack the parameter block the platform kernel reads
(``_kernels.STEER`` / ``_kernels.DRIVE``). The steering drive is also a stepped model of its own
(the steering rig: a lifted wheel unit following a target angle against an external torque), which
the latency study (time-optimal step time) and the powertrain's holding experiment use directly.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import DesignError, ParameterError
from wmds._model import ModelState, one_sample, run_times, step_time
from wmds._signals import Signals
from wmds._validate import signal
from wmds.design import Design
from wmds.platform._control import steering_step_time
from wmds.platform._kernels import DRIVE, STEER, STEER_OUT, STEER_STATE, steering_run


@dataclass(frozen=True)
class SteeringDrive:
    """Position-controlled steering drive of one wheel unit (cascade: position loop, rate loop,
    torque limit).

    Attributes
    ----------
    inertia_kgm2 : float, kg m^2
        Wheel unit about its steering axis.
    acceleration_max_radps2 : float, rad/s^2
        Torque limit over the inertia.
    rate_max_radps : float, rad/s
    position_gain_1ps : float, 1/s
        Rate demand kp |e| (capped by the rate limit and by the braking distance).
    rate_gain_1ps : float, 1/s
        Torque J kv (rate demand - rate), continuous-time gain (discretised exactly).
    deceleration_fraction : float, -
        The position loop brakes at this share of the acceleration limit.
    """

    inertia_kgm2: float
    acceleration_max_radps2: float
    rate_max_radps: float
    position_gain_1ps: float
    rate_gain_1ps: float
    deceleration_fraction: float

    @classmethod
    def from_design(cls, design: Design) -> SteeringDrive:
        """Tuned from the design's 90 deg step time T_90 (``design.Steering``): acc_max =
        4 (pi/2) / (f T_90)^2, rate limit (factor) sqrt(acc_max pi/2), kp = (kp T_90) / T_90,
        kv = (kv T_90) / T_90. Within the steering motor's envelope where the design gives it:
        acc_max <= T_motor i / J (peak torque through the gear ratio over the inertia at the
        axis) and rate limit <= P_motor / (J acc_max) (the corner speed at full torque), so a
        motor too weak for T_90 makes the step slower than the sizing (:meth:`step_time_s`)."""
        sd = design.wheel_unit.steering
        t90 = sd.step_90deg_time_s
        acc = 4.0 * (math.pi / 2) / (sd.step_time_fraction * t90) ** 2
        if sd.motor_peak_torque_nm is not None:
            acc = min(acc, sd.motor_peak_torque_nm * sd.gear_ratio / sd.inertia_kgm2)
        rate = sd.rate_max_radps if sd.rate_max_radps is not None else sd.rate_limit_factor * math.sqrt(acc * math.pi / 2)
        if sd.motor_peak_power_w is not None:
            rate = min(rate, sd.motor_peak_power_w / (sd.inertia_kgm2 * acc))
        return cls(inertia_kgm2=sd.inertia_kgm2, acceleration_max_radps2=acc, rate_max_radps=rate,
                   position_gain_1ps=sd.position_gain_per_step_time / t90,
                   rate_gain_1ps=sd.rate_gain_per_step_time / t90, deceleration_fraction=sd.deceleration_fraction)

    @property
    def torque_max_nm(self) -> float:
        """Torque limit at the steering axis, J acc_max, N m."""
        return self.inertia_kgm2 * self.acceleration_max_radps2

    def step_time_s(self, angle_rad: float = math.pi / 2) -> float:
        """Time-optimal rest-to-rest step of ``angle_rad`` within the rate and acceleration limits
        (bang-bang, :func:`wmds.platform.steering_step_time`), s."""
        return steering_step_time(angle_rad, self.rate_max_radps, self.acceleration_max_radps2)

    def step_peak_power_w(self, angle_rad: float = math.pi / 2) -> float:
        """Peak mechanical power of the time-optimal step of ``angle_rad``: the torque limit
        times the peak rate min(rate_max, sqrt(acc_max angle)), W (the lifted wheel unit; the
        bore torque at standstill adds to the torque while accelerating)."""
        return self.torque_max_nm * min(self.rate_max_radps, math.sqrt(self.acceleration_max_radps2 * abs(angle_rad)))

    def settle_time_s(self, angle_rad: float = math.pi / 2, *, tolerance: float = 0.02, dt_s: float = 1e-3) -> float:
        """Time the simulated rig (from rest, no external torque) takes to enter and stay within
        ``tolerance`` x ``angle_rad`` of a step to ``angle_rad``, s, over a window of 5 x the
        time-optimal step plus 0.2 s; ``inf`` if it is still outside at the window's end."""
        if not (angle_rad != 0 and math.isfinite(angle_rad) and tolerance > 0 and dt_s > 0):
            raise ParameterError("settle_time_s: angle_rad must be non-zero, tolerance and dt_s positive")
        n = int(math.ceil((5.0 * self.step_time_s(angle_rad) + 0.2) / dt_s))
        t = np.arange(1, n + 1) * dt_s
        y = self.simulate(t, {"delta_ref_rad": np.full(n, float(angle_rad))}, dt_s=dt_s)["delta_rad"]
        bad = np.flatnonzero(np.abs(y - angle_rad) > tolerance * abs(angle_rad))
        if bad.size and bad[-1] == n - 1:
            return math.inf
        return float((bad[-1] + 1) * dt_s) if bad.size else 0.0

    def parameter_array(self, dt_s: float) -> NDArray[np.float64]:
        """The kernel's block (layout ``_kernels.STEER``) at the step ``dt_s``; the rate loop is
        discretised exactly, (1 - exp(-kv dt)) / dt, so the drive behaves the same at any step."""
        return STEER.pack(inertia_kgm2=self.inertia_kgm2, position_gain_1ps=self.position_gain_1ps,
                          rate_gain_1ps=-math.expm1(-self.rate_gain_1ps * dt_s) / dt_s,
                          rate_max_radps=self.rate_max_radps, acc_max_radps2=self.acceleration_max_radps2,
                          deceleration_fraction=self.deceleration_fraction)

    # -- the steering rig as a stepped model
    def initial_state(self, *, delta_rad: float = 0.0, delta_rate_radps: float = 0.0) -> SteeringDriveState:
        """The wheel unit at ``delta_rad``, turning at ``delta_rate_radps``."""
        return SteeringDriveState(STEER_STATE.pack(delta_rad=delta_rad, delta_rate_radps=delta_rate_radps))

    def step(self, state: SteeringDriveState, inputs: Mapping[str, ArrayLike], dt_s: float) -> SteeringRun:
        """One sample ``dt_s`` after ``state``."""
        return self.simulate(step_time(state, dt_s), one_sample(inputs, STEERING_INPUTS), state, dt_s=dt_s)

    def simulate(self, t_s: ArrayLike, inputs: Mapping[str, ArrayLike], state: SteeringDriveState | None = None,
                 *, dt_s: float | None = None) -> SteeringRun:
        """The lifted wheel unit (no tyre moments) following ``delta_ref_rad`` with the external
        torque ``external_torque_nm`` (optional, N m) on its axis. Channels ``delta_rad``,
        ``delta_rate_radps`` and the drive's ``torque_nm`` after each sample."""
        t, dt = run_times(t_s, state, dt_s)
        if "delta_ref_rad" not in inputs:
            raise ParameterError("the steering rig needs the input delta_ref_rad (target angle, rad)")
        target = signal(inputs["delta_ref_rad"], name="delta_ref_rad", n=t.size)
        ext = (signal(inputs["external_torque_nm"], name="external_torque_nm", n=t.size)
               if "external_torque_nm" in inputs else np.zeros(t.size))
        base = state or self.initial_state()
        st = base.writable()
        out = np.empty((t.size, STEER_OUT.size))
        steering_run(self.parameter_array(dt), st, target, ext, dt, out)
        ch = {name: out[:, j] for j, name in enumerate(STEER_OUT.names)}
        return SteeringRun(t, ch, base.after(st, t[-1], dt, t.size))


STEERING_INPUTS = ("delta_ref_rad", "external_torque_nm")
"""Input channels of the steering rig."""


@dataclass(frozen=True, eq=False)
class SteeringDriveState(ModelState):
    """State of the steering rig: ``delta_rad``, ``delta_rate_radps``."""

    LAYOUT = STEER_STATE


@dataclass(frozen=True, eq=False)
class SteeringRun(Signals):
    """Output of :meth:`SteeringDrive.simulate`: ``delta_rad``, ``delta_rate_radps``, ``torque_nm``;
    ``state`` after the last sample."""

    state: SteeringDriveState | None = field(default=None, repr=False)


@dataclass(frozen=True)
class WheelDrive:
    """Traction drive of one wheel unit as the platform sees it, at the wheel.

    Attributes
    ----------
    inertia_kgm2 : float, kg m^2
        Rotational inertia reduced to the wheel: rotor gear_ratio^2 plus the wheel side.
    torque_lag_s : float, s
        First-order lag of the torque.
    torque_max_nm : float, N m
        min(motor peak torque x gear ratio, gearbox short-time torque).
    power_max_w : float, W
        min(motor peak power, the accumulator's share, :func:`accumulator_wheel_power_limit_w`).
    """

    inertia_kgm2: float
    torque_lag_s: float
    torque_max_nm: float
    power_max_w: float

    @classmethod
    def from_design(cls, design: Design) -> WheelDrive:
        """The design's drive (``design.wheel_unit.drive``) with the accumulator's power cap."""
        dr = design.wheel_unit.drive
        return cls(inertia_kgm2=dr.rotor_inertia_kgm2 * dr.gear_ratio ** 2 + dr.wheel_side_inertia_kgm2,
                   torque_lag_s=dr.torque_lag_s,
                   torque_max_nm=min(dr.motor_peak_torque_nm * dr.gear_ratio, dr.gearbox_short_torque_nm),
                   power_max_w=min(dr.motor_peak_power_w, accumulator_wheel_power_limit_w(design)))

    def parameter_array(self) -> NDArray[np.float64]:
        """The kernel's block (layout ``_kernels.DRIVE``)."""
        return DRIVE.pack(inertia_kgm2=self.inertia_kgm2, torque_lag_s=self.torque_lag_s,
                          torque_max_nm=self.torque_max_nm, power_max_w=self.power_max_w)


def accumulator_wheel_power_limit_w(design: Design) -> float:
    """Mechanical power one drive may take from the accumulator, W.

    eta (P_acc,max - P_aux) / 3 with the design's ``powertrain.limit_efficiency`` eta and
    ``auxiliary_power_w``; ``inf`` (no cap) with ``powertrain.accumulator_model = "ideal"``,
    which has no limits. Only the **drives** are capped: the steering drives and the hexapod
    are not reserved a share although their peaks are not small (steering transients reach
    26-32 kW on MORPHEUS and 100-150 kW on the full-scale concept, more than the drives' peaks
    in urban driving, docs/powertrain.md). Whether the sum of all consumers was deliverable is
    checked afterwards by the accumulator model of ``wmds.powertrain.evaluate_energy``
    (``accumulator_limited_s``, ``unserved_kwh``).

    Raises
    ------
    DesignError
        If the auxiliaries take the accumulator's whole power (nothing is left to drive).
    """
    pt = design.powertrain
    if pt.accumulator_model == "ideal":
        return math.inf
    p_acc, p_aux = design.accumulator.max_power_w, pt.auxiliary_power_w
    if p_aux >= p_acc:
        raise DesignError(f"powertrain.auxiliary_power_w = {p_aux:g} W is not below the accumulator's "
                          f"max_power_w = {p_acc:g} W: no power is left for the drives; lower the "
                          "auxiliary power or raise accumulator.max_power_w")
    return pt.limit_efficiency * (p_acc - p_aux) / 3.0
