"""Platform: motion control of the three wheel units and the planar platform dynamics in closed
loop (04-platform.md).

- Motion control (numpy, any shape): :func:`quasi_static_wheel_loads`, :func:`distribute_forces`
  (:class:`ForceDistribution`), :func:`wheel_velocities`, :func:`kinematic_steering`,
  :func:`blend_steering_line`, :func:`wheel_frame_forces`, :func:`steering_step_time`.
- The wheel unit's drives: :class:`SteeringDrive` (position-controlled steering, also a stepped
  model of the lifted wheel unit: :class:`SteeringDriveState`, :class:`SteeringRun`) and
  :class:`WheelDrive` (inertia, torque lag, torque and power limits;
  :func:`accumulator_wheel_power_limit_w`).
- Closed-loop dynamics: the stepped model :class:`PlatformModel` (``from_design``,
  ``initial_state``, ``step``, ``simulate``; state :class:`PlatformState`, result
  :class:`PlatformResult` with the channels :data:`PLATFORM_CHANNELS`), its [chosen] parameters
  :class:`PlatformParams`, and the shortcut :func:`simulate_platform`.
"""

from wmds.platform._control import (
    ForceDistribution,
    blend_steering_line,
    distribute_forces,
    kinematic_steering,
    quasi_static_wheel_loads,
    steering_step_time,
    wheel_frame_forces,
    wheel_velocities,
)
from wmds.platform._drives import (
    SteeringDrive,
    SteeringDriveState,
    SteeringRun,
    WheelDrive,
    accumulator_wheel_power_limit_w,
)
from wmds.platform._dynamics import (
    INITIAL_KEYS,
    REFERENCE_INPUTS,
    PlatformModel,
    PlatformParams,
    PlatformResult,
    PlatformState,
    simulate_platform,
)
from wmds.platform._kernels import CHANNELS as PLATFORM_CHANNELS

__all__ = [
    # motion control
    "ForceDistribution",
    "blend_steering_line",
    "distribute_forces",
    "kinematic_steering",
    "quasi_static_wheel_loads",
    "steering_step_time",
    "wheel_frame_forces",
    "wheel_velocities",
    # drives
    "SteeringDrive",
    "SteeringDriveState",
    "SteeringRun",
    "WheelDrive",
    "accumulator_wheel_power_limit_w",
    # closed-loop dynamics
    "INITIAL_KEYS",
    "PLATFORM_CHANNELS",
    "REFERENCE_INPUTS",
    "PlatformModel",
    "PlatformParams",
    "PlatformResult",
    "PlatformState",
    "simulate_platform",
]
