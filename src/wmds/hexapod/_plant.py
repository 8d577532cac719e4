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

    Attributes
    ----------
    dof : {"heave", "pitch", "roll"}
    base_inertia : float, kg or kg m^2
        Mass (heave) or inertia (pitch, roll) m_B of the hexapod bottom plate.
    top_inertia : float, kg or kg m^2
        Mass or inertia m_T of the top plate.
    stiffness : float, N/m or N m/rad
        Generalised tyre stiffness C (rolling).
    damping : float, N s/m or N m s/rad
        Generalised tyre damping D.
    """

    dof: str
    base_inertia: float
    top_inertia: float
    stiffness: float
    damping: float

    def __post_init__(self) -> None:
        if self.dof not in DOFS:
            raise ParameterError(f"dof {self.dof!r}: use one of {', '.join(DOFS)}")
        for name in ("base_inertia", "top_inertia", "stiffness"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ParameterError(f"{self.dof} plant: {name} = {v!r} must be a positive number")
        if not (math.isfinite(self.damping) and self.damping >= 0.0):
            raise ParameterError(f"{self.dof} plant: damping = {self.damping!r} must be >= 0")

    @property
    def total_inertia(self) -> float:
        """M = m_B + m_T."""
        return self.base_inertia + self.top_inertia

    @property
    def pole_radps(self) -> float:
        """Natural frequency sqrt(C / M) of the MRB pole (= the DB resonance), rad/s."""
        return math.sqrt(self.stiffness / self.total_inertia)

    @property
    def pole_damping(self) -> float:
        """Damping ratio D / (2 sqrt(C M)) of the pole pair."""
        return self.damping / (2.0 * math.sqrt(self.stiffness * self.total_inertia))

    @property
    def zero_radps(self) -> float:
        """Natural frequency sqrt(C / m_B) of the MRB zero pair, rad/s."""
        return math.sqrt(self.stiffness / self.base_inertia)

    @property
    def zero_damping(self) -> float:
        """Damping ratio D / (2 sqrt(C m_B)) of the MRB zero pair."""
        return self.damping / (2.0 * math.sqrt(self.stiffness * self.base_inertia))

    def deviated(self, frequency_factor: float = 1.0, damping_factor: float = 1.0) -> DofPlant:
        """The plant with its natural frequencies times ``frequency_factor`` (stiffness times its
        square) and its damping ratios times ``damping_factor`` (tyre wear, robustness maps)."""
        if not (frequency_factor > 0.0 and damping_factor >= 0.0):
            raise ParameterError("frequency_factor must be > 0 and damping_factor >= 0")
        return replace(self, stiffness=self.stiffness * frequency_factor**2,
                       damping=self.damping * frequency_factor * damping_factor)

    # --- transfer functions (python-control) ---------------------------------------------

    def _den(self) -> list[float]:
        return [self.total_inertia, self.damping, self.stiffness]

    def db(self) -> control.TransferFunction:
        """Disturbance behaviour Z_T / H (hexapod locked), dimensionless."""
        return control.tf([self.damping, self.stiffness], self._den())

    def mrb(self) -> control.TransferFunction:
        """Manipulation reaction behaviour Z_T / Z_H (floor still), dimensionless."""
        return control.tf([self.base_inertia, self.damping, self.stiffness], self._den())

    def mrb_base(self) -> control.TransferFunction:
        """Bottom-plate reaction Z_B / Z_H = -m_T s^2 / (M s^2 + D s + C) (floor still)."""
        return control.tf([-self.top_inertia, 0.0, 0.0], self._den())

    # --- frequency responses (numpy, for sweeps) -----------------------------------------

    def db_response(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """DB(s) at complex frequencies ``s`` (rad/s)."""
        return (self.damping * s + self.stiffness) / (self.total_inertia * s * s + self.damping * s + self.stiffness)

    def mrb_response(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """MRB(s) at complex frequencies ``s`` (rad/s)."""
        den = self.total_inertia * s * s + self.damping * s + self.stiffness
        return (self.base_inertia * s * s + self.damping * s + self.stiffness) / den

    def mrb_base_response(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """Z_B / Z_H at complex frequencies ``s`` (rad/s)."""
        return -self.top_inertia * s * s / (self.total_inertia * s * s + self.damping * s + self.stiffness)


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
        k, d = vp.rolling_stiffness_npm, vp.damping_nspm
        m_t = h.top_plate_mass_kg
        tops = {"heave": m_t, "pitch": h.top_plate_inertia_pitch_kgm2, "roll": h.top_plate_inertia_roll_kgm2}
        totals = {"heave": vp.mass_kg, "pitch": vp.inertia_pitch_kgm2, "roll": vp.inertia_roll_kgm2}
        plants = {dof: DofPlant(dof, totals[dof] - tops[dof], tops[dof], k * ttt[j], d * ttt[j])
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
