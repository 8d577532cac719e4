"""The drum rig's pure-longitudinal Magic Formula equals the full formula at zero slip angle and camber.

``constant_torque_run`` evaluates ``_mf52_longitudinal_jit`` (Fx, sigma_x, Re only) instead of the
full combined-slip ``_mf52_jit``; both must give the same numbers (bit for bit by construction,
checked here to 1e-12), for the shipped MORPHEUS solid tyre, for a variant of it with every
longitudinal term switched on, and for the vendored MFeval MF 5.2 and MF 6.1 parameter sets.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wmds.tyre import MagicFormula
from wmds.tyre._kernels import (
    _mf52_jit,
    _mf52_longitudinal_jit,
    _relax_one,
    constant_torque_run,
)

REF = Path(__file__).resolve().parent / "data" / "mfeval"  # vendored, see tests/data/mfeval/README.md
RTOL = 1e-12


def _solid_all_terms() -> MagicFormula:
    """The solid tyre with the longitudinal coefficients it leaves at zero made non-zero (shifts,
    curvature, load and drive/brake dependence, speed growth of Re), so each term is compared."""
    return MagicFormula.morpheus_solid().replace(
        PDX2=-0.05, PEX1=0.3, PEX2=-0.2, PEX3=0.1, PEX4=0.25, PKX2=-1.5, PKX3=0.2, PHX1=0.002, PHX2=-0.001,
        PVX1=0.01, PVX2=-0.005, PTX2=0.05, PTX3=0.3, BREFF=8.0, DREFF=0.25, Q_V1=5e-4, Q_RE0=1.01, LMUX=0.9,
        LKX=1.1, LCX=0.95, LEX=0.8, LHX=1.2, LVX=0.7, LSGKP=1.3, LFZO=1.05)


def _tyres() -> dict[str, MagicFormula]:
    out = {"morpheus_solid": MagicFormula.morpheus_solid(), "solid_all_terms": _solid_all_terms()}
    if (REF / "MagicFormula52_Parameters.tir").is_file():
        out["mfeval_52"] = MagicFormula.from_tir(REF / "MagicFormula52_Parameters.tir")
    if (REF / "MagicFormula61_Parameters.tir").is_file():
        mf61 = MagicFormula.from_tir(REF / "MagicFormula61_Parameters.tir")
        out["mfeval_61"] = mf61
        # off the nominal pressure, so the MF 6.1 pressure factors (PPX1..4, PCFX3, PFZ1) count
        out["mfeval_61_240kPa"] = mf61.replace(INFLPRES=0.85 * mf61["NOMPRES"])
    return out


TYRES = _tyres()
LOAD_FACTORS = (-0.1, 0.0, 1e-9, 1e-3, 0.1, 0.5, 1.0, 1.5, 2.0)  # of FNOMIN (negative: taken as zero)
SLIPS = tuple(np.concatenate([np.linspace(-1.0, 1.0, 41), [-1e-9, 1e-9, -3e-3, 3e-3, 0.07, -0.07]]))
SPEEDS = (0.0, 0.1, 1.0, 3.0, 12.0, 35.0, -2.0)


def _grid(tyre: MagicFormula):
    p = tyre.as_array()
    fn = tyre["FNOMIN"]
    new, full = [], []
    for lf in LOAD_FACTORS:
        for kappa in SLIPS:
            for vx in SPEEDS:
                new.append(_mf52_longitudinal_jit(p, lf * fn, float(kappa), vx))
                r = _mf52_jit(p, lf * fn, float(kappa), 0.0, 0.0, vx)
                full.append((r[0], r[7], r[9]))
    return np.array(new), np.array(full)


@pytest.mark.parametrize("name", sorted(TYRES))
def test_longitudinal_helper_equals_full_formula(name):
    tyre = TYRES[name]
    new, full = _grid(tyre)
    assert np.all(np.isfinite(new))
    for j, (what, scale) in enumerate((("Fx", tyre["FNOMIN"]), ("sigma_x", 1.0), ("Re", 1.0))):
        np.testing.assert_allclose(new[:, j], full[:, j], rtol=RTOL, atol=RTOL * 1e-3 * scale, err_msg=what)
    # the grid is not degenerate: driving and braking forces, load-dependent sigma_x and Re
    assert new[:, 0].max() > 0.1 * tyre["FNOMIN"] and new[:, 0].min() < -0.1 * tyre["FNOMIN"]
    assert np.ptp(new[:, 1]) > 0.0 and np.ptp(new[:, 2]) > 0.0


def test_longitudinal_helper_is_not_the_combined_slip_value():
    """Control: with a slip angle the full formula's Fx differs (G_xalpha < 1), so the comparison
    above would see a wrong combined-slip shortcut; and a sign error in kappa would show."""
    tyre = TYRES["morpheus_solid"]
    p = tyre.as_array()
    fz = tyre["FNOMIN"]
    fx, _, _ = _mf52_longitudinal_jit(p, fz, 0.05, 3.0)
    assert abs(_mf52_jit(p, fz, 0.05, 0.1, 0.0, 3.0)[0] - fx) > 1e-3 * abs(fx)
    assert _mf52_longitudinal_jit(p, fz, -0.05, 3.0)[0] == pytest.approx(-fx, rel=1e-12)  # symmetric tyre
    assert fx > 0.0


def _reference_run(p, fz, torque, speed, dt, inertia, omega0, u0, sigma_min, kappa_max, substeps):
    """``constant_torque_run`` as it was, with the full ``_mf52_jit`` (plain Python loop)."""
    fx_out = np.empty(fz.shape[0])
    omega, u = omega0, u0
    h = dt / substeps
    sx = max(_mf52_jit(p, fz[0], 0.0, 0.0, 0.0, speed)[7], sigma_min)
    for k in range(fz.shape[0]):
        acc = 0.0
        for _ in range(substeps):
            r = _mf52_jit(p, fz[k], u / sx, 0.0, 0.0, speed)
            fx, re = r[0], r[9]
            sx = max(r[7], sigma_min)
            acc += fx
            omega += h * (torque - fx * re) / inertia
            u = _relax_one(u, speed - omega * re, speed, sx, h, kappa_max * sx)
        fx_out[k] = acc / substeps
    return fx_out, omega, u


@pytest.mark.parametrize("name", sorted(TYRES))
@pytest.mark.parametrize("torque_factor", [0.3, -0.6, 1.5])  # of FNOMIN R0; 1.5: beyond friction, spins up
def test_constant_torque_run_equals_full_formula_loop(name, torque_factor):
    tyre = TYRES[name]
    p = tyre.as_array()
    fn, r0 = tyre["FNOMIN"], tyre["UNLOADED_RADIUS"]
    n = 250
    t = np.arange(n) * 1e-3
    fz = fn * (1.0 + 0.4 * np.sin(2 * np.pi * 23.0 * t)) + np.random.default_rng(7).normal(0.0, 0.05 * fn, n)
    fz[100:103] = (0.0, 1e-3 * fn, 2.0 * fn)  # lift-off, near zero and twice the nominal load
    speed, inertia = 3.0, 1.2
    args = (p, fz, torque_factor * fn * r0, speed, 1e-3, inertia, speed / r0, 0.0, 1e-4, 1.0)
    out = np.empty(n)
    omega, u = constant_torque_run(*args, out, 4)
    ref, omega_ref, u_ref = _reference_run(*args, 4)
    np.testing.assert_allclose(out, ref, rtol=RTOL, atol=RTOL * 1e-3 * fn)
    assert omega == pytest.approx(omega_ref, rel=RTOL, abs=1e-15)
    assert u == pytest.approx(u_ref, rel=RTOL, abs=1e-18)
    assert np.ptp(out) > 0.05 * fn  # the load variation shows in the force
