"""Tyre-sprung vertical model: modes, linear vs nonlinear, scipy reference, contact loss."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, signal

from wmds import ParameterError
from wmds.design import load_design
from wmds.vertical import VerticalModel, VerticalParams, linear_matrices, modes, simulate_vertical, state_space
from wmds.vertical._kernels import tyre_force

P = VerticalParams.from_design(load_design("morpheus-vd2019"))
A_SIDE = load_design("morpheus-vd2019").platform.triangle_side_m
DT = 1e-3


def test_rolling_stiffness_and_heave_frequency_follow_the_thesis():
    """1300 N/mm linearised static stiffness times rho = 0.49: rolling frequency 0.7 x static."""
    k = P.rolling_stiffness_npm
    assert k == pytest.approx(0.49 * 1.3e6, rel=0.01)
    f_static = math.sqrt(1.3e6 / (P.mass_kg / 3)) / (2 * math.pi)
    heave = modes(P)[0]
    assert heave.name == "heave"
    assert heave.frequency_hz == pytest.approx(math.sqrt(0.49) * f_static, rel=0.01)
    assert heave.damping_ratio == pytest.approx(0.10, rel=1e-9)
    # the thesis's static-stiffness heave frequency of the analysed configuration (issue 15): 9.7 Hz
    from dataclasses import replace

    assert modes(replace(P, rolling_factor=1.0))[0].frequency_hz == pytest.approx(9.7, rel=0.001)
    assert P.characteristic.stiffness_npm(P.static_load_n) == pytest.approx(1.3e6, rel=0.001)


def test_natural_frequencies_against_the_closed_form():
    """sum x_i^2 = sum y_i^2 = a^2/2, so w_theta^2 = k a^2/(2 J_y), w_phi^2 = k a^2/(2 J_x)."""
    k, d, m = P.rolling_stiffness_npm, P.damping_nspm, P.mass_kg
    closed = {
        "heave": (math.sqrt(3 * k / m), 3 * d / (2 * math.sqrt(3 * k * m))),
        "pitch": (math.sqrt(k * A_SIDE**2 / (2 * P.inertia_pitch_kgm2)),
                  d * A_SIDE**2 / 2 / (2 * math.sqrt(k * A_SIDE**2 / 2 * P.inertia_pitch_kgm2))),
        "roll": (math.sqrt(k * A_SIDE**2 / (2 * P.inertia_roll_kgm2)),
                 d * A_SIDE**2 / 2 / (2 * math.sqrt(k * A_SIDE**2 / 2 * P.inertia_roll_kgm2))),
    }
    for mode in modes(P):
        wn, zeta = closed[mode.name]
        assert mode.frequency_hz == pytest.approx(wn / (2 * math.pi), rel=1e-9)
        assert mode.damping_ratio == pytest.approx(zeta, rel=1e-9)
    mass, damp, stiff = linear_matrices(P)
    assert np.allclose(stiff, np.diag(np.diag(stiff)), atol=1e-6 * stiff.max())  # decoupled


def test_zero_floor_gives_zero_response():
    t = np.arange(0, 2.0, DT)
    res = simulate_vertical(P, t, np.zeros((t.size, 3)))
    for name in ("z_m", "pitch_rad", "roll_rad", "z_acc_mps2", "head_a_x_mps2"):
        assert np.all(res[name] == 0.0)
    assert np.allclose(res["f1_n"], P.static_load_n)


def test_raised_floor_under_wheel_1_lifts_and_pitches_nose_up():
    """A three-point support follows its floor rigidly in steady state: h_1 = e gives
    z = e/3, theta = -e/(R + r) (nose up, ISO 8855 pitch positive nose down), phi = 0."""
    e = 1e-3
    t = np.arange(0, 3.0, DT)
    h = np.zeros((t.size, 3))
    h[:, 0] = e * (1 - np.exp(-t / 0.05))
    res = simulate_vertical(P, t, h)
    r = A_SIDE / (2 * math.sqrt(3))
    assert res["z_m"][-1] == pytest.approx(e / 3, rel=1e-3)
    assert res["pitch_rad"][-1] == pytest.approx(-e / (3 * r), rel=1e-3)
    assert abs(res["roll_rad"][-1]) < 1e-9


def test_free_decay_frequency_in_the_nonlinear_model():
    """Small initial heave: damped frequency f_n sqrt(1 - zeta^2) from the zero crossings."""
    model = VerticalModel(P)
    t = np.arange(3000) * DT
    zero = np.zeros(t.size)
    rows = model.simulate(t, {"h1_m": zero, "h2_m": zero, "h3_m": zero}, model.initial_state(z_m=1e-5))
    z = rows["z_m"]
    crossings = np.flatnonzero(np.diff(np.sign(z)) != 0)
    # sub-sample crossing times by linear interpolation
    tc = (crossings + z[crossings] / (z[crossings] - z[crossings + 1])) * DT
    f_d = 0.5 / np.mean(np.diff(tc))
    heave = modes(P)[0]
    assert f_d == pytest.approx(heave.frequency_hz * math.sqrt(1 - heave.damping_ratio**2), rel=2e-3)


def _random_floor(n, amp, seed=0):
    rng = np.random.default_rng(seed)
    b, a = signal.butter(2, 30.0, fs=1 / DT)
    return amp * signal.lfilter(b, a, rng.normal(size=(n, 3)), axis=0)


def test_small_amplitude_nonlinear_equals_linear_state_space():
    t = np.arange(0, 5.0, DT)
    h = _random_floor(t.size, 1e-7)
    hd = np.gradient(h, DT, axis=0)
    res = simulate_vertical(P, t, h, hd)
    sys = signal.StateSpace(*state_space(P))
    _, y, _ = signal.lsim(sys, np.hstack([h, hd]), t, interp=True)
    for j, name in enumerate(("z_acc_mps2", "pitch_acc_radps2", "roll_acc_radps2")):
        err = np.sqrt(np.mean((res[name] - y[:, j]) ** 2)) / np.sqrt(np.mean(y[:, j] ** 2))
        assert err < 2e-3, (name, err)  # quadratic tyre term ~ c1 dh / c2 ~ 1e-4 at 1e-7 m


@pytest.mark.slow
def test_kernel_against_scipy_solve_ivp_on_the_nonlinear_model():
    """Larger floor (1 mm) where the quadratic characteristic matters: RK4 at 1 ms against an
    adaptive solver with tight tolerances on the same (piecewise linear) input."""
    t = np.arange(0, 2.0, DT)
    h = _random_floor(t.size, 1e-3, seed=3)
    hd = np.gradient(h, DT, axis=0)
    res = simulate_vertical(P, t, h, hd)
    p = P.as_array()
    w = np.asarray(P.wheel_positions_m)

    def rhs(tt, x):
        k = min(int(tt / DT), t.size - 2)
        s = tt / DT - k
        hh = (1 - s) * h[k] + s * h[k + 1]
        hhd = (1 - s) * hd[k] + s * hd[k + 1]
        zi = x[0] - w[:, 0] * x[1] + w[:, 1] * x[2]
        zid = x[3] - w[:, 0] * x[4] + w[:, 1] * x[5]
        df = np.array([tyre_force(p, hh[i] - zi[i], hhd[i] - zid[i]) for i in range(3)]) - P.static_load_n
        return [x[3], x[4], x[5], df.sum() / P.mass_kg, -(w[:, 0] * df).sum() / P.inertia_pitch_kgm2,
                (w[:, 1] * df).sum() / P.inertia_roll_kgm2]

    sol = integrate.solve_ivp(rhs, (0, t[-1]), np.zeros(6), t_eval=t, rtol=1e-10, atol=1e-13, max_step=DT)
    for j, name in enumerate(("z_m", "pitch_rad", "roll_rad")):
        scale = np.abs(sol.y[j]).max()
        assert np.abs(res[name] - sol.y[j]).max() < 1e-4 * scale, name


def test_contact_loss_on_a_large_step_down():
    """The floor drops 20 mm under wheel 1 (more than the static deflection of ~4 mm): the
    tyre leaves the floor (force exactly 0), the body falls onto it again, nothing blows up."""
    t = np.arange(0, 2.0, DT)
    h = np.zeros((t.size, 3))
    h[t >= 0.5, 0] = -0.02
    res = simulate_vertical(P, t, h)
    assert P.static_deflection_m < 0.02
    assert res.contact_lost > 0 and np.min(res["f1_n"]) == 0.0
    assert np.all(np.isfinite(res["z_acc_mps2"]))
    # finally at rest on the new floor: the support follows it rigidly
    r = A_SIDE / (2 * math.sqrt(3))
    assert res["z_m"][-1] == pytest.approx(-0.02 / 3, rel=2e-2)
    assert res["pitch_rad"][-1] == pytest.approx(0.02 / (3 * r), rel=2e-2)


def test_chunked_equals_whole():
    """Resuming from a returned state equals one pass, with given rates and with the default
    (slope) rates, whatever the chunk boundaries (a chunk of one sample included)."""
    h = _random_floor(4000, 1e-3, seed=5)
    hd = np.gradient(h, DT, axis=0)
    t = np.arange(4000) * DT
    model = VerticalModel(P)

    def inputs(a, b, rates):
        u = {f"h{i + 1}_m": h[a:b, i] for i in range(3)}
        if rates:
            u.update({f"h_dot{i + 1}_mps": hd[a:b, i] for i in range(3)})
        return u

    for rates in (True, False):
        whole = model.simulate(t, inputs(0, 4000, rates))
        state, parts = None, []
        for a, b in ((0, 1000), (1000, 1001), (1001, 2600), (2600, 4000)):
            r = model.simulate(t[a:b], inputs(a, b, rates), state, dt_s=DT)
            parts.append(np.column_stack([r[c] for c in whole.names]))
            state = r.state
        assert np.array_equal(np.vstack(parts), np.column_stack([whole[c] for c in whole.names]))
        np.testing.assert_array_equal(state.values, whole.state.values)
    # the array shortcut is the same model
    again = simulate_vertical(P, t, h, hd)
    assert np.array_equal(again["z_m"], model.simulate(t, inputs(0, 4000, True))["z_m"])


def test_head_sees_pitch_as_horizontal_acceleration():
    """A pitch acceleration at a head 1 m above the CoG is felt as x acceleration theta'' z_h,
    and a static nose-up pitch as -g theta (gravity component)."""
    from wmds.vertical import head_acceleration

    a = head_acceleration(P, 0.0, 2.0, 0.0, theta=-0.01, phi=0.0)
    zh = P.head_position_m[2]
    assert a["a_x_mps2"] == pytest.approx(2.0 * zh + P.g * 0.01)


def test_bad_inputs():
    t = np.arange(0, 1, DT)
    with pytest.raises(ParameterError, match="shape"):
        simulate_vertical(P, t, np.zeros((t.size, 2)))
    with pytest.raises(ParameterError, match="rows"):
        simulate_vertical(P, t, np.zeros((t.size - 1, 3)))
    with pytest.raises(ParameterError, match="NaN"):
        simulate_vertical(P, t, np.full((t.size, 3), np.nan))


def test_vertical_modes_command(capsys):
    import json

    from wmds.cli import main

    assert main(["vertical", "modes", "--design", "morpheus-vd2019", "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    heave = next(m for m in res["modes"] if m["name"] == "heave")
    k = res["rolling_stiffness_per_wheel_unit_npm"]
    assert heave["frequency_hz"] == pytest.approx(math.sqrt(3 * k / P.mass_kg) / (2 * math.pi), rel=1e-9)
    assert main(["vertical", "modes", "--design", "nope"]) == 1
