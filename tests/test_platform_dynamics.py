"""Planar platform dynamics in closed loop: kernel vs reference, force and moment balance,
circular driving, load transfer, steering step, step halving, standstill, friction limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds import ParameterError
from wmds.design import G, load_design
from wmds.platform import (
    PLATFORM_CHANNELS,
    PlatformModel,
    PlatformParams,
    SteeringDrive,
    blend_steering_line,
    distribute_forces,
    kinematic_steering,
    quasi_static_wheel_loads,
    simulate_platform,
)
from wmds.platform import _kernels as K
from wmds.platform._dynamics import reference_step
from wmds.tyre import MagicFormula

D = load_design("morpheus")
PL = D.platform
M, H, JZ = PL.mass_kg, PL.cog_height_m, PL.inertia_yaw_kgm2
W = PL.wheel_positions_m()
RC, RI = PL.circumradius_m, PL.inradius_m
TYRE = MagicFormula.morpheus_solid()
TP = TYRE.as_array()
MU = D.wheel_unit.tyre.peak_friction
MODEL = PlatformModel.from_design(D, tyre=TYRE)


def _wheel(i):
    """Offset of wheel i's record in the state array."""
    return K.STATE.wheels + K.WHEEL.size * i


def _step(par, st, ref, dt=1e-3):
    """One compiled step on a copy of ``st``: (state, output row)."""
    s1, o1 = st.copy(), np.empty(K.OUT.size)
    K.platform_step(par, TP, s1, ref, dt, o1, np.empty(K.WORK.size))
    return s1, o1


def _run(t_end, a_x=0.0, a_y=0.0, dt=1e-3, design=D, **kw):
    n = int(round(t_end / dt))
    t = np.arange(1, n + 1) * dt
    ref = {"a_cmd_x_mps2": np.broadcast_to(np.asarray(a_x, float), (n,)).copy(),
           "a_cmd_y_mps2": np.broadcast_to(np.asarray(a_y, float), (n,)).copy()}
    ref.update(kw.pop("extra", {}))
    return simulate_platform(design, t, ref, **kw)


def _wheel_forces_p(res, i):
    d = res[f"delta{i}_rad"]
    fx, fy = res[f"fx{i}_n"], res[f"fy{i}_n"]
    return np.cos(d) * fx - np.sin(d) * fy, np.sin(d) * fx + np.cos(d) * fy


# --------------------------------------------------------------------------- kernel pieces
def test_layouts_are_consistent_and_the_packer_fills_every_field():
    """The kernel, the packer and the reference address the arrays only through the layouts:
    every field has its own slots, the packer sets every one (``pack`` refuses a missing field),
    and the output channels line up with the output layout."""
    for lay in (K.PAR, K.STATE, K.WHEEL, K.REF, K.OUT, K.WHEEL_OUT, K.STEER, K.DRIVE):
        slots = sorted(i for n in lay.names for i in range(lay.block(n).start, lay.block(n).stop))
        assert slots == list(range(lay.size))
    par = MODEL.parameter_array(1e-3)
    assert par.shape == (K.PAR.size,) and np.all(np.isfinite(par))
    assert par[K.PAR.mass_kg] == M and par[K.PAR.cog_height_m] == H
    assert par[K.PAR.steering + K.STEER.inertia_kgm2] == D.wheel_unit.steering.inertia_kgm2
    np.testing.assert_array_equal(par[K.PAR.block("wheel_x_m")], W[:, 0])
    assert len(set(PLATFORM_CHANNELS)) == len(PLATFORM_CHANNELS) == K.OUT.size
    assert PLATFORM_CHANNELS[K.OUT.wheels] == "fz1_n"
    assert PLATFORM_CHANNELS[K.OUT.wheels + K.WHEEL_OUT.size] == "fz2_n"
    assert PLATFORM_CHANNELS[K.OUT.wheels + K.WHEEL_OUT.size * 2 + K.WHEEL_OUT.torque_cmd_nm] == "torque_cmd3_nm"
    state = MODEL.initial_state(steering_rad=[0.1, 0.2, 0.3])
    np.testing.assert_array_equal(state["delta_rad"], [0.1, 0.2, 0.3])
    assert set(state.to_dict()) >= {"x_m", "omega_radps", "delta_kin_rad", "ref_psi_rad", "t_s", "steps"}


