"""Platform: motion control of the three wheel units (wheel loads, force distribution,
kinematic steering) and the planar platform dynamics in closed loop (04-platform.md)."""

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
from wmds.platform._dynamics import PlatformParams, PlatformResult, simulate_platform, wheel_inertia_kgm2
from wmds.platform._kernels import CHANNELS as PLATFORM_CHANNELS

__all__ = [
    "PLATFORM_CHANNELS",
    "ForceDistribution",
    "PlatformParams",
    "PlatformResult",
    "blend_steering_line",
    "distribute_forces",
    "kinematic_steering",
    "quasi_static_wheel_loads",
    "simulate_platform",
    "steering_step_time",
    "wheel_frame_forces",
    "wheel_inertia_kgm2",
    "wheel_velocities",
]
