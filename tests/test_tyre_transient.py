"""Transient slip: analytic step response, standstill behaviour, step-size convergence, chunking."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wmds
from wmds.tyre import RelaxedSlip


def test_step_response_is_exponential_in_distance():
    """Constant Vx and slip: kappa'(s) = kappa (1 - exp(-s/sigma)), s = Vx t (exact integrator)."""
    sx, sy, vx, dt = 0.03, 0.05, 4.0, 1e-3
    kappa, tana = 0.05, 0.1
    n = 200
    rs = RelaxedSlip(sx, sy)
    out = rs.simulate(np.full(n, -kappa * vx), np.full(n, tana * vx), np.full(n, vx), dt)
    s = vx * dt * np.arange(1, n + 1)
    np.testing.assert_allclose(out.kappa, kappa * (1 - np.exp(-s / sx)), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(np.tan(out.alpha), tana * (1 - np.exp(-s / sy)), rtol=1e-12, atol=1e-15)
    # same distance at a different speed gives the same slip (relaxation in distance, not time)
    out2 = rs.simulate(np.full(2 * n, -kappa * vx / 2), np.zeros(2 * n), np.full(2 * n, vx / 2), dt)
    np.testing.assert_allclose(out2.kappa[1::2], out.kappa, rtol=1e-12)


def test_standstill_with_slip_velocity_stays_bounded_and_monotone():
    """Vx = 0, wheel spinning in place: deflection grows at -Vsx (sticking) up to full sliding."""
    rs = RelaxedSlip(0.03, 0.03, kappa_max=1.0, alpha_max=math.pi / 3)
    n = 2000
    out = rs.simulate(np.full(n, -0.5), np.full(n, 0.2), np.zeros(n), 1e-3)
    assert np.all(np.isfinite(out.kappa)) and np.all(np.isfinite(out.alpha))
    np.testing.assert_allclose(out.u[:10], 0.5 * 1e-3 * np.arange(1, 11), rtol=1e-12)  # du/dt = -Vsx
    assert np.all(np.diff(out.kappa) >= 0) and out.kappa.max() == pytest.approx(1.0)
    assert np.abs(out.alpha).max() == pytest.approx(math.pi / 3)
    # then rolling off slowly with no slip velocity: decays, no overshoot or oscillation
    rs2 = RelaxedSlip(0.03, 0.03, u0=out.u[-1], v0=out.v[-1])
    dec = rs2.simulate(np.zeros(n), np.zeros(n), np.full(n, 0.05), 1e-3)
    s = 0.05 * 1e-3 * np.arange(1, n + 1)
    np.testing.assert_allclose(dec.kappa, np.exp(-s / 0.03), rtol=1e-12)
    assert np.all(dec.kappa > 0) and np.all(np.diff(dec.kappa) < 0)
    # at rest with nothing moving the deflection (and force) is held, not lost or amplified
    hold = RelaxedSlip(0.03, 0.03, u0=0.01).simulate(np.zeros(50), np.zeros(50), np.zeros(50), 1e-3)
    np.testing.assert_array_equal(hold.u, 0.01)


def test_converges_when_step_is_halved():
    """Time-varying inputs through standstill (Vx from +2 to -2 m/s): halving dt converges at first order."""
    T = 2.0

    def run(dt):
        t = np.arange(1, int(round(T / dt)) + 1) * dt - dt  # zero-order hold from the step start
        vx = 2.0 * np.cos(np.pi * t / T)
        vsx = 0.3 * np.sin(2 * np.pi * t / T)
        vsy = 0.1 * np.cos(3 * np.pi * t / T)
        out = RelaxedSlip(0.03, 0.04).simulate(vsx, vsy, vx, dt)
        return out.kappa[-1], out.alpha[-1]

    e1 = np.subtract(run(1e-3), run(5e-4))
    e2 = np.subtract(run(5e-4), run(2.5e-4))
    assert np.all(np.abs(e2) <= 0.6 * np.abs(e1) + 1e-12)
    assert np.all(np.abs(e2) < 1e-3)


def test_chunked_stepping_equals_one_pass():
    rng = np.random.default_rng(1)
    n = 500
    vsx, vsy, vx = rng.normal(0, 0.3, n), rng.normal(0, 0.3, n), rng.normal(0, 2.0, n)
    sx = 0.02 + 0.01 * rng.random(n)
    rs = RelaxedSlip(0.03, 0.03)
    whole = rs.simulate(vsx, vsy, vx, 1e-3, sigma_x=sx)
    parts = []
    for a, b in ((0, 1), (1, 137), (137, 300), (300, n)):
        parts.append(rs.step(vsx[a:b], vsy[a:b], vx[a:b], 1e-3, sigma_x=sx[a:b]))
    for key in ("kappa", "alpha", "u", "v"):
        np.testing.assert_array_equal(np.concatenate([getattr(p, key) for p in parts]), getattr(whole, key))
    rs.reset()
    assert rs.u == 0.0 and rs.v == 0.0


def test_bad_arguments():
    with pytest.raises(wmds.ParameterError, match="sigma_x"):
        RelaxedSlip(0.0, 0.03)
    with pytest.raises(wmds.ParameterError, match="alpha_max"):
        RelaxedSlip(0.03, 0.03, alpha_max=2.0)
    with pytest.raises(wmds.ParameterError, match="dt"):
        RelaxedSlip(0.03, 0.03).step(0.0, 0.0, 1.0, 0.0)
    with pytest.raises(wmds.ParameterError):
        RelaxedSlip(0.03, 0.03).step(np.zeros(3), np.zeros(4), 1.0, 1e-3)