def test_numba_pieces_equal_numpy_motion_control():
    par = MODEL.parameter_array(1e-3)
    rng = np.random.default_rng(3)
    for ax, ay, rdd in rng.normal(0, 3, (20, 3)):
        dist = distribute_forces(W, M, JZ, H, ax, ay, rdd, peak_friction=MU)
        for i in range(3):
            fx, fy, load = K.distributed_force(par, ax, ay, rdd, i)
            assert load == pytest.approx(quasi_static_wheel_loads(W, M, H, ax, ay)[i], rel=1e-12)
            assert (fx, fy) == pytest.approx(tuple(dist.forces_n[i]), rel=1e-12, abs=1e-9)
    for d, cur in zip(rng.normal(0, 1, (50, 2)), rng.uniform(-10, 10, 50)):
        a_ref, s_ref = kinematic_steering(d, cur)
        a, s = K.nearest_heading(d[0], d[1], cur)
        assert a == pytest.approx(float(a_ref), abs=1e-12) and s == float(s_ref)
    assert K.nearest_heading(0.0, 0.0, 1.3) == (1.3, 1.0)
    f_full = M * 1.0 / 3
    for v, f in zip(rng.normal(0, 0.06, (50, 2)), rng.normal(0, 150, (50, 2))):
        d_ref, c_ref = blend_steering_line(v, f, 0.1, 100.0, f_full)
        cv = math.hypot(*v)
        dx, dy, c = K.steering_direction(v[0], v[1], cv, min(cv / 0.1, 1.0), f[0], f[1], math.hypot(*f), 100.0, f_full)
        # the same line (the kernel's vector is not normalised)
        assert abs(dx * d_ref[1] - dy * d_ref[0]) < 1e-12 * math.hypot(dx, dy) and c == pytest.approx(float(c_ref))


