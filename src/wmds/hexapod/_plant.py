"""The vertical model with hexapod, linearised, per degree of freedom (06-hexapod.md).

Two bodies per DoF (heave, pitch, roll): the hexapod bottom plate (HBP, mass or inertia
``m_B``) on the three linearised tyres, and the top plate (HTP, ``m_T``) moved by the hexapod
relative to it, ``z_T = z_B + z_H``. With the generalised tyre stiffness ``C`` and damping ``D``
of the DoF, ``M = m_B + m_T`` and the floor's generalised displacement ``h``:

    m_B z_B'' = C (h - z_B) + D (h' - z_B') - F_H,     m_T z_T'' = F_H,

so, with the hexapod locked (``z_H = 0``), the **disturbance behaviour**

    DB(s)  = Z_T / H = (D s + C) / (M s^2 + D s + C)

and, with the floor still (``h = 0``), the **manipulation reaction behaviour**

    MRB(s) = Z_T / Z_H = (m_B s^2 + D s + C) / (M s^2 + D s + C),

a pole pair at ``sqrt(C / M)`` and a lightly damped zero pair at ``sqrt(C / m_B)`` just above it.
Both are motion ratios: the same for displacements, velocities and accelerations (the IMU's
translational acceleration or rotational rate on both sides), so they are dimensionless; the
HTP acceleration is ``s^2`` times them. The bottom plate moves by ``Z_B = DB H - m_T s^2 /
(M s^2 + D s + C) Z_H`` (used by open-loop compensation).

Generalised coordinates: with the wheel-point map ``T`` (rows ``(1, -x_i, y_i)``) and the
per-tyre rolling stiffness ``k`` and damping ``d`` of the vertical model, ``C = k (T^T T)_jj``,
``D = d (T^T T)_jj`` and ``h = ((T^T T)^-1 T^T h_wheels)_j``: ``3 k`` in heave and ``k a^2 / 2``
in pitch and roll for the equilateral layout (where ``T^T T`` is diagonal and the DoFs decouple).
The HTP's inertias are the design's ``hexapod.top_plate_inertia_*``; the HBP keeps the rest of the
platform's inertia (about the platform's centre of gravity; the parallel-axis share of the HTP's
offset stays with the HBP, as in the thesis's decoupled model).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import control
import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._geometry import support_map
from wmds.design import Design
from wmds.vertical import VerticalParams

DOFS = ("heave", "pitch", "roll")
"""The degrees of freedom the vertical dynamics excite, in this order."""

WEIGHTINGS = {"heave": "Wk", "pitch": "We", "roll": "We"}
"""ISO 2631-1 frequency weighting of each DoF's HTP acceleration."""


