"""The nonlinear vertical model with hexapod in the time domain, as a stepped model.

:class:`HexapodVerticalModel` follows the model contract of ``wmds._model``: six actuators with
their cascades and limits, inverse and forward kinematics, sample and hold at the hexapod's
input rate, the true dead time, the nonlinear solid tyres (or their tangent), and closed-loop
control (CLC), open-loop compensation (OLC) or none. Inputs are the floor heights under the three
wheels ``h1_m, h2_m, h3_m`` and optionally their rates, as for :class:`wmds.vertical.VerticalModel`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.signal
from numpy.typing import ArrayLike

from wmds._errors import ParameterError
from wmds._model import ModelState, one_sample, run_times, step_time
from wmds._signals import Signals
from wmds.design import Design
from wmds.hexapod._actuator import ActuatorBank, ActuatorParams
from wmds.hexapod._control import ControlSettings, LeadCompensator, design_control, resolve_tire
from wmds.hexapod._kinematics import Hexapod
from wmds.hexapod._plant import DOFS
from wmds.hexapod._sim_kernels import HOUT, HPAR, HSTATE, MAX_DELAY_STEPS, MODES, N_CTRL, hexapod_vertical_run
from wmds.vertical import HEIGHTS, RATES, VerticalParams, floor_inputs, floor_state, head_acceleration

CHANNELS = tuple(n for n in HOUT.all_names if n != "f_n")[:9] + ("f1_n", "f2_n", "f3_n") + tuple(
    n for n in HOUT.all_names if n != "f_n")[9:]
"""Kernel output channels, one per column (bottom plate, tyre forces, top plate, hexapod offsets),
then ``head_a_*``."""
assert len(CHANNELS) == HOUT.size

CONTROLS = ("none", "clc-ideal", "clc-robust", "olc")
"""Control modes of :meth:`HexapodVerticalModel.from_design`."""


@dataclass(frozen=True, eq=False)
class HexapodVerticalState(ModelState):
    """State of :class:`HexapodVerticalModel` (layout ``HSTATE``): the bottom plate's DoFs from
    static equilibrium and rates, the last floor sample, the six actuator states, the top plate's
    pose (forward kinematics) and rates, the controller states, the held set values and the
    dead-time ring, and the running maxima of each leg's stroke, velocity and acceleration."""

    LAYOUT = HSTATE


@dataclass(frozen=True, eq=False)
class HexapodVerticalResult(Signals):
    """Both plates, tyre forces and the accelerations at the head (on the top plate).

    Channels: :data:`CHANNELS` plus ``head_a_x_mps2``, ``head_a_y_mps2``, ``head_a_z_mps2``.

    Attributes
    ----------
    leg_stroke_max_m, leg_velocity_max_mps, leg_acceleration_max_mps2 : tuple of 6 float
        Largest |extension from mid-stroke|, |velocity| and |mean acceleration over a step| of
        each leg since the initial state.
    fk_failures : int
        Samples whose forward kinematics did not converge (the last pose was kept).
    contact_lost : int
        Samples with a tyre force of zero.
    """

    leg_stroke_max_m: tuple = ()
    leg_velocity_max_mps: tuple = ()
    leg_acceleration_max_mps2: tuple = ()
    fk_failures: int = 0
    contact_lost: int = 0
    state: HexapodVerticalState | None = field(default=None, repr=False)


def _controller_ss(ctrl: LeadCompensator, dof: str, dt: float):
    """Discrete (Tustin) state space of ``-G_C W / s^n`` (n = 2 heave: acceleration -> position;
    n = 1 pitch and roll: rate -> angle), padded to ``N_CTRL`` states; the integrations cancel
    against the zeros at the origin of ``G_C`` and ``W`` (exactly, before discretising)."""
    w, z = ctrl.pole_radps, ctrl.pole_damping
    num = -np.asarray(ctrl.numerator, float)  # -K s (s + w_z)
    den = np.array([1.0, 2.0 * z * w, w * w])
    if ctrl.washout_radps > 0.0:
        ww, zw = ctrl.washout_radps, ctrl.washout_damping
        num = np.polymul(num, [1.0, 0.0, 0.0])
        den = np.polymul(den, [1.0, 2.0 * zw * ww, ww * ww])
    n = 2 if dof == "heave" else 1  # the integrations into the set pose, cancelled against the zeros at 0
    while n > 0 and num[-1] == 0.0:
        num, n = num[:-1], n - 1
    den = np.polymul(den, [1.0] + [0.0] * n)
    a, b, c, d = scipy.signal.tf2ss(num, den)
    ad, bd, cd, dd, _ = scipy.signal.cont2discrete((a, b, c, d), dt, method="bilinear")
    k = ad.shape[0]
    out_a, out_b, out_c = np.zeros((N_CTRL, N_CTRL)), np.zeros(N_CTRL), np.zeros(N_CTRL)
    out_a[:k, :k], out_b[:k], out_c[:k] = ad, bd[:, 0], cd[0, :]
    return out_a, out_b, out_c, float(dd[0, 0])


