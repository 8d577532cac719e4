"""Kinematics of a 6-6 Gough-Stewart platform (06-hexapod.md, "Hexapod kinematics").

Frames and conventions (ISO 8855, right-handed: x forward, y left, z up):

- the **base frame** is fixed to the hexapod's bottom plate (HBP), its origin the centre of the
  base joint circle; the **top frame** is fixed to the top plate (HTP), its origin the centre of
  the top joint circle. Leg i joins the base joint b_i (base frame) and the top joint p_i (top
  frame);
- a pose is the position t of the top-frame origin in the base frame, m, and the rotation
  R = Rz(yaw) Ry(pitch) Rx(roll) taking top-frame vectors to the base frame (intrinsic
  yaw-pitch-roll); ``pose6`` is ``(x, y, z, roll, pitch, yaw)`` in m and rad. Wherever a method
  takes ``rotation`` it accepts either the 3x3 matrix R or ``(roll, pitch, yaw)`` in rad;
- inverse kinematics l_i = |t + R p_i - b_i|; leg unit vectors u_i point from the base joint to the
  top joint;
- the twist Jacobian J has rows [u_i, (R p_i) x u_i]: leg rates = J (v, omega), with v the velocity
  of the top-frame origin and omega the angular velocity, both in the base frame;
- **leg forces are positive in compression** (the leg pushes the plates apart): a wrench
  (F, M) applied to the top plate (M about the top-frame origin, both in the base frame) is
  balanced when J^T f = -(F, M); a load carried against gravity gives positive forces. By virtual
  work, f . dl = -(F, M) . (v, omega) dt.

>>> from wmds.design import load_design
>>> hx = Hexapod.from_design(load_design("morpheus"))
>>> bool(hx.within_limits(hx.inverse(hx.neutral_position_m + [0.0, 0.0, 0.05], (0.0, 0.0, 0.0))))
True
>>> pose = hx.forward(hx.inverse(hx.neutral_position_m + [0.02, 0.0, 0.0], (0.0, 0.05, 0.0)))
>>> [round(float(v), 9) + 0.0 for v in pose.pose6 - hx.neutral_pose6]
[0.02, 0.0, 0.0, 0.0, 0.05, 0.0]
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from wmds._errors import ParameterError
from wmds._results import Result, json_field
from wmds.hexapod import _kin_kernels as kk

SINGULAR_CONDITION = 1.0e6
"""Scaled Jacobian condition number above which a pose counts as singular (:meth:`Hexapod.is_singular`)."""
DISTINCT_JOINT_M = 1.0e-6
"""Two joints of one plate closer than this, m, count as the same point (refused)."""
ROTATION_TOL = 1.0e-9
"""Largest deviation of R^T R from the identity accepted for a rotation matrix."""

DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
"""The six degrees of freedom in ``pose6`` order."""
_FK_REASONS = {
    kk.FK_NOT_CONVERGED: "did not converge in {max_iter} iterations",
    kk.FK_SINGULAR: "met a singular Jacobian (the platform is in or near a singular configuration)",
    kk.FK_STALLED: "stalled: no Newton step reduced the length residual (tol {tol:g} m below round-off, "
                   "or lengths no pose can take)",
}


class KinematicsError(ParameterError):
    """The forward kinematics has no (unique) solution near the guess, or a pose is singular."""


# --------------------------------------------------------------------------------------------
# rotations
# --------------------------------------------------------------------------------------------


def _finite_scalar(value: Any, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {value!r}: give a finite number") from None
    if not math.isfinite(v):
        raise ParameterError(f"{name} = {v}: give a finite number")
    return v


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll) (top frame to base frame).

    Parameters
    ----------
    roll, pitch, yaw : float, rad
        Rotations about x, y and z (ISO 8855: x forward, y left, z up; right-handed: a positive
        roll turns y towards z, a positive pitch z towards x, a positive yaw x towards y).

    Returns
    -------
    numpy.ndarray, (3, 3)
        R; a top-frame vector p is R @ p in the base frame.

    >>> np.round(rotation_rpy(0.0, 0.0, np.pi / 2) @ [1.0, 0.0, 0.0], 12) + 0.0
    array([0., 1., 0.])
    """
    r = np.empty((3, 3))
    kk.rotation_kernel(_finite_scalar(roll, "roll"), _finite_scalar(pitch, "pitch"),
                       _finite_scalar(yaw, "yaw"), r)
    return r


