"""The simulator-design schema: validated, frozen parameter objects.

A design is what a simulator designer varies: platform geometry and masses, the wheel units
(tyre, drive, steering), the accumulator, the hexapod, the driver's position, the perception
thresholds, the driving area and the operating envelope. Every value is SI (m, kg, s, N, rad,
W, V, A). Later capabilities extend the schema by adding fields with defaults, so older design
files stay valid; ``schema_version`` is bumped only for incompatible changes.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from wmds.design._thresholds import PerceptionThresholds

G = 9.80665  # standard gravity, m/s^2

SCHEMA_VERSION = 1


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Platform(_Frozen):
    """Rigid platform with three wheel units at the corners of an equilateral triangle.

    Attributes
    ----------
    mass_kg : float, kg
        Total mass of the simulator including the test person.
    cog_height_m : float, m
        Height of the centre of gravity above the floor (the CoG is above the centroid).
    inertia_roll_kgm2, inertia_pitch_kgm2, inertia_yaw_kgm2 : float, kg m^2
        Principal moments of inertia about the centre of gravity (platform frame P).
    triangle_side_m : float, m
        Side a of the wheel triangle (distance between two wheel contact points).
    overall_height_m : float, m
        Height of the whole simulator.
    wheel1_angle_rad : float, rad
        Direction of wheel 1 from the centroid, measured from the platform x axis (0: on +x).
    mass_breakdown_kg : dict of str to float, kg
        Optional masses of the subsystems; when given they must add up to ``mass_kg``.
    """

    mass_kg: float = Field(gt=0.0, le=1.0e5)
    cog_height_m: float = Field(gt=0.0, le=10.0)
    inertia_roll_kgm2: float = Field(gt=0.0, le=1.0e6)
    inertia_pitch_kgm2: float = Field(gt=0.0, le=1.0e6)
    inertia_yaw_kgm2: float = Field(gt=0.0, le=1.0e6)
    triangle_side_m: float = Field(ge=0.3, le=30.0)
    overall_height_m: float = Field(gt=0.0, le=15.0)
    wheel1_angle_rad: float = Field(0.0, ge=-math.pi, le=math.pi)
    mass_breakdown_kg: dict[str, float] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _consistent(self) -> Platform:
        if self.cog_height_m >= self.overall_height_m:
            raise ValueError(
                f"cog_height_m = {self.cog_height_m} must be below overall_height_m = "
                f"{self.overall_height_m}"
            )
        if any(v < 0 for v in self.mass_breakdown_kg.values()):
            raise ValueError("mass_breakdown_kg: every subsystem mass must be >= 0")
        if self.mass_breakdown_kg:
            total = sum(self.mass_breakdown_kg.values())
            if abs(total - self.mass_kg) > 0.01 * self.mass_kg:
                raise ValueError(
                    f"mass_breakdown_kg adds up to {total:g} kg but mass_kg = {self.mass_kg:g}; "
                    "make them agree within 1 % or drop the breakdown"
                )
        jx, jy, jz = self.inertia_roll_kgm2, self.inertia_pitch_kgm2, self.inertia_yaw_kgm2
        if jx + jy < jz * (1 - 1e-9) or jx + jz < jy * (1 - 1e-9) or jy + jz < jx * (1 - 1e-9):
            raise ValueError(
                f"inertias ({jx:g}, {jy:g}, {jz:g}) kg m^2 violate the triangle inequality of a "
                "rigid body (each must be at most the sum of the other two)"
            )
        return self

    @property
    def circumradius_m(self) -> float:
        """Distance R = a/sqrt(3) from the centroid to each wheel, m."""
        return self.triangle_side_m / math.sqrt(3.0)

    @property
    def inradius_m(self) -> float:
        """Distance r = a/(2 sqrt(3)) from the centroid to each triangle side, m."""
        return self.triangle_side_m / (2.0 * math.sqrt(3.0))

    def wheel_positions_m(self) -> np.ndarray:
        """Wheel contact points in the platform frame P, shape (3, 2), m.

        Wheel i sits at angle ``wheel1_angle_rad + 2 pi (i - 1) / 3`` from the x axis
        (counter-clockwise, ISO 8855: x forward, y left).
        """
        ang = self.wheel1_angle_rad + 2.0 * np.pi * np.arange(3) / 3.0
        return self.circumradius_m * np.column_stack([np.cos(ang), np.sin(ang)])

    def tipping_acceleration_mps2(self) -> float:
        """Smallest horizontal acceleration that lifts a wheel (quasi-static), m/s^2.

        The worst direction is perpendicular to a triangle side: a_tip = g r / h.
        """
        return G * self.inradius_m / self.cog_height_m


class Tyre(_Frozen):
    """Tyre of a wheel unit: vertical and friction data, the worn characteristic, the rigid-ring file.

    Attributes
    ----------
    kind : {"solid", "pneumatic"}
    name : str
        Product name, for the report.
    radius_m, width_m : float, m
        Unloaded radius and width.
    wheels_per_unit : int
        1 for a single wheel, 2 for twin wheels (the full-scale concept).
    peak_friction : float, -
        Peak friction coefficient on the driving surface.
    vertical_stiffness_datasheet_npm : float or None, N/m
        Manufacturer's vertical stiffness (static), for comparison.
    static_c1_npm2 : float, N/m^2
        Quadratic coefficient of the static characteristic F = c1 d^2 + c2 d.
    static_c2_npm : float, N/m
        Linear coefficient of the static characteristic.
    rolling_stiffness_factor : float, -
        Factor rho on the linearised static stiffness in rolling (rolling natural frequency is
        sqrt(rho) times the static one).
    damping_ratio : float, -
        Viscous damping as damping ratio of the rolling heave mode.
    worn_static_c1_npm2, worn_static_c2_npm : float or None
        The static characteristic of the worn tyre (``--tire solid-worn``); None: no worn data.
    property_file : str or None
        MF-Swift ``.tir`` with the rigid-ring (structural, contact-patch, enveloping) parameters of
        a pneumatic tyre: a file shipped with wmds by name (``tno_205_60r15.tir``) or a path.
        Required for ``kind = "pneumatic"``: the vertical model then rolls on the rigid ring
        (``wmds.tyre.RigidRingTyre``), ``wheels_per_unit`` of them per wheel unit.

    The characteristic's physics (inverse, slope, rolling law) is in
    ``wmds.tyre.VerticalCharacteristic.of(tyre)``.
    """

    kind: Literal["solid", "pneumatic"]
    name: str = ""
    radius_m: float = Field(gt=0.02, le=2.0)
    width_m: float = Field(gt=0.005, le=1.0)
    wheels_per_unit: int = Field(1, ge=1, le=4)
    peak_friction: float = Field(gt=0.05, le=2.0)
    vertical_stiffness_datasheet_npm: float | None = Field(None, gt=0.0, le=1.0e9)
    static_c1_npm2: float = Field(ge=0.0, le=1.0e12)
    static_c2_npm: float = Field(gt=0.0, le=1.0e9)
    rolling_stiffness_factor: float = Field(1.0, gt=0.0, le=1.0)
    damping_ratio: float = Field(0.1, ge=0.0, lt=1.0)
    worn_static_c1_npm2: float | None = Field(None, ge=0.0, le=1.0e12)
    worn_static_c2_npm: float | None = Field(None, gt=0.0, le=1.0e9)
    property_file: str | None = Field(None, min_length=1)

    @model_validator(mode="after")
    def _check_tyre(self) -> Tyre:
        if (self.worn_static_c1_npm2 is None) != (self.worn_static_c2_npm is None):
            raise ValueError("give both worn_static_c1_npm2 and worn_static_c2_npm (the worn tyre's static "
                             "characteristic) or neither")
        if self.kind == "pneumatic" and self.property_file is None:
            raise ValueError("a pneumatic tyre needs property_file: an MF-Swift .tir with its rigid-ring parameters "
                             "(shipped: 'tno_205_60r15.tir', the 205/60R15 of the vertical-dynamics thesis)")
        return self


class Drive(_Frozen):
    """Traction drive of one wheel unit: motor, controller and gearbox.

    Attributes
    ----------
    motor : str
    motor_peak_torque_nm, motor_continuous_torque_nm : float, N m
    motor_peak_power_w : float, W
    gear_ratio : float, -
        Motor speed / wheel speed.
    gearbox_continuous_torque_nm, gearbox_short_torque_nm : float, N m
        Output-side limits of the gearbox.
    torque_lag_s : float, s
        First-order lag of the motor torque.
    controller_continuous_current_a, controller_peak_current_a : float, A
    rotor_inertia_kgm2 : float, kg m^2
        Motor rotor [chosen 0.0421: the EMRAX 228 datasheet's 421 kg cm^2, not in the theses].
    wheel_side_inertia_kgm2 : float, kg m^2
        Wheel, rim and gearbox on the wheel side [chosen 0.15]. The inertia reduced to the wheel is
        rotor_inertia_kgm2 gear_ratio^2 + wheel_side_inertia_kgm2 (1.2 kg m^2 for MORPHEUS).
    """

    motor: str = ""
    motor_peak_torque_nm: float = Field(gt=0.0, le=1.0e5)
    motor_continuous_torque_nm: float = Field(gt=0.0, le=1.0e5)
    motor_peak_power_w: float = Field(gt=0.0, le=1.0e7)
    gear_ratio: float = Field(gt=0.0, le=1000.0)
    gearbox_continuous_torque_nm: float = Field(gt=0.0, le=1.0e6)
    gearbox_short_torque_nm: float = Field(gt=0.0, le=1.0e6)
    torque_lag_s: float = Field(0.005, ge=0.0, le=1.0)
    controller_continuous_current_a: float | None = Field(None, gt=0.0)
    controller_peak_current_a: float | None = Field(None, gt=0.0)
    rotor_inertia_kgm2: float = Field(0.0421, ge=0.0, le=100.0)
    wheel_side_inertia_kgm2: float = Field(0.15, ge=0.0, le=1.0e3)

    @model_validator(mode="after")
    def _consistent(self) -> Drive:
        if self.motor_continuous_torque_nm > self.motor_peak_torque_nm:
            raise ValueError("motor_continuous_torque_nm must not exceed motor_peak_torque_nm")
        if self.gearbox_continuous_torque_nm > self.gearbox_short_torque_nm:
            raise ValueError("gearbox_continuous_torque_nm must not exceed gearbox_short_torque_nm")
        if (self.controller_continuous_current_a and self.controller_peak_current_a
                and self.controller_continuous_current_a > self.controller_peak_current_a):
            raise ValueError("controller_continuous_current_a must not exceed controller_peak_current_a")
        if self.rotor_inertia_kgm2 * self.gear_ratio ** 2 + self.wheel_side_inertia_kgm2 <= 0.0:
            raise ValueError("rotor_inertia_kgm2 and wheel_side_inertia_kgm2 are both zero: the wheel needs an "
                             "inertia; give at least one of them")
        return self


class Steering(_Frozen):
    """Steering drive of one wheel unit (infinitely steerable), position controlled.

    The drive is a cascade of a position loop and a rate loop with a torque limit, tuned from
    the required 90 deg step time T_90 (``wmds.platform.SteeringDrive``): the torque limit is
    J acc_max with acc_max = 4 (pi/2) / (f T_90)^2, so the time-optimal 90 deg step takes f T_90;
    the rate limit is ``rate_limit_factor`` sqrt(acc_max pi/2) (or ``rate_max_radps``); the
    position gain kp = ``position_gain_per_step_time`` / T_90 and the rate gain
    kv = ``rate_gain_per_step_time`` / T_90; the position loop decelerates at
    ``deceleration_fraction`` acc_max. With the defaults a 90 deg step settles within 2 % in
    about T_90. Where the steering motor's envelope is given (``motor_peak_torque_nm``,
    ``motor_peak_power_w``), the drive cannot exceed it: acc_max is capped at
    T_motor i / J and the rate limit at the corner speed P_motor / (J acc_max), so a motor too weak
    for the sizing lengthens the step (``wmds design check`` reports the step time against
    the 0.1 s requirement).

    Attributes
    ----------
    motor : str
    gear_ratio : float, -
        Steering motor speed / steering-axis speed.
    inertia_kgm2 : float, kg m^2
        Everything that turns about the steering axis, reduced to it: the wheel unit and the
        steering motor's rotor (J_rotor i^2). MORPHEUS [chosen 1.5]: with the EMRAX 228 rotor
        (0.0421 kg m^2, datasheet) at i = 5 the rotor alone is 1.05 kg m^2 of it
        (docs/platform-dynamics.md, steering drive).
    step_90deg_time_s : float, s
        Required time T_90 of a 90 deg steering step (the sizing target).
    step_time_fraction : float, -
        f above [chosen 0.93, as the presets: the time-optimal 90 deg step takes 0.93 T_90, so
        that with the bore torque at standstill it still meets T_90; docs/platform-dynamics.md].
    motor_peak_torque_nm : float or None, N m
        Peak torque of the steering motor (motor side) [None: not checked].
    motor_peak_power_w : float or None, W
        Peak power of the steering motor [None: not checked].
    rate_limit_factor : float, -
        [chosen 1.25: the rate limit leaves the time-optimal step nearly bang-bang].
    rate_max_radps : float or None, rad/s
        Explicit rate limit instead of the factor [chosen None].
    position_gain_per_step_time : float, -
        kp T_90 [chosen 12].
    rate_gain_per_step_time : float, -
        kv T_90 [chosen 50]; the rate loop is discretised exactly, (1 - exp(-kv dt)) / dt, so its
        behaviour does not depend on the simulation step.
    deceleration_fraction : float, -
        [chosen 0.8: the position loop brakes below the torque limit, so it does not overshoot].
    """

    motor: str = ""
    gear_ratio: float = Field(gt=0.0, le=1000.0)
    inertia_kgm2: float = Field(gt=0.0, le=1.0e4)
    step_90deg_time_s: float = Field(gt=0.0, le=10.0)
    step_time_fraction: float = Field(0.93, gt=0.1, le=10.0)
    rate_limit_factor: float = Field(1.25, gt=0.1, le=100.0)
    rate_max_radps: float | None = Field(None, gt=0.0, le=1.0e4)
    position_gain_per_step_time: float = Field(12.0, gt=0.0, le=1.0e4)
    rate_gain_per_step_time: float = Field(50.0, gt=0.0, le=1.0e5)
    deceleration_fraction: float = Field(0.8, gt=0.0, le=1.0)
    motor_peak_torque_nm: float | None = Field(None, gt=0.0, le=1.0e5)
    motor_peak_power_w: float | None = Field(None, gt=0.0, le=1.0e7)


class WheelUnit(_Frozen):
    """One of the three identical wheel units."""

    tyre: Tyre
    drive: Drive
    steering: Steering
    camber_rad: float = Field(0.0, ge=-0.5, le=0.5)
    toe_rad: float = Field(0.0, ge=-0.5, le=0.5)
    caster_rad: float = Field(0.0, ge=-0.5, le=0.5)
    offset_m: float = Field(0.0, ge=-0.5, le=0.5)


class Accumulator(_Frozen):
    """High-voltage accumulator.

    Attributes
    ----------
    chemistry : str
    cells : int
        Number of cells in series.
    nominal_voltage_v, max_voltage_v : float, V
    capacity_ah : float, A h
    energy_wh : float, W h
        Nominal energy; must agree with nominal voltage x capacity within 5 %.
    nominal_current_a, peak_current_a : float, A
    peak_current_duration_s : float, s
    max_power_w : float, W
    """

    chemistry: str = ""
    cells: int | None = Field(None, ge=1, le=10000)
    nominal_voltage_v: float = Field(gt=0.0, le=2000.0)
    max_voltage_v: float = Field(gt=0.0, le=2000.0)
    capacity_ah: float = Field(gt=0.0, le=1.0e4)
    energy_wh: float = Field(gt=0.0, le=1.0e7)
    nominal_current_a: float = Field(gt=0.0, le=1.0e4)
    peak_current_a: float = Field(gt=0.0, le=1.0e4)
    peak_current_duration_s: float = Field(gt=0.0, le=3600.0)
    max_power_w: float = Field(gt=0.0, le=1.0e7)

    @model_validator(mode="after")
    def _consistent(self) -> Accumulator:
        if self.max_voltage_v < self.nominal_voltage_v:
            raise ValueError("max_voltage_v must be at least nominal_voltage_v")
        if self.peak_current_a < self.nominal_current_a:
            raise ValueError("peak_current_a must be at least nominal_current_a")
        e = self.nominal_voltage_v * self.capacity_ah
        if abs(e - self.energy_wh) > 0.05 * self.energy_wh:
            raise ValueError(
                f"energy_wh = {self.energy_wh:g} disagrees with nominal_voltage_v x capacity_ah = "
                f"{e:g} W h by more than 5 %"
            )
        return self


class Hexapod(_Frozen):
    """Hexapod (6-6 Gough-Stewart platform) between platform (bottom plate, HBP) and cockpit
    (top plate, HTP): masses, joint geometry, actuator limits and the actuator cascade
    (06-hexapod.md; docs/hexapod.md).

    The joints lie on two circles: base joint pairs centred at 0, 120 and 240 deg from the
    platform x axis (half-angle ``base_joint_half_angle_rad``), top joint pairs centred at 60,
    180 and 300 deg (half-angle ``top_joint_half_angle_rad``); each leg joins a base joint to the
    top joint of the neighbouring pair (the usual zig-zag). ``base_joints_m`` / ``top_joints_m``
    replace this layout by any six joint points.

    Attributes
    ----------
    model : str
    top_plate_mass_kg : float, kg
        Mass moved by the hexapod (top plate and cockpit, HTP).
    top_plate_inertia_roll_kgm2, top_plate_inertia_pitch_kgm2 : float, kg m^2
        Inertias of the HTP about its centre of gravity [chosen 40: 155 kg, radius of gyration
        0.5 m]; the bottom plate (HBP) keeps the rest of the platform's inertia.
    dead_time_s : float, s
        Dead time from set pose to actuator response.
    rise_time_s : float, s
        Rise time (10-90 %) of the actuator position loop, without overshoot; the position gain
        K_x is calibrated to it.
    current_loop_hz : float, Hz
        Current-controller bandwidth; the equivalent time constant of the closed current loop
        is T = 1 / (2 f) (0.45 ms at 1.1 kHz, the thesis).
    speed_loop_factor_a : float
        Time-constant factor a of the symmetric optimum of the speed loop [chosen 2].
    input_rate_hz : float, Hz
        Rate at which the hexapod accepts set poses (sample and hold) [chosen 500].
    base_radius_m, top_radius_m : float, m
        Radii of the base and top joint circles [chosen 0.80, 0.60: Mevea-1200E-like].
    base_joint_half_angle_rad, top_joint_half_angle_rad : float, rad
        Half the angle between the two joints of a pair [chosen 10 deg each].
    neutral_height_m : float, m
        Height of the top joint plane above the base joint plane in the neutral pose
        [chosen 0.65].
    stroke_m : float, m
        Usable actuator stroke; the neutral pose is at mid-stroke [chosen 0.25].
    velocity_max_mps, acceleration_max_mps2, force_max_n : float
        Limits of each actuator [chosen 0.6 m/s, 10 m/s^2, 5 kN].
    base_joints_m, top_joints_m : list of six (x, y, z), m, optional
        Explicit joint points (base frame, top frame) instead of the circle layout; give both.
    """

    model: str = ""
    top_plate_mass_kg: float = Field(gt=0.0, le=1.0e4)
    top_plate_inertia_roll_kgm2: float = Field(40.0, gt=0.0, le=1.0e5)
    top_plate_inertia_pitch_kgm2: float = Field(40.0, gt=0.0, le=1.0e5)
    dead_time_s: float = Field(0.02, ge=0.0, le=1.0)
    rise_time_s: float = Field(0.018, gt=0.0, le=1.0)
    current_loop_hz: float = Field(1100.0, gt=0.0, le=1.0e5)
    speed_loop_factor_a: float = Field(2.0, gt=1.0, le=10.0)
    input_rate_hz: float = Field(500.0, gt=0.0, le=1.0e5)
    base_radius_m: float = Field(0.80, gt=0.0, le=20.0)
    top_radius_m: float = Field(0.60, gt=0.0, le=20.0)
    base_joint_half_angle_rad: float = Field(math.radians(10.0), ge=0.0, lt=math.pi / 3.0)
    top_joint_half_angle_rad: float = Field(math.radians(10.0), ge=0.0, lt=math.pi / 3.0)
    neutral_height_m: float = Field(0.65, gt=0.0, le=20.0)
    stroke_m: float = Field(0.25, gt=0.0, le=10.0)
    velocity_max_mps: float = Field(0.6, gt=0.0, le=100.0)
    acceleration_max_mps2: float = Field(10.0, gt=0.0, le=1.0e4)
    force_max_n: float = Field(5000.0, gt=0.0, le=1.0e7)
    base_joints_m: list[tuple[float, float, float]] | None = None
    top_joints_m: list[tuple[float, float, float]] | None = None

    @model_validator(mode="after")
    def _joints(self) -> Hexapod:
        given = (self.base_joints_m is not None, self.top_joints_m is not None)
        if given[0] != given[1]:
            raise ValueError("give both base_joints_m and top_joints_m (six (x, y, z) points each), or neither")
        if given[0] and (len(self.base_joints_m) != 6 or len(self.top_joints_m) != 6):
            raise ValueError("base_joints_m and top_joints_m need exactly six (x, y, z) points each")
        return self

    @property
    def current_loop_time_constant_s(self) -> float:
        """Equivalent time constant T = 1 / (2 f) of the closed current loop, s."""
        return 1.0 / (2.0 * self.current_loop_hz)

    def joint_points_m(self) -> tuple[np.ndarray, np.ndarray]:
        """Base joints (base frame) and top joints (top frame), each (6, 3), m.

        Leg i joins ``base[i]`` and ``top[i]``; the frames' origins are the centres of the joint
        circles, so in the neutral pose the top frame sits at (0, 0, ``neutral_height_m``).
        """
        if self.base_joints_m is not None:
            return np.asarray(self.base_joints_m, float), np.asarray(self.top_joints_m, float)
        gb, gt = self.base_joint_half_angle_rad, self.top_joint_half_angle_rad
        k = np.repeat(np.arange(3), 2) * 2.0 * math.pi / 3.0
        sgn = np.tile([-1.0, 1.0], 3)
        ab = k + sgn * gb
        at = k + sgn * (math.pi / 3.0 - gt)
        base = np.column_stack([self.base_radius_m * np.cos(ab), self.base_radius_m * np.sin(ab), np.zeros(6)])
        top = np.column_stack([self.top_radius_m * np.cos(at), self.top_radius_m * np.sin(at), np.zeros(6)])
        return base, top


class Powertrain(_Frozen):
    """Energy-relevant parameters of the high-voltage powertrain (docs/powertrain.md).

    Defaults are the MORPHEUS values ([chosen] where the sources are silent), so a design file
    without a ``[powertrain]`` section stays valid.

    Attributes
    ----------
    resistance_k0_mps2 : float, m/s^2
        Constant term of the driving resistance F_R = m (k0 + k1 v) [chosen 0.225, as the MORPHEUS
        presets: the coasting experiments' 0.2 m/s^2 at standstill, scaled by the rotating masses
        (m + 3 J_w / R^2) / m; docs/powertrain.md].
    resistance_k1_per_s : float, 1/s
        Speed term [chosen 0.16: their 0.7 m/s^2 at 3.5 m/s, scaled likewise].
    motor_copper_loss_w_per_nm2 : float, W/(N m)^2
        Loss model of motor + controller (motor side): P_loss = c_cu T^2 + c_fe w + c_fr w^2 + c_0
        [chosen 0.069: 4 kW copper loss at the EMRAX's 240 N m peak].
    motor_iron_loss_w_s : float, W s (per rad/s of motor speed)
        [chosen 1.0: 0.4 kW at 4000 rpm].
    motor_friction_loss_w_s2 : float, W s^2
        [chosen 0.0017: 0.3 kW at 4000 rpm].
    controller_loss_w : float, W
        Constant loss of a motor controller in operation [chosen 50].
    efficiency_map : str
        ``"loss-model"`` (map sampled from the loss model above, the virtual prototype's "true"
        map) or the path of a map CSV (``speed_radps``, ``torque_nm``, ``efficiency`` columns,
        motor side; as written by ``wmds powertrain identify --experiment acceleration``).
    steering_hold_p2_w_per_nm2, steering_hold_p1_w_per_nm, steering_hold_p0_w : float or None
        Electric holding power of one steering drive P_hold = p2 T^2 + p1 |T| + p0, T at the
        steering axis [chosen None: derived from the loss model, p2 = c_cu / i_s^2, p1 = 0,
        p0 = c_0; identify them with the holding-torque test]. The MORPHEUS presets set p1 [F/C]
        15.7 W/(N m): about 1 kW at 60 N m as in the thesis's holding test (docs/powertrain.md).
    steering_hold_torque_max_nm : float or None, N m
        Top of the torque range the holding coefficients were identified over. Above it the
        regression is not extrapolated: P_hold(|T|) = P_hold(T_r) + c_cu / i_s^2 (T^2 - T_r^2),
        only the loss model's copper loss keeps growing [chosen None: the regression at every
        torque; MORPHEUS presets [F/C] 60, the range of the thesis's holding test].
    auxiliary_power_w : float, W
        Constant low-voltage consumers (safety system, electronics, measurement) [chosen 500].
    hexapod_standby_w : float, W
        Hexapod drives enabled, not moving [chosen 300].
    hexapod_efficiency : float, -
        Electric-to-mechanical efficiency of the hexapod actuators; no recuperation [chosen 0.6].
    hexapod_lever_m : float, m
        Height of the moved mass's centre of gravity above the centre of tilt [chosen 0.5].
    accumulator_model : {"circuit", "ideal"}
        Equivalent circuit (open-circuit voltage over state of charge, internal resistance,
        limits) or ideal (constant nominal voltage, no losses, no limits; the thesis).
    internal_resistance_ohm : float, ohm
        Pack internal resistance [chosen 0.3: about 2 mOhm per Li-polymer cell x 144].
    limit_efficiency : float, -
        Drive efficiency used to turn the accumulator's power limit into the platform's
        per-wheel mechanical power cap [chosen 0.9].
    """

    resistance_k0_mps2: float = Field(0.225, ge=0.0, le=10.0)
    resistance_k1_per_s: float = Field(0.16, ge=0.0, le=10.0)
    motor_copper_loss_w_per_nm2: float = Field(0.069, ge=0.0, le=1.0e3)
    motor_iron_loss_w_s: float = Field(1.0, ge=0.0, le=1.0e4)
    motor_friction_loss_w_s2: float = Field(0.0017, ge=0.0, le=1.0e2)
    controller_loss_w: float = Field(50.0, ge=0.0, le=1.0e5)
    efficiency_map: str = "loss-model"
    steering_hold_p2_w_per_nm2: float | None = Field(None, ge=0.0, le=1.0e3)
    steering_hold_p1_w_per_nm: float | None = Field(None, ge=-1.0e3, le=1.0e3)
    steering_hold_p0_w: float | None = Field(None, ge=0.0, le=1.0e5)
    steering_hold_torque_max_nm: float | None = Field(None, gt=0.0, le=1.0e6)
    auxiliary_power_w: float = Field(500.0, ge=0.0, le=1.0e6)
    hexapod_standby_w: float = Field(300.0, ge=0.0, le=1.0e6)
    hexapod_efficiency: float = Field(0.6, gt=0.0, le=1.0)
    hexapod_lever_m: float = Field(0.5, ge=0.0, le=10.0)
    accumulator_model: Literal["circuit", "ideal"] = "circuit"
    internal_resistance_ohm: float = Field(0.3, ge=0.0, le=100.0)
    limit_efficiency: float = Field(0.9, gt=0.0, le=1.0)


class Cockpit(_Frozen):
    """Driver position.

    Attributes
    ----------
    head_position_m : tuple of 3 float, m
        Driver's head relative to the platform's centre of gravity, platform frame P
        (x forward, y left, z up).
    """

    head_position_m: tuple[float, float, float] = (0.0, 0.0, 1.0)

    @model_validator(mode="after")
    def _plausible(self) -> Cockpit:
        if max(abs(v) for v in self.head_position_m) > 10.0:
            raise ValueError("head_position_m: every component must be within +-10 m of the CoG")
        return self


class DrivingArea(_Frozen):
    """Where the simulator may drive, earth frame E (origin at the start point).

    Attributes
    ----------
    shape : {"circle", "polygon"}
    radius_m : float, m
        Radius of the circle (shape = "circle").
    vertices_m : list of (x, y), m
        Polygon corners in order (shape = "polygon"); the origin must lie inside.
    """

    shape: Literal["circle", "polygon"] = "circle"
    radius_m: float | None = Field(None, gt=0.0, le=1.0e5)
    vertices_m: list[tuple[float, float]] | None = None

    @model_validator(mode="after")
    def _consistent(self) -> DrivingArea:
        if self.shape == "circle" and self.radius_m is None:
            raise ValueError("shape = 'circle' needs radius_m")
        if self.shape == "polygon":
            if not self.vertices_m or len(self.vertices_m) < 3:
                raise ValueError("shape = 'polygon' needs vertices_m with at least 3 corners")
            if not self.contains(0.0, 0.0):
                raise ValueError("the start point (0, 0) must lie inside the polygon vertices_m")
        return self

    def contains(self, x: float | np.ndarray, y: float | np.ndarray) -> np.ndarray:
        """Whether earth-frame points lie inside the area (boolean array)."""
        x, y = np.asarray(x, float), np.asarray(y, float)
        if self.shape == "circle":
            return np.hypot(x, y) <= self.radius_m
        v = np.asarray(self.vertices_m, float)
        inside = np.zeros(np.broadcast(x, y).shape, bool)
        for (x1, y1), (x2, y2) in zip(v, np.roll(v, -1, axis=0)):
            crosses = (y1 > y) != (y2 > y)
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            inside ^= crosses & (x < xc)
        return inside


class Operation(_Frozen):
    """Operating envelope.

    Attributes
    ----------
    max_speed_mps : float, m/s
    max_acceleration_mps2 : float, m/s^2
        Largest horizontal acceleration the platform is designed for.
    """

    max_speed_mps: float = Field(gt=0.0, le=100.0)
    max_acceleration_mps2: float = Field(gt=0.0, le=50.0)


class Design(_Frozen):
    """A complete simulator design.

    Build one with :func:`wmds.design.load_design` (preset name or TOML file) rather than by
    hand; the TOML layout mirrors these fields (``wmds design show morpheus``).
    """

    schema_version: int = Field(SCHEMA_VERSION, ge=1, le=SCHEMA_VERSION)
    name: str = Field(min_length=1)
    description: str = ""
    platform: Platform
    wheel_unit: WheelUnit
    accumulator: Accumulator
    hexapod: Hexapod
    cockpit: Cockpit = Cockpit()
    perception: PerceptionThresholds = PerceptionThresholds()
    driving_area: DrivingArea
    operation: Operation
    powertrain: Powertrain = Powertrain()

    @model_validator(mode="after")
    def _consistent(self) -> Design:
        a_tip = self.platform.tipping_acceleration_mps2()
        if self.operation.max_acceleration_mps2 > a_tip:
            raise ValueError(
                f"operation.max_acceleration_mps2 = {self.operation.max_acceleration_mps2:g} exceeds "
                f"the quasi-static tipping limit g*r/h = {a_tip:.3g} m/s^2 of this platform; lower it, "
                "lower platform.cog_height_m or widen platform.triangle_side_m"
            )
        if self.hexapod.top_plate_mass_kg >= self.platform.mass_kg:
            raise ValueError("hexapod.top_plate_mass_kg must be less than platform.mass_kg")
        h, p = self.hexapod, self.platform
        for axis in ("roll", "pitch"):
            if getattr(h, f"top_plate_inertia_{axis}_kgm2") >= getattr(p, f"inertia_{axis}_kgm2"):
                raise ValueError(f"hexapod.top_plate_inertia_{axis}_kgm2 must be less than platform.inertia_{axis}_kgm2 "
                                 "(the platform's inertia includes the top plate)")
        return self
