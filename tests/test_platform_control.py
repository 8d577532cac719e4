"""Motion control: load transfer, force and moment balance, equal friction use, steering."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds.design import G, load_design
from wmds.platform import (
    blend_steering_line,
    distribute_forces,
    kinematic_steering,
    quasi_static_wheel_loads,
    steering_step_time,
    wheel_frame_forces,
    wheel_velocities,
)

P = load_design("morpheus").platform
W = P.wheel_positions_m()
M, H, JZ = P.mass_kg, P.cog_height_m, P.inertia_yaw_kgm2
R, r = P.circumradius_m, P.inradius_m


def test_load_transfer_against_hand_computed_moments():
    """Accelerating along +x by a: moments about the rear side (x = -r) give
    F1 (R + r) = m g r - m a h, hence F1 = m (g r - a h) / (R + r); F2 = F3 by symmetry."""
    a = 3.0
    loads = quasi_static_wheel_loads(W, M, H, a, 0.0)
    f1 = M * (G * r - a * H) / (R + r)
    assert loads[0] == pytest.approx(f1, rel=1e-12)
    assert loads[1] == pytest.approx(loads[2], rel=1e-12)
    assert loads.sum() == pytest.approx(M * G, rel=1e-12)
    # lateral (+y): wheel 3 (at -y) gains what wheel 2 loses, moment about the x axis:
    # (F2 - F3) a/2 = -m a_y h
    ay = 2.0
    loads = quasi_static_wheel_loads(W, M, H, 0.0, ay)
    assert (loads[1] - loads[2]) * P.triangle_side_m / 2 == pytest.approx(-M * ay * H, rel=1e-12)
    assert loads[0] == pytest.approx(M * G / 3, rel=1e-12)


def test_force_balance_for_pure_translation_and_equal_friction_use():
    a = np.array([2.0, -1.5])
    d = distribute_forces(W, M, JZ, H, a[0], a[1], 0.0, peak_friction=0.8)
    assert d.forces_n.sum(axis=0) == pytest.approx(M * a, rel=1e-12)
    # no spurious yaw moment: the centre of pressure of the loads moves by -a h / g, parallel to
    # the force, so sum r_i x F_i = (sum share_i r_i) x m a = 0
    moment = np.sum(W[:, 0] * d.forces_n[:, 1] - W[:, 1] * d.forces_n[:, 0])
    assert moment == pytest.approx(0.0, abs=1e-9 * M * G)
    # every wheel uses the same friction fraction |a| / (mu g)
    assert d.friction_utilisation == pytest.approx([np.hypot(*a) / (0.8 * G)] * 3, rel=1e-12)
    assert not d.beyond_friction


def test_yaw_from_equal_tangential_forces():
    yacc = 1.2
    d = distribute_forces(W, M, JZ, H, 0.0, 0.0, yacc)
    assert d.forces_n.sum(axis=0) == pytest.approx([0.0, 0.0], abs=1e-9)
    moment = np.sum(W[:, 0] * d.forces_n[:, 1] - W[:, 1] * d.forces_n[:, 0])
    assert moment == pytest.approx(JZ * yacc, rel=1e-12)
    mags = np.hypot(d.forces_n[:, 0], d.forces_n[:, 1])
    assert mags == pytest.approx([JZ * yacc / (3 * R)] * 3, rel=1e-12)
    assert np.abs(np.sum(d.forces_n * W, axis=1)).max() < 1e-9  # perpendicular to r_i


def test_friction_limit_is_flagged():
    d = distribute_forces(W, M, JZ, H, 9.0, 0.0, peak_friction=0.8)
    assert d.beyond_friction
    batch = distribute_forces(W, M, JZ, H, np.array([1.0, 9.0]), 0.0, peak_friction=0.8)
    assert batch.beyond_friction.tolist() == [False, True] and batch.forces_n.shape == (2, 3, 2)


def test_steady_circular_driving_wheel_velocities():
    """Driving a circle of radius Rc at speed v with the platform heading tangent: yaw rate v/Rc;
    every contact point moves perpendicular to the line to the circle centre."""
    v, rc = 4.0, 12.0
    vel = wheel_velocities(W, v, 0.0, v / rc)
    centre = np.array([0.0, rc])
    for i in range(3):
        assert np.dot(vel[i], W[i] - centre) == pytest.approx(0.0, abs=1e-12)
        assert np.hypot(*vel[i]) == pytest.approx(v / rc * np.hypot(*(W[i] - centre)), rel=1e-12)


def test_kinematic_steering_never_turns_more_than_90_degrees():
    cur = np.array([0.0, 0.0, 2 * np.pi + 0.1])
    dirs = np.array([[-1.0, 0.05], [0.0, 1.0], [np.cos(0.3), np.sin(0.3)]])
    angle, sign = kinematic_steering(dirs, cur)
    assert np.all(np.abs(angle - cur) <= np.pi / 2 + 1e-12)
    assert sign[0] == -1.0  # reverse instead of turning by ~180 deg
    assert angle[0] == pytest.approx(math.atan2(0.05, -1.0) - np.pi)
    assert sign[2] == 1.0 and angle[2] == pytest.approx(2 * np.pi + 0.3)
    # rolling direction reached: heading times drive sign is parallel to the wanted direction
    heading = sign[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    unit = dirs / np.hypot(dirs[:, 0], dirs[:, 1])[:, None]
    assert heading == pytest.approx(unit, abs=1e-12)
    keep, s = kinematic_steering(np.zeros((1, 2)), np.array([0.7]))
    assert keep[0] == 0.7 and s[0] == 1.0


def test_wheel_frame_forces_rotate_into_the_wheel():
    f = np.array([[10.0, 0.0]])
    fw = wheel_frame_forces(f, np.array([np.pi / 2]))
    assert fw[0] == pytest.approx([0.0, -10.0], abs=1e-12)  # wheel points along +y: force is to its right


def test_steering_step_time():
    # acceleration-limited: t = 2 sqrt(theta / a)
    assert steering_step_time(np.pi / 2, 1e6, 628.0) == pytest.approx(2 * math.sqrt(np.pi / 2 / 628.0))
    assert steering_step_time(np.pi / 2, 1e6, 4 * (np.pi / 2) / 0.1**2) == pytest.approx(0.1)
    # rate-limited: theta / w + w / a
    assert steering_step_time(np.pi / 2, 10.0, 1000.0) == pytest.approx(np.pi / 2 / 10.0 + 10.0 / 1000.0)


def _line_deg(d):
    """Angle of a line (direction modulo 180 deg) in [0, 180)."""
    return math.degrees(math.atan2(d[1], d[0])) % 180.0


def test_blend_steering_line_limits_symmetry_and_certainty():
    """Rolling faster than v_blend: the velocity's line, certain. At rest: the force's line,
    certainty |F|/f_full. A line has no sense: reversing the velocity or the force changes
    nothing. Equal weights on lines at 0 and 60 deg give the bisector, 30 deg, by symmetry."""
    d, c = blend_steering_line([-0.3, 0.4], [50.0, 0.0], 0.1, 100.0, 400.0)
    assert _line_deg(d) == pytest.approx(_line_deg([-0.3, 0.4]), abs=1e-9) and c == 1.0
    d, c = blend_steering_line([0.0, 0.0], [30.0, -40.0], 0.1, 100.0, 400.0)
    assert _line_deg(d) == pytest.approx(_line_deg([30.0, -40.0]), abs=1e-9)
    assert c == pytest.approx(50.0 / 400.0, rel=1e-12)
    for v, f in (([0.04, 0.01], [20.0, 90.0]), ([-0.07, 0.03], [-60.0, 10.0])):
        ref, c_ref = blend_steering_line(v, f, 0.1, 100.0, 400.0)
        for sv, sf in ((-1, 1), (1, -1), (-1, -1)):
            d, c = blend_steering_line(np.multiply(sv, v), np.multiply(sf, f), 0.1, 100.0, 400.0)
            assert _line_deg(d) == pytest.approx(_line_deg(ref), abs=1e-9) and c == pytest.approx(float(c_ref))
    # |v| = 0.05 m/s: w_v = 0.5; |F| = 200 N >= f_blend: w_f = 0.5
    d, _ = blend_steering_line([0.05, 0.0], [100.0, 100.0 * math.sqrt(3.0)], 0.1, 100.0)
    assert _line_deg(d) == pytest.approx(30.0, abs=1e-9)
    assert blend_steering_line([0.0, 0.0], [0.0, 0.0], 0.1, 100.0)[0].tolist() == [0.0, 0.0]


def test_blend_steering_line_turns_continuously_through_the_perpendicular():
    """The artefact of the summed vectors (with the velocity's sense taken to agree with the
    force): when the velocity passes 90 deg from the force, the sense flips and the blended
    direction jumps by 2 atan(w_v / w_f) = 101 deg (79 deg as a line), so the wheels were
    whipped round. Averaged as axial data (doubled angles) the line turns continuously: for w_v e^(2i
    theta) + w_f the half angle changes at most at w_v / (w_v - w_f) times the velocity's
    rotation (at the perpendicular), here 0.55 / 0.10 = 5.5, i.e. < 0.56 deg per 0.1 deg step.
    The certainty there is |w_v - w_c| with w_c = (1 - w_v) min(|F|/f_full, 1)."""
    f = np.array([200.0, 0.0])  # w_f = (1 - 0.55) * 1
    steps = np.radians(np.arange(0.0, 180.0, 0.1))
    lines = []
    for th in steps:
        d, _ = blend_steering_line(0.055 * np.array([math.cos(th), math.sin(th)]), f, 0.1, 100.0)
        lines.append(math.degrees(math.atan2(d[1], d[0])))
    jumps = (np.diff(lines) + 90.0) % 180.0 - 90.0  # line angle differences, modulo 180 deg
    assert np.abs(jumps).max() < 0.56
    # the old blend for comparison: the jump this test is about
    old = []
    for th in steps:
        v = 0.055 * np.array([math.cos(th), math.sin(th)])
        u = 0.55 * v / np.hypot(*v) * (1.0 if v @ f >= 0 else -1.0)
        old.append(math.degrees(math.atan2(*(u + 0.45 * f / 200.0)[::-1])))
    assert np.abs((np.diff(old) + 90.0) % 180.0 - 90.0).max() == pytest.approx(
        180.0 - 2.0 * math.degrees(math.atan(0.55 / 0.45)), abs=0.2)
    _, c = blend_steering_line([0.0, 0.055], f, 0.1, 100.0, 800.0)
    assert c == pytest.approx(abs(0.55 - 0.45 * 200.0 / 800.0), rel=1e-9)
