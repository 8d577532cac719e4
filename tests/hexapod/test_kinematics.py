"""Stewart-platform kinematics (wmds.hexapod._kinematics, _kin_kernels): kernels against a slow
numpy reference, IK/FK round trips, assembly modes, Jacobians against finite differences, leg
forces against virtual work and statics, singularities, workspace, CLI."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from wmds._errors import ParameterError
from wmds.cli import main
from wmds.design import G, load_design, preset_names
from wmds.hexapod import (
    SINGULAR_CONDITION,
    Hexapod,
    KinematicsError,
    Pose,
    Workspace,
    rotation_rpy,
    rpy_from_rotation,
)
from wmds.hexapod import _kin_kernels as kk

# ---- slow plain-numpy reference ---------------------------------------------------------------


def ref_rotation(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def ref_legs(base, top, pose6):
    r = ref_rotation(*pose6[3:])
    return pose6[:3] + top @ r.T - base


def ref_lengths(base, top, pose6):
    return np.linalg.norm(ref_legs(base, top, pose6), axis=1)


def ref_twist_jacobian(base, top, pose6):
    r = ref_rotation(*pose6[3:])
    legs = ref_legs(base, top, pose6)
    u = legs / np.linalg.norm(legs, axis=1)[:, None]
    return np.hstack([u, np.cross(top @ r.T, u)])


def skew_inv(w):
    return np.array([w[2, 1], w[0, 2], w[1, 0]])


def ref_e_matrix(rpy, h=1e-6):
    """omega = E rpy_dot, from central differences of R: skew(E[:, k]) = dR/d rpy_k R^T."""
    r = ref_rotation(*rpy)
    cols = []
    for k in range(3):
        d = np.zeros(3)
        d[k] = h
        dr = (ref_rotation(*(rpy + d)) - ref_rotation(*(rpy - d))) / (2 * h)
        cols.append(skew_inv(dr @ r.T))
    return np.column_stack(cols)


def ref_newton(base, top, lengths, pose6, tol=1e-12, max_iter=100):
    """Undamped Newton with a finite-difference Jacobian and numpy's solver."""
    p = np.array(pose6, float)
    for _ in range(max_iter):
        r = ref_lengths(base, top, p) - lengths
        if np.max(np.abs(r)) <= tol:
            return p
        jac = np.empty((6, 6))
        for k in range(6):
            d = np.zeros(6)
            d[k] = 1e-7
            jac[:, k] = (ref_lengths(base, top, p + d) - ref_lengths(base, top, p - d)) / 2e-7
        p = p - np.linalg.solve(jac, r)
    raise AssertionError("reference Newton did not converge")


def rodrigues(w):
    th = np.linalg.norm(w)
    if th == 0:
        return np.eye(3)
    k = w / th
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(th) * kx + (1 - math.cos(th)) * kx @ kx


# ---- fixtures -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def design():
    return load_design("morpheus")


@pytest.fixture(scope="module")
def hx(design):
    return Hexapod.from_design(design)


def random_poses(hx, n, seed, dpos=0.05, dang=math.radians(5)):
    rng = np.random.default_rng(seed)
    off = np.hstack([rng.uniform(-dpos, dpos, (n, 3)), rng.uniform(-dang, dang, (n, 3))])
    return hx.neutral_pose6 + off


def general_geometry():
    """A general (non-symmetric, non-planar) 6-6 geometry: several real assembly modes."""
    rng = np.random.default_rng(7)
    ab = np.sort(rng.uniform(0, 2 * np.pi, 6))
    at = np.sort(rng.uniform(0, 2 * np.pi, 6))
    base = np.column_stack([rng.uniform(0.8, 1.2, 6) * np.cos(ab), rng.uniform(0.8, 1.2, 6) * np.sin(ab),
                            rng.uniform(-0.1, 0.1, 6)])
    top = np.column_stack([rng.uniform(0.4, 0.6, 6) * np.cos(at), rng.uniform(0.4, 0.6, 6) * np.sin(at),
                           rng.uniform(-0.05, 0.05, 6)])
    return Hexapod.from_points(base, top, neutral_height_m=1.0, stroke_m=0.2)


# ---- rotations -----------------------------------------------------------------------------------


