"""Platform: motion control of the three wheel units (wheel loads, force distribution,
kinematic steering); the planar platform dynamics follow (04-platform.md)."""

from wmds.platform._control import (
    ForceDistribution,
    distribute_forces,
    kinematic_steering,
    quasi_static_wheel_loads,
    steering_step_time,
    wheel_frame_forces,
    wheel_velocities,
)

__all__ = [
    "ForceDistribution",
    "distribute_forces",
    "kinematic_steering",
    "quasi_static_wheel_loads",
    "steering_step_time",
    "wheel_frame_forces",
    "wheel_velocities",
]
