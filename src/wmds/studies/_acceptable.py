"""The acceptable driving surface (05-vertical.md): the roughest floor whose road-induced vibration
the driver does not perceive, for a design, a scenario and a motion scaling factor.

Method, per floor seed:

1. the horizontal chain (:func:`~wmds.studies.horizontal_run`) gives the platform trajectory;
2. a 2-D floor with unit roughness coefficient (``Phi_h(1 rad/m) = 1 m^3``, shape fixed by the
   seed) is sampled under the three wheels along it; a floor with roughness ``Phi`` is the same
   field scaled by ``sqrt(Phi)``;
3. the tyre-sprung vertical model is simulated and ``a_v(t)``, the 1-s running total vibration
   value at the driver's head (z with Wk; pitch and roll with We and the factors 0.40, 0.63), is
   compared with the perception threshold (0.015 m/s^2): the acceptable roughness is the largest
   ``Phi`` for which the share of time with ``a_v > threshold`` is at most the allowed exceedance.
   For the linear tyre ``a_v`` scales with ``sqrt(Phi)`` and one simulation gives the answer
   exactly; for the nonlinear solid tyre the criterion is bracketed and bisected in ``log Phi``
   (regula falsi in log-log with the Illinois safeguard, always keeping a bracket);
4. seeds give the median and range; the roughness is converted to the mean depth gauge over
   4 m (:func:`wmds.surface.depth_gauge_relation`) and the ISO 8608 class.

On the acceptable floor: indirect disturbances (tyre-load variations turned into longitudinal
force variations by an isolated wheel at constant drive torque, for reference accelerations
1-7 m/s^2, as Weber ratios) and static horizontal-dynamic disturbances (the tilt of the platform
on its deflected tyres under a sustained acceleration adds a gravity component to the felt
acceleration: magnitude and direction error).
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.interpolate import CubicSpline

from wmds._errors import InputFileError, ParameterError
from wmds._geometry import plane_through
from wmds._io import atomic_write_text, json_default
from wmds._results import Result, json_field
from wmds.design import G, Design
from wmds.hexapod import CONTROLS, HexapodVerticalModel, resolve_tire
from wmds.perception import direction_deviation, evaluate_vibration, weber_ratio
from wmds.platform import WheelDrive, quasi_static_wheel_loads
from wmds.surface import DEFAULT_PATH_SPACING_M, PathNodes, SurfaceField, iso8608_class, path_track_nodes
from wmds.surface import DEFAULT_OMEGA_MAX_RAD_M
from wmds.tyre import EllipticalCams, MagicFormula, constant_torque_response
from wmds.vertical import VerticalParams, floor_state, simulate_vertical

if TYPE_CHECKING:  # _transient builds on this module
    from wmds.studies._transient import TransientDisturbances

Progress = Callable[[str, float], None]
"""``progress(description, fraction_done)`` with fraction_done in [0, 1] of the current task."""

MODEL_REVISION = 2
"""Revision of the vertical physics behind a stored point (part of every point's key, so a study
resumed after a change never reuses points of the older physics). 2: a_v with the head's x and y,
contact ending at zero tyre deflection (issue 15)."""

ASPHALT_DEPTH_GAUGE_M = 0.002
"""What road asphalt achieves: about 2 mm depth gauge over 4 m (05-vertical.md)."""


@dataclass(frozen=True)
class AcceptableSurfaceParams:
    """Settings of the acceptable-surface search; all **[chosen]** unless noted.

    Attributes
    ----------
    tyre : str
        "design" (default): the design's own tyre (MORPHEUS: the nonlinear solid tyre with loss of
        contact, as the theses; a pneumatic design: rigid rings on the enveloped floor);
        "solid", "solid-worn", "pneumatic" or an MF-Swift ``.tir`` path (:func:`vertical_params`);
        "linear": the design's tyre linearised at the static load without contact loss (exact in
        one run).
    waviness : float
        w of the floor [chosen 2, most floors].
    omega_min_rad_m, omega_max_rad_m : float, rad/m
        Band of the floor. [chosen] 2 pi / 20 m: longer waves pass under a platform below
        5 m/s at under 0.25 Hz, below the Wk band (band limit 0.4 Hz), and only tilt it slowly;
        leaving them out saves surface evaluations. Upper: the surface default 2 pi / 0.02 m.
    spacing_m : float, m
        Arc-length step of the floor sampling (:func:`wmds.surface.path_track_heights`).
    rtol : float
        The bisection stops when the bracket hi / lo < 1 + rtol [chosen 0.01: 1 % in Phi,
        0.5 % in depth gauge, far inside the spread over seeds].
    max_evaluations : int
        Bound on the nonlinear simulations of one search.
    record_every : int
        Platform steps per recorded sample of the horizontal run (the pose is interpolated back
        to every step with a cubic spline) [chosen 10, i.e. 100 Hz at 1 kHz].
    tau_s : float, s
        Integration time of the running total vibration value (1 s, the theses).
    disturbance_accelerations_mps2 : tuple of float, m/s^2
        Reference accelerations of the indirect and static disturbances (1 ... 7, the thesis).
    disturbance_speed_mps : float, m/s
        Rolling speed of the isolated wheel [chosen 1.0, about the mean platform speed of the
        urban drive at s = 0.7].
    disturbance_minutes : float, min
        Length of the record of tyre loads used for the indirect disturbances [chosen 2: each
        minute costs about 3 s (7 accelerations, 2 directions, 3 wheels, 8 sub-steps)].
    static_directions : int
        Directions of the sustained acceleration checked for the static disturbances [chosen 72,
        every 5 deg].
    control : {"none", "clc-ideal", "clc-robust", "olc"}
        Vertical-dynamics control by the hexapod (06-hexapod.md): "none" is the tyre-sprung
        model alone (the hexapod locked); otherwise the nonlinear time-domain model with the six
        actuators, kinematics, sample and hold, dead time and limits
        (:class:`wmds.hexapod.HexapodVerticalModel`), the driver's head on the top plate.
    """

    tyre: str = "design"
    waviness: float = 2.0
    omega_min_rad_m: float = 2.0 * math.pi / 20.0
    omega_max_rad_m: float = DEFAULT_OMEGA_MAX_RAD_M
    spacing_m: float = DEFAULT_PATH_SPACING_M
    rtol: float = 0.01
    max_evaluations: int = 40
    record_every: int = 10
    tau_s: float = 1.0
    disturbance_accelerations_mps2: tuple[float, ...] = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0)
    disturbance_speed_mps: float = 1.0
    disturbance_minutes: float = 2.0
    static_directions: int = 72
    control: str = "none"

    def __post_init__(self) -> None:
        check_tyre(self.tyre)
        if self.control not in CONTROLS:
            raise ParameterError(f"control {self.control!r}: use one of {', '.join(CONTROLS)}")
        for name in ("waviness", "omega_min_rad_m", "omega_max_rad_m", "spacing_m", "rtol", "tau_s",
                     "disturbance_speed_mps", "disturbance_minutes"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ParameterError(f"AcceptableSurfaceParams.{name} = {v!r}: must be positive")
        if self.omega_min_rad_m >= self.omega_max_rad_m:
            raise ParameterError("omega_min_rad_m must be below omega_max_rad_m")
        if self.max_evaluations < 3 or self.record_every < 1 or self.static_directions < 1:
            raise ParameterError("max_evaluations >= 3, record_every >= 1 and static_directions >= 1 are required")
        if not self.disturbance_accelerations_mps2 or min(self.disturbance_accelerations_mps2) <= 0.0:
            raise ParameterError("disturbance_accelerations_mps2 must be positive accelerations")


def _check_exceedance(e: float) -> float:
    if not (math.isfinite(e) and 0.0 <= e < 1.0):
        raise ParameterError(f"exceedance {e!r}: the allowed share of time above the threshold must be in [0, 1)")
    return float(e)


TYRES = ("design", "solid", "solid-worn", "pneumatic", "linear")
"""Tyre choices of the vertical studies (or the path of an MF-Swift ``.tir``)."""


def check_tyre(tyre: str) -> str:
    """Validate a tyre choice: one of :data:`TYRES` or an existing ``.tir`` file."""
    if tyre in TYRES:
        return tyre
    if str(tyre).lower().endswith(".tir"):
        if not Path(tyre).is_file():
            raise ParameterError(f"tyre file {tyre!r} not found")
        return str(tyre)
    raise ParameterError(f"tyre {tyre!r}: use one of {', '.join(TYRES)} or the path of an MF-Swift .tir file")


def hexapod_tyre(design: Design, tyre: str) -> str:
    """The tyre of :class:`wmds.hexapod.HexapodVerticalModel` for a study's tyre choice ("design"
    and "linear" name the design's own tyre)."""
    return resolve_tire(design, "design" if check_tyre(tyre) == "linear" else tyre)