@dataclass(frozen=True)
class HexapodVerticalModel:
    """The tyre-sprung platform with the hexapod and its control, nonlinear, in the time domain.

    Attributes
    ----------
    vertical : VerticalParams
        The whole platform on its tyres (masses and inertias of both plates together).
    kinematics : Hexapod
    actuator : ActuatorParams
    control : {"none", "clc", "olc"}
    controllers : tuple of three LeadCompensator or None
        CLC: heave, pitch, roll.
    ratios : tuple of 3 float
        m_T / M and the top plate's share of the pitch and roll inertias.
    dead_time_s : float, s
    input_rate_hz : float, Hz
    limits : bool
        Actuator stroke, velocity and acceleration limits on.
    n_sub : int
        Actuator sub-steps per sample.
    """

    vertical: VerticalParams
    kinematics: Hexapod
    actuator: ActuatorParams
    control: str
    controllers: tuple | None
    ratios: tuple[float, float, float]
    dead_time_s: float
    input_rate_hz: float
    limits: bool = True
    n_sub: int = 4

    def __post_init__(self) -> None:
        if self.control not in MODES:
            raise ParameterError(f"control {self.control!r}: use one of {', '.join(MODES)}")
        if self.control == "clc" and (self.controllers is None or len(self.controllers) != 3):
            raise ParameterError("control 'clc' needs three controllers (heave, pitch, roll)")
        if not (math.isfinite(self.dead_time_s) and self.dead_time_s >= 0.0):
            raise ParameterError(f"dead_time_s = {self.dead_time_s!r}: must be >= 0 s")
        if not (math.isfinite(self.input_rate_hz) and self.input_rate_hz > 0.0):
            raise ParameterError(f"input_rate_hz = {self.input_rate_hz!r}: must be > 0 Hz")

    @classmethod
    def from_design(cls, design: Design, *, control: str = "clc-ideal", linear: bool = False,
                    dead_time_s: float | None = None, input_rate_hz: float | None = None, limits: bool = True,
                    settings: ControlSettings | None = None, tire: str = "design") -> HexapodVerticalModel:
        """The design's platform, hexapod and actuators with ``control`` ("none", "clc-ideal",
        "clc-robust", "olc"); CLC designed by :func:`wmds.hexapod.design_control` for the dead time
        of the model. ``linear``: the tangent tyre without contact loss. ``tire``: a tyre of
        :meth:`wmds.vertical.VerticalParams.from_design` ("design": the design's own; solid laws and
        rigid rings alike, ``CONTROL_TIRES``)."""
        if control not in CONTROLS:
            raise ParameterError(f"control {control!r}: use one of {', '.join(CONTROLS)}")
        tire = resolve_tire(design, tire)
        vp = VerticalParams.from_design(design, tire)
        vp = vp.linearised() if linear else vp
        h = design.hexapod
        tau = h.dead_time_s if dead_time_s is None else float(dead_time_s)
        ctrls = None
        if control.startswith("clc"):
            des = design_control(design, tire=tire, variant=control.split("-")[1], dead_time_s=tau,
                                 settings=settings)
            ctrls = tuple(des.controllers[d] for d in DOFS)
        jy, jx = vp.body_inertias_kgm2  # the body the tyres (or the rings' sidewalls) carry
        ratios = (h.top_plate_mass_kg / vp.body_mass_kg, h.top_plate_inertia_pitch_kgm2 / jy,
                  h.top_plate_inertia_roll_kgm2 / jx)
        return cls(vertical=vp, kinematics=Hexapod.from_design(design), actuator=ActuatorParams.from_design(design),
                   control=control.split("-")[0], controllers=ctrls, ratios=ratios, dead_time_s=tau,
                   input_rate_hz=h.input_rate_hz if input_rate_hz is None else float(input_rate_hz), limits=limits)

    # --- states ---------------------------------------------------------------------------

    def _base_state(self):
        vals = HSTATE.empty()
        vals[HSTATE.pose:HSTATE.pose + 6] = self.kinematics.neutral_pose6
        return vals

    def initial_state(self) -> HexapodVerticalState:
        """Both plates at rest in static equilibrium on the mean floor, the hexapod neutral."""
        return HexapodVerticalState(self._base_state())

    def floor_state(self, h0_m: ArrayLike, h_dot0_mps: ArrayLike | None = None) -> HexapodVerticalState:
        """At rest on the floor plane through ``h0_m`` under the wheels, moving with it."""
        vals = self._base_state()
        dof = floor_state(self.vertical, h0_m, h_dot0_mps)
        vals[:dof.size] = dof
        return HexapodVerticalState(vals)

    # --- running --------------------------------------------------------------------------

    def _arrays(self, dt: float):
        hold = max(1, round(1.0 / (self.input_rate_hz * dt)))
        if self.input_rate_hz * dt < 1.0 and abs(1.0 / (self.input_rate_hz * dt) - hold) > 1e-6:
            raise ParameterError(f"input_rate_hz = {self.input_rate_hz:g}: the step {dt:g} s must divide its period "
                                 f"{1.0 / self.input_rate_hz:g} s; choose a rate of 1 / (n dt)")
        ratio = self.dead_time_s / dt
        if abs(ratio - round(ratio)) > 1e-6:
            raise ParameterError(f"dead time {self.dead_time_s:g} s is not a whole number of steps of {dt:g} s; "
                                 "choose a multiple of the step")
        delay = max(int(round(ratio)) - 1, 0)  # the one-sample measurement delay is part of it
        if delay > MAX_DELAY_STEPS:
            raise ParameterError(f"dead time {self.dead_time_s:g} s is longer than {MAX_DELAY_STEPS} steps; "
                                 "use a larger step or a shorter dead time")
        bank = ActuatorBank(self.actuator, dt_s=dt, n_sub=self.n_sub, limits=self.limits)
        kin = self.kinematics
        hp = HPAR.pack(
            hold_steps=float(hold), delay_steps=float(delay), mode=float(MODES[self.control]),
            kx_per_s=self.actuator.position_gain_per_s, v_max_mps=bank.v_max_mps, a_max_mps2=bank.a_max_mps2,
            n_sub=float(self.n_sub), dt_sub_s=bank.dt_sub_s, fk_tol_m=1e-11, fk_max_iter=20.0,
            ratio=np.asarray(self.ratios), neutral=kin.neutral_pose6, leg_neutral_m=kin.neutral_lengths_m,
            x_min_m=bank.x_min_m, x_max_m=bank.x_max_m,
        )
        ca, cb, cc, cd = np.zeros((3, N_CTRL, N_CTRL)), np.zeros((3, N_CTRL)), np.zeros((3, N_CTRL)), np.zeros(3)
        if self.control == "clc":
            for j, dof in enumerate(DOFS):
                ca[j], cb[j], cc[j], cd[j] = _controller_ss(self.controllers[j], dof, dt)
        elif self.control == "olc":
            cd[:] = -1.0
        return hp, np.ascontiguousarray(kin.base_m), np.ascontiguousarray(kin.top_m), bank, ca, cb, cc, cd

    def step(self, state: HexapodVerticalState, inputs: Mapping[str, ArrayLike], dt_s: float) -> HexapodVerticalResult:
        """Consume one input sample ``dt_s`` after ``state``."""
        return self.simulate(step_time(state, dt_s), one_sample(inputs, HEIGHTS + RATES), state, dt_s=dt_s)

    def simulate(self, t_s: ArrayLike, inputs: Mapping[str, ArrayLike], state: HexapodVerticalState | None = None,
                 *, dt_s: float | None = None) -> HexapodVerticalResult:
        """Consume the samples of ``t_s``: floor heights ``h1_m, h2_m, h3_m`` (m), optionally their
        rates ``h_dot1_mps ...`` (m/s; default the slope of each interval).

        Returns
        -------
        HexapodVerticalResult
            With ``state`` after the last sample (resuming from it equals one pass).
        """
        t, dt = run_times(t_s, state, dt_s)
        h, hd, slope_rates = floor_inputs(inputs, t.size)
        return self._run(t, dt, h, hd, slope_rates, state)

    def _run(self, t, dt, h, hd, slope_rates, state) -> HexapodVerticalResult:
        hp, base, top, bank, ca, cb, cc, cd = self._arrays(dt)
        st = (state or self.initial_state()).writable()
        rows = np.empty((t.size, HOUT.size))
        hexapod_vertical_run(self.vertical.as_array(), hp, base, top, bank.ad, bank.bd, ca, cb, cc, cd,
                             np.ascontiguousarray(h), np.ascontiguousarray(hd), bool(slope_rates), float(dt), st, rows)
        ch = {name: rows[:, j] for j, name in enumerate(CHANNELS)}
        head = head_acceleration(self.vertical, ch["top_z_acc_mps2"], ch["top_pitch_acc_radps2"],
                                 ch["top_roll_acc_radps2"], ch["pitch_rad"] + ch["hex_pitch_rad"],
                                 ch["roll_rad"] + ch["hex_roll_rad"])
        for a in ("x", "y", "z"):
            ch[f"head_a_{a}_mps2"] = head[f"a_{a}_mps2"]
        base_state = state or HexapodVerticalState(self._base_state())
        new = base_state.after(st, t[-1], dt, t.size)
        lost = int(np.count_nonzero((rows[:, HOUT.f_n:HOUT.f_n + 3] <= 0.0).any(axis=1)))
        return HexapodVerticalResult(
            t, ch, leg_stroke_max_m=tuple(new["leg_x_max_m"].tolist()),
            leg_velocity_max_mps=tuple(new["leg_v_max_mps"].tolist()),
            leg_acceleration_max_mps2=tuple(new["leg_a_max_mps2"].tolist()),
            fk_failures=int(new["fk_failures"]), contact_lost=lost, state=new)
