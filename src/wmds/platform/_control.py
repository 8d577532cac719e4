"""Motion control of the three-wheeled platform (Betz et al. 2013; 04-platform.md).

Everything here is in the platform frame P (ISO 8855: x forward, y left, z up; origin at the
centroid of the wheel triangle, below the centre of gravity). Arrays of wheel quantities have
the wheel as their last-but-one or last axis as documented; wheels are ordered as in
``Platform.wheel_positions_m()``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._geometry import contact_point_velocity, load_balance_matrix
from wmds.design import G


def quasi_static_wheel_loads(
    wheel_positions_m: ArrayLike,
    mass_kg: float,
    cog_height_m: float,
    a_x_mps2: ArrayLike = 0.0,
    a_y_mps2: ArrayLike = 0.0,
    g: float = G,
) -> NDArray[np.float64]:
    """Vertical wheel loads of the statically determinate three-point support, N.

    The horizontal acceleration a of the platform acts as the inertial force -m a at the centre
    of gravity (height h above the centroid). Force and moment balance about the floor:

        sum F_i = m g,   sum F_i x_i = -m a_x h,   sum F_i y_i = -m a_y h.

    Parameters
    ----------
    wheel_positions_m : array (3, 2), m
        Contact points (x_i, y_i) in P.
    mass_kg : float, kg
    cog_height_m : float, m
    a_x_mps2, a_y_mps2 : float or ndarray, m/s^2
        Platform acceleration in P (broadcast together).

    Returns
    -------
    ndarray, shape (..., 3), N
        Loads; a negative value means that wheel would lift off (the support cannot pull).
    """
    w = np.asarray(wheel_positions_m, dtype=float)
    if w.shape != (3, 2):
        raise ParameterError("wheel_positions_m must have shape (3, 2)")
    ax, ay = np.broadcast_arrays(np.asarray(a_x_mps2, float), np.asarray(a_y_mps2, float))
    inv = np.linalg.inv(load_balance_matrix(w))  # 3x3, columns map (m g, -m a_x h, -m a_y h) to loads
    rhs = np.stack([np.full(ax.shape, mass_kg * g), -mass_kg * ax * cog_height_m,
                    -mass_kg * ay * cog_height_m], axis=-1)
    return rhs @ inv.T


@dataclass(frozen=True, eq=False)
class ForceDistribution:
    """Wheel forces from the point-mass demand (translational task + yaw task).

    Attributes
    ----------
    forces_n : ndarray (..., 3, 2), N
        Horizontal force of each wheel in P.
    loads_n : ndarray (..., 3), N
        Quasi-static wheel loads used for the translational shares.
    friction_utilisation : ndarray (..., 3)
        |F_i| / (mu F_z,i); above 1 the demand exceeds the friction limit of that wheel.
    beyond_friction : ndarray (..., ) of bool
        Whether any wheel's utilisation exceeds 1 (or a wheel is unloaded).
    """

    forces_n: NDArray[np.float64]
    loads_n: NDArray[np.float64]
    friction_utilisation: NDArray[np.float64]
    beyond_friction: NDArray[np.bool_]


def distribute_forces(
    wheel_positions_m: ArrayLike,
    mass_kg: float,
    yaw_inertia_kgm2: float,
    cog_height_m: float,
    a_x_mps2: ArrayLike,
    a_y_mps2: ArrayLike,
    yaw_acceleration_radps2: ArrayLike = 0.0,
    *,
    peak_friction: float = 1.0,
    g: float = G,
) -> ForceDistribution:
    """Distribute the demanded platform force and yaw moment over the three wheels.

    - Point-mass demand: F_dem = m a_dem, M_dem = J_z psi_ddot_dem.
    - Translational task: every wheel force points along F_dem with a share proportional to its
      quasi-static load (including the load transfer from a_dem at the CoG height), so all wheels
      use the same fraction of their friction.
    - Yaw task: forces perpendicular to the line from the centroid to each wheel, equal for the
      three wheels: F_t = M_dem / (3 R) (their sum is zero because the centroid is the origin).

    Parameters
    ----------
    wheel_positions_m : array (3, 2), m
    mass_kg, yaw_inertia_kgm2, cog_height_m : float
    a_x_mps2, a_y_mps2 : float or ndarray, m/s^2
        Demanded platform acceleration in P.
    yaw_acceleration_radps2 : float or ndarray, rad/s^2
    peak_friction : float
        Peak friction coefficient for the utilisation.

    Returns
    -------
    ForceDistribution
    """
    w = np.asarray(wheel_positions_m, dtype=float)
    ax, ay, yacc = np.broadcast_arrays(*(np.asarray(v, float) for v in (a_x_mps2, a_y_mps2, yaw_acceleration_radps2)))
    loads = quasi_static_wheel_loads(w, mass_kg, cog_height_m, ax, ay, g)
    share = loads / (mass_kg * g)  # sums to 1
    f_dem = mass_kg * np.stack([ax, ay], axis=-1)  # (..., 2)
    trans = share[..., :, None] * f_dem[..., None, :]  # (..., 3, 2)
    radius = np.hypot(w[:, 0], w[:, 1])
    tangent = np.stack([-w[:, 1], w[:, 0]], axis=-1) / radius[:, None]  # e_z x r_i / |r_i|
    f_yaw = yaw_inertia_kgm2 * yacc / (radius.sum())  # = M / (3 R) for equal radii
    forces = trans + f_yaw[..., None, None] * tangent
    with np.errstate(divide="ignore", invalid="ignore"):
        util = np.where(loads > 0, np.hypot(forces[..., 0], forces[..., 1]) / (peak_friction * loads), np.inf)
    return ForceDistribution(forces, loads, util, np.any(util > 1.0, axis=-1))


def wheel_velocities(wheel_positions_m: ArrayLike, v_x_mps: ArrayLike, v_y_mps: ArrayLike,
                     yaw_rate_radps: ArrayLike) -> NDArray[np.float64]:
    """Velocities of the wheel contact points in P, v_i = v + omega x r_i, shape (..., 3, 2), m/s."""
    w = np.asarray(wheel_positions_m, dtype=float)
    vx, vy, r = np.broadcast_arrays(*(np.asarray(v, float) for v in (v_x_mps, v_y_mps, yaw_rate_radps)))
    cx, cy = contact_point_velocity(vx[..., None], vy[..., None], r[..., None], w[:, 0], w[:, 1])
    return np.stack([cx, cy], axis=-1)


def kinematic_steering(
    direction_xy: ArrayLike,
    current_angle_rad: ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Steering angle and drive direction that align a wheel with a direction, fastest.

    Steering is unlimited in angle, so a wheel can roll along ``direction`` either forwards at
    angle ``atan2(d_y, d_x)`` or backwards at that angle + pi. The one closer to the current
    angle is chosen (never turn more than 90 deg; reverse the drive instead). The returned angle
    is the current angle plus the shortest rotation, so it is continuous (not wrapped).

    Parameters
    ----------
    direction_xy : array (..., 2)
        Wanted rolling direction in P (the contact-point velocity, or at standstill the wanted
        force direction). A zero vector keeps the current angle.
    current_angle_rad : array (...)
        Current steering angles (any multiple of 2 pi).

    Returns
    -------
    angle_rad : ndarray (...)
        New steering angle, within pi/2 of the current one.
    drive_sign : ndarray (...)
        +1 if the wheel rolls forwards along ``direction``, -1 if backwards.
    """
    d = np.asarray(direction_xy, dtype=float)
    cur = np.asarray(current_angle_rad, dtype=float)
    target = np.arctan2(d[..., 1], d[..., 0])
    delta = (target - cur + np.pi) % (2 * np.pi) - np.pi  # in [-pi, pi)
    sign = np.where(np.abs(delta) > np.pi / 2, -1.0, 1.0)
    delta = np.where(delta > np.pi / 2, delta - np.pi, np.where(delta < -np.pi / 2, delta + np.pi, delta))
    zero = np.hypot(d[..., 0], d[..., 1]) == 0.0
    return np.where(zero, cur, cur + delta), np.where(zero, 1.0, sign)


