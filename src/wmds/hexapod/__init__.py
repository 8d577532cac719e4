"""Hexapod and active vertical-dynamics control (06-hexapod.md, first half).

- Kinematics of a 6-6 Gough-Stewart platform of any geometry: inverse and forward kinematics,
  Jacobian, conditioning, leg forces, workspace.
- The actuator model: current, speed and position loops of each electric linear actuator,
  dead time, limits.
- The vertical model with hexapod (disturbance and manipulation-reaction behaviour per DoF),
  the design of closed-loop control (CLC) and the analysis of open-loop compensation (OLC),
  robustness maps, and the nonlinear time-domain model.
"""

# --- kinematics (wmds.hexapod._kinematics) ---
from wmds.hexapod._kinematics import (
    SINGULAR_CONDITION,
    Hexapod,
    KinematicsError,
    Pose,
    Workspace,
    rotation_rpy,
    rpy_from_rotation,
)

# --- actuator (wmds.hexapod._actuator) ---
from wmds.hexapod._actuator import (
    ActuatorBank,
    ActuatorParams,
    ActuatorReport,
    actuator_report,
    actuator_tf,
    calibrate_position_gain,
    current_loop_tf,
    dead_time_tf,
    pade_order_for,
    pade_phase_error_deg,
    position_step_metrics,
    speed_loop_discretisation,
    speed_loop_tf,
)

# --- plant and control (wmds.hexapod._plant, wmds.hexapod._control) ---
from wmds.hexapod._control import (
    CONTROL_TIRES,
    ActuatorLoop,
    ClcDof,
    ClcDofs,
    ControlDesign,
    ControlSettings,
    LeadCompensator,
    Margins,
    OlcDof,
    OlcDofs,
    Robustness,
    RobustnessDof,
    Washout,
    command_bandwidth_hz,
    command_response,
    design_control,
    design_gain,
    loop_margins,
    loop_tf,
    nyquist_stable,
    olc_dof,
    relative_attenuation,
    resolve_tire,
    robustness,
)
from wmds.hexapod._plant import DOFS, DofPlant, HexapodPlant

# --- time domain (wmds.hexapod._simulate) ---
from wmds.hexapod._simulate import (
    CHANNELS,
    CONTROLS,
    HexapodVerticalModel,
    HexapodVerticalResult,
    HexapodVerticalState,
)

__all__ = [
    "SINGULAR_CONDITION",
    "Hexapod",
    "KinematicsError",
    "Pose",
    "Workspace",
    "rotation_rpy",
    "rpy_from_rotation",
    "ActuatorBank",
    "ActuatorParams",
    "ActuatorReport",
    "actuator_report",
    "actuator_tf",
    "calibrate_position_gain",
    "current_loop_tf",
    "dead_time_tf",
    "pade_order_for",
    "pade_phase_error_deg",
    "position_step_metrics",
    "speed_loop_discretisation",
    "speed_loop_tf",
    "ActuatorLoop",
    "ClcDof",
    "ClcDofs",
    "ControlDesign",
    "ControlSettings",
    "LeadCompensator",
    "Margins",
    "OlcDof",
    "OlcDofs",
    "Robustness",
    "RobustnessDof",
    "Washout",
    "command_bandwidth_hz",
    "command_response",
    "design_control",
    "design_gain",
    "loop_margins",
    "loop_tf",
    "nyquist_stable",
    "olc_dof",
    "relative_attenuation",
    "resolve_tire",
    "robustness",
    "CHANNELS",
    "CONTROLS",
    "CONTROL_TIRES",
    "HexapodVerticalModel",
    "HexapodVerticalResult",
    "HexapodVerticalState",
    "DOFS",
    "DofPlant",
    "HexapodPlant",
]
