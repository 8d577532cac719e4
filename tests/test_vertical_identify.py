"""Identification tools: static characteristic, natural frequency, Hilbert-envelope damping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wmds import ParameterError
from wmds.design import load_design
from wmds.vertical import (
    VerticalModel,
    VerticalParams,
    fit_static_characteristic,
    hilbert_damping,
    modes,
    natural_frequency_psd,
)

FS = 1000.0


def test_static_fit_recovers_the_thesis_characteristic():
    """Shaker data from c1 = 118 N/mm^2, c2 = 353.7 N/mm with 20 N noise: the least-squares fit
    recovers both within a few standard errors, and the linearised stiffness at 3315 N is the
    thesis's 1300 N/mm."""
    rng = np.random.default_rng(0)
    d = np.linspace(0.0, 0.008, 200)
    f = 118e6 * d**2 + 353.7e3 * d + rng.normal(0, 20.0, d.size)
    fit = fit_static_characteristic(d, f)
    assert fit.c1_npm2 == pytest.approx(118e6, rel=0.02)
    assert fit.c2_npm == pytest.approx(353.7e3, rel=0.01)
    assert fit.linearised_stiffness_npm(3315.0) == pytest.approx(1.3e6, rel=0.01)
    assert fit.r_squared > 0.999
    with pytest.raises(ParameterError):
        fit_static_characteristic([0.0, 1.0], [0.0, 1.0])


def test_hilbert_on_a_damped_sine_with_known_damping():
    t = np.arange(0, 4.0, 1 / FS)
    f0, zeta = 8.0, 0.05
    w0 = 2 * math.pi * f0
    x = np.exp(-zeta * w0 * t) * np.cos(w0 * math.sqrt(1 - zeta**2) * t)
    res = hilbert_damping(x, FS, f0)
    assert res.damping_ratio == pytest.approx(zeta, rel=0.03)
    assert res.r_squared > 0.98  # a straight line: viscous damping fits


def test_identification_recovers_the_damping_of_a_simulated_platform():
    """Free heave decay of the nonlinear model (small amplitude), averaged over 6 trials with
    independent measurement noise: the PSD peak gives the damped heave frequency and the
    Hilbert envelope the damping ratio 0.10 that the identification did not see."""
    p = VerticalParams.from_design(load_design("morpheus-vd2019"))
    heave = modes(p)[0]
    model = VerticalModel(p)
    rng = np.random.default_rng(1)
    trials = []
    t = np.arange(3000) / FS
    floor = {name: np.zeros(t.size) for name in ("h1_m", "h2_m", "h3_m")}
    for _ in range(6):
        acc = model.simulate(t, floor, model.initial_state(z_m=1e-4))["z_acc_mps2"]
        trials.append(acc + rng.normal(0, 0.02 * np.abs(acc).max(), acc.size))
    mean = np.mean(trials, axis=0)
    f = natural_frequency_psd(mean, FS, band_hz=(2.0, 30.0))
    f_d = heave.frequency_hz * math.sqrt(1 - heave.damping_ratio**2)
    assert f == pytest.approx(f_d, rel=0.05)  # PSD bin width ~0.33 Hz at 3 s
    res = hilbert_damping(mean, FS, heave.frequency_hz)
    # the method itself reads 0.96 of D = 0.10 on an exact damped sine (band-pass distortion)
    assert res.damping_ratio == pytest.approx(heave.damping_ratio, rel=0.06)
