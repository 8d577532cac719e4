"""Numba kernels of the tyre package: the Magic Formula (MF 5.2 and MF 6.1/6.2) and the transient-slip step.

The Magic Formula is written once, in :func:`mf_eval`, with numpy ufuncs and arithmetic only, so
the same source runs vectorised on broadcast numpy arrays (``MagicFormula.forces``) and compiled
by numba on scalars (:func:`mf52_all` / :func:`mf_all`, :func:`mf52_forces`) for the 1 kHz
platform loop. One parameter array holds either version: the flag ``MF_VERSION`` (52 or 61/62)
selects the MF 6.x branches inside the one source; MF 5.2 arrays take exactly the operations
they took before MF 6.1 existed (the pressure factors are exact ones, ``dpi = 0``).

Parameter array ``p``: float64, one entry per name of :data:`PARAMETER_NAMES` in that order
(``MagicFormula.as_array()`` builds it; :data:`PARAMETER_INDEX` maps a name to its index). The
compiled kernels evaluate at the inflation pressure stored in the array (``INFLPRES``, Pa).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

PARAMETER_NAMES: tuple[str, ...] = (
    "FNOMIN", "UNLOADED_RADIUS", "LONGVL", "VERTICAL_STIFFNESS", "BREFF", "DREFF", "FREFF",
    "Q_RE0", "Q_V1", "LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX", "LCY", "LMUY", "LEY",
    "LKY", "LHY", "LVY", "LTR", "LRES", "LXAL", "LYKA", "LVYKA", "LS", "LKYC", "LKZC", "LVMX",
    "LMX", "LMY", "LSGKP", "LSGAL", "PCX1", "PDX1", "PDX2", "PDX3", "PEX1", "PEX2", "PEX3",
    "PEX4", "PKX1", "PKX2", "PKX3", "PHX1", "PHX2", "PVX1", "PVX2", "RBX1", "RBX2", "RBX3",
    "RCX1", "REX1", "REX2", "RHX1", "PCY1", "PDY1", "PDY2", "PDY3", "PEY1", "PEY2", "PEY3",
    "PEY4", "PEY5", "PKY1", "PKY2", "PKY3", "PKY4", "PKY5", "PHY1", "PHY2", "PHY3", "PVY1",
    "PVY2", "PVY3", "PVY4", "RBY1", "RBY2", "RBY3", "RBY4", "RCY1", "REY1", "REY2", "RHY1",
    "RHY2", "RVY1", "RVY2", "RVY3", "RVY4", "RVY5", "RVY6", "QBZ1", "QBZ2", "QBZ3", "QBZ4",
    "QBZ5", "QBZ9", "QBZ10", "QCZ1", "QDZ1", "QDZ2", "QDZ3", "QDZ4", "QDZ6", "QDZ7", "QDZ8",
    "QDZ9", "QDZ10", "QDZ11", "QEZ1", "QEZ2", "QEZ3", "QEZ4", "QEZ5", "QHZ1", "QHZ2", "QHZ3",
    "QHZ4", "SSZ1", "SSZ2", "SSZ3", "SSZ4", "QSX1", "QSX2", "QSX3", "QSX4", "QSX5", "QSX6",
    "QSX7", "QSX8", "QSX9", "QSX10", "QSX11", "QSX12", "QSX13", "QSX14", "QSY1", "QSY2", "QSY3",
    "QSY4", "PTX1", "PTX2", "PTX3", "PTY1", "PTY2",
    # ---- MF 6.1/6.2 (appended: the MF 5.2 indices above are unchanged) ----
    "MF_VERSION", "NOMPRES", "INFLPRES", "PPX1", "PPX2", "PPX3", "PPX4", "PPY1", "PPY2", "PPY3",
    "PPY4", "PPY5", "PPZ1", "PPZ2", "PPMX1", "PKY6", "PKY7", "QSY5", "QSY6", "QSY7", "QSY8",
    "PFZ1", "LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS", "PCFX1", "PCFX2", "PCFX3", "PCFY1",
    "PCFY2", "PCFY3",
)
"""Coefficients of the parameter array, in order (upper-case ``.tir`` names, SI units).