def _check_rotation_matrix(r: np.ndarray, name: str = "rotation") -> np.ndarray:
    if not np.all(np.isfinite(r)):
        raise ParameterError(f"{name}: the rotation matrix has non-finite entries")
    dev = float(np.max(np.abs(r.T @ r - np.eye(3))))
    if dev > ROTATION_TOL or np.linalg.det(r) <= 0.0:
        raise ParameterError(f"{name}: not a proper rotation matrix (|R^T R - I| = {dev:.3g}, "
                             f"det {np.linalg.det(r):.6g}); give an orthonormal matrix with det +1 "
                             f"or (roll, pitch, yaw) in rad")
    return r


def rpy_from_rotation(rotation: Any) -> np.ndarray:
    """Roll, pitch, yaw (rad) of a rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll).

    Parameters
    ----------
    rotation : array_like, (3, 3)
        A proper rotation matrix (orthonormal within 1e-9, det +1).

    Returns
    -------
    numpy.ndarray, (3,), rad
        ``(roll, pitch, yaw)`` with roll, yaw in (-pi, pi] and pitch in [-pi/2, pi/2]. At
        pitch = +-pi/2 (gimbal lock) roll is set to 0 and yaw carries the remaining rotation.

    >>> np.round(rpy_from_rotation(rotation_rpy(0.1, -0.2, 0.3)), 12)
    array([ 0.1, -0.2,  0.3])
    """
    r = _check_rotation_matrix(_array(rotation, (3, 3), "rotation"))
    c = math.hypot(r[0, 0], r[1, 0])
    pitch = math.atan2(-r[2, 0], c)
    if c > 1.0e-12:
        roll = math.atan2(r[2, 1], r[2, 2])
        yaw = math.atan2(r[1, 0], r[0, 0])
    else:
        roll = 0.0
        yaw = math.atan2(-r[0, 1], r[1, 1])
    return np.array([roll, pitch, yaw])


# --------------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------------


def _array(value: Any, shape: tuple[int, ...], name: str, what: str = "") -> np.ndarray:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected numbers of shape {shape}{what}, got {value!r}") from None
    if a.shape != shape:
        raise ParameterError(f"{name}: expected shape {shape}{what}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ParameterError(f"{name}: all values must be finite, got {a.tolist()}")
    return a


def _positive(value: Any, name: str, unit: str) -> float:
    v = _finite_scalar(value, name)
    if v <= 0.0:
        raise ParameterError(f"{name} = {v} {unit}: must be positive")
    return v


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=float).copy()
    a.flags.writeable = False
    return a


def _check_distinct(points: np.ndarray, name: str) -> None:
    d = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    d[np.diag_indices(6)] = np.inf
    i, j = np.unravel_index(int(np.argmin(d)), d.shape)
    if d[i, j] < DISTINCT_JOINT_M:
        raise ParameterError(f"{name}: joints {min(i, j)} and {max(i, j)} coincide (distance {d[i, j]:.3g} m); "
                             f"give six distinct joint points (at least {DISTINCT_JOINT_M:g} m apart)")


