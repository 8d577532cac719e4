"""The shipped [chosen] MORPHEUS solid-tyre estimate has the properties docs/tyre.md documents."""

from __future__ import annotations

from dataclasses import replace
from importlib import resources

import numpy as np
import pytest

from wmds.tyre import MagicFormula, VerticalCharacteristic, read_tir

FZ0 = 1302.0 * 9.80665 / 3  # static load per wheel, N


@pytest.fixture(scope="module")
def tyre() -> MagicFormula:
    return MagicFormula.morpheus_solid()


def test_file_is_documented_estimate():
    text = (resources.files("wmds.tyre") / "data" / "morpheus_solid.tir").read_text()
    assert "[chosen]" in text
    vals = read_tir(str(resources.files("wmds.tyre") / "data" / "morpheus_solid.tir"))
    section = ""
    for line in text.splitlines():  # every value outside [MDI_HEADER]/[UNITS] carries its reason
        if line.startswith("["):
            section = line
        elif "=" in line and section not in ("[MDI_HEADER]", "[UNITS]"):
            assert "$" in line, line
    assert vals["UNLOADED_RADIUS"] == 0.15 and vals["WIDTH"] == 0.075
    assert vals["VERTICAL_STIFFNESS"] == 1.036e6
    assert vals["FNOMIN"] == pytest.approx(FZ0, rel=0.01)


@pytest.mark.parametrize("load", [0.5, 1.0, 1.5])
def test_peaks_slips_and_stiffness(tyre, load):
    fz = load * FZ0
    k = np.linspace(-1, 1, 40001)
    fx = tyre.forces(fz, k, 0.0, 0.0, 5.0).Fx
    assert fx.max() / fz == pytest.approx(0.8, rel=1e-3)  # mu_x ~ 0.8 [V]
    assert -fx.min() / fz == pytest.approx(0.8, rel=1e-3)
    assert 0.12 <= k[np.argmax(fx)] <= 0.25
    a = np.linspace(-1.2, 1.2, 48001)
    f = tyre.forces(fz, 0.0, a, 0.0, 5.0)
    assert -f.Fy.min() / fz == pytest.approx(0.8, rel=1e-3)  # mu_y ~ 0.8, ISO-W: Fy < 0 for alpha > 0
    assert 0.20 <= a[np.argmin(f.Fy)] <= 0.35  # large peak slip angle (documented 0.20-0.35 rad)
    kya = float(tyre.forces(fz, 0.0, 0.0).Kya)
    assert 8.0 <= -kya / fz <= 12.0  # cornering stiffness per load, documented 8-12 /rad
    assert -kya / fz <= 12.0 < 15.0  # below pneumatic passenger-car tyres (~15-20 /rad)


def test_friction_circle_and_small_relaxation(tyre):
    K, A = np.meshgrid(np.linspace(-1, 1, 201), np.linspace(-1.2, 1.2, 201))
    for load in (0.25, 0.5, 1.0, 1.5):
        f = tyre.forces(load * FZ0, K, A, 0.0, 5.0)
        assert np.hypot(f.Fx, f.Fy).max() <= 0.8 * load * FZ0 * (1 + 1e-9)
    f = tyre.forces(FZ0, 0.0, 0.0)
    assert 0.01 <= float(f.sigmax) <= 0.05 and 0.01 <= float(f.sigmay) <= 0.05
    assert float(f.Re) == pytest.approx(0.15 - FZ0 / 1.036e6 / 3, rel=1e-3)


def test_default_tyre_of_a_design_follows_its_radius_and_friction():
    from wmds.design import load_design

    # MORPHEUS: the shipped file unchanged
    base = MagicFormula.morpheus_solid()
    for name in ("morpheus", "morpheus-vd2019"):
        assert MagicFormula.for_tyre(load_design(name).wheel_unit.tyre).coefficients == base.coefficients
    # full scale: 0.281 m twin tyres with friction 1.0
    spec = load_design("full-scale").wheel_unit.tyre
    mf = MagicFormula.for_tyre(spec)
    fz = 4260.0
    r = mf.forces(fz, 0.0, 0.0, 0.0, 5.0)
    # a free-rolling wheel's effective radius lies between the loaded and the unloaded radius
    deflection = fz / VerticalCharacteristic.of(spec).stiffness_npm(fz)
    assert spec.radius_m - deflection <= float(r.Re) <= spec.radius_m
    peak = max(abs(float(mf.forces(fz, k, 0.0, 0.0, 5.0).Fx)) for k in np.linspace(0.0, 0.5, 101))
    assert peak / fz == pytest.approx(spec.peak_friction, rel=0.05)


# ---- the rolling law: contact ends where the geometric deflection ends ------------------------


@pytest.mark.parametrize("rho", [0.49, 0.8, 1.0])
def test_rolling_law_ends_contact_at_zero_deflection(rho):
    """The rolling characteristic of the solid tyre (tyre/_vertical.py): F_s at the operating point
    with the rolling stiffness rho F'(d_s) on both sides (C^1), zero force exactly at zero
    geometric deflection and none above the floor, monotone, and the static law itself for
    rho = 1. (The former law, F_s + rho [F(d) - F(d_s)] for every d, still pushed with
    (1 - rho) F_s at d = 0.)"""
    from wmds.design import load_design

    d = load_design("morpheus-vd2019")
    ch = replace(VerticalCharacteristic.of(d.wheel_unit.tyre, per_unit=True), rolling_factor=rho)
    fs = d.platform.mass_kg * 9.80665 / 3.0
    ds = ch.deflection_m(fs)
    eps = 1e-9
    f = ch.rolling_force_n
    assert f(0.0, fs) == pytest.approx(fs, rel=1e-12)
    k = ch.rolling_stiffness_npm(fs)
    assert (f(eps, fs) - fs) / eps == pytest.approx(k, rel=1e-5)
    assert (fs - f(-eps, fs)) / eps == pytest.approx(k, rel=1e-5)
    assert f(-ds, fs) == 0.0 and f(-ds - 1e-4, fs) == 0.0
    assert f(-ds + 1e-6, fs) > 0.0
    grid = np.linspace(-ds, 2.0 * ds, 301)
    assert np.all(np.diff(f(grid, fs)) > 0.0)
    if rho == 1.0:
        assert np.allclose(f(grid, fs), ch.force_n(ds + grid), rtol=1e-12, atol=1e-9)
    # the inverse used by the static disturbances
    loads = np.linspace(0.0, 3.0 * fs, 61)
    assert np.allclose(f(ch.rolling_deflection_m(loads, fs), fs), loads, rtol=1e-9, atol=1e-6)
    assert ch.rolling_deflection_m(-5.0, fs) == pytest.approx(-ds)