``MF_VERSION`` is not a file key: 52 for MF 5.2 (FITTYP 5, 6, 21, PAC2002), 61 or 62 for
MF 6.1/6.2 (``MagicFormula`` sets it from ``fittyp``). ``INFLPRES`` is the pressure the compiled
kernels evaluate at."""

PARAMETER_DEFAULTS: dict[str, float] = {
    "Q_RE0": 1.0, "Q_V1": 0.0, "LFZO": 1.0, "LCX": 1.0, "LMUX": 1.0, "LEX": 1.0, "LKX": 1.0,
    "LHX": 1.0, "LVX": 1.0, "LCY": 1.0, "LMUY": 1.0, "LEY": 1.0, "LKY": 1.0, "LHY": 1.0,
    "LVY": 1.0, "LTR": 1.0, "LRES": 1.0, "LXAL": 1.0, "LYKA": 1.0, "LVYKA": 1.0, "LS": 1.0,
    "LKYC": 1.0, "LKZC": 1.0, "LVMX": 1.0, "LMX": 1.0, "LMY": 1.0, "LSGKP": 1.0, "LSGAL": 1.0,
    "PDX3": 0.0, "RBX3": 0.0, "PEY5": 0.0, "PKY4": 2.0, "PKY5": 0.0, "RBY4": 0.0, "QDZ10": 0.0,
    "QDZ11": 0.0, "QSX1": 0.0, "QSX2": 0.0, "QSX3": 0.0, "QSX4": 0.0, "QSX5": 0.0, "QSX6": 0.0,
    "QSX7": 0.0, "QSX8": 0.0, "QSX9": 0.0, "QSX10": 0.0, "QSX11": 0.0, "QSX12": 0.0,
    "QSX13": 0.0, "QSX14": 0.0, "QSY1": 0.0, "QSY2": 0.0, "QSY3": 0.0, "QSY4": 0.0,
    # MF 6.x entries: unused by MF 5.2; neutral for MF 6.x (no pressure effect, My ~ Fz as in
    # MF 5.2: QSY7 = 1). NOMPRES = 0 means "not given" (MF 5.2 only); INFLPRES defaults to NOMPRES.
    "MF_VERSION": 52.0, "NOMPRES": 0.0, "INFLPRES": 0.0, "PPX1": 0.0, "PPX2": 0.0, "PPX3": 0.0,
    "PPX4": 0.0, "PPY1": 0.0, "PPY2": 0.0, "PPY3": 0.0, "PPY4": 0.0, "PPY5": 0.0, "PPZ1": 0.0,
    "PPZ2": 0.0, "PPMX1": 0.0, "PKY6": 0.0, "PKY7": 0.0, "QSY5": 0.0, "QSY6": 0.0, "QSY7": 1.0,
    "QSY8": 0.0, "PFZ1": 0.0, "LONGITUDINAL_STIFFNESS": 0.0, "LATERAL_STIFFNESS": 0.0,
    "PCFX1": 0.0, "PCFX2": 0.0, "PCFX3": 0.0, "PCFY1": 0.0, "PCFY2": 0.0, "PCFY3": 0.0,
}
"""Neutral values of the optional coefficients; a name without a default is required by MF 5.2."""

PARAMETER_INDEX: dict[str, int] = {name: i for i, name in enumerate(PARAMETER_NAMES)}

# MF 5.2-only coefficients (MF 6.1 replaces PHY3 by PKY6/PKY7 and PTX/PTY by the carcass stiffnesses)
_MF52_ONLY = ("PHY3", "PTX1", "PTX2", "PTX3", "PTY1", "PTY2")
REQUIRED_MF52: tuple[str, ...] = tuple(n for n in PARAMETER_NAMES if n not in PARAMETER_DEFAULTS)
"""Coefficients an MF 5.2 parameter set must give (FITTYP 5, 6, 21 and PAC2002)."""
REQUIRED_MF61: tuple[str, ...] = tuple(n for n in REQUIRED_MF52 if n not in _MF52_ONLY) + (
    "NOMPRES", "LONGITUDINAL_STIFFNESS", "LATERAL_STIFFNESS", "PKY4", "PKY6", "PKY7",
    "PPX1", "PPX2", "PPX3", "PPX4", "PPY1", "PPY2", "PPY3", "PPY4", "PPY5", "PPZ1", "PPZ2",
)
"""Coefficients an MF 6.1/6.2 parameter set must give (FITTYP 61, 62): the MF 5.2 set without
PHY3 and PTX/PTY, plus the nominal pressure, the carcass stiffnesses of the relaxation lengths,
the MF 6.1 cornering/camber stiffness factors and the pressure coefficients."""

MF52_VERSION = 52.0
"""``MF_VERSION`` of an MF 5.2 array; any value above 60 selects the MF 6.1/6.2 equations."""
_MF6_THRESHOLD = 60.0
if PARAMETER_INDEX["INFLPRES"] != 149:  # pragma: no cover - guards the unpack lines of the MF 5.2 kernels
    raise RuntimeError("INFLPRES moved in PARAMETER_NAMES: update its index in mf52_eval, _mf52_jit and "
                       "_mf52_longitudinal_jit")

EPS = 1e-6
"""Regulariser of denominators (MFeval's epsilon, Pacejka 2012 eq. 4.E6a): Bx = Kxk/(Cx·Dx + ε),
By likewise, K'ya = Kya + ε, cos α' = Vcx/(Vc + ε)."""


def mf_eval(p, fz, kappa, alpha, gamma, vx, pressure):  # noqa: PLR0915 - one equation per line
    """Magic Formula steady-state forces and moments (ISO-W axes, MFeval useMode 221 semantics).

    MF 5.2 (``MF_VERSION`` = 52) or MF 6.1/6.2 (61, 62) by the flag in ``p``; equations as
    MFeval's ``Solver.m`` (Pacejka 2012 §4.3.2 with the TNO corrections it documents). The
    curvature factors E (Ex, Ey, Et, Exα, Eyκ) are capped at 1, the Magic Formula's validity
    condition, as MFeval.jl does in every mode and MATLAB MFeval with limit checks (useMode 1xx);
    nothing else is limited (see docs/tyre.md).

    Works on floats (numba) and on broadcast numpy arrays alike. ``pressure`` is the inflation
    pressure, Pa (only MF 6.x uses it: dpi = (pressure − NOMPRES)/NOMPRES; MF 5.2 has dpi = 0).
    Returns the tuple ``(Fx, Fy, Mz, Mx, My, Kxk, Kya, sigmax, sigmay, Re, mux, muy)``; see
    ``MagicFormula.forces`` for units.
    """
    # ---- parameters (index map: PARAMETER_NAMES) ----
    FNOMIN = p[0]
    UNLOADED_RADIUS = p[1]
    LONGVL = p[2]
    VERTICAL_STIFFNESS = p[3]
    BREFF = p[4]
    DREFF = p[5]
    FREFF = p[6]
    Q_RE0 = p[7]
    Q_V1 = p[8]
    LFZO = p[9]
    LCX = p[10]
    LMUX = p[11]
    LEX = p[12]
    LKX = p[13]
    LHX = p[14]
    LVX = p[15]
    LCY = p[16]
    LMUY = p[17]
    LEY = p[18]
    LKY = p[19]
    LHY = p[20]
    LVY = p[21]
    LTR = p[22]
    LRES = p[23]
    LXAL = p[24]
    LYKA = p[25]
    LVYKA = p[26]
    LS = p[27]
    LKYC = p[28]
    LKZC = p[29]
    LVMX = p[30]
    LMX = p[31]
    LMY = p[32]
    LSGKP = p[33]
    LSGAL = p[34]
    PCX1 = p[35]
    PDX1 = p[36]
    PDX2 = p[37]
    PDX3 = p[38]
    PEX1 = p[39]
    PEX2 = p[40]
    PEX3 = p[41]
    PEX4 = p[42]
    PKX1 = p[43]
    PKX2 = p[44]
    PKX3 = p[45]
    PHX1 = p[46]
    PHX2 = p[47]
    PVX1 = p[48]
    PVX2 = p[49]
    RBX1 = p[50]
    RBX2 = p[51]
    RBX3 = p[52]
    RCX1 = p[53]
    REX1 = p[54]
    REX2 = p[55]
    RHX1 = p[56]
    PCY1 = p[57]
    PDY1 = p[58]
    PDY2 = p[59]
    PDY3 = p[60]
    PEY1 = p[61]
    PEY2 = p[62]
    PEY3 = p[63]
    PEY4 = p[64]
    PEY5 = p[65]
    PKY1 = p[66]
    PKY2 = p[67]
    PKY3 = p[68]
    PKY4 = p[69]
    PKY5 = p[70]
    PHY1 = p[71]
    PHY2 = p[72]
    PHY3 = p[73]
    PVY1 = p[74]
    PVY2 = p[75]
    PVY3 = p[76]
    PVY4 = p[77]
    RBY1 = p[78]
    RBY2 = p[79]
    RBY3 = p[80]
    RBY4 = p[81]
    RCY1 = p[82]
    REY1 = p[83]
    REY2 = p[84]
    RHY1 = p[85]
    RHY2 = p[86]
    RVY1 = p[87]
    RVY2 = p[88]
    RVY3 = p[89]
    RVY4 = p[90]
    RVY5 = p[91]
    RVY6 = p[92]
    QBZ1 = p[93]
    QBZ2 = p[94]
    QBZ3 = p[95]
    QBZ4 = p[96]
    QBZ5 = p[97]
    QBZ9 = p[98]
    QBZ10 = p[99]
    QCZ1 = p[100]
    QDZ1 = p[101]
    QDZ2 = p[102]
    QDZ3 = p[103]
    QDZ4 = p[104]
    QDZ6 = p[105]
    QDZ7 = p[106]
    QDZ8 = p[107]
    QDZ9 = p[108]
    QDZ10 = p[109]
    QDZ11 = p[110]
    QEZ1 = p[111]
    QEZ2 = p[112]
    QEZ3 = p[113]
    QEZ4 = p[114]
    QEZ5 = p[115]
    QHZ1 = p[116]
    QHZ2 = p[117]
    QHZ3 = p[118]
    QHZ4 = p[119]
    SSZ1 = p[120]
    SSZ2 = p[121]
    SSZ3 = p[122]
    SSZ4 = p[123]
    QSX1 = p[124]
    QSX2 = p[125]
    QSX3 = p[126]
    QSX4 = p[127]
    QSX5 = p[128]
    QSX6 = p[129]
    QSX7 = p[130]
    QSX8 = p[131]
    QSX9 = p[132]
    QSX10 = p[133]
    QSX11 = p[134]
    QSX12 = p[135]
    QSX13 = p[136]
    QSX14 = p[137]
    QSY1 = p[138]
    QSY2 = p[139]
    QSY3 = p[140]
    QSY4 = p[141]
    PTX1 = p[142]
    PTX2 = p[143]
    PTX3 = p[144]
    PTY1 = p[145]
    PTY2 = p[146]
    MF_VERSION = p[147]
    NOMPRES = p[148]
    # INFLPRES (p[149]) is the default of ``pressure``: see mf52_eval
    PPX1 = p[150]
    PPX2 = p[151]
    PPX3 = p[152]
    PPX4 = p[153]
    PPY1 = p[154]
    PPY2 = p[155]
    PPY3 = p[156]
    PPY4 = p[157]
    PPY5 = p[158]
    PPZ1 = p[159]
    PPZ2 = p[160]
    PPMX1 = p[161]
    PKY6 = p[162]
    PKY7 = p[163]
    QSY5 = p[164]
    QSY6 = p[165]
    QSY7 = p[166]
    QSY8 = p[167]
    PFZ1 = p[168]
    LONGITUDINAL_STIFFNESS = p[169]
    LATERAL_STIFFNESS = p[170]
    PCFX1 = p[171]
    PCFX2 = p[172]
    PCFX3 = p[173]
    PCFY1 = p[174]
    PCFY2 = p[175]
    PCFY3 = p[176]
    R0 = UNLOADED_RADIUS
    mf6 = MF_VERSION > _MF6_THRESHOLD

    # ---- basic quantities (Pacejka 2012 4.E1-4.E8; no speed decay of friction) ----
    Fz = np.maximum(fz, 0.0)
    loaded = 1.0 * (Fz > 0.0)
    sv = 1.0 - 2.0 * (vx < 0.0)  # sign of Vcx; standstill counts as forward
    Fz0p = LFZO * FNOMIN
    dfz = (Fz - Fz0p) / Fz0p
    if mf6:
        dpi = (pressure - NOMPRES) / NOMPRES  # 4.E2b
    else:
        dpi = 0.0  # MF 5.2: no pressure terms (every pressure factor below is exactly 1)
    ta = np.tan(alpha)
    a_s = ta * sv  # alpha* = tan(alpha) sign(Vcx)
    g_s = np.sin(gamma)  # gamma* = sin(gamma)
    vsy = ta * np.abs(vx)
    cos_ap = vx / (np.sqrt(vx * vx + vsy * vsy) + EPS)  # cos(alpha'), 4.E6

    # ---- pure longitudinal slip (4.E9-4.E18; pressure: PPX1..PPX4) ----
    Cx = PCX1 * LCX
    mux = ((PDX1 + PDX2 * dfz) * (1.0 + PPX3 * dpi + PPX4 * dpi * dpi) * (1.0 - PDX3 * gamma * gamma)
           * LMUX * loaded)
    Dx = mux * Fz
    Kxk = Fz * (PKX1 + PKX2 * dfz) * np.exp(PKX3 * dfz) * (1.0 + PPX1 * dpi + PPX2 * dpi * dpi) * LKX
    Bx = Kxk / (Cx * Dx + EPS * (1.0 - 2.0 * (Dx < 0.0)))
    SHx = (PHX1 + PHX2 * dfz) * LHX
    SVx = Fz * (PVX1 + PVX2 * dfz) * LVX * LMUX
    kx = kappa + SHx
    Ex = np.minimum((PEX1 + PEX2 * dfz + PEX3 * dfz * dfz) * (1.0 - PEX4 * np.sign(kx)) * LEX, 1.0)
    bk = Bx * kx
    Fx0 = (Dx * np.sin(Cx * np.arctan(bk - Ex * (bk - np.arctan(bk)))) + SVx) * sv

    # ---- pure lateral slip (4.E19-4.E30; MF 5.2 camber shift PHY3, MF 6.1 camber stiffness Kyg0) ----
    Kya = (PKY1 * Fz0p * (1.0 + PPY1 * dpi) * (1.0 - PKY3 * np.abs(g_s))
           * np.sin(PKY4 * np.arctan(Fz / (Fz0p * ((PKY2 + PKY5 * g_s * g_s) * (1.0 + PPY2 * dpi))))) * LKY)
    Kyap = Kya + EPS * (1.0 - 2.0 * (Kya < 0.0))  # K'ya, 4.E39 (sign(0) taken as +1)
    SVyg = Fz * (PVY3 + PVY4 * dfz) * g_s * LKYC * LMUY
    if mf6:
        Kyg0 = Fz * (PKY6 + PKY7 * dfz) * (1.0 + PPY5 * dpi) * LKYC  # 4.E30
        SHy = (PHY1 + PHY2 * dfz) * LHY + (Kyg0 * g_s - SVyg) / Kyap  # 4.E27
    else:
        SHy = (PHY1 + PHY2 * dfz) * LHY + PHY3 * g_s * LKYC
    SVy = Fz * (PVY1 + PVY2 * dfz) * LVY * LMUY + SVyg
    ay = a_s + SHy
    Cy = PCY1 * LCY
    muy = ((PDY1 + PDY2 * dfz) * (1.0 + PPY3 * dpi + PPY4 * dpi * dpi) * (1.0 - PDY3 * g_s * g_s) * LMUY
           * loaded)
    Dy = muy * Fz
    Ey = np.minimum((PEY1 + PEY2 * dfz) * (1.0 + PEY5 * g_s * g_s - (PEY3 + PEY4 * g_s) * np.sign(ay)) * LEY,
                    1.0)
    By = Kya / (Cy * Dy + EPS * (1.0 - 2.0 * (Dy < 0.0)))
    ba = By * ay
    Fy0 = (Dy * np.sin(Cy * np.arctan(ba - Ey * (ba - np.arctan(ba)))) + SVy) * sv

    # ---- combined slip, longitudinal (4.E50-4.E57) ----
    Exa = np.minimum(REX1 + REX2 * dfz, 1.0)
    Bxa = (RBX1 + RBX3 * g_s * g_s) * np.cos(np.arctan(RBX2 * kappa)) * LXAL
    b0 = Bxa * RHX1
    b1 = Bxa * (a_s + RHX1)
    Gxa0 = np.cos(RCX1 * np.arctan(b0 - Exa * (b0 - np.arctan(b0))))
    Gxa = np.cos(RCX1 * np.arctan(b1 - Exa * (b1 - np.arctan(b1)))) / Gxa0
    Fx = Gxa * Fx0

    # ---- combined slip, lateral (4.E58-4.E67) ----
    DVyk = muy * Fz * (RVY1 + RVY2 * dfz + RVY3 * g_s) * np.cos(np.arctan(RVY4 * a_s))
    SVyk = DVyk * np.sin(RVY5 * np.arctan(RVY6 * kappa)) * LVYKA
    SHyk = RHY1 + RHY2 * dfz
    Eyk = np.minimum(REY1 + REY2 * dfz, 1.0)
    Byk = (RBY1 + RBY4 * g_s * g_s) * np.cos(np.arctan(RBY2 * (a_s - RBY3))) * LYKA
    c0 = Byk * SHyk
    c1 = Byk * (kappa + SHyk)
    Gyk0 = np.cos(RCY1 * np.arctan(c0 - Eyk * (c0 - np.arctan(c0))))
    Gyk = np.cos(RCY1 * np.arctan(c1 - Eyk * (c1 - np.arctan(c1)))) / Gyk0
    Fy = Gyk * Fy0 + SVyk

    # ---- aligning moment (4.E31-4.E49, combined 4.E71-4.E78; pressure: PPZ1, PPZ2) ----
    ar = a_s + SHy + SVy / Kyap
    at = a_s + QHZ1 + QHZ2 * dfz + (QHZ3 + QHZ4 * dfz) * g_s
    Bt = (QBZ1 + QBZ2 * dfz + QBZ3 * dfz * dfz) * (1.0 + QBZ4 * gamma + QBZ5 * np.abs(gamma)) * LKY / LMUY
    Ct = QCZ1
    Dt = ((QDZ1 + QDZ2 * dfz) * (1.0 - PPZ1 * dpi) * (1.0 + QDZ3 * gamma + QDZ4 * gamma * gamma) * Fz
          * (R0 / Fz0p) * LTR)
    Et = np.minimum((QEZ1 + QEZ2 * dfz + QEZ3 * dfz * dfz)
                    * (1.0 + (QEZ4 + QEZ5 * g_s) * (2.0 / math.pi) * np.arctan(Bt * Ct * at)), 1.0)
    Br = QBZ9 * LKY / LMUY + QBZ10 * By * Cy
    Dr = (Fz * R0 * ((QDZ6 + QDZ7 * dfz) * LRES
                     + ((QDZ8 + QDZ9 * dfz) * (1.0 + PPZ2 * dpi) + (QDZ10 + QDZ11 * dfz) * np.abs(g_s)) * g_s
                     * LKZC)
          * LMUY * sv * np.cos(a_s))
    rk = (Kxk / Kyap) * kappa
    tr = np.tan(ar)
    tt = np.tan(at)
    ar_eq = np.arctan(np.sqrt(tr * tr + rk * rk)) * np.sign(ar)
    at_eq = np.arctan(np.sqrt(tt * tt + rk * rk)) * np.sign(at)
    s = R0 * (SSZ1 + SSZ2 * (Fy / FNOMIN) + (SSZ3 + SSZ4 * dfz) * gamma) * LS
    Mzr = Dr * np.cos(np.arctan(Br * ar_eq))
    bt = Bt * at_eq
    t = Dt * np.cos(Ct * np.arctan(bt - Et * (bt - np.arctan(bt)))) * cos_ap * LFZO
    if mf6:
        # MF 6.1 form Mz = -t·Fy' + Mzr + s·Fx with Fy' = Gyk·Fy0(gamma = 0) (4.E71-4.E74)
        Kya_g0 = (PKY1 * Fz0p * (1.0 + PPY1 * dpi)
                  * np.sin(PKY4 * np.arctan(Fz / (Fz0p * (PKY2 * (1.0 + PPY2 * dpi))))) * LKY)
        ay_g0 = a_s + (PHY1 + PHY2 * dfz) * LHY
        Dy_g0 = (PDY1 + PDY2 * dfz) * (1.0 + PPY3 * dpi + PPY4 * dpi * dpi) * LMUY * loaded * Fz
        Ey_g0 = np.minimum((PEY1 + PEY2 * dfz) * (1.0 - PEY3 * np.sign(ay_g0)) * LEY, 1.0)
        By_g0 = Kya_g0 / (Cy * Dy_g0 + EPS * (1.0 - 2.0 * (Dy_g0 < 0.0)))
        ba_g0 = By_g0 * ay_g0
        Fy0_g0 = (Dy_g0 * np.sin(Cy * np.arctan(ba_g0 - Ey_g0 * (ba_g0 - np.arctan(ba_g0))))
                  + Fz * (PVY1 + PVY2 * dfz) * LVY * LMUY) * sv
        Mz = -t * (Gyk * Fy0_g0) + Mzr + s * Fx
    else:
        # MF 5.2 form -t(Fy - SVyk) + Mzr + s·Fx
        Mz = -t * (Fy - SVyk) + Mzr + s * Fx

    # ---- overturning moment (TNO MF-Tyre manual form, as in MFeval; pressure: PPMX1) ----
    fzn = Fz / FNOMIN
    fyn = Fy / FNOMIN
    Mx = (R0 * Fz * LMX * (QSX1 * LVMX - QSX2 * gamma * (1.0 + PPMX1 * dpi) + QSX3 * fyn
                           + QSX4 * np.cos(QSX5 * np.arctan((QSX6 * fzn) ** 2))
                           * np.sin(QSX7 * gamma + QSX8 * np.arctan(QSX9 * fyn))
                           + QSX10 * np.arctan(QSX11 * fzn) * gamma)
          + R0 * LMX * (Fy * (QSX13 + QSX14 * np.abs(gamma)) - Fz * QSX12 * gamma * np.abs(gamma)))

    # ---- rolling-resistance moment; zero at standstill and at lift-off ----
    vn = vx / LONGVL
    if mf6:
        # MF 6.1 form (Pacejka 2012 A48 as MFeval): load exponent QSY7, pressure exponent QSY8
        My = (-R0 * FNOMIN * LMY * (QSY1 + QSY2 * Fx / FNOMIN + QSY3 * np.abs(vn) + QSY4 * vn ** 4
                                    + (QSY5 + QSY6 * fzn) * gamma * gamma)
              * (fzn ** QSY7 * (pressure / NOMPRES) ** QSY8) * loaded * sv * (1.0 * (vx != 0.0)))
    else:
        # MF 5.2 form
        My = (-R0 * Fz * LMY * (QSY1 + QSY2 * Fx / FNOMIN + QSY3 * np.abs(vn) + QSY4 * vn ** 4)
              * sv * (1.0 * (vx != 0.0)))

    # ---- effective rolling radius (MF-Tyre; omega from kappa if Q_V1 != 0; pressure: PFZ1) ----
    rdefl = ((FNOMIN / (VERTICAL_STIFFNESS * (1.0 + PFZ1 * dpi)))
             * (DREFF * np.arctan(BREFF * fzn) + FREFF * fzn))
    Re = R0 * Q_RE0 - rdefl
    if Q_V1 != 0.0:
        Re = 0.965 * R0 + 0.0 * Re
        for _ in range(30):
            omega = (1.0 + kappa) * vx / Re
            Re = R0 * (Q_RE0 + Q_V1 * (omega * R0 / LONGVL) ** 2) - rdefl

    # ---- relaxation lengths ----
    if mf6:
        # MF 6.1: slip stiffness over the carcass stiffness (LONGITUDINAL/LATERAL_STIFFNESS, PCFX/PCFY)
        cxs = LONGITUDINAL_STIFFNESS * (1.0 + PCFX1 * dfz + PCFX2 * dfz * dfz) * (1.0 + PCFX3 * dpi)
        cys = LATERAL_STIFFNESS * (1.0 + PCFY1 * dfz + PCFY2 * dfz * dfz) * (1.0 + PCFY3 * dpi)
        sigmax = np.abs(Kxk / cxs)
        sigmay = np.abs(Kya / cys)
    else:
        # MF 5.2: PTX, PTY
        sigmax = (PTX1 + PTX2 * dfz) * np.exp(-PTX3 * dfz) * LSGKP * R0 * Fz / FNOMIN
        sigmay = (PTY1 * np.sin(2.0 * np.arctan(Fz / (PTY2 * Fz0p))) * (1.0 - PKY3 * np.abs(gamma))
                  * R0 * LFZO * LSGAL)

    return Fx, Fy, Mz, Mx, My, Kxk, Kya, sigmax, sigmay, Re, mux, muy


def mf52_eval(p, fz, kappa, alpha, gamma, vx):
    """Plain-Python twin of :func:`mf52_all`: :func:`mf_eval` at the array's ``INFLPRES``.

    Works on floats and broadcast numpy arrays; the name is historical, it evaluates whichever
    version ``p`` holds (MF 5.2 or MF 6.1/6.2).
    """
    INFLPRES = p[149]
    return mf_eval(p, fz, kappa, alpha, gamma, vx, INFLPRES)


_mf_jit = njit(cache=True)(mf_eval)


@njit(cache=True)
def _mf52_jit(p, fz, kappa, alpha, gamma, vx):  # pragma: no cover - jitted
    """Compiled :func:`mf52_eval` (the array's inflation pressure)."""
    INFLPRES = p[149]
    return _mf_jit(p, fz, kappa, alpha, gamma, vx, INFLPRES)


@njit(cache=True)
def mf52_all(p, fz, kappa, alpha, gamma, vx):  # pragma: no cover - jitted
    """Scalar Magic Formula: ``(Fx, Fy, Mz, Mx, My, Kxk, Kya, sigmax, sigmay, Re, mux, muy)``.

    Evaluates whichever version ``p`` holds (MF 5.2, or MF 6.1/6.2 at the array's ``INFLPRES``);
    the name is historical, :data:`mf_all` is the same kernel. Arguments as :func:`mf52_forces`.
    """
    return _mf52_jit(p, fz, kappa, alpha, gamma, vx)


mf_all = mf52_all
"""Alias of :func:`mf52_all` (the kernel evaluates MF 5.2 and MF 6.1/6.2 arrays alike)."""


@njit(cache=True)
def mf52_forces(p, fz, kappa, alpha, gamma, vx):  # pragma: no cover - jitted
    """Scalar Magic Formula forces ``(Fx, Fy, Mz)`` in N, N, N·m (ISO-W axes; MF 5.2 or 6.1/6.2).

    Parameters
    ----------
    p : ndarray, float64
        Parameter array, ``MagicFormula.as_array()`` (index map ``PARAMETER_INDEX``).
    fz : float, N
        Vertical load (negative is taken as zero).
    kappa : float, -
        Longitudinal slip.
    alpha : float, rad
        Slip angle (ISO-W: positive alpha gives negative Fy).
    gamma : float, rad
        Inclination angle.
    vx : float, m/s
        Longitudinal speed of the wheel centre (its sign matters; no division by it).
    """
    r = _mf52_jit(p, fz, kappa, alpha, gamma, vx)
    return r[0], r[1], r[2]


# ---------------------------------------------------------------------------------------------
# transient slip: contact-patch deflections relaxed in travelled distance
# ---------------------------------------------------------------------------------------------


@njit(cache=True)
def _relax_one(q, vs, vx, sigma, dt, q_max):  # pragma: no cover - jitted
    """Exact step of dq/dt = -vs - |vx| q / sigma over dt (vs, vx, sigma held), then |q| <= q_max."""
    x = abs(vx) * dt / sigma
    e = math.exp(-x)
    phi = 1.0 - 0.5 * x if x < 1e-8 else -math.expm1(-x) / x  # (1 - e^-x)/x
    q = q * e - vs * dt * phi
    if q > q_max:
        q = q_max
    elif q < -q_max:
        q = -q_max
    return q


@njit(cache=True)
def relaxed_slip_step(u, v, vsx, vsy, vx, sigma_x, sigma_y, dt, kappa_max, tan_alpha_max,
                      sigma_min):  # pragma: no cover - jitted
    """One step of the transient-slip model; returns ``(u, v, kappa', tan alpha')``.

    ``du/dt = -Vsx - |Vx| u/sigma_x``, ``kappa' = u/sigma_x``;
    ``dv/dt = -Vsy - |Vx| v/sigma_y``, ``tan alpha' = -v/sigma_y``; sigma floored at sigma_min;
    ``|kappa'| <= kappa_max``, ``|tan alpha'| <= tan_alpha_max`` (contact patch fully sliding).
    """
    sx = max(sigma_x, sigma_min)
    sy = max(sigma_y, sigma_min)
    u = _relax_one(u, vsx, vx, sx, dt, kappa_max * sx)
    v = _relax_one(v, vsy, vx, sy, dt, tan_alpha_max * sy)
    return u, v, u / sx, -v / sy


@njit(cache=True)
def relaxed_slip_run(u0, v0, vsx, vsy, vx, sigma_x, sigma_y, dt, kappa_max, tan_alpha_max,
                     sigma_min):  # pragma: no cover - jitted
    """Run :func:`relaxed_slip_step` over sample arrays (all of length n); returns u, v, kappa', tan alpha'."""
    n = vsx.shape[0]
    u = np.empty(n)
    v = np.empty(n)
    k = np.empty(n)
    ta = np.empty(n)
    uu = u0
    vv = v0
    for i in range(n):
        uu, vv, k[i], ta[i] = relaxed_slip_step(uu, vv, vsx[i], vsy[i], vx[i], sigma_x[i], sigma_y[i],
                                                dt, kappa_max, tan_alpha_max, sigma_min)
        u[i] = uu
        v[i] = vv
    return u, v, k, ta


# ---------------------------------------------------------------------------------------------
# isolated wheel at constant drive torque on a drum (indirect disturbances of a rough floor)
# ---------------------------------------------------------------------------------------------


@njit(cache=True)
def _mf52_longitudinal_jit(p, fz, kappa, vx):  # pragma: no cover - jitted
    """Pure longitudinal Magic Formula (slip angle and inclination zero): ``(Fx, sigma_x, Re)``.

    The three outputs of ``_mf52_jit(p, fz, kappa, 0.0, 0.0, vx)`` that the drum rig
    (:func:`constant_torque_run`) uses, ``r[0]``, ``r[7]`` and ``r[9]``, with only the equations
    they need: those of :func:`mf_eval`, line for line and in the same order of operations, so the
    values are the same bit for bit. With alpha = gamma = 0 the combined-slip weighting is exactly
    one (Gxa = Gxa0 / Gxa0, its two arguments being equal: alpha* = 0, gamma* = 0), so Fx = Fx0;
    the camber factor of the friction, 1 - PDX3 gamma^2, is exactly one and left out. Evaluates
    whichever version ``p`` holds, as ``_mf52_jit`` does (MF 5.2, or MF 6.1/6.2 at the array's
    ``INFLPRES``).

    Parameters
    ----------
    p : ndarray, float64
        Parameter array, ``MagicFormula.as_array()`` (index map ``PARAMETER_INDEX``).
    fz : float, N
        Vertical load (negative is taken as zero).
    kappa : float, -
        Longitudinal slip.
    vx : float, m/s
        Longitudinal speed of the wheel centre (its sign matters; no division by it).

    Returns
    -------
    fx : float, N
        Longitudinal force (ISO-W, positive driving).
    sigma_x : float, m
        Longitudinal relaxation length.
    re : float, m
        Effective rolling radius.
    """
    # ---- parameters (index map: PARAMETER_NAMES; the subset the three outputs need) ----
    FNOMIN = p[0]
    UNLOADED_RADIUS = p[1]
    LONGVL = p[2]
    VERTICAL_STIFFNESS = p[3]
    BREFF = p[4]
    DREFF = p[5]
    FREFF = p[6]
    Q_RE0 = p[7]
    Q_V1 = p[8]
    LFZO = p[9]
    LCX = p[10]
    LMUX = p[11]
    LEX = p[12]
    LKX = p[13]
    LHX = p[14]
    LVX = p[15]
    LSGKP = p[33]
    PCX1 = p[35]
    PDX1 = p[36]
    PDX2 = p[37]
    PEX1 = p[39]
    PEX2 = p[40]
    PEX3 = p[41]
    PEX4 = p[42]
    PKX1 = p[43]
    PKX2 = p[44]
    PKX3 = p[45]
    PHX1 = p[46]
    PHX2 = p[47]
    PVX1 = p[48]
    PVX2 = p[49]
    PTX1 = p[142]
    PTX2 = p[143]
    PTX3 = p[144]
    MF_VERSION = p[147]
    NOMPRES = p[148]
    INFLPRES = p[149]
    PPX1 = p[150]
    PPX2 = p[151]
    PPX3 = p[152]
    PPX4 = p[153]
    PFZ1 = p[168]
    LONGITUDINAL_STIFFNESS = p[169]
    PCFX1 = p[171]
    PCFX2 = p[172]
    PCFX3 = p[173]
    R0 = UNLOADED_RADIUS
    mf6 = MF_VERSION > _MF6_THRESHOLD

    # ---- basic quantities (as mf_eval) ----
    Fz = np.maximum(fz, 0.0)
    loaded = 1.0 * (Fz > 0.0)
    sv = 1.0 - 2.0 * (vx < 0.0)  # sign of Vcx; standstill counts as forward
    Fz0p = LFZO * FNOMIN
    dfz = (Fz - Fz0p) / Fz0p
    if mf6:
        dpi = (INFLPRES - NOMPRES) / NOMPRES  # 4.E2b
    else:
        dpi = 0.0  # MF 5.2: no pressure terms (every pressure factor below is exactly 1)

    # ---- pure longitudinal slip (4.E9-4.E18), gamma = 0; combined slip: Gxa = 1, Fx = Fx0 ----
    Cx = PCX1 * LCX
    mux = (PDX1 + PDX2 * dfz) * (1.0 + PPX3 * dpi + PPX4 * dpi * dpi) * LMUX * loaded
    Dx = mux * Fz
    Kxk = Fz * (PKX1 + PKX2 * dfz) * np.exp(PKX3 * dfz) * (1.0 + PPX1 * dpi + PPX2 * dpi * dpi) * LKX
    Bx = Kxk / (Cx * Dx + EPS * (1.0 - 2.0 * (Dx < 0.0)))
    SHx = (PHX1 + PHX2 * dfz) * LHX
    SVx = Fz * (PVX1 + PVX2 * dfz) * LVX * LMUX
    kx = kappa + SHx
    Ex = np.minimum((PEX1 + PEX2 * dfz + PEX3 * dfz * dfz) * (1.0 - PEX4 * np.sign(kx)) * LEX, 1.0)
    bk = Bx * kx
    Fx = (Dx * np.sin(Cx * np.arctan(bk - Ex * (bk - np.arctan(bk)))) + SVx) * sv

    # ---- effective rolling radius (MF-Tyre; omega from kappa if Q_V1 != 0; pressure: PFZ1) ----
    fzn = Fz / FNOMIN
    rdefl = ((FNOMIN / (VERTICAL_STIFFNESS * (1.0 + PFZ1 * dpi)))
             * (DREFF * np.arctan(BREFF * fzn) + FREFF * fzn))
    Re = R0 * Q_RE0 - rdefl
    if Q_V1 != 0.0:
        Re = 0.965 * R0 + 0.0 * Re
        for _ in range(30):
            omega = (1.0 + kappa) * vx / Re
            Re = R0 * (Q_RE0 + Q_V1 * (omega * R0 / LONGVL) ** 2) - rdefl

    # ---- longitudinal relaxation length ----
    if mf6:
        cxs = LONGITUDINAL_STIFFNESS * (1.0 + PCFX1 * dfz + PCFX2 * dfz * dfz) * (1.0 + PCFX3 * dpi)
        sigmax = np.abs(Kxk / cxs)
    else:
        sigmax = (PTX1 + PTX2 * dfz) * np.exp(-PTX3 * dfz) * LSGKP * R0 * Fz / FNOMIN

    return Fx, sigmax, Re


@njit(cache=True)
def constant_torque_run(p, fz, torque, speed, dt, inertia, omega0, u0, sigma_min, kappa_max,
                        fx_out, substeps=1):  # pragma: no cover - jitted
    """Wheel with inertia ``inertia`` driven by ``torque`` on a surface moving at ``speed`` > 0.

    Per sub-step (``substeps`` per sample of ``fz``, the load held): Magic Formula at the relaxed
    slip u / sigma_x (sigma_x of the previous sub-step) and the load; wheel spin
    J omega' = T - Fx Re (semi-implicit: omega first, then the contact-patch deflection from
    du/dt = -(V - omega Re) - V u / sigma_x, exact step). Writes the sample's mean Fx (N) to
    ``fx_out``; returns the final (omega, u).
    """
    omega = omega0
    u = u0
    h = dt / substeps
    sx = max(_mf52_longitudinal_jit(p, fz[0], 0.0, speed)[1], sigma_min)
    for k in range(fz.shape[0]):
        acc = 0.0
        for _ in range(substeps):
            fx, sigma_x, re = _mf52_longitudinal_jit(p, fz[k], u / sx, speed)
            sx = max(sigma_x, sigma_min)
            acc += fx
            omega += h * (torque - fx * re) / inertia
            u = _relax_one(u, speed - omega * re, speed, sx, h, kappa_max * sx)
        fx_out[k] = acc / substeps
    return omega, u


@njit(cache=True)
def rolling_vertical_force(c1, c2, rho, static_load, static_deflection, damping, contact_loss,
                           delta, delta_dot):  # pragma: no cover - jitted
    """Vertical force of a rolling tyre, N (``_vertical.VerticalCharacteristic``'s rolling law).

    ``delta`` is the additional deflection from the static point (m), d = d_s + delta the
    geometric one, F(x) = c1 x^2 + c2 x the static law.

    - d >= d_s (loaded beyond the operating point): F_s + rho [F(d) - F(d_s)];
    - 0 < d < d_s (unloading): the quadratic a d^2 + b d through the origin with the rolling law's
      value F_s and slope k_r = rho F'(d_s) at d_s: a = (k_r d_s - F_s) / d_s^2,
      b = 2 F_s / d_s - k_r (the static law itself for rho = 1; monotone for every rho in (0, 1]);
    - d <= 0: no deflection, no force with ``contact_loss``; without it the tangent b d.

    plus the damping d delta_dot; with ``contact_loss`` (non-zero) the force never pulls. Contact
    thus ends where the geometric deflection ends, and the rolling stiffness at the operating point
    is rho F'(d_s).
    """
    ds = static_deflection
    d_tot = ds + delta
    if d_tot >= ds:
        f = static_load + rho * (c1 * (d_tot * d_tot - ds * ds) + c2 * (d_tot - ds))
    else:
        k_r = rho * (2.0 * c1 * ds + c2)
        b = 2.0 * static_load / ds - k_r
        if d_tot > 0.0:
            a = (k_r * ds - static_load) / (ds * ds)
            f = a * d_tot * d_tot + b * d_tot
        elif contact_loss != 0.0:
            return 0.0
        else:
            f = b * d_tot
    f += damping * delta_dot
    if contact_loss != 0.0 and f < 0.0:
        return 0.0
    return f