def vertical_params(design: Design, tyre: str = "design") -> VerticalParams:
    """The vertical model of a design on the tyre ``tyre``: "design" (its own: solid law, or rigid
    rings for a pneumatic tyre), "solid", "solid-worn", "pneumatic", a ``.tir`` path (see
    :meth:`wmds.vertical.VerticalParams.from_design`) or "linear" (the design's tyre linearised
    at the static load, no contact loss: exact in one run)."""
    check_tyre(tyre)
    if tyre == "linear":
        return VerticalParams.from_design(design, "design").linearised()
    return VerticalParams.from_design(design, tyre)


# --------------------------------------------------------------------------------------------
# excitation along a trajectory and a_v(t)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class FloorExcitation:
    """The unit-roughness floor (``Phi = 1 m^3``) along a trajectory, sampled along the contact paths.

    ``nodes`` are the floor samples along each contact point's path
    (:class:`wmds.surface.PathNodes`); :meth:`heights` gives the heights under the wheels for a
    roughness, enveloped by a pneumatic tyre's cams where one is given. ``h_m`` and ``h_dot_mps``
    (n, 3) are the point-contact heights of the unit floor (multiply by ``sqrt(Phi)``).
    """

    t_s: np.ndarray
    nodes: PathNodes
    seed: int

    @functools.cached_property
    def _unit(self) -> tuple[np.ndarray, np.ndarray]:
        return self.nodes.heights()

    @property
    def h_m(self) -> np.ndarray:
        return self._unit[0]

    @property
    def h_dot_mps(self) -> np.ndarray:
        return self._unit[1]

    def heights(self, roughness_m3: float, envelope: EllipticalCams | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Heights (m) and rates (m/s) under the wheels on the floor of ``roughness_m3``, (n, 3):
        point contact (the unit floor times ``sqrt(Phi)``), or the effective road of the tandem
        cams ``envelope`` (nonlinear in the heights, so computed per roughness)."""
        k = math.sqrt(roughness_m3)
        if envelope is None:
            return self.h_m * k, self.h_dot_mps * k
        return self.nodes.heights(k, profile=lambda ds, z, dz: _enveloped(envelope, ds, z, dz))


def _enveloped(cams: EllipticalCams, spacing_m: float, z: np.ndarray, dz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The effective road over a path's nodes (the floor linear between the nodes, 5 mm apart by
    default: 3x faster than the cams on the Hermite spline of (z, dz/ds), and the cams' own
    bridging is far wider). The floor is continued level beyond both ends of the path by the cams'
    reach, so the cams do not drop off the end of the sampled floor."""
    pad = int(math.ceil((cams.reach_m + cams.shift_m) / spacing_m)) + 2
    zp = np.concatenate([np.full(pad, z[0]), z, np.full(pad, z[-1])])
    road = cams.effective_road(spacing_m, zp)
    return road.w_m[pad:-pad], road.dw_ds[pad:-pad]


def floor_excitation(design: Design, t_s: np.ndarray, pose_t_s: np.ndarray, x_m: np.ndarray, y_m: np.ndarray,
                     psi_rad: np.ndarray, *, seed: int, params: AcceptableSurfaceParams | None = None,
                     progress: Progress | None = None) -> FloorExcitation:
    """Sample the unit-roughness floor of ``seed`` along the contact paths of ``design``.

    The pose (E) recorded at ``pose_t_s`` is interpolated to ``t_s`` (cubic spline; yaw unwrapped).
    """
    p = params or AcceptableSurfaceParams()
    t = np.asarray(t_s, float)
    tp = np.asarray(pose_t_s, float)
    if tp.size >= 2 and (tp.size != t.size or np.any(tp != t)):
        pose = [CubicSpline(tp, a)(t) for a in (x_m, y_m, np.unwrap(psi_rad))]
    else:
        pose = [np.asarray(a, float) for a in (x_m, y_m, psi_rad)]
    field = SurfaceField(1.0, p.waviness, seed=seed, omega_min=p.omega_min_rad_m, omega_max=p.omega_max_rad_m)
    cb = None if progress is None else (lambda done, total: progress("floor under the wheels", done / total))
    nodes = path_track_nodes(field, t, *pose, design.platform.wheel_positions_m(), spacing_m=p.spacing_m,
                             progress=cb)
    return FloorExcitation(t, nodes, seed)


def vertical_response(vp: VerticalParams, exc: FloorExcitation, roughness_m3: float):
    """The vertical model on the floor of roughness ``roughness_m3`` (the unit floor times
    sqrt(Phi), enveloped by pneumatic tyres), starting at rest on it
    (:func:`wmds.vertical.floor_state`): a VerticalResult."""
    h, hd = exc.heights(roughness_m3, vp.envelope)
    return simulate_vertical(vp, exc.t_s, h, hd, initial_state=floor_state(vp, h[0], hd[0]))


def hexapod_response(model: HexapodVerticalModel, exc: FloorExcitation, roughness_m3: float):
    """The vertical model with hexapod on the floor of roughness ``roughness_m3``, starting at rest
    on it: a :class:`wmds.hexapod.HexapodVerticalResult`."""
    h, hd = exc.heights(roughness_m3, model.vertical.envelope)
    inputs = {f"h{i + 1}_m": h[:, i] for i in range(3)} | {f"h_dot{i + 1}_mps": hd[:, i] for i in range(3)}
    return model.simulate(exc.t_s, inputs, model.floor_state(h[0], hd[0]))


def running_total_vibration(res, *, tau_s: float = 1.0) -> np.ndarray:
    """a_v(t), m/s^2: the running total vibration value at the head of a VerticalResult (or of a
    HexapodVerticalResult: the top plate's rotations), ISO 2631-1: z with Wk; x and y with Wd --
    the horizontal acceleration at the head from the body's rotation about the centre of gravity
    and the gravity component of its tilt (:func:`wmds.vertical.head_acceleration`), direct
    disturbances as in the thesis; pitch and roll with We and the factors 0.40 and 0.63 m/rad."""
    top = "top_pitch_acc_radps2" in res.names  # the hexapod model: the head rides on the top plate
    ev = evaluate_vibration(res.t_s, {"x": res["head_a_x_mps2"], "y": res["head_a_y_mps2"], "z": res["head_a_z_mps2"],
                                      "pitch": res["top_pitch_acc_radps2" if top else "pitch_acc_radps2"],
                                      "roll": res["top_roll_acc_radps2" if top else "roll_acc_radps2"]}, tau_s=tau_s)
    return np.asarray(ev.running_total_vibration_value_mps2)


def head_vibration(vp: VerticalParams, exc: FloorExcitation, roughness_m3: float, *, tau_s: float = 1.0,
                   keep_forces: bool = False):
    """Simulate the vertical model on the floor of roughness ``roughness_m3``.

    Returns ``(a_v, forces)``: the running total vibration value at the head (m/s^2, per sample)
    and, if ``keep_forces``, the tyre forces (n, 3) in N.
    """
    res = vertical_response(vp, exc, roughness_m3)
    forces = np.column_stack([res[f"f{i}_n"] for i in (1, 2, 3)]) if keep_forces else None
    return running_total_vibration(res, tau_s=tau_s), forces


def exceedance_level(a_v: np.ndarray, exceedance: float) -> float:
    """The level L with share(a_v > L) <= exceedance that is smallest: the (k+1)-th largest sample,
    k = floor(exceedance n). The criterion holds at a floor iff L <= threshold."""
    a = np.asarray(a_v, float)
    k = min(int(math.floor(exceedance * a.size + 1e-9)), a.size - 1)
    return float(np.partition(a, a.size - 1 - k)[a.size - 1 - k])


# --------------------------------------------------------------------------------------------
# the search
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SearchResult:
    """Acceptable roughness of one floor seed and exceedance.

    Attributes
    ----------
    roughness_coefficient_m3 : float, m^3
        Largest roughness found at which the criterion holds (lower end of the final bracket).
    upper_m3 : float, m^3
        Smallest roughness found at which it fails (upper end); equal for the exact linear case.
    exceedance : float
        Allowed share of time above the threshold.
    exceedance_share : float
        Share of time with a_v above the threshold at ``roughness_coefficient_m3``.
    evaluations : int
        Simulations used (1 for the linear tyre).
    """

    roughness_coefficient_m3: float
    upper_m3: float
    exceedance: float
    exceedance_share: float
    evaluations: int


def search_roughness(level: Callable[[float], dict[float, float]], exceedances: Sequence[float], threshold: float,
                     *, linear: bool, rtol: float = 0.01, max_evaluations: int = 40) -> dict[float, SearchResult]:
    """Largest roughness with ``level(Phi)[e] <= threshold`` for each exceedance ``e``.

    ``level(Phi)`` returns the exceedance level (:func:`exceedance_level`) of ``a_v`` at roughness
    Phi for every exceedance; calls are memoised and shared between the exceedances. The first
    call is at 1 cm^3. Linear: ``Phi* = Phi_1 (threshold / L(Phi_1))^2`` from that one call.
    Otherwise bracket from there (factor 1.5 steps) and narrow by regula falsi in
    (log Phi, log L) with the Illinois modification, ending with plain bisection, until
    hi / lo < 1 + rtol; the lower end (where the criterion holds) is returned.
    ``exceedance_share`` of the results is left NaN for the caller to fill.
    """
    memo: dict[float, dict[float, float]] = {}

    def lev(phi: float) -> dict[float, float]:
        if phi not in memo:
            if len(memo) >= max_evaluations:
                raise ParameterError(f"the acceptable-surface search did not converge in {max_evaluations} simulations")
            memo[phi] = level(phi)
        return memo[phi]

    phi1 = 1e-6
    out: dict[float, SearchResult] = {}
    base = lev(phi1)
    for e in exceedances:
        l1 = base[e]
        if not l1 > 0.0:
            raise ParameterError(
                f"a_v is zero for more than {1 - e:.0%} of the time (the platform stands still that long), so "
                f"every floor meets an exceedance of {e:g}: choose a smaller exceedance or a scenario that moves")
        est = phi1 * (threshold / l1) ** 2
        if linear:
            est *= 1.0 - 1e-9  # the level lands on the threshold: keep it from rounding above
            out[e] = SearchResult(est, est, e, float("nan"), 1)
            continue
        n0 = len(memo)
        g = lambda phi: math.log(lev(phi)[e] / threshold)  # noqa: E731 - <= 0 where the criterion holds
        lo = hi = None
        phi = est
        gv = g(phi)
        if gv <= 0.0:
            lo, glo = phi, gv
            while hi is None:
                phi *= 1.5
                gv = g(phi)
                if gv <= 0.0:
                    lo, glo = phi, gv
                else:
                    hi, ghi = phi, gv
        else:
            hi, ghi = phi, gv
            while lo is None:
                phi /= 1.5
                gv = g(phi)
                if gv > 0.0:
                    hi, ghi = phi, gv
                else:
                    lo, glo = phi, gv
        side = 0
        while hi / lo > 1.0 + rtol:
            a, b = math.log(lo), math.log(hi)
            x = b - ghi * (b - a) / (ghi - glo) if ghi != glo else 0.5 * (a + b)
            x = min(max(x, a + 0.02 * (b - a)), b - 0.02 * (b - a))
            if hi / lo < (1.0 + rtol) ** 4:  # near the end: plain bisection closes the bracket
                x = 0.5 * (a + b)
            phi = math.exp(x)
            gv = g(phi)
            if gv <= 0.0:
                lo, glo = phi, gv
                if side == -1:
                    ghi *= 0.5
                side = -1
            else:
                hi, ghi = phi, gv
                if side == 1:
                    glo *= 0.5
                side = 1
        out[e] = SearchResult(lo, hi, e, float("nan"), 1 + len(memo) - n0)
    return out


# --------------------------------------------------------------------------------------------
# disturbances on the acceptable floor
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StaticDisturbanceRow(Result):
    """Static disturbance at one sustained acceleration: maxima over the checked directions
    (those where no wheel lifts off).

    Attributes
    ----------
    acceleration_mps2 : float, m/s^2
        Magnitude of the sustained horizontal acceleration.
    tilt_deg_max : float, deg
        Largest tilt of the body on its deflected tyres.
    direction_deviation_deg_max : float, deg
        Largest angle between the felt and the demanded acceleration.
    weber_ratio_max : float
        Largest Weber ratio of the felt against the demanded acceleration (vectors).
    felt_excess_mps2_max, felt_excess_mps2_min : float, m/s^2
        Range of |felt| - |a| (positive where the tilt adds to the cue).
    """

    acceleration_mps2: float
    tilt_deg_max: float
    direction_deviation_deg_max: float
    weber_ratio_max: float
    felt_excess_mps2_max: float
    felt_excess_mps2_min: float


@dataclass(frozen=True)
class StaticDisturbances(Result):
    """Result of :func:`static_disturbances`.

    Attributes
    ----------
    tilt_deg_max, direction_deviation_deg_max : float, deg
        Maxima over all accelerations and directions.
    weber_ratio_max : float
        Maximum Weber ratio over all accelerations and directions.
    direction_jnd_deg : float, deg
        The design's just-noticeable direction difference, for comparison.
    by_acceleration : tuple of StaticDisturbanceRow
        One row per acceleration with at least one direction without lift-off.
    lift_off_mps2 : tuple of float, m/s^2
        Accelerations at which a wheel lifts off in some direction (those directions left out).
    """

    tilt_deg_max: float
    direction_deviation_deg_max: float
    weber_ratio_max: float
    direction_jnd_deg: float
    by_acceleration: tuple[StaticDisturbanceRow, ...]
    lift_off_mps2: tuple[float, ...]


@dataclass(frozen=True)
class IndirectDisturbanceRow(Result):
    """Indirect disturbance at one reference acceleration and direction.

    Attributes
    ----------
    acceleration_mps2 : float, m/s^2
        Reference acceleration.
    direction_deg : float, deg
        Its direction in the platform frame P.
    weber_ratio_q50, weber_ratio_q95, weber_ratio_max : float
        Median, 95 % quantile and maximum over the samples of the Weber ratio of the felt
        acceleration against the reference.
    """

    acceleration_mps2: float
    direction_deg: float
    weber_ratio_q50: float
    weber_ratio_q95: float
    weber_ratio_max: float


@dataclass(frozen=True)
class IndirectDisturbances(Result):
    """Result of :func:`indirect_disturbances`.

    Attributes
    ----------
    weber_ratio_max : float
        Largest Weber ratio over all rows.
    weber_ratio_q95_max : float
        Largest 95 % quantile over all rows.
    speed_mps : float, m/s
        Rolling speed of the isolated wheels.
    by_acceleration : tuple of IndirectDisturbanceRow
        One row per evaluated acceleration and direction.
    skipped_mps2 : tuple of float, m/s^2
        Accelerations skipped (beyond the friction margin, or a wheel lifts off), sorted.
    """

    weber_ratio_max: float
    weber_ratio_q95_max: float
    speed_mps: float
    by_acceleration: tuple[IndirectDisturbanceRow, ...]
    skipped_mps2: tuple[float, ...]


@dataclass(frozen=True)
class FloorDisturbances(Result):
    """Result of :func:`disturbances_on_floor`.

    Attributes
    ----------
    indirect : IndirectDisturbances
        Floor-induced load variations turned into drive-force variations.
    static : StaticDisturbances
        Tilt on the tyres under sustained acceleration.
    roughness_coefficient_m3 : float, m^3
        The floor they were evaluated on.
    record_s : float, s
        Length of the record of tyre loads used for the indirect disturbances.
    """

    indirect: IndirectDisturbances
    static: StaticDisturbances
    roughness_coefficient_m3: float
    record_s: float


def static_disturbances(design: Design, accelerations_mps2: Sequence[float], *, directions: int = 72,
                        tyre: str = "design") -> StaticDisturbances:
    """Tilt of the platform on its tyres under sustained horizontal acceleration, and its effect.

    For an acceleration a in direction beta (P) the quasi-static wheel loads
    (:func:`wmds.platform.quasi_static_wheel_loads`) deflect the tyres by Delta_i from
    F_s + rho [F(delta_s + Delta_i) - F(delta_s)] = F_i; the body plane through the deflected
    contact points has pitch theta and roll phi (z_i = z - x_i theta + y_i phi = -Delta_i), and
    the specific force felt in the tilted body is (a_x - g theta, a_y + g phi) (small angles).

    Returns maxima over the directions per acceleration and overall: ``tilt_deg_max``,
    ``direction_deviation_deg_max``, ``weber_ratio_max`` and ``by_acceleration`` (also the range of
    |felt| - |a|, positive where the tilt adds to the cue); accelerations at which a wheel's
    quasi-static load vanishes in some direction (tipping, a/g >= r/h) are listed under
    ``lift_off_mps2`` and those directions left out (:class:`StaticDisturbances`).
    ``tyre``: a tyre choice of :func:`vertical_params` (rigid rings: sidewalls and residual
    spring in series).
    """
    vp = vertical_params(design, tyre)
    w = np.asarray(vp.wheel_positions_m, float)
    beta = np.arange(directions) * 2.0 * math.pi / directions
    th = design.perception
    rows = []
    lift = []
    for a in accelerations_mps2:
        ax, ay = a * np.cos(beta), a * np.sin(beta)
        loads = quasi_static_wheel_loads(w, vp.mass_kg, design.platform.cog_height_m, ax, ay, g=vp.g)
        # the additional deflection at which the rolling law carries each load (the tyre's inverse)
        delta = vp.deflection_change_m(loads)
        ok = (loads > 0.0).all(axis=1)  # a wheel lifts off where its quasi-static load vanishes
        if not ok.all():
            lift.append(float(a))
        z_th_ph = plane_through(w, -delta)  # (z, theta, phi) per direction
        theta, phi = z_th_ph[:, 1], z_th_ph[:, 2]
        felt = np.column_stack([ax - vp.g * theta, ay + vp.g * phi])
        demand = np.column_stack([ax, ay])
        tilt = np.degrees(np.hypot(theta, phi))[ok]
        dev = np.degrees(direction_deviation(felt, demand))[ok]
        wr = np.asarray(weber_ratio(felt, demand, weber_coefficient=th.weber_coefficient,
                                    absolute_threshold_mps2=th.translational_acceleration_mps2, vectors=True))[ok]
        excess = (np.hypot(felt[:, 0], felt[:, 1]) - a)[ok]
        if tilt.size:
            rows.append(StaticDisturbanceRow(
                acceleration_mps2=float(a), tilt_deg_max=float(tilt.max()),
                direction_deviation_deg_max=float(dev.max()), weber_ratio_max=float(wr.max()),
                felt_excess_mps2_max=float(excess.max()), felt_excess_mps2_min=float(excess.min())))
    if not rows:
        raise ParameterError("every checked acceleration lifts a wheel off: no static disturbance to evaluate")
    return StaticDisturbances(
        tilt_deg_max=max(r.tilt_deg_max for r in rows),
        direction_deviation_deg_max=max(r.direction_deviation_deg_max for r in rows),
        weber_ratio_max=max(r.weber_ratio_max for r in rows),
        direction_jnd_deg=math.degrees(th.direction_jnd_rad),
        by_acceleration=tuple(rows),
        lift_off_mps2=tuple(lift),
    )


def indirect_disturbances(design: Design, dt_s: float, forces_n: np.ndarray, accelerations_mps2: Sequence[float],
                          *, speed_mps: float = 1.0, directions_rad: Sequence[float] = (0.0, math.pi),
                          magic_formula: MagicFormula | None = None,
                          wheel_inertia_kgm2: float | None = None) -> IndirectDisturbances:
    """Weber ratios of the drive acceleration when the floor makes the tyre loads vary.

    For a reference acceleration a in direction beta (platform frame P) the quasi-static wheel
    loads F_qs,i(a) carry the load transfer through the CoG height; the motion controller
    distributes the drive force in proportion to load (04-platform.md), so wheel unit i pushes
    F_qs,i a / g. Each unit is an isolated wheel (:func:`wmds.tyre.constant_torque_response`)
    steered along beta and held at the torque that gives that force, T_i = F_qs,i (a / g) Re_i,
    with its load F_qs,i + (F_i(t) - F_s): the simulated floor-induced variation on top. The
    felt acceleration is sum F_x,i(t) / m; its Weber ratio against a (perception thresholds of
    the design) is taken at every sample.

    Returns ``weber_ratio_max``, ``weber_ratio_q95_max`` and per acceleration and direction the
    50 % / 95 % quantiles and maximum (:class:`IndirectDisturbances`). Accelerations with a / g >=
    95 % of the tyres' friction (the wheels would spin up on the first load dip; the margin is
    [chosen]) or at which a wheel lifts off are skipped and listed under ``skipped_mps2``.
    ``magic_formula`` is the wheels' tyre model (default ``MagicFormula.for_tyre`` of the design's
    tyre); ``wheel_inertia_kgm2`` the wheel drive's (default :class:`wmds.platform.WheelDrive`'s).
    """
    tyre = magic_formula or MagicFormula.for_tyre(design.wheel_unit.tyre)
    pl, wu = design.platform, design.wheel_unit
    nw = wu.tyre.wheels_per_unit
    jw = WheelDrive.from_design(design).inertia_kgm2 if wheel_inertia_kgm2 is None else wheel_inertia_kgm2
    fz = np.asarray(forces_n, float)
    th = design.perception
    fs = pl.mass_kg * G / 3.0
    w = pl.wheel_positions_m()
    rows, skipped = [], []
    for a in accelerations_mps2:
        if a / G >= 0.95 * wu.tyre.peak_friction:
            skipped.append(float(a))
            continue
        for beta in directions_rad:
            qs = quasi_static_wheel_loads(w, pl.mass_kg, pl.cog_height_m, a * math.cos(beta), a * math.sin(beta))
            if np.any(qs <= 0.0) or np.any(qs[None, :] + fz - fs <= 0.0):
                skipped.append(float(a))
                continue
            total = np.zeros(fz.shape[0])
            for i in range(3):
                re = float(tyre.forces(qs[i] / nw, 0.0, 0.0, 0.0, speed_mps).Re)
                torque = qs[i] * a / G / nw * re
                total += nw * constant_torque_response(tyre, dt_s, (qs[i] + fz[:, i] - fs) / nw, torque, speed_mps,
                                                       wheel_inertia_kgm2=jw / nw)
            felt = total / pl.mass_kg
            wr = np.asarray(weber_ratio(felt, a, weber_coefficient=th.weber_coefficient,
                                        absolute_threshold_mps2=th.translational_acceleration_mps2))
            rows.append(IndirectDisturbanceRow(
                acceleration_mps2=float(a), direction_deg=math.degrees(beta),
                weber_ratio_q50=float(np.quantile(wr, 0.5)), weber_ratio_q95=float(np.quantile(wr, 0.95)),
                weber_ratio_max=float(wr.max())))
    if not rows:
        raise ParameterError("every reference acceleration is beyond the tyres' friction or lifts a wheel")
    return IndirectDisturbances(
        weber_ratio_max=max(r.weber_ratio_max for r in rows),
        weber_ratio_q95_max=max(r.weber_ratio_q95 for r in rows),
        speed_mps=speed_mps,
        by_acceleration=tuple(rows),
        skipped_mps2=tuple(sorted(set(skipped))),
    )


# --------------------------------------------------------------------------------------------
# the study: one point and the grid
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HexapodUsage(Result):
    """What the hexapod used on a floor, against its limits (largest over the six legs).

    Attributes
    ----------
    stroke_m : float, m
        Largest |leg extension from mid-stroke|.
    velocity_mps : float, m/s
    acceleration_mps2 : float, m/s^2
        Largest |mean leg acceleration over a step|.
    stroke_limit_m : float, m
        Half the stroke (the neutral pose is at mid-stroke).
    velocity_limit_mps, acceleration_limit_mps2 : float
    within_limits : bool
        All three below their limits.
    fk_failures : int
        Samples whose forward kinematics did not converge.
    """

    stroke_m: float
    velocity_mps: float
    acceleration_mps2: float
    stroke_limit_m: float
    velocity_limit_mps: float
    acceleration_limit_mps2: float
    within_limits: bool
    fk_failures: int


@dataclass(frozen=True)
class SeedExceedance(Result):
    """Acceptable roughness of one floor seed for one allowed exceedance.

    Attributes
    ----------
    roughness_coefficient_m3 : float, m^3
        Largest roughness found at which the criterion holds.
    upper_m3 : float, m^3
        Smallest roughness found at which it fails (equal for the linear tyre).
    exceedance_share : float
        Share of time with a_v above the threshold at ``roughness_coefficient_m3``.
    evaluations : int
        Vertical simulations the search used for this exceedance.
    a_v_max_mps2 : float, m/s^2
        Largest a_v at ``roughness_coefficient_m3``.
    hexapod : HexapodUsage or None
        With control: what the hexapod used on that floor (left out of the JSON without).
    """

    roughness_coefficient_m3: float
    upper_m3: float
    exceedance_share: float
    evaluations: int
    a_v_max_mps2: float
    hexapod: HexapodUsage | None = json_field(omit_if_none=True, default=None)


@dataclass(frozen=True)
class SeedPoint(Result):
    """The acceptable roughness on one floor seed for every exceedance; the unit that the grid
    persists (``points/*.json`` hold ``{"settings": ..., "point": point.to_dict()}``).

    Attributes
    ----------
    seed : int
        Floor seed.
    by_exceedance : dict of str to SeedExceedance
        Keyed by the exceedance written with ``f"{e:g}"`` ("0", "0.1", ...).
    elapsed_s : float, s
        Wall time of the point.
    """

    seed: int
    by_exceedance: dict[str, SeedExceedance]
    elapsed_s: float

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> SeedPoint:
        """The point from its :meth:`to_dict` form (as stored by the grid)."""
        return cls(seed=data["seed"], elapsed_s=data["elapsed_s"],
                   by_exceedance={k: SeedExceedance(**{**v, "hexapod": HexapodUsage(**v["hexapod"])} if v.get("hexapod")
                                                    else v) for k, v in data["by_exceedance"].items()})


@dataclass(frozen=True)
class ExceedanceSummary(Result):
    """The acceptable floor for one allowed exceedance, over the floor seeds.

    Attributes
    ----------
    exceedance : float
        Allowed share of time with a_v above the threshold.
    roughness_coefficient_m3 : float, m^3
        Median over the seeds of the acceptable roughness coefficient Phi_h(1 rad/m).
    roughness_coefficient_m3_range : tuple of 2 float, m^3
        Smallest and largest over the seeds.
    roughness_coefficient_m3_per_seed : tuple of float, m^3
        Per seed, in seed order.
    depth_gauge_4m_m : float, m
        Mean depth gauge over 4 m of a floor with the median roughness.
    iso8608_class : str
        ISO 8608 class of the median roughness.
    exceedance_share : float
        Median over the seeds of the share of time above the threshold on the found floor.
    """

    exceedance: float
    roughness_coefficient_m3: float
    roughness_coefficient_m3_range: tuple[float, float]
    roughness_coefficient_m3_per_seed: tuple[float, ...]
    depth_gauge_4m_m: float
    iso8608_class: str
    exceedance_share: float


@dataclass(frozen=True)
class GridRow(Result):
    """One (scale, exceedance) row of :func:`acceptable_surface_grid`.

    Attributes
    ----------
    scale : float
        Motion scaling factor s.
    exceedance : float
        Allowed share of time with a_v above the threshold.
    roughness_coefficient_m3 : float, m^3
        Median over the seeds of the acceptable roughness coefficient.
    roughness_coefficient_m3_range : tuple of 2 float, m^3
        Smallest and largest over the seeds.
    roughness_coefficient_m3_per_seed : tuple of float, m^3
        Per seed.
    depth_gauge_4m_m : float, m
        Mean depth gauge over 4 m of the median roughness.
    iso8608_class : str
        Its ISO 8608 class.
    exceedance_share : float
        Median over the seeds of the share of time above the threshold on the found floor.
    """

    scale: float
    exceedance: float
    roughness_coefficient_m3: float
    roughness_coefficient_m3_range: tuple[float, float]
    roughness_coefficient_m3_per_seed: tuple[float, ...]
    depth_gauge_4m_m: float
    iso8608_class: str
    exceedance_share: float


@dataclass(frozen=True)
class AsphaltComparison(Result):
    """What road asphalt means for the acceptable floor.

    Attributes
    ----------
    depth_gauge_4m_m : float, m
        Depth gauge over 4 m of good asphalt (:data:`ASPHALT_DEPTH_GAUGE_M`).
    roughness_coefficient_m3 : float, m^3
        The roughness coefficient with that mean depth gauge.
    acceptable : bool
        Whether it is at most the acceptable roughness (first exceedance).
    """

    depth_gauge_4m_m: float
    roughness_coefficient_m3: float
    acceptable: bool


@dataclass(frozen=True)
class TrajectoryBrief(Result):
    """Headline numbers of the horizontal run that gave the trajectory.

    Attributes
    ----------
    tracking_rms_mps2 : float, m/s^2
        R.m.s. of perceived minus scaled demanded horizontal specific force.
    max_speed_mps : float, m/s
        Top platform speed.
    max_distance_from_origin_m : float, m
        Farthest distance from the origin of the driving area.
    """

    tracking_rms_mps2: float
    max_speed_mps: float
    max_distance_from_origin_m: float


@dataclass(frozen=True)
class AcceptableSurface(Result):
    """Result of :func:`acceptable_surface`. The first seven fields are those of the first
    exceedance's :class:`ExceedanceSummary` (``by_exceedance[0]``).

    Attributes
    ----------
    exceedance ... exceedance_share
        The seven fields of :class:`ExceedanceSummary` (same names, m^3 and m), for the first
        exceedance.
    design : str
        Design name.
    tyre : str
        "solid" or "linear" (JSON key ``tire``).
    control : str
        "none", "clc-ideal", "clc-robust" or "olc" (:class:`AcceptableSurfaceParams`).
    scale : float
        Motion scaling factor.
    minutes : float, min
        Length of the scenario.
    seeds : tuple of SeedPoint
        Per-seed results.
    threshold_mps2 : float, m/s^2
        Perception threshold of the total vibration value.
    by_exceedance : tuple of ExceedanceSummary
        One per exceedance, in the order given.
    asphalt : AsphaltComparison
    horizontal : TrajectoryBrief
    weber_ratio_max : float or None
        Largest Weber ratio of the indirect disturbances (None, and left out of the JSON,
        without ``disturbances``; so are the next three).
    tilt_deg_max, direction_deviation_deg_max : float or None, deg
        Largest static tilt and direction error.
    disturbances : FloorDisturbances or None
        The details of both disturbances.
    hexapod : HexapodUsage or None
        With control: the largest use over the seeds on the first exceedance's acceptable floors.
    transient_ok : bool or None
        Transient horizontal-dynamic disturbances (the tyre-sprung body, hexapod locked) below the
        thresholds for the 2 m/s^2, 50 ms step and along the drive (None, and left out of the
        JSON, without ``disturbances``; so are the next two).
    transient_max_horizontal_accel_mps2 : float or None, m/s^2
        Largest step (50 ms rise, all directions) below the transient thresholds.
    transient : TransientDisturbances or None
        The details (:func:`wmds.studies.transient_disturbances`).
    elapsed_s : float, s
        Wall time.
    """

    exceedance: float
    roughness_coefficient_m3: float
    roughness_coefficient_m3_range: tuple[float, float]
    roughness_coefficient_m3_per_seed: tuple[float, ...]
    depth_gauge_4m_m: float
    iso8608_class: str
    exceedance_share: float
    design: str
    tyre: str = json_field(key="tire")
    control: str
    scale: float
    minutes: float
    seeds: tuple[SeedPoint, ...]
    threshold_mps2: float
    by_exceedance: tuple[ExceedanceSummary, ...]
    asphalt: AsphaltComparison
    horizontal: TrajectoryBrief
    weber_ratio_max: float | None = json_field(omit_if_none=True)
    tilt_deg_max: float | None = json_field(omit_if_none=True)
    direction_deviation_deg_max: float | None = json_field(omit_if_none=True)
    disturbances: FloorDisturbances | None = json_field(omit_if_none=True)
    hexapod: HexapodUsage | None = json_field(omit_if_none=True)
    transient_ok: bool | None = json_field(omit_if_none=True)
    transient_max_horizontal_accel_mps2: float | None = json_field(omit_if_none=True)
    transient: TransientDisturbances | None = json_field(omit_if_none=True)
    elapsed_s: float


@dataclass(frozen=True)
class AcceptableSurfaceGrid(Result):
    """Result of :func:`acceptable_surface_grid`.

    Attributes
    ----------
    design : str
        Design name.
    tyre : str
        "solid" or "linear" (JSON key ``tire``).
    control : str
        Vertical-dynamics control (:class:`AcceptableSurfaceParams`).
    waviness : float
        Waviness w of the floors.
    minutes : float, min
        Length of the urban parcours.
    seeds : int
        Number of floor seeds per scale.
    scales : tuple of float
        Scaling factors, in the order given.
    exceedances : tuple of float
        Allowed exceedances.
    rows : tuple of GridRow
        One per scale and exceedance (scale-major).
    points_reused : int
        Finished (scale, seed) points read back from ``out_dir/points/``.
    asphalt_roughness_coefficient_m3 : float, m^3
        Roughness coefficient of 2 mm mean depth gauge over 4 m.
    """

    design: str
    tyre: str = json_field(key="tire")
    control: str
    waviness: float
    minutes: float
    seeds: int
    scales: tuple[float, ...]
    exceedances: tuple[float, ...]
    rows: tuple[GridRow, ...]
    points_reused: int
    asphalt_roughness_coefficient_m3: float


def _trajectory(design: Design, motion, scale: float, params: AcceptableSurfaceParams):
    from wmds.studies._horizontal import horizontal_run

    hr = horizontal_run(design, motion, scale=scale, record_every=params.record_every)
    ch = hr.platform.channels
    return hr, (hr.platform.t_s, ch["x_m"], ch["y_m"], ch["psi_rad"])


def _usage(design: Design, res, factor: float = 1.0) -> HexapodUsage:
    """The hexapod's largest leg stroke, velocity and acceleration in ``res`` (times ``factor``)."""
    h = design.hexapod
    stroke = factor * max(res.leg_stroke_max_m)
    vel = factor * max(res.leg_velocity_max_mps)
    acc = factor * max(res.leg_acceleration_max_mps2)
    return HexapodUsage(stroke_m=stroke, velocity_mps=vel, acceleration_mps2=acc, stroke_limit_m=h.stroke_m / 2.0,
                        velocity_limit_mps=h.velocity_max_mps, acceleration_limit_mps2=h.acceleration_max_mps2,
                        within_limits=bool(stroke < h.stroke_m / 2.0 and vel <= h.velocity_max_mps
                                           and acc <= h.acceleration_max_mps2),
                        fk_failures=int(res.fk_failures))


def _seed_point(design: Design, vp: VerticalParams, motion, pose, seed: int, exceedances: Sequence[float],
                params: AcceptableSurfaceParams, progress: Progress | None,
                exc: FloorExcitation | None = None) -> SeedPoint:
    """Acceptable roughness on floor ``seed`` for every exceedance (``exc``: that floor along
    ``pose``, already sampled)."""
    t0 = time.perf_counter()
    if exc is None:
        exc = floor_excitation(design, motion.t_s, *pose, seed=seed, params=params, progress=progress)
    threshold = design.perception.vibration_total_mps2
    linear = params.tyre == "linear"
    hexapod = None
    if params.control != "none":
        hexapod = HexapodVerticalModel.from_design(design, control=params.control, linear=linear,
                                                   tire=hexapod_tyre(design, params.tyre))
    stats: dict[float, tuple[float, float]] = {}
    usage: dict[float, HexapodUsage] = {}
    base: dict[str, object] = {}

    def level(phi: float) -> dict[float, float]:
        if progress is not None:
            progress(f"seed {seed}: vertical simulation at {phi * 1e6:.3g} cm^3", 0.0)
        if hexapod is None:
            a_v, _ = head_vibration(vp, exc, phi, tau_s=params.tau_s)
        else:
            res = hexapod_response(hexapod, exc, phi)
            a_v = running_total_vibration(res, tau_s=params.tau_s)
            usage[phi] = _usage(design, res)
            base["res"] = res
        stats[phi] = (float(a_v.max()), float(np.mean(a_v > threshold)))
        if linear:
            base["a_v"], base["phi"] = a_v, phi
        return {e: exceedance_level(a_v, e) for e in exceedances}

    found = search_roughness(level, exceedances, threshold, linear=linear, rtol=params.rtol,
                             max_evaluations=params.max_evaluations)
    per_e = {}
    for e, r in found.items():
        phi = r.roughness_coefficient_m3
        use = None
        if linear:  # exact: a_v scales with sqrt(Phi) (with the hexapod: while no limit is reached)
            a_v = base["a_v"] * math.sqrt(phi / base["phi"])
            a_max, share = float(a_v.max()), float(np.mean(a_v > threshold))
            if hexapod is not None:
                use = _usage(design, base["res"], math.sqrt(phi / base["phi"]))
        else:
            a_max, share = stats[phi]
            use = usage.get(phi)
        per_e[f"{e:g}"] = SeedExceedance(roughness_coefficient_m3=phi, upper_m3=r.upper_m3, exceedance_share=share,
                                         evaluations=r.evaluations, a_v_max_mps2=a_max, hexapod=use)
    return SeedPoint(seed=seed, by_exceedance=per_e, elapsed_s=time.perf_counter() - t0)


@functools.lru_cache(maxsize=4)
def _relation(waviness: float):
    from wmds.surface import depth_gauge_relation

    return depth_gauge_relation(waviness=waviness)


def _summarise(points: Sequence[SeedPoint], exceedance: float, relation) -> ExceedanceSummary:
    key = f"{exceedance:g}"
    phis = np.array([p.by_exceedance[key].roughness_coefficient_m3 for p in points])
    shares = np.array([p.by_exceedance[key].exceedance_share for p in points])
    med = float(np.median(phis))
    return ExceedanceSummary(
        exceedance=exceedance,
        roughness_coefficient_m3=med,
        roughness_coefficient_m3_range=(float(phis.min()), float(phis.max())),
        roughness_coefficient_m3_per_seed=tuple(phis.tolist()),
        depth_gauge_4m_m=float(relation.depth_gauge(med)),
        iso8608_class=iso8608_class(med, relation.waviness),
        exceedance_share=float(np.median(shares)),
    )


def _fields_of(result: Result) -> dict[str, Any]:
    """The fields of a result as keyword arguments (not converted, unlike ``to_dict``)."""
    return {f.name: getattr(result, f.name) for f in fields(result)}


def acceptable_surface(design: Design, *, scale: float = 0.7, exceedance: float | Sequence[float] = 0.0,
                       minutes: float = 60.0, seeds: int = 3, scenario_seed: int = 0, floor_seed0: int = 1,
                       motion=None, horizontal=None, params: AcceptableSurfaceParams | None = None,
                       disturbances: bool = True, progress: Progress | None = None) -> AcceptableSurface:
    """The acceptable driving surface of a design at a scaling factor (05-vertical.md).

    Parameters
    ----------
    design : Design
    scale : float
        Motion scaling factor of the ideal MCA.
    exceedance : float or sequence of float
        Allowed share of scenario time with a_v above the threshold (0, 0.1, 0.5 in the thesis).
    minutes : float, min
        Length of the urban parcours (ignored with ``motion``).
    seeds : int
        Floor realisations (seeds ``floor_seed0 ...``); the result is their median.
    scenario_seed : int
        Seed of the urban parcours.
    motion : wmds.scenario.VehicleMotion, optional
        A user scenario at a uniform step (1 kHz recommended) instead of the parcours.
    horizontal : HorizontalRun, optional
        The horizontal chain already run on ``motion`` (then ``motion`` is required and
        ``scale`` is taken from it).
    params : AcceptableSurfaceParams, optional
    disturbances : bool
        Also evaluate the indirect and static disturbances on the (first exceedance's) floor.
    progress : callable(description, fraction), optional

    Returns
    -------
    AcceptableSurface
        For the first exceedance at top level: ``roughness_coefficient_m3`` (median over seeds),
        ``roughness_coefficient_m3_range``, ``depth_gauge_4m_m``, ``iso8608_class``,
        ``exceedance_share``, ``weber_ratio_max``, ``tilt_deg_max``, ``direction_deviation_deg_max``;
        ``by_exceedance`` for all; ``asphalt`` (what 2 mm depth gauge means), ``seeds`` (per-seed
        details), ``elapsed_s``; ``to_dict()`` is the ``--json`` output.
    """
    from wmds.scenario import urban_parcours

    p = params or AcceptableSurfaceParams()
    vertical_params(design, p.tyre)  # and a tyre the design cannot have (no worn data, a bad file)
    exceedances = [_check_exceedance(float(e)) for e in np.atleast_1d(np.asarray(exceedance, dtype=float))]
    if not exceedances:
        raise ParameterError("give at least one exceedance")
    if not (isinstance(seeds, int) and 1 <= seeds <= 1000):
        raise ParameterError(f"seeds {seeds!r}: give 1 ... 1000 floor realisations")
    if not (0.0 < scale <= 2.0):
        raise ParameterError(f"scale {scale!r}: must be in (0, 2]")
    t_start = time.perf_counter()
    if horizontal is not None:
        if motion is None:
            raise ParameterError("pass the motion that the horizontal run was made with")
        hr = horizontal
        scale = float(hr.summary.scale)
        pose = (hr.platform.t_s, hr.platform["x_m"], hr.platform["y_m"], hr.platform["psi_rad"])
    else:
        if motion is None:
            if not (0.0 < minutes <= 600.0):
                raise ParameterError(f"minutes {minutes!r}: must be in (0, 600]")
            motion = urban_parcours(minutes, seed=scenario_seed)
        if progress is not None:
            progress("horizontal chain (trajectory)", 0.0)
        hr, pose = _trajectory(design, motion, scale, p)
    vp = vertical_params(design, p.tyre)
    points = []
    for j in range(seeds):
        points.append(_seed_point(design, vp, motion, pose, floor_seed0 + j, exceedances, p, progress))
        if progress is not None:
            progress(f"seed {floor_seed0 + j} done", 1.0)
    relation = _relation(p.waviness)
    by_e = [_summarise(points, e, relation) for e in exceedances]
    first = by_e[0]
    asphalt_phi = relation.roughness(ASPHALT_DEPTH_GAUGE_M)
    dist = trans = None
    if disturbances:
        from wmds.studies._transient import transient_disturbances

        if progress is not None:
            progress("disturbances on the acceptable floor", 0.0)
        dist = disturbances_on_floor(design, vp, motion, pose, first.roughness_coefficient_m3, seed=floor_seed0,
                                     params=p)
        trans = transient_disturbances(design, tyre=p.tyre, drive=hr.platform)
    return AcceptableSurface(
        **_fields_of(first),
        design=design.name,
        tyre=p.tyre,
        control=p.control,
        scale=scale,
        minutes=float(motion.t_s[-1] - motion.t_s[0]) / 60.0,
        seeds=tuple(points),
        threshold_mps2=design.perception.vibration_total_mps2,
        by_exceedance=tuple(by_e),
        asphalt=AsphaltComparison(depth_gauge_4m_m=ASPHALT_DEPTH_GAUGE_M, roughness_coefficient_m3=float(asphalt_phi),
                                  acceptable=bool(asphalt_phi <= first.roughness_coefficient_m3)),
        horizontal=TrajectoryBrief(tracking_rms_mps2=hr.summary.tracking_rms_mps2,
                                   max_speed_mps=hr.summary.max_speed_mps,
                                   max_distance_from_origin_m=hr.summary.max_distance_from_origin_m),
        weber_ratio_max=None if dist is None else dist.indirect.weber_ratio_max,
        tilt_deg_max=None if dist is None else dist.static.tilt_deg_max,
        direction_deviation_deg_max=None if dist is None else dist.static.direction_deviation_deg_max,
        disturbances=dist,
        hexapod=_worst_usage([pt.by_exceedance[f"{first.exceedance:g}"].hexapod for pt in points]),
        transient_ok=None if trans is None else trans.ok,
        transient_max_horizontal_accel_mps2=None if trans is None else trans.max_horizontal_accel_mps2,
        transient=trans,
        elapsed_s=time.perf_counter() - t_start,
    )


def _worst_usage(uses) -> HexapodUsage | None:
    uses = [u for u in uses if u is not None]
    if not uses:
        return None
    return HexapodUsage(stroke_m=max(u.stroke_m for u in uses), velocity_mps=max(u.velocity_mps for u in uses),
                        acceleration_mps2=max(u.acceleration_mps2 for u in uses), stroke_limit_m=uses[0].stroke_limit_m,
                        velocity_limit_mps=uses[0].velocity_limit_mps,
                        acceleration_limit_mps2=uses[0].acceleration_limit_mps2,
                        within_limits=all(u.within_limits for u in uses), fk_failures=sum(u.fk_failures for u in uses))


def disturbances_on_floor(design: Design, vp: VerticalParams, motion, pose, roughness_m3: float, *, seed: int,
                          params: AcceptableSurfaceParams) -> FloorDisturbances:
    """Indirect (floor-induced load variations) and static (tilt) disturbances on a floor."""
    dt = float(motion.t_s[1] - motion.t_s[0])
    n = min(motion.t_s.size, max(2, int(round(params.disturbance_minutes * 60.0 / dt))))
    tp = pose[0]
    m = max(2, int(np.searchsorted(tp, motion.t_s[n - 1])) + 2)
    short_pose = tuple(a[:m] for a in pose)
    exc = floor_excitation(design, motion.t_s[:n], *short_pose, seed=seed, params=params)
    _, forces = head_vibration(vp, exc, roughness_m3, tau_s=params.tau_s, keep_forces=True)
    return FloorDisturbances(
        indirect=indirect_disturbances(design, dt, forces, params.disturbance_accelerations_mps2,
                                       speed_mps=params.disturbance_speed_mps),
        static=static_disturbances(design, params.disturbance_accelerations_mps2,
                                   directions=params.static_directions, tyre=params.tyre),
        roughness_coefficient_m3=roughness_m3,
        record_s=float(motion.t_s[n - 1] - motion.t_s[0]),
    )


def design_sha256(design: Design) -> str:
    """A short digest of a design's whole content (a stored point is reused only for the same)."""
    return hashlib.sha256(design.model_dump_json().encode()).hexdigest()[:16]


def stored_point(folder: Path | None, name: str, key: dict[str, Any]) -> SeedPoint | None:
    """The finished point ``folder/name`` if it was computed with the settings ``key`` (None
    otherwise, or without a folder)."""
    if folder is None or not (folder / name).exists():
        return None
    try:
        saved = json.loads((folder / name).read_text())
    except (OSError, ValueError):
        return None  # a damaged point is computed again
    return SeedPoint.from_dict(saved["point"]) if saved.get("settings") == key else None


def store_point(folder: Path | None, name: str, key: dict[str, Any], point: SeedPoint) -> None:
    """Write a finished point with its settings ``key`` atomically to ``folder/name``."""
    if folder is not None:
        atomic_write_text(folder / name, json.dumps({"settings": key, "point": point.to_dict()}, default=json_default))


def points_folder(out_dir: str | Path | None) -> Path | None:
    """``out_dir/points``, created (None without ``out_dir``); a clear error where it cannot be."""
    if out_dir is None:
        return None
    folder = Path(out_dir) / "points"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputFileError(f"--out {out_dir}: cannot create the folder for the study's points ({exc.strerror})") from None
    return folder


def acceptable_surface_grid(design: Design, *, scales: Sequence[float] = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
                            exceedances: Sequence[float] = (0.0, 0.1, 0.5), minutes: float = 60.0,
                            seeds: int = 3, scenario_seed: int = 0, floor_seed0: int = 1,
                            params: AcceptableSurfaceParams | None = None, out_dir: str | Path | None = None,
                            progress: Progress | None = None) -> AcceptableSurfaceGrid:
    """Acceptable roughness against scaling factor, one curve per exceedance.

    With ``out_dir`` every finished (scale, seed) point is written at once (atomically) to
    ``out_dir/points/``; a rerun with the same settings reuses them, so an interrupted grid
    keeps what it finished. Returns ``rows`` (scale, exceedance, median, range, depth gauge,
    class) and ``points_reused`` (:class:`AcceptableSurfaceGrid`).
    """
    from wmds.scenario import urban_parcours

    p = params or AcceptableSurfaceParams()
    vertical_params(design, p.tyre)
    es = [_check_exceedance(e) for e in exceedances]
    scs = [float(s) for s in scales]
    if not scs or not es:
        raise ParameterError("give at least one scale and one exceedance")
    for s in scs:
        if not (0.0 < s <= 2.0):
            raise ParameterError(f"scale {s!r}: must be in (0, 2]")
    if not (0.0 < minutes <= 600.0):
        raise ParameterError(f"minutes {minutes!r}: must be in (0, 600]")
    if not (isinstance(seeds, int) and 1 <= seeds <= 1000):
        raise ParameterError(f"seeds {seeds!r}: give 1 ... 1000 floor realisations")
    if len(set(round(s, 6) for s in scs)) != len(scs):
        raise ParameterError(f"scales {scs}: give each scaling factor once")
    folder = points_folder(out_dir)
    # a finished point is reused only for the same design (its whole content), tyre, scenario,
    # exceedances and settings; the exact scale is part of each point's key. The key keeps the
    # spelling "tire" of the points stored before the field was renamed, so they stay reusable.
    design_hash = design_sha256(design)
    settings = {"model_revision": MODEL_REVISION, "design": design.name, "design_sha256": design_hash, "tire": p.tyre,
                "minutes": minutes,
                "scenario_seed": scenario_seed, "exceedances": es,
                "params": repr(p).replace("AcceptableSurfaceParams(tyre=", "AcceptableSurfaceParams(tire=", 1)}
    motion = None
    vp = vertical_params(design, p.tyre)
    relation = _relation(p.waviness)
    rows, reused = [], 0
    total = len(scs) * seeds
    done = 0
    for s in scs:
        points = []
        traj = None
        for j in range(seeds):
            seed = floor_seed0 + j
            key = {**settings, "scale": s, "seed": seed}
            point = stored_point(folder, f"scale{s:.6g}_seed{seed}.json", key)
            if point is not None:
                points.append(point)
                reused += 1
                done += 1
                continue
            if motion is None:
                motion = urban_parcours(minutes, seed=scenario_seed)
            if traj is None:
                if progress is not None:
                    progress(f"s = {s:g}: horizontal chain", done / total)
                traj = _trajectory(design, motion, s, p)[1]
            point = _seed_point(design, vp, motion, traj, seed, es, p, None)
            store_point(folder, f"scale{s:.6g}_seed{seed}.json", key, point)
            points.append(point)
            done += 1
            if progress is not None:
                progress(f"s = {s:g}: seed {seed} done", done / total)
        for e in es:
            rows.append(GridRow(scale=s, **_fields_of(_summarise(points, e, relation))))
    return AcceptableSurfaceGrid(design=design.name, tyre=p.tyre, control=p.control, waviness=p.waviness, minutes=minutes, seeds=seeds,
                                 scales=tuple(scs), exceedances=tuple(es), rows=tuple(rows), points_reused=reused,
                                 asphalt_roughness_coefficient_m3=float(relation.roughness(ASPHALT_DEPTH_GAUGE_M)))