def test_rotation_matches_reference_and_inverts():
    rng = np.random.default_rng(1)
    for _ in range(200):
        rpy = rng.uniform([-np.pi, -np.pi / 2 + 1e-3, -np.pi], [np.pi, np.pi / 2 - 1e-3, np.pi])
        r = rotation_rpy(*rpy)
        np.testing.assert_allclose(r, ref_rotation(*rpy), atol=1e-15)
        np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-14)
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-14)
        np.testing.assert_allclose(rpy_from_rotation(r), rpy, atol=1e-9)
    # right-handed, ISO 8855: yaw turns x to y, pitch turns z to x, roll turns y to z
    np.testing.assert_allclose(rotation_rpy(0, 0, np.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(rotation_rpy(0, np.pi / 2, 0) @ [0, 0, 1], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(rotation_rpy(np.pi / 2, 0, 0) @ [0, 1, 0], [0, 0, 1], atol=1e-15)


def test_rpy_gimbal_lock_and_bad_matrices():
    r = rotation_rpy(0.3, np.pi / 2, 0.5)
    np.testing.assert_allclose(rotation_rpy(*rpy_from_rotation(r)), r, atol=1e-12)
    with pytest.raises(ParameterError, match="rotation matrix"):
        rpy_from_rotation(np.diag([1.0, 1.0, -1.0]))  # a reflection
    with pytest.raises(ParameterError, match="shape"):
        rpy_from_rotation(np.eye(2))
    with pytest.raises(ParameterError, match="finite"):
        rotation_rpy(float("nan"), 0, 0)


# ---- kernels against the reference -------------------------------------------------------------


def test_kernels_equal_reference(hx):
    g = general_geometry()
    for h, poses in ((hx, random_poses(hx, 50, 2, 0.1, 0.3)), (g, random_poses(g, 50, 3, 0.2, 0.5))):
        out = np.empty(6)
        jac = np.empty((6, 6))
        lengths = np.empty(6)
        many = np.empty((len(poses), 6))
        kk.leg_lengths_many(h.base_m, h.top_m, poses, many)
        for k, p in enumerate(poses):
            kk.leg_lengths(h.base_m, h.top_m, p, out)
            np.testing.assert_allclose(out, ref_lengths(h.base_m, h.top_m, p), rtol=1e-14)  # round-off only
            np.testing.assert_array_equal(many[k], out)
            kk.twist_jacobian_kernel(h.base_m, h.top_m, p, jac, lengths)
            np.testing.assert_allclose(jac, ref_twist_jacobian(h.base_m, h.top_m, p), atol=1e-14)
            np.testing.assert_array_equal(lengths, out)
            # pose Jacobian = twist Jacobian . blockdiag(I, E); E from differences of R (error ~1e-10)
            e = ref_e_matrix(p[3:])
            ref_pose = ref_twist_jacobian(h.base_m, h.top_m, p) @ np.block([[np.eye(3), np.zeros((3, 3))],
                                                                           [np.zeros((3, 3)), e]])
            kk.pose_jacobian_kernel(h.base_m, h.top_m, p, jac)
            np.testing.assert_allclose(jac, ref_pose, atol=1e-9)


def test_solver_matches_numpy_and_flags_singular():
    rng = np.random.default_rng(4)
    for _ in range(100):
        a = rng.normal(size=(6, 6))
        b = rng.normal(size=6)
        x = b.copy()
        assert kk.solve_inplace(a.copy(), x)
        # forward error <= cond * eps-level backward error
        np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=0, atol=1e-12 * np.linalg.cond(a))
    a = rng.normal(size=(6, 6))
    a[5] = 2.0 * a[1] - a[3]  # rank 5
    assert not kk.solve_inplace(a, rng.normal(size=6))
    assert not kk.solve_inplace(np.zeros((6, 6)), np.ones(6))


def test_kernel_newton_equals_reference_newton(hx):
    for p in random_poses(hx, 20, 5, 0.08, 0.15):
        lengths = ref_lengths(hx.base_m, hx.top_m, p)
        sol = hx.neutral_pose6.copy()
        it = kk.forward_newton(hx.base_m, hx.top_m, lengths, sol, 1e-12, 50)
        assert 0 < it <= 10
        np.testing.assert_allclose(sol, ref_newton(hx.base_m, hx.top_m, lengths, hx.neutral_pose6), atol=1e-10)
    # codes: too few iterations; a guess that already fits takes none; preallocated work equals allocating
    lengths = hx.inverse(hx.neutral_position_m + [0.04, 0.0, 0.0], (0.0, 0.0, 0.08))
    p = hx.neutral_pose6.copy()
    assert kk.forward_newton(hx.base_m, hx.top_m, lengths, p, 1e-12, 1) == kk.FK_NOT_CONVERGED
    assert kk.forward_newton(hx.base_m, hx.top_m, lengths, p, 1e-12, 50) > 0
    assert kk.forward_newton(hx.base_m, hx.top_m, lengths, p, 1e-12, 50) == 0
    q = hx.neutral_pose6.copy()
    work = np.empty(kk.WORK_SHAPE)
    assert kk.forward_newton_work(hx.base_m, hx.top_m, lengths, q, 1e-12, 50, work) >= 0
    np.testing.assert_allclose(q, p, atol=1e-12)


# ---- inverse / forward ---------------------------------------------------------------------------


def test_neutral_pose_is_mid_stroke(hx, design):
    h = design.hexapod
    l0 = hx.neutral_lengths_m
    np.testing.assert_allclose(hx.leg_max_m - l0, h.stroke_m / 2, rtol=1e-14)
    np.testing.assert_allclose(l0 - hx.leg_min_m, h.stroke_m / 2, rtol=1e-14)
    np.testing.assert_array_equal(hx.neutral_position_m, [0.0, 0.0, h.neutral_height_m])
    np.testing.assert_allclose(hx.inverse(hx.neutral_position_m, np.eye(3)), l0, rtol=1e-15)
    assert hx.characteristic_length_m == pytest.approx(h.top_radius_m, rel=1e-14)
    assert hx.force_max_n == h.force_max_n and hx.velocity_max_mps == h.velocity_max_mps


def test_ik_fk_round_trip(hx):
    """200 poses within +-5 cm, +-5 deg of neutral: FK from the neutral guess recovers them. The
    FK stops at |l - l*| <= 1e-12 m; with the pose Jacobian's smallest singular value ~0.3 the
    pose error is ~1e-11, so 1e-9 is a safe bound."""
    poses = [p for p in random_poses(hx, 400, 11) if hx.within_limits(hx.inverse(p[:3], p[3:]))][:200]
    assert len(poses) == 200  # the corners of the box can exceed the stroke; those are left out
    for p in poses:
        lengths = hx.inverse(p[:3], p[3:])
        pose = hx.forward(lengths)
        assert isinstance(pose, Pose) and 0 < pose.iterations <= 8 and pose.residual_m <= 1e-12
        np.testing.assert_allclose(pose.pose6, p, atol=1e-9)
        np.testing.assert_allclose(pose.rotation, rotation_rpy(*p[3:]), atol=1e-9)
        np.testing.assert_allclose(hx.inverse(pose.position_m, pose.rotation), lengths, atol=1e-12)


def test_forward_from_last_pose_converges_in_few_steps(hx):
    """The 1 kHz use: a small move from the previous pose takes at most a few Newton steps."""
    p_prev = hx.neutral_pose6 + [0.01, 0.0, 0.02, 0.0, 0.02, 0.0]
    p_next = p_prev + [1e-4, -1e-4, 2e-4, 1e-4, 0.0, -2e-4]  # 0.6 m/s, 0.2 rad/s over 1 ms
    pose = hx.forward(hx.inverse(p_next[:3], p_next[3:]), guess=(p_prev[:3], p_prev[3:]))
    assert pose.iterations <= 3
    np.testing.assert_allclose(pose.pose6, p_next, atol=1e-12)
    again = hx.forward(hx.inverse(p_next[:3], p_next[3:]), guess=pose)  # a Pose is a guess too
    assert again.iterations == 0


def test_assembly_modes_of_a_general_geometry():
    """A general 6-6 platform has several real assembly modes for one set of lengths: Newton from
    many random guesses finds them; each reproduces the lengths and FK seeded near one returns it."""
    g = general_geometry()
    p_true = g.neutral_pose6 + [0.05, -0.03, 0.02, 0.1, -0.05, 0.2]
    lengths = g.inverse(p_true[:3], p_true[3:])
    rng = np.random.default_rng(0)
    found: list[np.ndarray] = []
    for _ in range(1500):
        guess = np.concatenate([rng.uniform([-1, -1, -1.5], [1, 1, 1.5]),
                                rng.uniform([-np.pi, -1.4, -np.pi], [np.pi, 1.4, np.pi])])
        p = guess.copy()
        if kk.forward_newton(g.base_m, g.top_m, lengths, p, 1e-12, 200) < 0 or g.is_singular(p[:3], p[3:]):
            continue
        p = np.concatenate([p[:3], rpy_from_rotation(rotation_rpy(*p[3:]))])  # canonical angles
        if not any(np.allclose(p, q, atol=1e-7) for q in found):
            found.append(p)
    assert len(found) >= 6, len(found)  # 10 real modes for this geometry, whatever the guesses' seed
    assert any(np.allclose(p_true, q, atol=1e-9) for q in found)
    rng = np.random.default_rng(1)
    for q in found:
        np.testing.assert_allclose(g.inverse(q[:3], q[3:]), lengths, atol=1e-12)
        # nearest to the guess: every solution is at least this far from the others (pose6 units)
        gap = min(np.max(np.abs(q - o)) for o in found if o is not q)
        for _ in range(5):
            guess = q + rng.uniform(-1, 1, 6) * min(0.02, 0.1 * gap)
            pose = g.forward(lengths, guess=(guess[:3], guess[3:]))
            np.testing.assert_allclose(pose.position_m, q[:3], atol=1e-9)
            np.testing.assert_allclose(pose.rotation, rotation_rpy(*q[3:]), atol=1e-9)


# ---- Jacobians ------------------------------------------------------------------------------------


def test_jacobians_against_finite_differences(hx):
    """Central differences of ``inverse``: truncation ~h^2 |l'''| ~ 1e-10, round-off ~eps/h ~ 1e-10,
    so rel 1e-6 of the largest entry is generous."""
    g = general_geometry()
    rng = np.random.default_rng(8)
    h = 1e-5
    for geom, poses in ((hx, random_poses(hx, 10, 9, 0.1, 0.2)), (g, random_poses(g, 10, 10, 0.1, 0.3))):
        for p in poses:
            jp = geom.pose_jacobian(p)
            fd = np.empty((6, 6))
            for k in range(6):
                d = np.zeros(6)
                d[k] = h
                fd[:, k] = (geom.inverse((p + d)[:3], (p + d)[3:]) - geom.inverse((p - d)[:3], (p - d)[3:])) / (2 * h)
            np.testing.assert_allclose(jp, fd, rtol=1e-6, atol=1e-6 * np.max(np.abs(fd)))
            # twist Jacobian: move the origin by v h and rotate by omega h in the base frame
            r = rotation_rpy(*p[3:])
            jt = geom.jacobian(p[:3], r)
            for _ in range(3):
                tw = rng.normal(size=6)
                lp = geom.inverse(p[:3] + tw[:3] * h, rodrigues(tw[3:] * h) @ r)
                lm = geom.inverse(p[:3] - tw[:3] * h, rodrigues(-tw[3:] * h) @ r)
                np.testing.assert_allclose(jt @ tw, (lp - lm) / (2 * h), rtol=1e-6, atol=1e-6 * np.abs(jt @ tw).max())


# ---- leg forces ----------------------------------------------------------------------------------


def test_leg_forces_virtual_work(hx):
    """Compression positive: f . dl = -wrench . twist dt for a small twist (central differences)."""
    rng = np.random.default_rng(12)
    for p in random_poses(hx, 20, 13, 0.05, 0.1):
        r = rotation_rpy(*p[3:])
        wrench = rng.normal(size=6) * [1000, 1000, 1000, 300, 300, 300]
        f = hx.leg_forces(p[:3], r, wrench)
        tw, dt = rng.normal(size=6), 1e-6
        dl = (hx.inverse(p[:3] + tw[:3] * dt, rodrigues(tw[3:] * dt) @ r)
              - hx.inverse(p[:3] - tw[:3] * dt, rodrigues(-tw[3:] * dt) @ r)) / 2
        assert f @ dl == pytest.approx(-wrench @ tw * dt, rel=1e-6)


def test_gravity_load_statics(hx, design):
    """The top-plate mass at the top-frame origin: the legs' vertical components carry m g, the
    moments cancel, and every leg is in compression (positive) in the neutral pose."""
    m = design.hexapod.top_plate_mass_kg
    for pose in (hx.neutral_pose6, hx.neutral_pose6 + [0.03, -0.02, 0.04, 0.05, -0.04, 0.06]):
        r = rotation_rpy(*pose[3:])
        f = hx.leg_forces(pose[:3], r, [0, 0, -m * G, 0, 0, 0])
        legs = ref_legs(hx.base_m, hx.top_m, pose)
        u = legs / np.linalg.norm(legs, axis=1)[:, None]
        forces = f[:, None] * u  # on the top plate
        np.testing.assert_allclose(forces.sum(axis=0), [0, 0, m * G], atol=1e-9 * m * G)
        np.testing.assert_allclose(np.cross(hx.top_m @ r.T, forces).sum(axis=0), 0.0, atol=1e-9 * m * G)
        assert np.all(f > 0)
    f0 = hx.leg_forces(hx.neutral_position_m, np.eye(3), [0, 0, -m * G, 0, 0, 0])
    np.testing.assert_allclose(f0, f0[0], rtol=1e-12)  # all legs alike by symmetry
    # an eccentric centre of gravity (0.1 m forward, 0.4 m up): the moment about the origin is r x F
    c = np.array([0.1, 0.0, 0.4])
    w = np.concatenate([[0, 0, -m * G], np.cross(c, [0, 0, -m * G])])
    fe = hx.leg_forces(hx.neutral_position_m, np.eye(3), w)
    np.testing.assert_allclose(hx.jacobian(hx.neutral_position_m, np.eye(3)).T @ fe, -w, atol=1e-9 * m * G)
    assert fe.sum() == pytest.approx(f0.sum(), rel=1e-3) and not np.allclose(fe, f0)


# ---- singularities -------------------------------------------------------------------------------


def test_yaw_90_deg_is_singular(hx):
    """At 90 deg yaw the design's legs reach the classic rotational singularity of the symmetric
    platform (det J changes sign there): flagged, and the forward kinematics refuses it."""
    assert not hx.is_singular(hx.neutral_position_m, np.eye(3))
    assert hx.condition(hx.neutral_position_m, np.eye(3)) < 3
    yaw = np.pi / 2
    assert hx.is_singular(hx.neutral_position_m, (0, 0, yaw))
    assert hx.condition(hx.neutral_position_m, (0, 0, yaw)) > SINGULAR_CONDITION
    dets = [np.linalg.det(hx.jacobian(hx.neutral_position_m, (0, 0, y))) for y in (yaw - 0.01, yaw + 0.01)]
    assert dets[0] * dets[1] < 0
    lengths = hx.inverse(hx.neutral_position_m, (0, 0, yaw))
    with pytest.raises(KinematicsError, match="singular"):
        hx.forward(lengths, guess=(hx.neutral_position_m, (0, 0, yaw)))
    with pytest.raises(KinematicsError):
        hx.forward(lengths)  # from neutral
    with pytest.raises(KinematicsError, match="singular"):
        hx.leg_forces(hx.neutral_position_m, (0, 0, yaw), [0, 0, -1000, 0, 0, 0])


def test_degenerate_geometry_is_singular_everywhere():
    """Top joints on one line (distinct points): rotation about that line leaves every length
    unchanged, so the Jacobian is rank-deficient at any pose."""
    base = Hexapod.from_design(load_design("morpheus")).base_m
    top = np.column_stack([np.linspace(-0.5, 0.5, 6), np.zeros(6), np.zeros(6)])
    g = Hexapod.from_points(base, top, neutral_height_m=0.7, stroke_m=0.2)
    for p in random_poses(g, 5, 14):
        assert g.is_singular(p[:3], p[3:])
    lengths = g.inverse(g.neutral_position_m + [0.02, 0, 0], (0.0, 0.1, 0.0))
    with pytest.raises(KinematicsError, match="singular"):
        g.forward(lengths)
    p = g.neutral_pose6.copy()
    assert kk.forward_newton(g.base_m, g.top_m, lengths, p, 1e-12, 50) == kk.FK_SINGULAR


# ---- workspace -----------------------------------------------------------------------------------


def test_workspace_extents(hx, design):
    ws = hx.workspace()
    assert isinstance(ws, Workspace)
    assert set(ws.limited_by.values()) == {"stroke"}
    # The layout is D3-symmetric: 3-fold about z and mirrored in the x-z plane (y -> -y). The
    # mirror makes y, roll and yaw symmetric; nothing maps x to -x or pitch to -pitch, and indeed
    # they are not symmetric; z is one-sided by nature.
    for dof in ("y", "roll", "yaw"):
        lo, hi = ws.extent(dof)
        assert lo == pytest.approx(-hi, rel=1e-9)
    for dof in ("x", "pitch"):
        lo, hi = ws.extent(dof)
        assert abs(lo + hi) > 1e-3 * (hi - lo)
    # 3-fold symmetry: along 120 deg in the x-y plane as far as along x
    c, s = math.cos(2 * math.pi / 3), math.sin(2 * math.pi / 3)
    assert hx.reach([c, s, 0, 0, 0, 0]) == pytest.approx(ws.x_max_m, rel=1e-9)
    assert hx.reach([-c, -s, 0, 0, 0, 0]) == pytest.approx(-ws.x_min_m, rel=1e-9)
    # z: all legs alike, so the extents follow from the stroke directly
    h0, l0 = design.hexapod.neutral_height_m, hx.neutral_lengths_m[0]
    rho2 = l0 ** 2 - h0 ** 2  # squared horizontal leg projection
    half = design.hexapod.stroke_m / 2
    assert ws.z_max_m == pytest.approx(math.sqrt((l0 + half) ** 2 - rho2) - h0, abs=1e-11)
    assert ws.z_min_m == pytest.approx(math.sqrt((l0 - half) ** 2 - rho2) - h0, abs=1e-11)
    # just inside every extent is within limits and regular, just outside is not within limits
    for k, dof in enumerate(("x", "y", "z", "roll", "pitch", "yaw")):
        for e in ws.extent(dof):
            for factor, inside in ((1 - 1e-6, True), (1 + 1e-6, False)):
                p = hx.neutral_pose6.copy()
                p[k] += factor * e
                assert hx.within_limits(hx.inverse(p[:3], p[3:])) is inside, (dof, e, factor)
                assert not hx.is_singular(p[:3], p[3:])
    d = ws.to_dict()
    assert set(d) >= {"x_min_m", "yaw_max_rad", "limited_by"} and json.dumps(d)


def test_workspace_limited_by_singularity():
    """A tight condition bound ends the yaw range before the stroke does."""
    hx = Hexapod.from_points(*load_design("morpheus").hexapod.joint_points_m(), neutral_height_m=0.65, stroke_m=1.6)
    ws = hx.workspace(condition_max=10.0)
    assert ws.limited_by["yaw_max"] == "singularity"
    assert hx.condition(hx.neutral_position_m, (0, 0, ws.yaw_max_rad)) == pytest.approx(10.0, rel=1e-6)


# ---- construction and validation -----------------------------------------------------------------


def test_every_preset_builds():
    for name in preset_names():
        h = Hexapod.from_design(load_design(name))
        assert h.within_limits(h.neutral_lengths_m) and not h.is_singular(h.neutral_position_m, np.eye(3))


def test_frozen_and_read_only(hx):
    with pytest.raises(dataclasses.FrozenInstanceError):
        hx.force_max_n = 1.0
    with pytest.raises(ValueError):
        hx.base_m[0, 0] = 1.0
    pose = hx.forward(hx.neutral_lengths_m)
    with pytest.raises(ValueError):
        pose.position_m[0] = 1.0
    assert pose.to_dict()["iterations"] == 0


def test_validation_errors(hx):
    base, top = hx.base_m, hx.top_m
    with pytest.raises(ParameterError, match=r"base_m: expected shape \(6, 3\)"):
        Hexapod.from_points(base[:5], top, neutral_height_m=0.65)
    bad = top.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ParameterError, match="finite"):
        Hexapod.from_points(base, bad, neutral_height_m=0.65)
    bad = top.copy()
    bad[3] = bad[1]
    with pytest.raises(ParameterError, match="joints 1 and 3 coincide"):
        Hexapod.from_points(base, bad, neutral_height_m=0.65)
    with pytest.raises(ParameterError, match="half the stroke"):
        Hexapod.from_points(base, top, neutral_height_m=0.65, stroke_m=2.0)
    with pytest.raises(ParameterError, match="neutral_height_m"):
        Hexapod.from_points(base, top, neutral_height_m=-1.0)
    with pytest.raises(ParameterError, match="force_max_n"):
        Hexapod.from_points(base, top, neutral_height_m=0.65, force_max_n=0.0)
    with pytest.raises(ParameterError, match="leg limits"):
        Hexapod(base, top, hx.neutral_position_m, 1.0, 0.5)
    with pytest.raises(ParameterError, match="outside the leg limits"):
        Hexapod(base, top, hx.neutral_position_m, 0.9, 1.0)
    with pytest.raises(ParameterError, match="position_m"):
        hx.inverse([0, 0], np.eye(3))
    with pytest.raises(ParameterError, match="rotation"):
        hx.inverse(hx.neutral_position_m, [0, 0])
    with pytest.raises(ParameterError, match="rotation matrix"):
        hx.inverse(hx.neutral_position_m, 2 * np.eye(3))
    with pytest.raises(ParameterError, match="positive"):
        hx.forward(-hx.neutral_lengths_m)
    with pytest.raises(ParameterError, match="max_iter"):
        hx.forward(hx.neutral_lengths_m, max_iter=0)
    with pytest.raises(ParameterError, match="guess"):
        hx.forward(hx.neutral_lengths_m, guess=3.0)
    with pytest.raises(ParameterError, match="wrench"):
        hx.leg_forces(hx.neutral_position_m, np.eye(3), [1, 2, 3])
    with pytest.raises(ParameterError, match="from_design"):
        Hexapod.from_design(object())
    with pytest.raises(KinematicsError, match="did not converge|stalled"):
        hx.forward(hx.neutral_lengths_m * [1, 1, 1, 1, 1, 3])  # no pose has these lengths


# ---- CLI -----------------------------------------------------------------------------------------


def run_cli(capsys, *args):
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_cli_kinematics_json(capsys, hx):
    code, out, err = run_cli(capsys, "hexapod", "kinematics", "--design", "morpheus", "--pose", "0,0,0,0,0,0", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert {"leg_lengths_m", "stroke_used_m", "jacobian_condition", "singular", "within_limits"} <= set(d)
    np.testing.assert_allclose(d["leg_lengths_m"], hx.neutral_lengths_m, rtol=1e-15)
    np.testing.assert_allclose(d["stroke_used_m"], 0.0, atol=1e-15)
    assert d["within_limits"] is True and d["singular"] is False and 1 < d["jacobian_condition"] < 3
    code, out_deg, _ = run_cli(capsys, "hexapod", "kinematics", "--pose", "0.01,-0.02,0.03,2,-3,4", "--degrees", "--json")
    code, out_rad, _ = run_cli(capsys, "hexapod", "kinematics", "--json", "--pose",
                               f"0.01,-0.02,0.03,{math.radians(2)},{math.radians(-3)},{math.radians(4)}")
    a, b = json.loads(out_deg), json.loads(out_rad)
    np.testing.assert_allclose(a["leg_lengths_m"], b["leg_lengths_m"], rtol=1e-14)
    p = hx.neutral_pose6 + [0.01, -0.02, 0.03, *np.radians([2, -3, 4])]
    np.testing.assert_allclose(a["leg_lengths_m"], hx.inverse(p[:3], p[3:]), rtol=1e-14)
    code, out, _ = run_cli(capsys, "hexapod", "kinematics", "--pose", "0,0,0.3,0,0,0", "--json")
    assert json.loads(out)["within_limits"] is False
    code, out, _ = run_cli(capsys, "hexapod", "kinematics", "--pose", f"0,0,0,0,0,{math.pi / 2}", "--json")
    assert json.loads(out)["singular"] is True


@pytest.mark.parametrize("pose", ["1,2,3", "0,0,0,0,0,0,0", "a,0,0,0,0,0", "0,0,nan,0,0,0", "0,0,inf,0,0,0", ""])
def test_cli_bad_pose(capsys, pose):
    code, out, err = run_cli(capsys, "hexapod", "kinematics", "--pose", pose)
    assert code == 1 and out == ""
    assert "Traceback" not in err and err.strip().startswith("error:") and "--pose" in err
    assert len(err.strip().splitlines()) == 1, err


def test_cli_text_and_workspace(capsys, hx):
    code, out, err = run_cli(capsys, "hexapod", "kinematics", "--pose", "0,0,0.05,0,0.05,0")
    assert code == 0, err
    assert "condition" in out and "within limits" in out
    code, out, err = run_cli(capsys, "hexapod", "workspace", "--design", "morpheus", "--json")
    assert code == 0, err
    d = json.loads(out)
    ws = hx.workspace()
    for k, v in ws.to_dict().items():
        assert d[k] == v
    code, out, err = run_cli(capsys, "hexapod", "workspace")
    assert code == 0 and "yaw" in out and "stroke" in out
