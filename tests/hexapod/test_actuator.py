"""The electric linear actuator of the hexapod (wmds.hexapod._actuator, _act_kernels).

Analytic references: the closed speed loop of the symmetric optimum,
D(s) = 1 + a^2 T s + a^3 T^2 s^2 + a^3 T^3 s^3 = (1 + a T s)(1 + (a^2 - a) T s + a^2 T^2 s^2),
has the poles p1 = -1/(aT) and p2,3 = (-(a - 1) +- j sqrt(4 - (a - 1)^2)) / (2 a T) (1 < a < 3),
so its step response is y(t) = 1 + sum_k N(p_k) / (p_k D'(p_k)) e^(p_k t) (partial fractions,
N = 1 with the set-point filter, N = 1 + a^2 T s without), and its impulse response (the
acceleration after a unit velocity step) is sum_k N(p_k) / D'(p_k) e^(p_k t).
"""

from __future__ import annotations

import json
import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from wmds._errors import ParameterError
from wmds.design import load_design
from wmds.hexapod import (
    ActuatorBank,
    ActuatorParams,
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
from wmds.hexapod._act_kernels import LEG, actuator_step


@pytest.fixture(scope="module")
def params() -> ActuatorParams:
    return ActuatorParams.from_design(load_design("morpheus"))


# ----------------------------------------------------------------------------- analytic speed loop
def _so_poles(T: float, a: float) -> np.ndarray:
    w = math.sqrt(4.0 - (a - 1.0) ** 2)
    return np.array([-1.0 / (a * T), (-(a - 1.0) + 1j * w) / (2 * a * T), (-(a - 1.0) - 1j * w) / (2 * a * T)])


def _so_coeffs(T: float, a: float, filtered: bool) -> tuple[np.ndarray, np.ndarray]:
    """Partial-fraction coefficients (c_k of the step response, r_k of the impulse response)."""
    p = _so_poles(T, a)

    def N(s):
        return 1.0 if filtered else 1.0 + a * a * T * s

    def Q(s):
        return 1.0 + (a * a - a) * T * s + a * a * T * T * s * s

    def dQ(s):
        return (a * a - a) * T + 2.0 * a * a * T * T * s

    d_prime = np.array([a * T * Q(p[0]), (1 + a * T * p[1]) * dQ(p[1]), (1 + a * T * p[2]) * dQ(p[2])])
    r = np.array([N(pk) for pk in p]) / d_prime
    return r / p, r


def so_step(t, T, a, filtered=True):
    c, _ = _so_coeffs(T, a, filtered)
    p = _so_poles(T, a)
    return 1.0 + np.real(np.exp(np.multiply.outer(t, p)) @ c)


def so_impulse(t, T, a, filtered=True):
    _, r = _so_coeffs(T, a, filtered)
    p = _so_poles(T, a)
    return np.real(np.exp(np.multiply.outer(t, p)) @ r)


def so_overshoot(T, a, filtered=True):
    """Overshoot from the analytic response: the peak is the first zero of the impulse response."""
    t = np.linspace(1e-9, 40 * a * T, 20001)
    h = so_impulse(t, T, a, filtered)
    k = int(np.argmax((h[:-1] > 0) & (h[1:] <= 0)))
    tp = brentq(lambda tt: float(so_impulse(np.array([tt]), T, a, filtered)[0]), t[k], t[k + 1], xtol=1e-15)
    return float(so_step(np.array([tp]), T, a, filtered)[0]) - 1.0


@pytest.mark.parametrize("a", [2.0, 2.5])
@pytest.mark.parametrize("filtered", [True, False])
def test_speed_loop_step_matches_analytic(params, a, filtered):
    T = params.T_s
    p = ActuatorParams(T_s=T, factor_a=a, position_gain_per_s=10.0)
    t = np.linspace(0.0, 0.02, 2001)
    ref = so_step(t, T, a, filtered)
    resp = control.step_response(speed_loop_tf(p, setpoint_filter=filtered), T=t)
    assert np.max(np.abs(resp.outputs - ref)) < 1e-9
    # the overshoot of the analytic response, and python-control's sampled maximum
    os_ = so_overshoot(T, a, filtered)
    fine = control.step_response(speed_loop_tf(p, setpoint_filter=filtered), T=np.linspace(0, 0.02, 200001))
    assert abs((fine.outputs.max() - 1.0) - os_) < 1e-7


def test_setpoint_filter_overshoot(params):
    """a = 2: the filter cuts the overshoot from ~43 % to ~8 % (values from the analytic response)."""
    T = params.T_s
    with_f, without = so_overshoot(T, 2.0, True), so_overshoot(T, 2.0, False)
    assert 0.0 < with_f < without / 4
    rep = actuator_report(params)
    assert rep.speed_loop_overshoot == pytest.approx(with_f, abs=1e-7)
    assert rep.speed_loop_overshoot_unfiltered == pytest.approx(without, abs=1e-7)
    # the overshoot does not depend on T (time scaling): same at 2 T
    assert so_overshoot(2 * T, 2.0, True) == pytest.approx(with_f, abs=1e-9)


def test_speed_loop_kernel_matches_analytic(params):
    """The exact discretisation in the kernel: a held unit velocity set value (position loop
    neutralised: K_x = 1e-9, x_cmd = 1e9) gives the analytic step and impulse responses."""
    T, a = params.T_s, params.factor_a
    dt = 1e-4
    ad, bd = speed_loop_discretisation(params, dt)
    st = np.zeros((6, LEG.size))
    st[:, LEG.v_set_mps] = 1.0
    x_cmd = np.full(6, 1e9)
    inf = np.full(6, np.inf)
    acc = np.empty(6)
    n = 300
    v, acc_inst, x = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        actuator_step(x_cmd, st, ad, bd, 1e-9, np.inf, np.inf, -inf, inf, 1, dt, acc)
        v[k], acc_inst[k], x[k] = st[0, LEG.v_mps], st[0, LEG.a_mps2], st[0, LEG.x_m]
    t = dt * np.arange(1, n + 1)
    assert np.max(np.abs(v - so_step(t, T, a))) < 1e-8
    h = so_impulse(t, T, a)
    assert np.max(np.abs(acc_inst - h)) < 1e-8 * np.max(np.abs(h))
    # x integrates v: x(t) = t - b1 + ... -> compare with the integral of the analytic step response
    c, _ = _so_coeffs(T, a, True)
    p = _so_poles(T, a)
    x_ref = t + np.real((np.exp(np.multiply.outer(t, p)) - 1.0) @ (c / p))
    assert np.max(np.abs(x - x_ref)) < 1e-10


# ----------------------------------------------------------------------------- loops from blocks
def _freq(g, f):
    return np.array([complex(g(1j * 2 * math.pi * fk)) for fk in f])


def test_current_loop_magnitude_optimum_from_blocks(params):
    s = control.tf("s")
    p = params
    pi = p.current_kp_v_per_a * (1 + s * p.current_ti_s) / (s * p.current_ti_s)
    motor = (1 / p.resistance_ohm) / (1 + s * p.inductance_h / p.resistance_ohm)
    lump = 1 / (1 + s * p.sigma_time_constant_s)
    conv, sens = 1 / (1 + s * p.converter_lag_s), 1 / (1 + s * p.sensor_lag_s)
    f = np.logspace(-1, math.log10(5000.0), 200)
    mo = _freq(current_loop_tf(p), f)
    ts = p.sigma_time_constant_s
    assert np.allclose(mo, 1 / (1 + 2 * ts * 2j * np.pi * f + 2 * ts ** 2 * (2j * np.pi * f) ** 2), rtol=1e-12)
    # one lag of T_sigma: the MO closed loop exactly
    exact = _freq(control.feedback(pi * lump * motor, 1), f)
    assert np.max(np.abs(exact - mo)) < 1e-12
    # converter and sensor lags in series (sum T_sigma): the same up to 100 Hz within 0.2 %
    two = _freq(control.feedback(pi * conv * sens * motor, 1), f)
    band = f <= 100.0
    assert np.max(np.abs(two - mo)[band]) < 2e-3
    # and the first-order equivalent 1/(1 + T s), T = 2 T_sigma, within 4 % up to 100 Hz
    first = _freq(current_loop_tf(p, approximate=True), f)
    assert np.max(np.abs(first - mo)[band]) < 0.04


def test_speed_loop_symmetric_optimum_from_blocks(params):
    s = control.tf("s")
    p = params
    pi = p.speed_kp_a_s_per_m * (1 + s * p.speed_tn_s) / (s * p.speed_tn_s)
    plant = current_loop_tf(p, approximate=True) * p.force_constant_n_per_a / (p.moved_mass_kg * s)
    closed = control.feedback(pi * plant, 1)
    f = np.logspace(-1, 4, 200)
    ref = _freq(speed_loop_tf(p, setpoint_filter=False), f)
    assert np.allclose(_freq(closed, f), ref, rtol=1e-9, atol=1e-12)
    filt = closed / (1 + s * p.speed_tn_s)
    assert np.allclose(_freq(filt, f), _freq(speed_loop_tf(p), f), rtol=1e-9, atol=1e-12)
    # the position loop closed around it is G_act
    gact = control.feedback(p.position_gain_per_s * speed_loop_tf(p) / s, 1)
    assert np.allclose(_freq(gact, f), _freq(actuator_tf(p), f), rtol=1e-9, atol=1e-12)


def test_misread_time_constant_would_fail(params):
    """T from the design is 1/(2 f_cl), ~0.45 ms (spec); the speed loop's -3 dB frequency
    solves |D(j w)|^2 = 2, a cubic in w^2 with the spec's T: a factor 2 in T moves it by 2."""
    d = load_design("morpheus")
    assert params.T_s == pytest.approx(1.0 / (2.0 * d.hexapod.current_loop_hz), rel=1e-15)
    assert params.T_s == pytest.approx(0.45e-3, rel=0.02)
    T, a = 0.45e-3, 2.0
    b1, b2, b3 = a * a * T, a ** 3 * T * T, a ** 3 * T ** 3
    u = np.roots([b3 * b3, b2 * b2 - 2 * b1 * b3, b1 * b1 - 2 * b2, -1.0])
    w = math.sqrt(min(r.real for r in u if abs(r.imag) < 1e-9 * abs(r) and r.real > 0))
    rep = actuator_report(params)
    assert rep.speed_loop_bandwidth_hz == pytest.approx(w / (2 * math.pi), rel=0.02)
    assert rep.current_loop_time_constant_s == pytest.approx(T, rel=0.02)


# ----------------------------------------------------------------------------- position loop
def _rise_overshoot(t, y):
    def cross(level):
        k = int(np.argmax(y >= level))
        return t[k - 1] + (level - y[k - 1]) * (t[k] - t[k - 1]) / (y[k] - y[k - 1])

    return cross(0.9) - cross(0.1), float(y.max() - 1.0)


def test_calibrated_rise_time_without_overshoot(params):
    assert params.position_gain_per_s == pytest.approx(97.64, abs=0.01)
    t = np.arange(0.0, 0.15, 2e-6)
    y = control.step_response(actuator_tf(params), T=t).outputs
    rise, os_ = _rise_overshoot(t, y)
    assert rise == pytest.approx(0.018, abs=1e-7)
    assert os_ < 1e-3
    rep = actuator_report(params)
    assert rep.rise_time_s == pytest.approx(0.018, abs=1e-9)
    assert rep.overshoot < 1e-3
    assert rep.pade_order == params.pade_order == 8


def test_calibration_other_values_and_errors():
    T = 0.45e-3
    kx = calibrate_position_gain(T, 2.5, 0.03)
    t = np.arange(0.0, 0.25, 5e-6)
    p = ActuatorParams(T_s=T, factor_a=2.5, position_gain_per_s=kx)
    rise, os_ = _rise_overshoot(t, control.step_response(actuator_tf(p), T=t).outputs)
    assert rise == pytest.approx(0.03, abs=2e-7) and os_ < 1e-3
    assert position_step_metrics(T, 2.5, kx)[0] == pytest.approx(0.03, rel=1e-9)
    with pytest.raises(ParameterError, match="fastest rise without overshoot"):
        calibrate_position_gain(T, 2.0, 0.004)       # needs ~3 % overshoot
    with pytest.raises(ParameterError, match="out of reach"):
        calibrate_position_gain(T, 2.0, 0.001)
    with pytest.raises(ParameterError, match="a > 1"):
        calibrate_position_gain(T, 1.0, 0.02)
    with pytest.raises(ParameterError, match="rise_time_s"):
        calibrate_position_gain(T, 2.0, -1.0)


def test_bandwidth_and_delay(params):
    rep = actuator_report(params)
    g = actuator_tf(params)
    w = 2 * math.pi * rep.bandwidth_hz
    assert abs(complex(g(1j * w))) == pytest.approx(1 / math.sqrt(2), rel=1e-9)
    assert 15.0 < rep.bandwidth_hz < 25.0
    # low-frequency delay of K_x / (s D + K_x) ~ 1 / K_x + (higher order)
    assert rep.phase_delay_at_1hz_s == pytest.approx(1.0 / params.position_gain_per_s, rel=0.02)
    assert rep.total_delay_at_1hz_s == pytest.approx(rep.phase_delay_at_1hz_s + 0.02 + 0.001, rel=1e-12)


# ----------------------------------------------------------------------------- dead time
def test_pade_phase_within_tolerance():
    """Documented: the chosen order keeps |phase + w tau| <= 1 deg over 0 < f <= 80 Hz."""
    tau = 0.02
    n = pade_order_for(tau)
    assert n == 8
    f = np.linspace(0.01, 80.0, 8000)
    w = 2 * math.pi * f
    resp = _freq(dead_time_tf(tau, n), f)
    assert np.allclose(np.abs(resp), 1.0, atol=1e-9)
    err = np.degrees(np.unwrap(np.angle(resp)) + w * tau)
    assert np.max(np.abs(err)) <= 1.0
    assert np.max(np.abs(err)) == pytest.approx(pade_phase_error_deg(tau, n), abs=1e-3)
    err7 = np.degrees(np.unwrap(np.angle(_freq(dead_time_tf(tau, 7), f))) + w * tau)
    assert np.max(np.abs(err7)) > 1.0
    # longer dead times need higher orders, still within the tolerance
    n60 = pade_order_for(0.06)
    assert n60 > n and pade_phase_error_deg(0.06, n60) <= 1.0
    with pytest.raises(ParameterError, match="no Padé order"):
        pade_order_for(0.5)
    assert complex(dead_time_tf(tau, 0)(1j)) == 1.0 and complex(dead_time_tf(0.0, 5)(1j)) == 1.0
    with pytest.raises(ParameterError, match="order"):
        dead_time_tf(tau, 99)


def test_actuator_tf_with_dead_time(params):
    g = actuator_tf(params, with_dead_time=True)
    f = np.array([1.0, 10.0])
    ratio = _freq(g, f) / _freq(actuator_tf(params), f)
    assert np.allclose(np.angle(ratio), -2 * np.pi * f * params.dead_time_s, atol=1e-6)


# ----------------------------------------------------------------------------- kernel
def reference_step(x_cmd, state, ad, bd, kx, v_max, a_max, x_min, x_max, n_sub, dt_sub):
    """Plain numpy version of the kernel step (returns the new state and the accelerations)."""
    st = state.copy()
    acc = np.empty(st.shape[0])
    for i in range(st.shape[0]):
        s = st[i, :4].copy()
        vs = st[i, LEG.v_set_mps]
        v0 = s[1]
        for _ in range(n_sub):
            target = min(max(kx * (x_cmd[i] - s[0]), -v_max), v_max)
            vs = vs + min(max(target - vs, -a_max * dt_sub), a_max * dt_sub)
            s = ad @ s + bd * vs
            if s[0] > x_max[i]:
                s[0] = x_max[i]
                if s[1] > 0:
                    s[1:] = 0.0
            elif s[0] < x_min[i]:
                s[0] = x_min[i]
                if s[1] < 0:
                    s[1:] = 0.0
        st[i, :4] = s
        st[i, LEG.v_set_mps] = vs
        acc[i] = (s[1] - v0) / (n_sub * dt_sub)
    return st, acc


def test_kernel_matches_reference(params):
    rng = np.random.default_rng(7)
    bank = ActuatorBank(params)
    x_min = np.array([-0.125, -0.1, -0.125, -0.05, -0.125, -0.11])
    x_max = np.array([0.125, 0.1, 0.03, 0.125, 0.125, 0.09])
    st = bank.initial_state(np.linspace(-0.04, 0.04, 6))
    ref = st.copy()
    acc = np.empty(6)
    cmd = np.cumsum(rng.normal(0.0, 5e-4, (1200, 6)), axis=0)
    cmd[200:500] = 0.3                               # drive into the upper stops
    cmd[700:1000] = -0.3                             # and the lower ones
    scale = np.array([1.0, 1.0, 100.0, 1e5, 1.0])   # typical magnitudes of x, v, a, j, v_set
    hit = np.zeros(6, bool)
    for k in range(cmd.shape[0]):
        actuator_step(cmd[k], st, bank.ad, bank.bd, params.position_gain_per_s, bank.v_max_mps,
                      bank.a_max_mps2, x_min, x_max, bank.n_sub, bank.dt_sub_s, acc)
        ref, acc_ref = reference_step(cmd[k], ref, bank.ad, bank.bd, params.position_gain_per_s,
                                      bank.v_max_mps, bank.a_max_mps2, x_min, x_max, bank.n_sub, bank.dt_sub_s)
        assert np.all(np.abs(st - ref) <= 1e-12 * scale), k
        assert np.allclose(acc, acc_ref, rtol=1e-10, atol=1e-9)
        hit |= (st[:, 0] == x_max) | (st[:, 0] == x_min)
    assert hit.all()                                  # every leg met a stop


def test_kernel_step_response_matches_actuator_tf(params):
    bank = ActuatorBank(params, limits=False)
    st = bank.initial_state()
    n = 200
    x, v, _ = bank.run(st, np.full((n, 6), 1.0))
    t = 1e-3 * np.arange(n + 1)
    y = control.step_response(actuator_tf(params), T=t).outputs[1:]
    assert np.max(np.abs(x[:, 0] - y)) < 0.01         # 4 kHz position loop: ~0.6 %
    assert np.array_equal(x[:, 0], x[:, 5])


def test_run_chunks_and_steps_agree(params):
    bank = ActuatorBank(params)
    cmd = 0.05 * np.sin(np.linspace(0, 20, 300))[:, None] * np.linspace(0.5, 1.5, 6)[None, :]
    st1 = bank.initial_state()
    x1, v1, a1 = bank.run(st1, cmd)
    st2 = bank.initial_state()
    xa, _, aa = bank.run(st2, cmd[:100])
    xb, _, ab = bank.run(st2, cmd[100:])
    assert np.array_equal(np.vstack([xa, xb]), x1) and np.array_equal(np.vstack([aa, ab]), a1)
    assert np.array_equal(st1, st2)
    st3 = bank.initial_state()
    for k in range(cmd.shape[0]):
        acc = bank.step(st3, cmd[k])
    assert np.array_equal(st3, st1) and np.array_equal(acc, a1[-1])


def _speed_loop_norms(T, a):
    """E1 = int |step - 1| dt and L1 = int |impulse| dt of the filtered speed loop (analytic
    responses, trapezoid over 60 a T)."""
    t = np.linspace(0.0, 60 * a * T, 600001)
    return (np.trapezoid(np.abs(so_step(t, T, a) - 1.0), t), np.trapezoid(np.abs(so_impulse(t, T, a)), t))


def test_velocity_and_acceleration_limits(params):
    """|v_set| <= v_max and |dv_set/dt| <= a_max hold exactly; the speed loop between v_set and v
    bounds the actual velocity by v_max + a_max E1 and the acceleration by a_max L1."""
    bank = ActuatorBank(params)
    e1, l1 = _speed_loop_norms(params.T_s, params.factor_a)
    st = bank.initial_state(-0.1)
    n = 1500
    xs, vs, accs, vset = np.empty((n, 6)), np.empty((n, 6)), np.empty((n, 6)), np.empty((n + 1, 6))
    vset[0] = 0.0
    for k in range(n):
        accs[k] = bank.step(st, np.full(6, 0.1))
        xs[k], vs[k], vset[k + 1] = st[:, LEG.x_m], st[:, LEG.v_mps], st[:, LEG.v_set_mps]
    vm, am = params.velocity_max_mps, params.acceleration_max_mps2
    assert np.all(xs < params.stroke_max_m)              # no end stop in this move
    assert np.max(np.abs(vset)) <= vm
    assert np.max(np.abs(np.diff(vset, axis=0))) <= am * bank.dt_s * (1 + 1e-12)
    assert np.max(np.abs(vs - vm)) > 0 and np.min(np.abs(vs - vm)) < 1e-9   # cruises at v_max
    assert np.max(np.abs(vs)) <= vm + am * e1
    assert 0.9 * am < np.max(np.abs(accs)) <= am * l1
    assert np.all(np.abs(xs[-1] - 0.1) < 1e-9)


def test_end_stops_hold(params):
    bank = ActuatorBank(params)
    st = bank.initial_state()
    for target, stop in ((0.5, params.stroke_max_m), (-0.5, params.stroke_min_m)):
        x, v, _ = bank.run(st, np.full((800, 6), target))
        assert np.all(x <= params.stroke_max_m) and np.all(x >= params.stroke_min_m)
        assert np.all(x[-1] == stop) and np.all(v[-1] == 0.0)
    x, _, _ = bank.run(st, np.zeros((1500, 6)))       # leaves the stop and settles at mid-stroke
    assert np.all(np.abs(x[-1]) < 1e-6) and np.all(x[200] > params.stroke_min_m)


# ----------------------------------------------------------------------------- API and CLI
def test_params_and_bank_validation(params):
    with pytest.raises(ParameterError, match="T_s"):
        ActuatorParams(T_s=0.0, factor_a=2.0, position_gain_per_s=10.0)
    with pytest.raises(ParameterError, match="unstable"):
        ActuatorParams(T_s=0.45e-3, factor_a=2.0, position_gain_per_s=1e4)
    with pytest.raises(ParameterError, match="stroke"):
        ActuatorParams(T_s=0.45e-3, factor_a=2.0, position_gain_per_s=10.0, stroke_min_m=0.1)
    with pytest.raises(ParameterError, match="pade_order"):
        ActuatorParams(T_s=0.45e-3, factor_a=2.0, position_gain_per_s=10.0, pade_order=2.5)
    with pytest.raises(ParameterError, match="n_sub"):
        ActuatorBank(params, n_sub=0)
    bank = ActuatorBank(params)
    with pytest.raises(ParameterError, match="state"):
        bank.step(np.zeros((6, 3)), np.zeros(6))
    with pytest.raises(ParameterError, match="x_cmd_m"):
        bank.step(bank.initial_state(), np.zeros(5))
    with pytest.raises(ValueError):
        bank.ad[0, 0] = 1.0                               # read-only
    d = load_design("morpheus")
    fast = d.model_copy(update={"hexapod": d.hexapod.model_copy(update={"rise_time_s": 0.004})})
    with pytest.raises(ParameterError, match="hexapod.rise_time_s"):
        ActuatorParams.from_design(fast)
    long = d.model_copy(update={"hexapod": d.hexapod.model_copy(update={"dead_time_s": 0.3})})
    assert ActuatorParams.from_design(long).pade_order == 24    # none good enough: the highest offered


def test_report_json(params):
    data = actuator_report(params).to_dict()
    json.dumps(data, allow_nan=False)
    for key in ("rise_time_s", "overshoot", "bandwidth_hz", "current_kp_v_per_a", "current_ti_s",
                "speed_kp_a_s_per_m", "speed_tn_s", "position_gain_per_s", "pade_order"):
        assert key in data
    assert data["current_ti_s"] == pytest.approx(params.inductance_h / params.resistance_ohm)
    assert data["speed_tn_s"] == pytest.approx(4 * params.T_s)


def test_cli_actuator(capsys, tmp_path):
    from wmds.cli import main

    assert main(["hexapod", "actuator", "--design", "morpheus", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["design"] == "morpheus" and data["rise_time_s"] == pytest.approx(0.018)
    assert data["position_gain_per_s"] == pytest.approx(97.64, abs=0.01)
    assert main(["hexapod", "actuator"]) == 0
    assert "K_x" in capsys.readouterr().out
    bad = tmp_path / "fast.toml"
    bad.write_text('extends = "morpheus"\n[hexapod]\nrise_time_s = 0.004\n')
    assert main(["hexapod", "actuator", "--design", str(bad)]) == 1
    err = capsys.readouterr().err
    assert err.strip().startswith("error:") and "overshoot" in err and "Traceback" not in err