def blend_steering_line(
    velocity_xy: ArrayLike,
    force_xy: ArrayLike,
    v_blend_mps: float,
    f_blend_n: float,
    f_full_n: float = 0.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Line a wheel is steered along near standstill, and how certain it is.

    A wheel rolls along a line and pushes both ways along it, so only lines (angles modulo pi)
    matter. The line of the contact-point velocity (weight w_v = min(|v|/v_blend, 1)) and the
    line of the wheel's wanted force (weight (1 - w_v) min(|F|/f_blend, 1)) are averaged as
    axial data: unit vectors at twice their angles are summed with these weights and the
    result's angle is halved. Unlike a sum of the vectors themselves, this does not depend on
    the sense of the velocity or the force and turns continuously when the velocity passes 90
    deg from the force.

    Parameters
    ----------
    velocity_xy, force_xy : array (..., 2)
        Contact-point velocity (m/s) and wanted force (N) in P.
    v_blend_mps, f_blend_n : float
        Blend scales (``PlatformParams.v_blend_mps``, ``f_blend_n``).
    f_full_n : float, N
        Force at which the direction is taken as certain (``steer_full_rate_accel_mps2`` times
        the static mass share); 0: always certain.

    Returns
    -------
    direction : ndarray (..., 2)
        Unit vector along the line (zero where both weights vanish: keep the heading).
    certainty : ndarray (...)
        Length of the same average with the force weighted by (1 - w_v) min(|F|/f_full, 1),
        capped at 1: 1 when rolling faster than v_blend or pushing with f_full, small when the
        demand is small or the two lines are perpendicular with about equal weights.
    """
    v = np.asarray(velocity_xy, dtype=float)
    f = np.asarray(force_xy, dtype=float)
    speed = np.hypot(v[..., 0], v[..., 1])
    fmag = np.hypot(f[..., 0], f[..., 1])
    wv = np.minimum(speed / v_blend_mps, 1.0)
    wv = np.where(speed > 0, wv, 0.0)
    two_v = 2.0 * np.arctan2(v[..., 1], v[..., 0])
    two_f = 2.0 * np.arctan2(f[..., 1], f[..., 0])
    has_f = fmag > 0
    wf = np.where(has_f, (1.0 - wv) * np.minimum(fmag / f_blend_n, 1.0), 0.0)
    sx = wv * np.cos(two_v) + wf * np.cos(two_f)
    sy = wv * np.sin(two_v) + wf * np.sin(two_f)
    half = 0.5 * np.arctan2(sy, sx)
    none = np.hypot(sx, sy) == 0.0
    direction = np.where(none[..., None], 0.0, np.stack([np.cos(half), np.sin(half)], axis=-1))
    if f_full_n > 0:
        wc = np.where(has_f, (1.0 - wv) * np.minimum(fmag / f_full_n, 1.0), 0.0)
        cert = np.hypot(wv * np.cos(two_v) + wc * np.cos(two_f), wv * np.sin(two_v) + wc * np.sin(two_f))
        cert = np.where(cert > 1.0 - 1e-9, 1.0, cert)  # round-off of unit vectors
    else:
        cert = np.ones_like(speed)
    return direction, cert


def wheel_frame_forces(forces_xy: ArrayLike, steering_angle_rad: ArrayLike) -> NDArray[np.float64]:
    """Rotate wheel forces from P into each wheel frame W_i (x along the wheel heading), N."""
    f = np.asarray(forces_xy, dtype=float)
    a = np.asarray(steering_angle_rad, dtype=float)
    c, s = np.cos(a), np.sin(a)
    return np.stack([c * f[..., 0] + s * f[..., 1], -s * f[..., 0] + c * f[..., 1]], axis=-1)


def steering_step_time(angle_rad: float, rate_max_radps: float, acc_max_radps2: float) -> float:
    """Minimum time of a rest-to-rest steering move with rate and acceleration limits, s.

    Bang-bang: accelerate, (cruise at the rate limit,) decelerate. A 90 deg step in under 0.1 s
    (the full-scale requirement) needs e.g. acc >= 4 (pi/2) / 0.1^2 = 628 rad/s^2 without a
    rate limit.
    """
    a = abs(float(angle_rad))
    if rate_max_radps <= 0 or acc_max_radps2 <= 0:
        raise ParameterError("rate_max_radps and acc_max_radps2 must be positive")
    if a <= rate_max_radps**2 / acc_max_radps2:
        return 2.0 * math.sqrt(a / acc_max_radps2)
    return a / rate_max_radps + rate_max_radps / acc_max_radps2