# --------------------------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, eq=False)
class Pose(Result):
    """A pose of the top plate (the result of :meth:`Hexapod.forward`).

    Attributes
    ----------
    position_m : numpy.ndarray, (3,), m
        Top-frame origin in the base frame.
    rotation : numpy.ndarray, (3, 3)
        R, top frame to base frame.
    rpy_rad : numpy.ndarray, (3,), rad
        ``(roll, pitch, yaw)`` of R (:func:`rpy_from_rotation`).
    iterations : int
        Newton steps the forward kinematics took (0: the guess fitted).
    residual_m : float, m
        Largest |l_i(pose) - l_i| left.
    """

    position_m: np.ndarray
    rotation: np.ndarray
    rpy_rad: np.ndarray
    iterations: int = 0
    residual_m: float = 0.0

    @property
    def pose6(self) -> np.ndarray:
        """``(x, y, z, roll, pitch, yaw)``, m and rad."""
        return np.concatenate([self.position_m, self.rpy_rad])


@dataclasses.dataclass(frozen=True, eq=False)
class Workspace(Result):
    """Per-DoF extents of the workspace: how far the top plate moves from the neutral pose along
    one degree of freedom at a time, the others held at neutral (:meth:`Hexapod.workspace`).

    The ``*_min_*`` / ``*_max_*`` fields are offsets from the neutral pose (min <= 0 <= max):
    translations in m, rotations about the top-frame origin in rad. ``limited_by`` says, per
    extent (key ``"x_min"`` ...), what ends it: ``"stroke"`` (a leg at its length limit),
    ``"singularity"`` (scaled Jacobian condition above ``condition_max``) or ``"search range"``
    (the search's bound: 2 x the longest leg, or pi rad).
    """

    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float
    z_min_m: float
    z_max_m: float
    roll_min_rad: float
    roll_max_rad: float
    pitch_min_rad: float
    pitch_max_rad: float
    yaw_min_rad: float
    yaw_max_rad: float
    limited_by: dict[str, str] = json_field(default_factory=dict)
    condition_max: float = SINGULAR_CONDITION

    def extent(self, dof: str) -> tuple[float, float]:
        """``(min, max)`` offset of one DoF (``"x"`` ... ``"yaw"``), m or rad."""
        if dof not in DOFS:
            raise ParameterError(f"dof {dof!r}: choose one of {', '.join(DOFS)}")
        unit = "m" if dof in ("x", "y", "z") else "rad"
        return getattr(self, f"{dof}_min_{unit}"), getattr(self, f"{dof}_max_{unit}")


# --------------------------------------------------------------------------------------------
# the hexapod
# --------------------------------------------------------------------------------------------


def _design_defaults() -> dict[str, float]:
    from wmds.design import Hexapod as HexapodDesign

    f = HexapodDesign.model_fields
    return {k: float(f[k].default) for k in ("stroke_m", "velocity_max_mps", "acceleration_max_mps2", "force_max_n")}


_DEFAULTS = _design_defaults()


