"""MF 5.2 Magic Formula: against MFeval (independent oracle), physics checks, kernel, reader."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import wmds
from wmds.tyre import PARAMETER_INDEX, MagicFormula, read_tir
from wmds.tyre._kernels import mf52_all, mf52_forces

REF = Path(__file__).resolve().parent / "data" / "mfeval"  # vendored, see tests/data/mfeval/README.md
needs_ref = pytest.mark.skipif(not (REF / "mf52_points.json").is_file(), reason="tests/data/mfeval absent")
OUT = ("Fx", "Fy", "Mz", "Mx", "My", "Kxk", "Kya", "sigmax", "sigmay", "Re", "mux", "muy")


@pytest.fixture(scope="module")
def ref_tyre() -> MagicFormula:
    if not (REF / "MagicFormula52_Parameters.tir").is_file():
        pytest.skip("tests/data/mfeval absent")
    return MagicFormula.from_tir(REF / "MagicFormula52_Parameters.tir")


@pytest.fixture(scope="module")
def points() -> list[dict]:
    if not (REF / "mf52_points.json").is_file():
        pytest.skip("tests/data/mfeval absent")
    return json.loads((REF / "mf52_points.json").read_text())["points"]


def _inputs(points):
    return {k: np.array([q[k] for q in points]) for k in ("fz", "kappa", "alpha", "gamma", "vx")}


@needs_ref
def test_against_mfeval(ref_tyre, points):
    """MFeval.jl useMode 221 outputs of its sample file (reference README's tolerances)."""
    f = ref_tyre.forces(**_inputs(points))
    fz = np.array([q["fz"] for q in points])
    peak = np.max(np.abs(ref_tyre.forces(fz, 0.0, 0.0, 0.0, 10.0).mux * fz))  # ~ largest peak force
    for key in ("Fx", "Fy"):
        ref = np.array([q[key] for q in points])
        np.testing.assert_allclose(getattr(f, key), ref, rtol=0, atol=1e-9 * peak, err_msg=key)
    # Mz: 1e-6 relative (README); we include MFeval's cos(alpha') regulariser, so it is met easily
    ref = np.array([q["Mz"] for q in points])
    np.testing.assert_allclose(f.Mz, ref, rtol=1e-6, atol=1e-9 * np.max(np.abs(ref)))
    for key in ("Mx", "My", "Kxk", "Kya", "sigmax", "sigmay", "Re"):
        ref = np.array([q[key] for q in points])
        np.testing.assert_allclose(getattr(f, key), ref, rtol=1e-9, atol=1e-12, err_msg=key)


@needs_ref
def test_kernel_equals_numpy_path(ref_tyre, points):
    p = ref_tyre.as_array()
    f = ref_tyre.forces(**_inputs(points))
    for i, q in enumerate(points):
        args = (q["fz"], q["kappa"], q["alpha"], q["gamma"], q["vx"])
        fx, fy, mz = mf52_forces(p, *args)
        allv = mf52_all(p, *args)
        for j, key in enumerate(OUT):
            ref = getattr(f, key)[i]
            assert abs(allv[j] - ref) <= 1e-12 * max(1.0, abs(ref)), key
        assert (fx, fy, mz) == (allv[0], allv[1], allv[2])
    # backwards and at standstill too
    for vx in (-3.0, 0.0):
        got = mf52_forces(p, 5000.0, 0.05, 0.1, 0.02, vx)
        ref = ref_tyre.forces(5000.0, 0.05, 0.1, 0.02, vx)
        np.testing.assert_allclose(got, (ref.Fx, ref.Fy, ref.Mz), rtol=1e-12, atol=1e-9)


def test_parameter_array_index_map(ref_tyre):
    p = ref_tyre.as_array()
    for name, i in PARAMETER_INDEX.items():
        assert p[i] == ref_tyre[name]
    # the kernel's unpack lines use exactly this map
    src = (Path(wmds.__file__).parent / "tyre" / "_kernels.py").read_text()
    for name, i in PARAMETER_INDEX.items():
        assert f"    {name} = p[{i}]\n" in src, name


@needs_ref
def test_slip_stiffness_is_slope_at_zero(ref_tyre):
    """Kxk = dFx/dkappa at kappa = -SHx, Kya = dFy/dtan(alpha) at alpha* = -SHy (pure slip, gamma 0).

    Central differences with h = 1e-6: truncation ~ h^2 F''' << 1e-6 relative.
    """
    tyre = ref_tyre
    h = 1e-6
    for fz in (3000.0, 9416.6, 14000.0):
        f0 = tyre.forces(fz, 0.0, 0.0)
        dfz = (fz - tyre["FNOMIN"]) / tyre["FNOMIN"]
        shx = tyre["PHX1"] + tyre["PHX2"] * dfz
        fxp = tyre.forces(fz, -shx + h, 0.0).Fx
        fxm = tyre.forces(fz, -shx - h, 0.0).Fx
        assert (fxp - fxm) / (2 * h) == pytest.approx(float(f0.Kxk), rel=1e-6)
        shy = tyre["PHY1"] + tyre["PHY2"] * dfz
        a = np.arctan(np.array([-shy + h, -shy - h]))
        fy = tyre.forces(fz, 0.0, a).Fy
        assert (fy[0] - fy[1]) / (np.tan(a[0]) - np.tan(a[1])) == pytest.approx(float(f0.Kya), rel=1e-6)


def _no_shifts(t: MagicFormula) -> MagicFormula:
    zero = {k: 0.0 for k in ("PHX1", "PHX2", "PVX1", "PVX2", "PHY1", "PHY2", "PHY3", "PVY1", "PVY2",
                             "PVY3", "PVY4", "RHX1", "RHY1", "RHY2", "RVY1", "RVY2", "RVY3",
                             "QHZ1", "QHZ2", "QHZ3", "QHZ4", "QDZ6", "QDZ7", "QDZ8", "QDZ9",
                             "SSZ1", "SSZ2", "SSZ3", "SSZ4", "PEX4", "PEY3", "PEY4", "RBY3", "QEZ4",
                             "QEZ5")}
    return t.replace(**zero)


@needs_ref
def test_peak_and_antisymmetry(ref_tyre):
    t = _no_shifts(ref_tyre)
    fz = 8000.0
    k = np.linspace(0, 1, 200001)
    f = t.forces(fz, k, 0.0)
    # peak of the sine form is D = mux Fz (gamma 0), reached where C atan(B k - E(...)) = pi/2
    assert f.Fx.max() == pytest.approx(float(f.mux[0]) * fz, rel=1e-9)
    assert 0.02 < k[np.argmax(f.Fx)] < 0.3
    a = np.linspace(0, 0.6, 60001)
    fy = t.forces(fz, 0.0, a).Fy
    assert -fy.min() == pytest.approx(float(t.forces(fz, 0, 0).muy) * fz, rel=1e-9)
    # antisymmetry without offsets: F(-s) = -F(s), Mz(-alpha) = -Mz(alpha)
    kk = np.array([0.01, 0.08, 0.3])
    aa = np.array([0.02, 0.1, 0.3])
    fp, fm = t.forces(fz, kk, aa), t.forces(fz, -kk, -aa)
    np.testing.assert_allclose(fm.Fx, -fp.Fx, rtol=1e-13)
    np.testing.assert_allclose(fm.Fy, -fp.Fy, rtol=1e-13)
    np.testing.assert_allclose(t.forces(fz, 0, -aa).Mz, -t.forces(fz, 0, aa).Mz, rtol=1e-12)


@needs_ref
def test_combined_slip_reduces_forces(ref_tyre):
    t = _no_shifts(ref_tyre)
    K, A = np.meshgrid(np.linspace(-1, 1, 81), np.linspace(-0.5, 0.5, 81))
    fz = 6000.0
    f = t.forces(fz, K, A)
    assert np.all(np.abs(f.Fx) <= np.abs(t.forces(fz, K, 0.0).Fx) * (1 + 1e-12) + 1e-9)
    assert np.all(np.abs(f.Fy) <= np.abs(t.forces(fz, 0.0, A).Fy) * (1 + 1e-12) + 1e-9)


@needs_ref
def test_zero_load_gives_zero_forces(ref_tyre):
    f = ref_tyre.forces([0.0, -100.0], 0.1, 0.1, 0.05, 10.0)
    for key in ("Fx", "Fy", "Mz", "Mx", "My", "Kxk", "Kya", "sigmax", "sigmay", "mux", "muy"):
        np.testing.assert_array_equal(getattr(f, key), 0.0, err_msg=key)
    assert np.all(np.isfinite(f.Re))


@needs_ref
def test_broadcasting_and_backwards(ref_tyre):
    f = ref_tyre.forces(np.array([[3000.0], [6000.0]]), np.array([0.0, 0.05, 0.1]), 0.05)
    assert f.Fx.shape == f.Mz.shape == f.Re.shape == (2, 3)
    t = _no_shifts(ref_tyre)
    fwd, bwd = t.forces(6000.0, 0.05, 0.05, 0, 10.0), t.forces(6000.0, 0.05, 0.05, 0, -10.0)
    # driving backwards flips Fx0 and Fy0 (alpha* = tan(alpha) sign(vx) flips too)
    assert float(bwd.Fx) == pytest.approx(-float(fwd.Fx), rel=1e-12)
    assert float(bwd.Fy) == pytest.approx(float(fwd.Fy), rel=1e-12)


# ---------------------------------------------------------------------------- reader


def _write(tmp_path, text, name="t.tir"):
    p = tmp_path / name
    p.write_text(text)
    return p


@needs_ref
def test_reader_format_details(tmp_path):
    text = (REF / "MagicFormula52_Parameters.tir").read_text()
    vals = read_tir(REF / "MagicFormula52_Parameters.tir")
    assert vals["FITTYP"] == 6.0 and vals["TYRESIDE"] == "LEFT" and vals["PKY1"] == -29.1
    # lower-case keys, comments, D exponents, tables and quoted '$' are accepted
    text2 = text.replace("PKY1 = -2.91e1", "pky1 = -2.91D1 $ comment ! more").replace(
        "[UNITS]", "[UNITS]\nNAME = 'a $ b' ! c\n[SHAPE]\n{radial width}\n 1.0 0.0\n[UNITS]")
    vals2 = read_tir(_write(tmp_path, text2))
    assert vals2["PKY1"] == -29.1 and vals2["NAME"] == "a $ b"


@needs_ref
def test_reader_errors(tmp_path):
    text = (REF / "MagicFormula52_Parameters.tir").read_text()
    with pytest.raises(wmds.InputFileError, match="not found"):
        read_tir(tmp_path / "missing.tir")
    with pytest.raises(wmds.InputFileError, match="PCX1"):
        read_tir(_write(tmp_path, text.replace("PCX1 = 1.3605e0\n", "")))
    with pytest.raises(wmds.InputFileError, match=r"line \d+: PDX1 must be a number"):
        read_tir(_write(tmp_path, text.replace("PDX1 = 8.85e-1", "PDX1 = abc")))
    with pytest.raises(wmds.InputFileError, match="MF 6.1"):
        read_tir(_write(tmp_path, text.replace("FITTYP = 6", "FITTYP = 61")))
    with pytest.raises(wmds.InputFileError, match="unknown FITTYP"):
        read_tir(_write(tmp_path, text.replace("FITTYP = 6", "FITTYP = 7")))
    with pytest.raises(wmds.InputFileError, match="line 3"):
        read_tir(_write(tmp_path, "[MODEL]\nFITTYP = 6\nthis is garbage\n"))
    with pytest.raises(wmds.ParameterError, match="unknown coefficient"):
        MagicFormula.from_tir(REF / "MagicFormula52_Parameters.tir").replace(NOPE=1.0)