@pytest.mark.parametrize("v", [(3.0, -1.0, 0.3), (-2.0, 0.5, -0.4), (0.0, 0.0, 0.0), (0.02, 0.0, 0.5)])
def test_numba_step_equals_plain_python_reference(v):
    par = MODEL.parameter_array(1e-3)
    st = MODEL.initial_state(v_x_mps=v[0], v_y_mps=v[1], yaw_rate_radps=v[2], psi_rad=0.4,
                             steering_rad=[0.1, 2.0, -1.0]).writable()
    st[K.STATE.a_x_mps2] = 1.0
    for i in range(3):
        b = _wheel(i)
        st[b + K.WHEEL.u_m] = 0.001 * (i - 1)
        st[b + K.WHEEL.v_m] = -0.002
        st[b + K.WHEEL.delta_rate_radps] = 3.0 * (i - 1)
        st[b + K.WHEEL.torque_nm] = 100.0 * i
    ref = K.REF.pack(a_ff_x_mps2=1.0, a_ff_y_mps2=-0.5, v_x_mps=v[0] + 0.1, v_y_mps=v[1] + 0.1, x_m=0.01, y_m=0.02,
                     psi_rad=0.41, yaw_rate_radps=v[2] + 0.01, yaw_acc_radps2=0.1)
    for _ in range(30):
        s1, o1 = _step(par, st, ref)
        s2, o2 = reference_step(par, TP, st, ref, 1e-3)
        np.testing.assert_allclose(s1, s2, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(o1, o2, rtol=1e-9, atol=1e-9)
        st = s1


# --------------------------------------------------------------------------- balances
def test_force_balance_in_pure_translation():
    """Constant demand (1.5, 1.0) m/s^2: after the transients (torque lag 5 ms, relaxation
    ~10 ms, feedback at 2 rad/s) the platform acceleration equals the demand, the three tyre
    forces sum to m a (Newton, to round-off) and each carries its load share (equal friction
    use); no yaw."""
    a = np.array([1.5, 1.0])
    res = _run(4.0, *a)
    late = res.t_s > 2.5
    ap = np.column_stack([res["a_x_mps2"], res["a_y_mps2"]])[late]
    np.testing.assert_allclose(ap.mean(axis=0), a, rtol=5e-3)
    assert np.abs(ap - a).max() < 0.02 * np.hypot(*a)
    # (the recorded steering angle is the one after the step, the forces were applied at the one
    # before: they differ by delta_rate dt, below 1e-3 rad while the wheels settle)
    fsum = sum(np.column_stack(_wheel_forces_p(res, i)) for i in (1, 2, 3))
    np.testing.assert_allclose(fsum, M * np.column_stack([res["a_x_mps2"], res["a_y_mps2"]]), rtol=1e-3, atol=1e-6)
    loads = quasi_static_wheel_loads(W, M, H, *a)
    for i in (1, 2, 3):
        f = np.hypot(*_wheel_forces_p(res, i))[late]
        assert f.mean() == pytest.approx(M * np.hypot(*a) * loads[i - 1] / (M * G), rel=0.01)
        # the wheels roll along the demand (kinematic steering, modulo reversing)
        ang = (res[f"delta{i}_rad"][late] - math.atan2(a[1], a[0]) + math.pi / 2) % math.pi - math.pi / 2
        assert np.abs(ang).max() < 1e-3
    # aligning moments and steering reactions of the start transient leave a trace of yaw
    assert np.abs(res["yaw_rate_radps"]).max() < 1e-4
    assert res.summary["max_position_error_m"] < 0.01


def test_yaw_from_equal_tangential_forces():
    """Reference yaw with constant yaw acceleration 0.5 rad/s^2 about the centroid: the tyre
    forces are perpendicular to the wheel radii, equal, J_z psi_ddot/(3R) each (steering
    reactions and aligning moments are a few N m against J_z psi_ddot = 365 N m, hence 3 %),
    no net force; head specific force from the rotation (head 0.5 m ahead of the CoG)."""
    acc = 0.5
    dt = 1e-3
    n = 3000
    t = np.arange(1, n + 1) * dt
    design = D.model_copy(update={"cockpit": D.cockpit.model_copy(update={"head_position_m": (0.5, 0.0, 1.0)})})
    res = simulate_platform(design, t, {"a_cmd_x_mps2": np.zeros(n), "a_cmd_y_mps2": np.zeros(n),
                                        "psi_rad": 0.5 * acc * t**2})
    late = res.t_s > 1.5
    assert np.abs(res["yaw_acc_radps2"][late] - acc).max() < 0.02 * acc
    np.testing.assert_allclose(res["yaw_rate_radps"][late], acc * res.t_s[late], rtol=0.01)
    ft_expected = JZ * acc / (3 * RC)
    for i in (1, 2, 3):
        fpx, fpy = _wheel_forces_p(res, i)
        tang = np.array([-W[i - 1, 1], W[i - 1, 0]]) / RC
        ft = (fpx * tang[0] + fpy * tang[1])[late]
        fr = (fpx * tang[1] - fpy * tang[0])[late]
        assert ft.mean() == pytest.approx(ft_expected, rel=0.03)
        # radial part: the centripetal force of the rotating mass is on the CoG (origin), so none
        assert np.abs(fr).max() < 0.05 * ft_expected + 0.01 * M * (acc * 3.0) ** 2 * RC / 3
    assert np.abs(res["a_x_mps2"][late]).max() < 0.02 and np.abs(res["a_y_mps2"][late]).max() < 0.02
    r = res["yaw_rate_radps"][late]
    np.testing.assert_allclose(res["f_head_x_mps2"][late], res["a_x_mps2"][late] - r**2 * 0.5, atol=1e-9)
    np.testing.assert_allclose(res["f_head_y_mps2"][late], res["a_y_mps2"][late] + res["yaw_acc_radps2"][late] * 0.5,
                               atol=1e-9)


def test_steady_circular_driving():
    """Reference on a circle R = 20 m at v = 5 m/s, heading tangent: a_y = v^2/R = 1.25 m/s^2
    and yaw rate v/R = 0.25 rad/s in steady state. Tolerances: 2 % on a_y and 0.5 % on the yaw
    rate (the feedback has to cancel only the small transients of the start from an undeflected
    tyre); the path radius within 5 cm."""
    v, radius = 5.0, 20.0
    w = v / radius
    dt = 1e-3
    n = 6000
    t = np.arange(1, n + 1) * dt
    ref = {"a_cmd_x_mps2": np.zeros(n), "a_cmd_y_mps2": np.full(n, v * w), "psi_rad": w * t,
           "x_m": radius * np.sin(w * t), "y_m": radius * (1 - np.cos(w * t)),
           "v_x_mps": v * np.cos(w * t), "v_y_mps": v * np.sin(w * t)}
    res = simulate_platform(D, t, ref, initial={"v_x_mps": v, "yaw_rate_radps": w})
    late = res.t_s > 3.0
    assert res["a_y_mps2"][late].mean() == pytest.approx(v * w, rel=0.02)
    assert np.abs(res["a_x_mps2"][late]).mean() < 0.02 * v * w
    assert res["yaw_rate_radps"][late].mean() == pytest.approx(w, rel=0.005)
    rr = np.hypot(res["x_m"][late], res["y_m"][late] - radius)
    assert np.abs(rr - radius).max() < 0.05
    assert np.hypot(res["v_x_mps"], res["v_y_mps"])[late].mean() == pytest.approx(v, rel=0.005)


def test_slip_angle_feed_forward_reduces_the_tracking_error():
    """The enhanced controller (slip-angle feed-forward) needs less feedback on a circle."""
    v, radius = 5.0, 15.0
    w = v / radius
    n = 4000
    t = np.arange(1, n + 1) * 1e-3
    ref = {"a_cmd_x_mps2": np.zeros(n), "a_cmd_y_mps2": np.full(n, v * w), "psi_rad": w * t,
           "x_m": radius * np.sin(w * t), "y_m": radius * (1 - np.cos(w * t)),
           "v_x_mps": v * np.cos(w * t), "v_y_mps": v * np.sin(w * t)}
    ini = {"v_x_mps": v, "yaw_rate_radps": w}
    basic = simulate_platform(D, t, ref, initial=ini, params=PlatformParams(slip_ff_iterations=0))
    enh = simulate_platform(D, t, ref, initial=ini)
    assert enh.summary["max_position_error_m"] < 0.5 * basic.summary["max_position_error_m"]


def test_load_transfer_against_hand_computed_moments():
    """a_x = 3 m/s^2: moments about the rear side give F1 = m (g r - a h)/(R + r), F2 = F3;
    a_y = 2 m/s^2: moments about the x axis give (F2 - F3) a/2 = -m a_y h. The simulated loads
    come from the actual acceleration, within 1 % of the demand after the transients."""
    res = _run(3.0, 3.0, 0.0)
    late = res.t_s > 2.0
    f1 = M * (G * RI - 3.0 * H) / (RC + RI)
    assert res["fz1_n"][late].mean() == pytest.approx(f1, rel=0.005)
    assert res["fz2_n"][late].mean() == pytest.approx((M * G - f1) / 2, rel=0.005)
    np.testing.assert_allclose(res["fz1_n"] + res["fz2_n"] + res["fz3_n"], M * G, rtol=1e-12)
    res = _run(3.0, 0.0, 2.0)
    late = res.t_s > 2.0
    y2 = W[1, 1]
    dfz = (res["fz2_n"] - res["fz3_n"])[late].mean()
    assert dfz * y2 == pytest.approx(-M * 2.0 * H, rel=0.01)
    # the same numbers as the motion-control function at the actual acceleration
    ax, ay = res["a_x_mps2"][late][-1], res["a_y_mps2"][late][-1]
    np.testing.assert_allclose([res[f"fz{i}_n"][late][-1] for i in (1, 2, 3)],
                               quasi_static_wheel_loads(W, M, H, ax, ay), rtol=0.002)


# --------------------------------------------------------------------------- wheel units
@pytest.mark.parametrize("dt", [1e-3, 5e-4])
def test_steering_step_takes_the_design_time(dt):
    """A 90 deg step (wheel unit alone, at rest) settles within 2 % in 0.8 ... 1.0 of the
    design's step_90deg_time_s (MORPHEUS: 90 deg in under 0.1 s), overshoot below 1 %, and the
    torque limit stays below the steering motor's 240 N m x ratio 5."""
    drive = SteeringDrive.from_design(D)
    t90 = D.wheel_unit.steering.step_90deg_time_s
    n = int(0.4 / dt)
    y = drive.simulate(np.arange(1, n + 1) * dt, {"delta_ref_rad": np.full(n, math.pi / 2)})["delta_rad"]
    bad = np.nonzero(np.abs(y - math.pi / 2) > 0.02 * math.pi / 2)[0]
    settle = (bad[-1] + 1) * dt
    assert 0.8 * t90 <= settle <= t90
    assert y.max() < 1.01 * math.pi / 2
    assert drive.torque_max_nm < 240.0 * 5.0


def test_steering_in_the_loop_turns_wheels_in_place_at_standstill():
    """At rest with the wheels 90 deg off the wanted force (bore torque acting): no NaN, the
    wheels reach their new heading within the step time plus a margin, the platform hardly moves
    while turning, and then follows the demand without growing oscillation."""
    n = 2000
    t = np.arange(1, n + 1) * 1e-3
    a = np.where(t > 0.2, 0.5, 0.0)
    res = simulate_platform(D, t, {"a_cmd_x_mps2": np.zeros(n), "a_cmd_y_mps2": a},
                            initial_steering_rad=[0.0, 0.0, 0.0])
    arr = np.column_stack([res[c] for c in PLATFORM_CHANNELS])
    assert np.all(np.isfinite(arr))
    # while a wheel turns its drive pushes along its current heading: a few mm/s across
    assert np.abs(res["v_x_mps"]).max() < 0.02
    for i in (1, 2, 3):
        d = res[f"delta{i}_rad"]
        k = np.searchsorted(res.t_s, 0.2 + 1.5 * D.wheel_unit.steering.step_90deg_time_s)
        # the target itself moves a little once the platform rolls (velocity blend)
        assert abs(d[k] - res[f"delta_ref{i}_rad"][k]) < 0.03
        late = res.t_s > 1.0
        # along the demand (y) within the direction error of the velocity, v_x/v_y < 0.03
        assert abs(abs(d[late]) - math.pi / 2).max() < 0.04
    assert res["a_y_mps2"][res.t_s > 1.5].mean() == pytest.approx(0.5, rel=0.02)
    # decaying, not growing: the last 0.3 s vary less than the 0.3 s after the turn
    def spread(x, t0):
        m = (res.t_s > t0) & (res.t_s < t0 + 0.3)
        return np.ptp(x[m])
    for i in (1, 2, 3):
        assert spread(res[f"fy{i}_n"], 1.7) <= spread(res[f"fy{i}_n"], 0.4) + 1.0


def test_rest_stays_at_rest():
    res = _run(1.0)
    for c in ("x_m", "y_m", "psi_rad", "v_x_mps", "omega1_radps", "fx2_n", "fy3_n", "delta1_rad"):
        assert np.abs(res[c]).max() < 1e-9


def test_yawing_on_the_spot_through_standstill_is_bounded():
    """Yaw rate reversing (wheels' contact points pass through standstill): finite, bounded,
    tracking within 0.01 rad of the 0.6 rad swing (feed-forward of the reference yaw acceleration,
    which starts with a step of 3 rad/s^2)."""
    n = 4000
    t = np.arange(1, n + 1) * 1e-3
    psi = 0.3 * (1 - np.cos(2 * math.pi * 0.5 * t))
    res = simulate_platform(D, t, {"a_cmd_x_mps2": np.zeros(n), "a_cmd_y_mps2": np.zeros(n), "psi_rad": psi})
    arr = np.column_stack([res[c] for c in PLATFORM_CHANNELS])
    assert np.all(np.isfinite(arr))
    assert np.abs(res["psi_rad"] - psi).max() < 0.01
    assert max(res[f"mu_use{i}"].max() for i in (1, 2, 3)) < 1.0


def test_creeping_rotating_small_demand_does_not_whip_the_wheels():
    """Issue-5 follow-up (the standstill steering artefact of the urban parcours): creeping at
    0.05 m/s along x while a 0.1 m/s^2 demand (the size of washout residue, below the 0.17 m/s^2
    perception threshold) rotates at 0.5 rad/s, starting along +y. The reference velocity is
    v = (0.05 + 0.2 (cos wt - 1), 0.2 sin wt) m/s, a circle that comes no nearer to zero than
    0.05 m/s, so the velocity's line turns at most at |a|/|v| = 2 rad/s and the force's line at
    0.5 rad/s: no wheel needs to turn faster than 2 rad/s (bound 4 rad/s: twice that, for the
    steering loop catching up with the blend of the two lines). Before the fix the velocity's
    sense flipped against the force and the wheels turned at 20 rad/s, with |a| up to 0.9 m/s^2
    (error r.m.s. 0.08 m/s^2) and 33 kW of steering power. Bounds: acceleration error r.m.s. below 30 % of the demand,
    99 % of |a| below twice the demand (the lightly damped lateral tread mode rings while the
    wheels turn), steering power below 5 kW (turning at <= 4 rad/s against the bore torque,
    <= 93 N m, and accelerating J_s = 1.5 kg m^2 to 4 rad/s in 20 ms: < 1.6 kW per unit)."""
    n = 10000
    t = np.arange(1, n + 1) * 1e-3
    amp, w = 0.1, 0.5
    ax, ay = -amp * np.sin(w * t), amp * np.cos(w * t)
    res = simulate_platform(D, t, {"a_cmd_x_mps2": ax, "a_cmd_y_mps2": ay}, initial={"v_x_mps": 0.05})
    rate = max(np.abs(res[f"delta_rate{i}_radps"]).max() for i in (1, 2, 3))
    assert rate < 4.0
    a = np.hypot(res["a_x_mps2"], res["a_y_mps2"])
    err = np.hypot(res["a_x_mps2"] - ax, res["a_y_mps2"] - ay)
    assert np.sqrt(np.mean(err**2)) < 0.3 * amp
    assert np.quantile(a, 0.99) < 2.0 * amp
    p_steer = sum(np.maximum(res[f"steer_torque{i}_nm"] * res[f"delta_rate{i}_radps"], 0.0) for i in (1, 2, 3))
    assert p_steer.max() < 5000.0
    assert np.hypot(res["v_x_mps"], res["v_y_mps"]).min() > 0.03  # it did creep past, not stop


@pytest.mark.parametrize("misalignment_deg", [60.0, 90.0])
def test_real_steps_at_standstill_re_orient_as_fast_as_without_the_rate_limit(misalignment_deg):
    """The latency campaign's worst case: a lateral step at standstill with misaligned wheels.
    From 1 m/s^2 on the steering-target limit must not slow the re-orientation: the 50 % time of
    the head's specific force equals that of the model with the limit off (0) within one step,
    and the wheels turn as fast (1 %)."""
    n = 500
    t = np.arange(1, n + 1) * 1e-3
    ref = {"a_cmd_x_mps2": np.zeros(n), "a_cmd_y_mps2": np.where(t > 0.05, 1.0, 0.0)}
    out = []
    for params in (PlatformParams(), PlatformParams(steer_full_rate_accel_mps2=0.0)):
        r = simulate_platform(D, t, ref, params=params, initial_steering_rad=math.radians(90.0 - misalignment_deg))
        t50 = t[np.nonzero((t > 0.05) & (r["f_head_y_mps2"] >= 0.5))[0][0]]
        out.append((t50, max(np.abs(r[f"delta_rate{i}_radps"]).max() for i in (1, 2, 3))))
    assert abs(out[0][0] - out[1][0]) <= 1e-3 + 1e-12
    assert out[0][1] == pytest.approx(out[1][1], rel=0.01)


# --------------------------------------------------------------------------- numerics
def test_step_halving():
    """1 ms vs 0.5 ms on a manoeuvre with acceleration from rest, yaw, a lateral step and
    washout (1.6 m travelled, 0.4 rad yaw, wheels re-orienting at low speed): positions agree
    within 2 mm and yaw within 0.5 mrad (0.1 % of the travel), tyre forces within 1 % of their
    peak in r.m.s. and 5 % at any instant (the sharp-edged steering-torque saturation and the
    lateral step); halving the step again halves the difference at least roughly (first-order
    method), so it is discretisation error, not instability."""
    t_end = 3.0

    def run(dt):
        n = int(round(t_end / dt))
        t = np.arange(1, n + 1) * dt
        ref = {"a_cmd_x_mps2": 2.0 * np.sin(2 * math.pi * 0.5 * t), "a_cmd_y_mps2": np.where(t > 1.0, 1.0, 0.0),
               "a_washout_x_mps2": np.full(n, 0.05), "psi_rad": 0.2 * (1 - np.cos(2 * math.pi * 0.3 * t))}
        return simulate_platform(D, t, ref)

    r1, r2, r4 = run(1e-3), run(5e-4), run(2.5e-4)

    def diff(a, b, name, k):
        return np.abs(a[name] - b[name][k - 1::k])

    for name, tol in (("x_m", 2e-3), ("y_m", 2e-3), ("psi_rad", 5e-4)):
        assert diff(r1, r2, name, 2).max() < tol
        assert diff(r2, r4, name, 2).max() < 0.75 * diff(r1, r2, name, 2).max()
    for i in (1, 2, 3):
        for f in (f"fx{i}_n", f"fy{i}_n"):
            peak = np.abs(r1[f]).max()
            d12 = np.sqrt(np.mean(diff(r1, r2, f, 2) ** 2))
            d24 = np.sqrt(np.mean(diff(r2, r4, f, 2) ** 2))
            assert d12 < 0.01 * peak
            assert diff(r1, r2, f, 2).max() < 0.05 * peak
            assert d24 < 0.75 * d12 + 1e-3 * peak


# --------------------------------------------------------------------------- limits
def test_friction_limit_saturates_and_is_reported():
    """A demand of 1.2 mu g along x: the distribution flags it, every tyre stays on its friction
    circle (|F| <= mu F_z), the platform cannot accelerate beyond mu g."""
    res = _run(1.5, 1.2 * MU * G, 0.0)
    assert res["beyond_friction"].all()
    assert res.summary["beyond_friction_steps"] == res.t_s.size
    for i in (1, 2, 3):
        assert res[f"mu_use{i}"].max() <= 1.0 + 1e-9
        # at the start (before the feedback adds to the unreachable demand)
        assert res[f"mu_dem{i}"][0] == pytest.approx(1.2, rel=0.01)
    assert res["a_x_mps2"].max() <= MU * G * (1 + 1e-9)
    assert np.all(np.isfinite(res["omega1_radps"]))


def test_lift_off_is_reported():
    """With a high-friction tyre (mu = 2) a demand of 1.2 times the tipping acceleration
    g r/h = 13.6 m/s^2 along +x (perpendicular to the rear side) unloads wheel 1: reported, and
    the run stays finite."""
    tyre = TYRE.replace(PDX1=2.0, PDY1=2.0)
    a_tip = PL.tipping_acceleration_mps2()
    res = _run(0.5, 1.2 * a_tip, 0.0, tyre=tyre)
    assert res["lift_off"].any() and res.summary["lift_off_steps"] > 0
    assert res["fz1_n"].min() <= 0.0
    assert np.all(np.isfinite(res["x_m"]))


def test_twin_wheels_of_the_full_scale_concept():
    """Full-scale concept (twin wheels per unit, 2.6 t, tyre friction 1.0): a 3 m/s^2 demand is
    followed, the twin tyres share the unit's load (friction use a/(mu g) as for a single tyre),
    and the numba step still equals the reference."""
    fs = load_design("full-scale")
    res = _run(3.0, 3.0, 0.0, design=fs)
    late = res.t_s > 2.0
    assert res["a_x_mps2"][late].mean() == pytest.approx(3.0, rel=0.01)
    mu = fs.wheel_unit.tyre.peak_friction  # the design's default tyre has the design's friction (1.0)
    for i in (1, 2, 3):
        # rolling resistance adds about 0.015 g / (mu g) = 2 % of utilisation on top
        assert res[f"mu_use{i}"][late].mean() == pytest.approx(3.0 / (mu * G), rel=0.04)
    model = PlatformModel.from_design(fs, tyre=TYRE)
    par = model.parameter_array(1e-3)
    st = model.initial_state(v_x_mps=2.0, steering_rad=[0.1, 0.2, 0.3]).writable()
    ref = K.REF.pack(a_ff_x_mps2=1.0, a_ff_y_mps2=0.5, v_x_mps=2.1, v_y_mps=0.1, x_m=0.0, y_m=0.0, psi_rad=0.0,
                     yaw_rate_radps=0.05, yaw_acc_radps2=0.0)
    for _ in range(10):
        s1, o1 = _step(par, st, ref)
        s2, o2 = reference_step(par, TP, st, ref, 1e-3)
        np.testing.assert_allclose(o1, o2, rtol=1e-9, atol=1e-9)
        st = s1


def test_unknown_initial_key_and_bad_reference_raise():
    from wmds import WmdsError

    t = np.arange(1, 11) * 1e-3
    with pytest.raises(WmdsError, match="initial"):
        simulate_platform(D, t, {"a_cmd_x_mps2": np.zeros(10), "a_cmd_y_mps2": np.zeros(10)}, initial={"vx": 1.0})
    with pytest.raises(WmdsError, match="a_cmd"):
        simulate_platform(D, t, {"a_cmd_x_mps2": np.zeros(10)})
    with pytest.raises(WmdsError, match="shape"):
        simulate_platform(D, t, {"a_cmd_x_mps2": np.zeros(9), "a_cmd_y_mps2": np.zeros(10)})


def test_runs_an_mca_result_directly():
    from wmds.cueing import ideal_mca

    n = 3000
    t = np.arange(n) * 1e-3
    mca = ideal_mca(t, np.where(t > 0.5, 2.0, 0.0), np.zeros(n), np.where(t > 1.0, 0.2, 0.0))
    res = simulate_platform(D, t, mca)
    assert res.summary["max_position_error_m"] < 0.05
    np.testing.assert_allclose(res["psi_rad"][-1], mca["psi_rad"][-1], atol=0.01)
    df = res.to_frame()
    assert list(df.columns[:3]) == ["t_s", "x_m", "y_m"]


def test_chunked_run_equals_one_pass():
    """The state lives apart from the model: running the record in chunks, resuming from the
    returned state, gives exactly the one-pass result (a chunk of one step included), also when
    only every 10th step is recorded; the reference's differences and integrals continue too."""
    n = 1500
    t = np.arange(1, n + 1) * 1e-3
    ref = {"a_cmd_x_mps2": np.full(n, 1.0), "a_cmd_y_mps2": np.sin(t), "psi_rad": 0.1 * t**2}
    for every in (1, 10):
        start = MODEL.initial_state(steering_rad=0.3)
        whole = MODEL.simulate(t, ref, start, record_every=every)
        state, parts, tt = start, [], []
        for a, b in ((0, 700), (700, 701), (701, 1023), (1023, n)):
            part = MODEL.simulate(t[a:b], {k: v[a:b] for k, v in ref.items()}, state, record_every=every)
            parts.append(np.column_stack([part[c] for c in PLATFORM_CHANNELS]))
            tt.append(part.t_s)
            state = part.state
        np.testing.assert_array_equal(np.vstack(parts), np.column_stack([whole[c] for c in PLATFORM_CHANNELS]))
        np.testing.assert_array_equal(np.concatenate(tt), whole.t_s)
        np.testing.assert_array_equal(state.values, whole.state.values)
    full = MODEL.simulate(t, ref, MODEL.initial_state(steering_rad=0.3))
    dec = MODEL.simulate(t, ref, MODEL.initial_state(steering_rad=0.3), record_every=10)
    np.testing.assert_array_equal(dec["x_m"], full["x_m"][9::10])
    # a chunk that does not continue the state is refused
    with pytest.raises(ParameterError, match="one step"):
        MODEL.simulate(t[5:10], {k: v[5:10] for k, v in ref.items()}, whole.state)


def test_params_are_validated():
    from wmds import WmdsError

    with pytest.raises(WmdsError, match="k_v_1ps"):
        PlatformParams(k_v_1ps=-1.0)
    with pytest.raises(WmdsError, match="steer_reference_weight"):
        PlatformParams(steer_reference_weight=1.5)
    with pytest.raises(WmdsError, match="record_every"):
        _run(0.01, record_every=0)


def test_drive_torque_lag_and_power_envelope():
    """Torque lag: after a step in the commanded wheel torque the actual torque reaches
    1 - 1/e of it after tau = 5 ms (first-order lag; the command itself moves by < 1 % in that
    time). Power envelope: with the peak power cut to 5 kW at 5 m/s, |T omega| <= P on every
    command and the platform accelerates at only (3 P/v - m (k0 + k1 v))/(m + 3 J_w/R_e^2)
    = 1.8 m/s^2 (drive power less driving resistance, into body and wheel inertia) instead of
    the demanded 3; 3 % for the longitudinal slip (the wheel turns 1-2 % faster than it rolls,
    so T omega exceeds F v by that much)."""
    tau = D.wheel_unit.drive.torque_lag_s
    res = _run(0.05, 1.0, 0.0)
    k = int(round(tau / 1e-3))
    cmd = res["torque_cmd1_nm"][0]
    assert res["torque1_nm"][0] == 0.0
    assert res["torque1_nm"][k] == pytest.approx(cmd * (1 - math.exp(-1.0)), rel=0.02)
    p = 5000.0
    drive = D.wheel_unit.drive.model_copy(update={"motor_peak_power_w": p})
    design = D.model_copy(update={"wheel_unit": D.wheel_unit.model_copy(update={"drive": drive})})
    v = 5.0
    res = _run(0.5, 3.0, 0.0, design=design, initial={"v_x_mps": v})
    for i in (1, 2, 3):
        assert np.all(np.abs(res[f"torque_cmd{i}_nm"][1:] * res[f"omega{i}_radps"][:-1]) <= p * (1 + 1e-9))
    late = (res.t_s > 0.1) & (res.t_s < 0.2)
    speed = np.hypot(res["v_x_mps"], res["v_y_mps"])[late]
    re = float(np.mean(TYRE.forces(fz=M * G / 3, kappa=0.0, alpha=0.0, gamma=0.0, vx=v).Re))
    pt = D.powertrain
    f_r = M * (pt.resistance_k0_mps2 + pt.resistance_k1_per_s * speed)  # driving resistance
    jw = 0.0421 * D.wheel_unit.drive.gear_ratio ** 2 + 0.15  # the design's default J_w (EMRAX rotor + wheel side)
    expected = (3 * p / speed - f_r) / (M + 3 * jw / re**2)
    np.testing.assert_allclose(res["a_x_mps2"][late], expected, rtol=0.03)
    assert res["a_x_mps2"][late].max() < 0.7 * 3.0


def test_coasting_and_resistance_in_kernel_equal_reference():
    """The driving-resistance torque (powertrain k0, k1) and the coast flag (drives off) are the
    same in the numba step and the plain-Python reference, also for a wheel spinning backwards."""
    design = D.model_copy(update={"powertrain": D.powertrain.model_copy(
        update={"resistance_k0_mps2": 0.3, "resistance_k1_per_s": 0.05})})
    for params in (PlatformParams(), PlatformParams(coast=True)):
        model = PlatformModel.from_design(design, tyre=TYRE, params=params)
        par = model.parameter_array(1e-3)
        st = model.initial_state(v_x_mps=2.0, v_y_mps=0.3, yaw_rate_radps=0.1, steering_rad=[0.0, 3.0, 0.2]).writable()
        ref = K.REF.pack(a_ff_x_mps2=0.5, a_ff_y_mps2=0.2, v_x_mps=2.1, v_y_mps=0.3, x_m=0.0, y_m=0.0, psi_rad=0.0,
                         yaw_rate_radps=0.1, yaw_acc_radps2=0.0)
        for _ in range(30):
            s1, o1 = _step(par, st, ref)
            s2, o2 = reference_step(par, TP, st, ref, 1e-3)
            np.testing.assert_allclose(s1, s2, rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(o1, o2, rtol=1e-9, atol=1e-9)
            st = s1
        wo = K.OUT.wheels + K.WHEEL_OUT.size * np.arange(3)
        if params.coast:
            assert all(o1[wo + K.WHEEL_OUT.torque_cmd_nm] == 0.0)
        assert o1[wo[1] + K.WHEEL_OUT.resist_nm] > 0.0  # wheel 2 rolls backwards: resistance torque positive