@dataclasses.dataclass(frozen=True, eq=False)
class Hexapod:
    """A 6-6 Gough-Stewart platform: joint geometry and actuator limits (frozen).

    Build it with :meth:`from_design` or :meth:`from_points`; the constructor validates too.
    Conventions: module docstring (pose6, Jacobian rows, leg forces positive in compression).

    Attributes
    ----------
    base_m : numpy.ndarray, (6, 3), m
        Base joints b_i in the base frame.
    top_m : numpy.ndarray, (6, 3), m
        Top joints p_i in the top frame; leg i joins ``base_m[i]`` and ``top_m[i]``.
    neutral_position_m : numpy.ndarray, (3,), m
        Top-frame origin in the neutral pose (rotation: identity).
    leg_min_m, leg_max_m : numpy.ndarray, (6,), m
        Length limits of each leg (scalars are broadcast).
    velocity_max_mps, acceleration_max_mps2, force_max_n : float
        Limits of each actuator, m/s, m/s^2, N.
    """

    base_m: np.ndarray
    top_m: np.ndarray
    neutral_position_m: np.ndarray
    leg_min_m: np.ndarray
    leg_max_m: np.ndarray
    velocity_max_mps: float = _DEFAULTS["velocity_max_mps"]
    acceleration_max_mps2: float = _DEFAULTS["acceleration_max_mps2"]
    force_max_n: float = _DEFAULTS["force_max_n"]

    def __post_init__(self) -> None:
        base = _array(self.base_m, (6, 3), "base_m", " (six (x, y, z) joint points)")
        top = _array(self.top_m, (6, 3), "top_m", " (six (x, y, z) joint points)")
        _check_distinct(base, "base_m")
        _check_distinct(top, "top_m")
        neutral = _array(self.neutral_position_m, (3,), "neutral_position_m")
        lo = np.broadcast_to(np.asarray(self.leg_min_m, float), (6,)) if np.ndim(self.leg_min_m) == 0 \
            else _array(self.leg_min_m, (6,), "leg_min_m")
        hi = np.broadcast_to(np.asarray(self.leg_max_m, float), (6,)) if np.ndim(self.leg_max_m) == 0 \
            else _array(self.leg_max_m, (6,), "leg_max_m")
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo > 0.0) and np.all(hi > lo)):
            raise ParameterError(f"leg limits: need 0 < leg_min_m < leg_max_m for every leg, got "
                                 f"min {np.round(lo, 6).tolist()} m, max {np.round(hi, 6).tolist()} m")
        for name, unit in (("velocity_max_mps", "m/s"), ("acceleration_max_mps2", "m/s^2"), ("force_max_n", "N")):
            object.__setattr__(self, name, _positive(getattr(self, name), name, unit))
        for name, value in (("base_m", base), ("top_m", top), ("neutral_position_m", neutral),
                            ("leg_min_m", lo), ("leg_max_m", hi)):
            object.__setattr__(self, name, _readonly(value))
        l0 = self.neutral_lengths_m
        bad = np.flatnonzero((l0 < self.leg_min_m) | (l0 > self.leg_max_m))
        if bad.size:
            raise ParameterError(f"the neutral pose is outside the leg limits (legs {bad.tolist()}: lengths "
                                 f"{np.round(l0[bad], 6).tolist()} m); widen leg_min_m/leg_max_m or move "
                                 f"neutral_position_m")

    # ---- constructors ----------------------------------------------------------------------

    @classmethod
    def from_points(cls, base_m: Any, top_m: Any, *, neutral_height_m: float,
                    stroke_m: float = _DEFAULTS["stroke_m"],
                    velocity_max_mps: float = _DEFAULTS["velocity_max_mps"],
                    acceleration_max_mps2: float = _DEFAULTS["acceleration_max_mps2"],
                    force_max_n: float = _DEFAULTS["force_max_n"]) -> Hexapod:
        """A hexapod from its joint points, neutral at mid-stroke.

        Parameters
        ----------
        base_m, top_m : array_like, (6, 3), m
            Base joints (base frame) and top joints (top frame), six distinct points each.
        neutral_height_m : float, m
            The neutral pose puts the top-frame origin at (0, 0, ``neutral_height_m``), unrotated.
        stroke_m : float, m
            Usable stroke of each leg: limits = neutral length +- stroke / 2 (default: the design
            schema's).
        velocity_max_mps, acceleration_max_mps2, force_max_n : float
            Actuator limits, m/s, m/s^2, N (defaults: the design schema's).

        Raises
        ------
        ParameterError
            Bad shapes, non-finite or coincident joints, non-positive limits, or a neutral leg not
            longer than half the stroke.
        """
        base = _array(base_m, (6, 3), "base_m", " (six (x, y, z) joint points)")
        top = _array(top_m, (6, 3), "top_m", " (six (x, y, z) joint points)")
        h0 = _positive(neutral_height_m, "neutral_height_m", "m")
        stroke = _positive(stroke_m, "stroke_m", "m")
        neutral = np.array([0.0, 0.0, h0])
        l0 = np.linalg.norm(neutral + top - base, axis=1)
        if np.any(l0 <= stroke / 2.0):
            raise ParameterError(f"stroke_m = {stroke} m: the neutral leg lengths {np.round(l0, 4).tolist()} m must "
                                 f"exceed half the stroke; shorten the stroke or raise neutral_height_m")
        return cls(base, top, neutral, l0 - stroke / 2.0, l0 + stroke / 2.0, velocity_max_mps=velocity_max_mps,
                   acceleration_max_mps2=acceleration_max_mps2, force_max_n=force_max_n)

    @classmethod
    def from_design(cls, design: Any) -> Hexapod:
        """The hexapod of a design (a :class:`wmds.design.Design` or its ``hexapod`` section):
        joints from ``joint_points_m()``, neutral height, stroke and actuator limits."""
        h = getattr(design, "hexapod", design)
        if not callable(getattr(h, "joint_points_m", None)):
            raise ParameterError(f"from_design: expected a wmds.design.Design or its hexapod section, got "
                                 f"{type(design).__name__}")
        base, top = h.joint_points_m()
        return cls.from_points(base, top, neutral_height_m=h.neutral_height_m, stroke_m=h.stroke_m,
                               velocity_max_mps=h.velocity_max_mps, acceleration_max_mps2=h.acceleration_max_mps2,
                               force_max_n=h.force_max_n)

    # ---- derived values ----------------------------------------------------------------------

    @property
    def neutral_pose6(self) -> np.ndarray:
        """``(x, y, z, roll, pitch, yaw)`` of the neutral pose (rotation: identity), m and rad."""
        return np.concatenate([self.neutral_position_m, np.zeros(3)])

    @property
    def neutral_lengths_m(self) -> np.ndarray:
        """Leg lengths in the neutral pose, (6,), m."""
        return self._lengths6(self.neutral_pose6)

    @property
    def stroke_m(self) -> np.ndarray:
        """Usable stroke of each leg, ``leg_max_m - leg_min_m``, (6,), m."""
        return self.leg_max_m - self.leg_min_m

    @property
    def characteristic_length_m(self) -> float:
        """Length scaling the rotational columns of the Jacobian in :meth:`condition`: the r.m.s.
        distance of the top joints from the top-frame origin (the top radius of a circle layout), m."""
        return float(np.sqrt(np.mean(np.sum(self.top_m ** 2, axis=1))))

    # ---- pose handling -------------------------------------------------------------------------

    def pose6(self, position_m: Any, rotation: Any) -> np.ndarray:
        """``(x, y, z, roll, pitch, yaw)`` from a position (3,), m, and a rotation (3x3 matrix or
        ``(roll, pitch, yaw)``, rad), validated."""
        t = _array(position_m, (3,), "position_m", " (x, y, z of the top-frame origin, m)")
        if np.shape(rotation) == (3, 3):
            rpy = rpy_from_rotation(rotation)
        else:
            rpy = _array(rotation, (3,), "rotation", " ((roll, pitch, yaw), rad) or (3, 3) (a rotation matrix)")
        return np.concatenate([t, rpy])

    def _checked_pose6(self, pose6: Any) -> np.ndarray:
        return _array(pose6, (6,), "pose6", " ((x, y, z) m, (roll, pitch, yaw) rad)")

    def _lengths6(self, pose6: np.ndarray) -> np.ndarray:
        out = np.empty(6)
        kk.leg_lengths(self.base_m, self.top_m, pose6, out)
        return out

    def _twist_jacobian6(self, pose6: np.ndarray) -> np.ndarray:
        jac, lengths = np.empty((6, 6)), np.empty(6)
        kk.twist_jacobian_kernel(self.base_m, self.top_m, pose6, jac, lengths)
        return jac

    # ---- kinematics --------------------------------------------------------------------------

    def inverse(self, position_m: Any, rotation: Any) -> np.ndarray:
        """Inverse kinematics: leg lengths l_i = |t + R p_i - b_i|.

        Parameters
        ----------
        position_m : array_like, (3,), m
            Top-frame origin t in the base frame (absolute, not an offset from neutral).
        rotation : array_like, (3, 3) or (3,)
            R (top to base frame) or ``(roll, pitch, yaw)``, rad.

        Returns
        -------
        numpy.ndarray, (6,), m
        """
        return self._lengths6(self.pose6(position_m, rotation))

    def forward(self, lengths_m: Any, guess: tuple[Any, Any] | None = None, *, tol: float = 1.0e-12,
                max_iter: int = 50, condition_max: float = SINGULAR_CONDITION) -> Pose:
        """Forward kinematics: the pose with the given leg lengths nearest the guess.

        Damped Newton iteration on the six lengths over pose6 (:func:`wmds.hexapod._kin_kernels.
        forward_newton`): step limiting (0.25 rad, a quarter of the mean leg length) and step
        halving keep it in the basin of the assembly mode nearest the guess.

        Parameters
        ----------
        lengths_m : array_like, (6,), m
            Leg lengths (positive, finite).
        guess : (position_m, rotation), optional
            Starting pose (rotation as in :meth:`inverse`); default: the neutral pose. In a
            time-domain loop pass the last pose.
        tol : float, m
            Converged when every leg length is matched within ``tol``.
        max_iter : int
            Most Newton steps.
        condition_max : float
            The solution is refused as singular when the scaled Jacobian condition
            (:meth:`condition`) exceeds this.

        Returns
        -------
        Pose

        Raises
        ------
        KinematicsError
            No convergence, a singular Jacobian on the way, or a singular solution (the assembly
            mode is not locally unique there).
        """
        lengths = _array(lengths_m, (6,), "lengths_m", " (six leg lengths, m)")
        if np.any(lengths <= 0.0):
            raise ParameterError(f"lengths_m: leg lengths must be positive, got {lengths.tolist()}")
        tol = _positive(tol, "tol", "m")
        if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
            raise ParameterError(f"max_iter = {max_iter!r}: give a positive integer")
        p6 = self.neutral_pose6 if guess is None else self._guess_pose6(guess)
        code = kk.forward_newton(self.base_m, self.top_m, lengths, p6, tol, int(max_iter))
        if code < 0:
            raise KinematicsError(f"forward kinematics of lengths {np.round(lengths, 6).tolist()} m "
                                  + _FK_REASONS[code].format(max_iter=max_iter, tol=tol)
                                  + "; start from a guess nearer the pose (the last pose), or check the lengths")
        cond = self._condition6(p6)
        if not cond <= condition_max:
            raise KinematicsError(f"forward kinematics of lengths {np.round(lengths, 6).tolist()} m: the solution "
                                  f"is singular (Jacobian condition {cond:.3g} > {condition_max:g}); the pose is "
                                  f"not locally unique there")
        r = np.empty((3, 3))
        kk.rotation_kernel(p6[3], p6[4], p6[5], r)
        residual = float(np.max(np.abs(self._lengths6(p6) - lengths)))
        return Pose(_readonly(p6[:3]), _readonly(r), _readonly(rpy_from_rotation(r)), int(code), residual)

    def _guess_pose6(self, guess: Any) -> np.ndarray:
        if isinstance(guess, Pose):
            return guess.pose6.copy()
        try:
            position, rotation = guess
        except (TypeError, ValueError):
            raise ParameterError("guess: give (position_m, rotation), a Pose, or None for the neutral pose") from None
        return self.pose6(position, rotation)

    def jacobian(self, position_m: Any, rotation: Any) -> np.ndarray:
        """Twist Jacobian, rows [u_i, (R p_i) x u_i]: leg rates = J @ (v, omega).

        Parameters
        ----------
        position_m, rotation
            The pose (as in :meth:`inverse`).

        Returns
        -------
        numpy.ndarray, (6, 6)
            Columns 0-2 dimensionless (m/s per m/s), 3-5 in m (m/s per rad/s); v is the velocity
            of the top-frame origin, omega the angular velocity, both in the base frame.
        """
        return self._twist_jacobian6(self.pose6(position_m, rotation))

    def pose_jacobian(self, pose6: Any) -> np.ndarray:
        """d l / d pose6, (6, 6): m per m (columns x, y, z) and m per rad (roll, pitch, yaw).

        Equals ``jacobian(...) @ blockdiag(I, E)`` with omega = E d(roll, pitch, yaw)/dt; it is
        what the forward kinematics inverts and converts pose rates to leg rates
        (``l_dot = pose_jacobian(p) @ pose6_dot``). Singular at pitch = +-pi/2.
        """
        jac = np.empty((6, 6))
        kk.pose_jacobian_kernel(self.base_m, self.top_m, self._checked_pose6(pose6), jac)
        return jac

    def _condition6(self, pose6: np.ndarray) -> float:
        js = self._twist_jacobian6(pose6)
        js[:, 3:] /= self.characteristic_length_m
        return _condition_of(np.linalg.svd(js, compute_uv=False))

    def condition(self, position_m: Any, rotation: Any) -> float:
        """2-norm condition number of the Jacobian with its rotational columns divided by
        :attr:`characteristic_length_m` (so both halves are dimensionless: twist (v, L omega)).

        Returns ``inf`` where the Jacobian is rank-deficient.
        """
        return self._condition6(self.pose6(position_m, rotation))

    def is_singular(self, position_m: Any, rotation: Any, *, condition_max: float = SINGULAR_CONDITION) -> bool:
        """True where :meth:`condition` exceeds ``condition_max`` (default ``SINGULAR_CONDITION``,
        1e6) or the Jacobian is rank-deficient."""
        return not self.condition(position_m, rotation) <= condition_max

    def leg_forces(self, position_m: Any, rotation: Any, wrench: Any) -> np.ndarray:
        """Leg forces balancing a wrench applied to the top plate, N, **positive in compression**.

        Parameters
        ----------
        position_m, rotation
            The pose (as in :meth:`inverse`).
        wrench : array_like, (6,)
            Force (N) and moment (N m, about the top-frame origin) applied to the top plate, both
            in the base frame; e.g. a mass m at the top-frame origin: (0, 0, -m g, 0, 0, 0).

        Returns
        -------
        numpy.ndarray, (6,), N
            f with J^T f = -wrench (the legs push with f_i u_i on the top plate).

        Raises
        ------
        KinematicsError
            At a singular pose (no unique balance).
        """
        p6 = self.pose6(position_m, rotation)
        w = _array(wrench, (6,), "wrench", " (force N, moment N m)")
        cond = self._condition6(p6)
        if not cond <= SINGULAR_CONDITION:
            raise KinematicsError(f"leg forces: the pose is singular (Jacobian condition {cond:.3g}); "
                                  f"the legs cannot balance a general wrench there")
        return np.linalg.solve(self._twist_jacobian6(p6).T, -w)

    def within_limits(self, lengths_m: Any) -> bool:
        """True when every leg length is within [``leg_min_m``, ``leg_max_m``] (inclusive)."""
        lengths = _array(lengths_m, (6,), "lengths_m", " (six leg lengths, m)")
        return bool(np.all((lengths >= self.leg_min_m) & (lengths <= self.leg_max_m)))

    # ---- workspace -----------------------------------------------------------------------------

    def _feasible(self, poses: np.ndarray, condition_max: float) -> tuple[np.ndarray, np.ndarray]:
        """(within stroke, not singular) for each row of poses (n, 6)."""
        n = poses.shape[0]
        jac, lengths = np.empty((n, 6, 6)), np.empty((n, 6))
        kk.twist_jacobian_many(self.base_m, self.top_m, np.ascontiguousarray(poses), jac, lengths)
        stroke_ok = np.all((lengths >= self.leg_min_m) & (lengths <= self.leg_max_m), axis=1)
        jac[:, :, 3:] /= self.characteristic_length_m
        s = np.linalg.svd(jac, compute_uv=False)
        cond = np.array([_condition_of(row) for row in s])
        return stroke_ok, cond <= condition_max

    def _reach(self, direction: np.ndarray, condition_max: float, tol: float,
               samples: int = 400) -> tuple[float, str]:
        t_norm = float(np.max(np.abs(direction[:3])))
        r_norm = float(np.max(np.abs(direction[3:])))
        bounds = []
        if t_norm > 0.0:
            bounds.append(2.0 * float(np.max(self.leg_max_m)) / t_norm)
        if r_norm > 0.0:
            bounds.append(math.pi / r_norm)
        s_bound = min(bounds)
        origin = self.neutral_pose6
        ok_s, ok_c = self._feasible(origin[None, :], condition_max)
        if not ok_c[0]:
            raise KinematicsError("workspace: the neutral pose is singular; no workspace around it")
        s = np.linspace(0.0, s_bound, samples + 1)
        ok_s, ok_c = self._feasible(origin + s[:, None] * direction, condition_max)
        bad = np.flatnonzero(~(ok_s & ok_c))
        if bad.size == 0:
            return s_bound, "search range"
        lo, hi = s[bad[0] - 1], s[bad[0]]
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            fs, fc = self._feasible((origin + mid * direction)[None, :], condition_max)
            if fs[0] and fc[0]:
                lo = mid
            else:
                hi = mid
        fs, _ = self._feasible((origin + hi * direction)[None, :], condition_max)
        return float(lo), ("stroke" if not fs[0] else "singularity")

    def reach(self, direction6: Any, *, condition_max: float = SINGULAR_CONDITION, tol: float = 1.0e-12) -> float:
        """How far the top plate moves from the neutral pose along ``direction6`` before a leg
        leaves its stroke or the pose turns singular.

        Parameters
        ----------
        direction6 : array_like, (6,)
            Direction in pose6 coordinates (m and rad per unit of the returned factor).
        condition_max : float
            Poses with a larger scaled condition (:meth:`condition`) count as unreachable.
        tol : float
            Bisection tolerance on the returned factor.

        Returns
        -------
        float
            The largest s found with neutral_pose6 + s' direction6 reachable for all 0 <= s' <= s
            (a coarse march of 400 samples finds the first exit, bisection refines it); capped at
            2 x the longest leg (translation) or pi rad (rotation).
        """
        d = self._checked_pose6(direction6)
        if not np.any(d != 0.0):
            raise ParameterError("direction6: give a non-zero direction")
        return self._reach(d, _positive(condition_max, "condition_max", ""), _positive(tol, "tol", ""))[0]

    def workspace(self, *, condition_max: float = SINGULAR_CONDITION, tol: float = 1.0e-12) -> Workspace:
        """Per-DoF extents from the neutral pose, one DoF at a time (see :class:`Workspace`),
        each found by :meth:`reach` along +e_k and -e_k (stroke limits and singularity)."""
        condition_max = _positive(condition_max, "condition_max", "")
        tol = _positive(tol, "tol", "")
        values: dict[str, float] = {}
        limited: dict[str, str] = {}
        for k, dof in enumerate(DOFS):
            unit = "m" if k < 3 else "rad"
            for sign, end in ((-1.0, "min"), (1.0, "max")):
                e = np.zeros(6)
                e[k] = sign
                s, why = self._reach(e, condition_max, tol)
                values[f"{dof}_{end}_{unit}"] = sign * s
                limited[f"{dof}_{end}"] = why
        return Workspace(**values, limited_by=limited, condition_max=condition_max)


def _condition_of(singular_values: np.ndarray) -> float:
    smax, smin = float(singular_values[0]), float(singular_values[-1])
    if not smin > smax * 1.0e-15:
        return math.inf
    return smax / smin