@dataclass(frozen=True)
class DofPlant:
    """One DoF of the linearised vertical model with hexapod.

    Solid tyres (``belt_inertia = 0``): the bottom plate sits on the tyre's spring-damper
    ``C + D s``. Pneumatic tyres as rigid rings: the bottom plate sits on the sidewalls
    ``K_b = C + D s``, which carry the belt (``m_b``), which rolls on the residual spring-damper
    ``K_r = C_r + D_r s``. With the tyre force ``F = A(s) H - B(s) Z_B`` on the bottom plate,

        solid:  A = B = C + D s,
        rings:  A = K_b K_r / (m_b s^2 + K_b + K_r),   B = K_b (K_r + m_b s^2) / (m_b s^2 + K_b + K_r),

    and ``DB = A / (M s^2 + B)``, ``MRB = (m_B s^2 + B) / (M s^2 + B)``, ``Z_B / Z_H =
    -m_T s^2 / (M s^2 + B)`` (module docstring). The pole and zero pairs named below are the
    lowest-frequency pair of each (the body on its tyres); a ring adds its belt modes above.

    Attributes
    ----------
    dof : {"heave", "pitch", "roll"}
    base_inertia : float, kg or kg m^2
        Mass (heave) or inertia (pitch, roll) m_B of the hexapod bottom plate (rings: without
        the belts).
    top_inertia : float, kg or kg m^2
        Mass or inertia m_T of the top plate.
    stiffness : float, N/m or N m/rad
        Generalised tyre stiffness C (rolling; rings: the sidewalls).
    damping : float, N s/m or N m s/rad
        Generalised tyre damping D (rings: the sidewalls).
    belt_inertia : float, kg or kg m^2
        Generalised belt mass or inertia m_b of the rings (0: solid tyres).
    residual_stiffness, residual_damping : float
        Generalised residual spring C_r and damper D_r between belt and floor (rings only).
    """

    dof: str
    base_inertia: float
    top_inertia: float
    stiffness: float
    damping: float
    belt_inertia: float = 0.0
    residual_stiffness: float = 0.0
    residual_damping: float = 0.0

    def __post_init__(self) -> None:
        if self.dof not in DOFS:
            raise ParameterError(f"dof {self.dof!r}: use one of {', '.join(DOFS)}")
        for name in ("base_inertia", "top_inertia", "stiffness"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ParameterError(f"{self.dof} plant: {name} = {v!r} must be a positive number")
        for name in ("damping", "belt_inertia", "residual_damping"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise ParameterError(f"{self.dof} plant: {name} = {v!r} must be >= 0")
        if self.belt_inertia > 0.0 and not (math.isfinite(self.residual_stiffness) and self.residual_stiffness > 0.0):
            raise ParameterError(f"{self.dof} plant: a belt needs residual_stiffness > 0, "
                                 f"not {self.residual_stiffness!r}")

    @property
    def has_belt(self) -> bool:
        """True for rigid rings."""
        return self.belt_inertia > 0.0

    @property
    def total_inertia(self) -> float:
        """M = m_B + m_T."""
        return self.base_inertia + self.top_inertia

    @property
    def static_stiffness(self) -> float:
        """Static generalised tyre stiffness (rings: sidewalls and residual spring in series)."""
        if not self.has_belt:
            return self.stiffness
        return 1.0 / (1.0 / self.stiffness + 1.0 / self.residual_stiffness)

    # --- polynomials (highest power first) -------------------------------------------------

    def _polys(self):
        """Numerators of DB, MRB, Z_B / Z_H and their common denominator (module docstring,
        multiplied through by the belt's ``m_b s^2 + K_b + K_r``), computed once."""
        return self._poly_cache

    @functools.cached_property
    def _poly_cache(self):
        m, mb, mt = self.total_inertia, self.base_inertia, self.top_inertia
        kb = np.array([self.damping, self.stiffness])
        if not self.has_belt:
            den = np.polyadd([m, 0.0, 0.0], kb)
            return kb, np.polyadd([mb, 0.0, 0.0], kb), np.array([-mt, 0.0, 0.0]), den
        kr = np.array([self.residual_damping, self.residual_stiffness])
        belt = np.polyadd(np.polyadd([self.belt_inertia, 0.0, 0.0], kb), kr)
        b_num = np.polymul(kb, np.polyadd(kr, [self.belt_inertia, 0.0, 0.0]))
        den = np.polyadd(np.polymul([m, 0.0, 0.0], belt), b_num)
        mrb = np.polyadd(np.polymul([mb, 0.0, 0.0], belt), b_num)
        return np.polymul(kb, kr), mrb, np.polymul([-mt, 0.0, 0.0], belt), den

    @staticmethod
    def _low_pair(poly) -> tuple[float, float]:
        """Natural frequency (rad/s) and damping ratio of the two lowest-frequency roots."""
        r = np.roots(poly)
        r = r[np.argsort(np.abs(r))][:2]
        a0, a1 = float(np.real(r[0] * r[1])), float(-np.real(r[0] + r[1]))
        w = math.sqrt(max(a0, 0.0))
        return w, (a1 / (2.0 * w) if w > 0.0 else math.inf)

    @functools.cached_property
    def _pole_pair(self) -> tuple[float, float]:
        return self._low_pair(self._polys()[3])

    @functools.cached_property
    def _zero_pair(self) -> tuple[float, float]:
        return self._low_pair(self._polys()[1])

    @property
    def pole_radps(self) -> float:
        """Natural frequency of the MRB pole (= the DB resonance), rad/s: sqrt(C / M) for solid
        tyres."""
        return self._pole_pair[0]

    @property
    def pole_damping(self) -> float:
        """Damping ratio of the pole pair: D / (2 sqrt(C M)) for solid tyres."""
        return self._pole_pair[1]

    @property
    def zero_radps(self) -> float:
        """Natural frequency of the MRB zero pair, rad/s: sqrt(C / m_B) for solid tyres."""
        return self._zero_pair[0]

    @property
    def zero_damping(self) -> float:
        """Damping ratio of the MRB zero pair: D / (2 sqrt(C m_B)) for solid tyres."""
        return self._zero_pair[1]

    def deviated(self, frequency_factor: float = 1.0, damping_factor: float = 1.0) -> DofPlant:
        """The plant with its natural frequencies times ``frequency_factor`` (stiffnesses times its
        square) and its damping ratios times ``damping_factor`` (tyre wear, robustness maps)."""
        if not (frequency_factor > 0.0 and damping_factor >= 0.0):
            raise ParameterError("frequency_factor must be > 0 and damping_factor >= 0")
        f2, fd = frequency_factor**2, frequency_factor * damping_factor
        return replace(self, stiffness=self.stiffness * f2, damping=self.damping * fd,
                       residual_stiffness=self.residual_stiffness * f2, residual_damping=self.residual_damping * fd)

    # --- transfer functions (python-control) ---------------------------------------------

    def db(self) -> control.TransferFunction:
        """Disturbance behaviour Z_T / H (hexapod locked), dimensionless."""
        db, _, _, den = self._polys()
        return control.tf(db, den)

    def mrb(self) -> control.TransferFunction:
        """Manipulation reaction behaviour Z_T / Z_H (floor still), dimensionless."""
        _, mrb, _, den = self._polys()
        return control.tf(mrb, den)

    def mrb_base(self) -> control.TransferFunction:
        """Bottom-plate reaction Z_B / Z_H = -m_T s^2 / (M s^2 + B) (floor still)."""
        _, _, base, den = self._polys()
        return control.tf(base, den)

    # --- frequency responses (numpy, for sweeps) -----------------------------------------

    def _response(self, k: int, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        polys = self._polys()
        return np.polyval(polys[k], s) / np.polyval(polys[3], s)

    def db_response(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """DB(s) at complex frequencies ``s`` (rad/s)."""
        return self._response(0, s)

    def mrb_response(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """MRB(s) at complex frequencies ``s`` (rad/s)."""
        return self._response(1, s)

    def mrb_base_response(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """Z_B / Z_H at complex frequencies ``s`` (rad/s)."""
        return self._response(2, s)


@dataclass(frozen=True)
class HexapodPlant:
    """The three DoFs of the linearised vertical model with hexapod of a design.

    Attributes
    ----------
    heave, pitch, roll : DofPlant
    vertical : VerticalParams
        The tyre-sprung model the tyre stiffness and damping come from.
    """

    heave: DofPlant
    pitch: DofPlant
    roll: DofPlant
    vertical: VerticalParams

    @classmethod
    def from_design(cls, design: Design, vertical: VerticalParams | None = None) -> HexapodPlant:
        """Masses and inertias of HBP and HTP, and the linearised rolling tyres of ``design``
        (or of ``vertical``, e.g. a worn tyre's :class:`~wmds.vertical.VerticalParams`)."""
        vp = vertical or VerticalParams.from_design(design)
        h = design.hexapod
        t = support_map(vp.wheel_positions_m)
        ttt = np.diag(t.T @ t)
        m_t = h.top_plate_mass_kg
        tops = {"heave": m_t, "pitch": h.top_plate_inertia_pitch_kgm2, "roll": h.top_plate_inertia_roll_kgm2}
        jy, jx = vp.body_inertias_kgm2
        totals = {"heave": vp.body_mass_kg, "pitch": jy, "roll": jx}
        r = vp.ring
        if r is None:
            tyre = {"stiffness": vp.rolling_stiffness_npm, "damping": vp.damping_nspm}
        else:  # the rings per wheel unit, linearised at the static load
            tyre = {"stiffness": r.sidewall_stiffness_npm, "damping": r.sidewall_damping_nspm,
                    "belt_inertia": r.mass_kg, "residual_stiffness": r.residual_stiffness_npm(vp.static_load_n),
                    "residual_damping": r.residual_damping_nspm}
        plants = {dof: DofPlant(dof, totals[dof] - tops[dof], tops[dof], **{k: v * ttt[j] for k, v in tyre.items()})
                  for j, dof in enumerate(DOFS)}
        return cls(vertical=vp, **plants)

    def dof(self, name: str) -> DofPlant:
        """The plant of DoF ``name`` ("heave", "pitch" or "roll")."""
        if name not in DOFS:
            raise ParameterError(f"dof {name!r}: use one of {', '.join(DOFS)}")
        return getattr(self, name)

    def floor_coordinates(self, h_m: ArrayLike) -> NDArray[np.float64]:
        """Generalised floor displacements (heave m, pitch rad, roll rad) from the floor heights
        under the three wheels, ``(..., 3)``: ``(T^T T)^-1 T^T h``."""
        t = support_map(self.vertical.wheel_positions_m)
        return np.asarray(h_m, float) @ np.linalg.solve(t.T @ t, t.T).T
