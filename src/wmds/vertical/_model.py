"""Tyre-sprung vertical model of the platform (05-vertical.md, after the vertical-dynamics thesis).

One rigid body (mass m, roll and pitch inertias J_x, J_y about the centre of gravity) on three
tyres at the wheel contact points (x_i, y_i) of the platform frame P. Degrees of freedom, measured
from static equilibrium: heave z (up), pitch theta and roll phi (ISO 8855: pitch positive nose
down about +y, roll positive right side down about +x). A body point (x, y) moves vertically by

    z_i = z - x_i theta + y_i phi

(wheel 1 on +x: z_1 = z - R theta; wheels 2, 3 at x = -r, y = +-a/2: z = z + r theta +- a/2 phi).
With Delta_i = h_i - z_i the additional tyre deflection under floor height h_i,

    F_i = max(0, F_s + rho [F(delta_s + Delta_i) - F(delta_s)] + d dDelta_i/dt),
    F(delta) = c1 delta^2 + c2 delta  (delta >= 0; continued as c2 delta below),

contact being lost when the force would be negative (the tyre cannot pull),

and, with the static loads F_s = m g / 3 removed (the CoG above the centroid),

    m z'' = sum (F_i - F_s),   J_y theta'' = -sum x_i (F_i - F_s),   J_x phi'' = sum y_i (F_i - F_s).

Because sum x_i = sum y_i = sum x_i y_i = 0 and sum x_i^2 = sum y_i^2 = a^2 / 2, the linearised
model decouples: omega_z^2 = 3 k / m, omega_theta^2 = k a^2 / (2 J_y), omega_phi^2 = k a^2 / (2 J_x)
with k = rho F'(delta_s) the rolling stiffness per tyre.

**Pneumatic tyres (rigid ring, 06-hexapod.md).** With ``ring`` set, each wheel unit carries a belt
(ring) of mass M_r between rim and road: the sidewalls (c_b, d_b) join the body's wheel point
z_i to the ring height r_i, the residual law F_r(rho) = c1 rho^2 + c2 rho (+ d_r rho') joins the
ring to the effective road w_i (the enveloped floor, ``h_i`` of the inputs):

    F_sw,i = F_sb + c_b (r_i - z_i) + d_b (r_i' - z_i'),     M_r r_i'' = F_r,i - F_r,s - (F_sw,i - F_sb),

the body (mass m - 3 M_r, inertias less the rings' M_r sum x_i^2, M_r sum y_i^2) moved by the
sidewall forces instead of the tyre forces; the wheel load on the floor is F_r,i. Static loads:
F_sb = (m - 3 M_r) g / 3 on the sidewalls, F_r,s = m g / 3 on the road. Contact is lost where
the residual deflection rho_s + w_i - r_i reaches zero or the patch would pull.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._geometry import support_map
from wmds._validate import signal
from wmds.design import G, Design
from wmds._errors import ParameterError
from wmds.tyre import EllipticalCams, RigidRingTyre, VerticalCharacteristic
from wmds.vertical._kernels import PAR


@dataclass(frozen=True)
class RingUnit:
    """The rigid rings of one wheel unit: ``tyres`` equal pneumatic tyres side by side (summed).

    Attributes
    ----------
    tyre : RigidRingTyre
    tyres : int
        Tyres per wheel unit (2: twin wheels).
    """

    tyre: RigidRingTyre
    tyres: int = 1

    def __post_init__(self) -> None:
        if not (isinstance(self.tyres, int) and 1 <= self.tyres <= 4):
            raise ParameterError(f"tyres = {self.tyres!r}: 1 to 4 tyres per wheel unit")

    @property
    def mass_kg(self) -> float:
        """Ring mass per wheel unit M_r, kg."""
        return self.tyres * self.tyre.belt_mass_kg

    @property
    def sidewall_stiffness_npm(self) -> float:
        """c_b per wheel unit, N/m."""
        return self.tyres * self.tyre.sidewall_stiffness_npm

    @property
    def sidewall_damping_nspm(self) -> float:
        """d_b per wheel unit, N s/m."""
        return self.tyres * self.tyre.sidewall_damping_nspm

    @property
    def residual_coefficients(self) -> tuple[float, float]:
        """(c1, c2) of the residual law per wheel unit (each tyre at the same deflection)."""
        c1, c2 = self.tyre.residual_coefficients
        return self.tyres * c1, self.tyres * c2

    @property
    def residual_damping_nspm(self) -> float:
        """d_r per wheel unit, N s/m."""
        return self.tyres * self.tyre.residual_damping_nspm

    def residual_deflection_m(self, load_n: float) -> float:
        """Residual deflection of the unit under ``load_n`` on the road, m."""
        return VerticalCharacteristic(*self.residual_coefficients).deflection_m(float(load_n))

    def residual_stiffness_npm(self, load_n: float) -> float:
        """Tangent of the unit's residual law at ``load_n``, N/m."""
        c1, c2 = self.residual_coefficients
        return 2.0 * c1 * self.residual_deflection_m(load_n) + c2

    def stiffness_npm(self, load_n: float) -> float:
        """Static tangent stiffness of the unit's series connection at ``load_n``, N/m."""
        return 1.0 / (1.0 / self.sidewall_stiffness_npm + 1.0 / self.residual_stiffness_npm(load_n))


@dataclass(frozen=True)
class VerticalParams:
    """Parameters of the tyre-sprung vertical model (derived from a design).

    Attributes
    ----------
    mass_kg : float, kg
    inertia_roll_kgm2, inertia_pitch_kgm2 : float, kg m^2
    wheel_positions_m : tuple of three (x, y), m
        Contact points in the platform frame P.
    c1_npm2, c2_npm : float
        Static tyre characteristic F = c1 d^2 + c2 d (per wheel unit; twin wheels summed).
    rolling_factor : float
        Factor rho on the static stiffness in rolling.
    damping_nspm : float, N s/m
        Viscous damping per tyre.
    head_position_m : tuple of 3 float, m
        Driver's head relative to the CoG in P.
    g : float, m/s^2
    contact_loss : bool
        True (default): a tyre cannot pull, F_i >= 0: it leaves the floor when its force would
        be negative. False: the force law holds for any deflection (with ``c1 = 0`` the model is
        then exactly linear; see :meth:`linearised`).
    ring : RingUnit or None
        Pneumatic tyres as rigid rings (then c1, c2, rolling_factor and damping_nspm are not used);
        None: the solid-tyre law.
    """

    mass_kg: float
    inertia_roll_kgm2: float
    inertia_pitch_kgm2: float
    wheel_positions_m: tuple[tuple[float, float], ...]
    c1_npm2: float
    c2_npm: float
    rolling_factor: float
    damping_nspm: float
    head_position_m: tuple[float, float, float] = (0.0, 0.0, 1.0)
    g: float = G
    contact_loss: bool = True
    ring: RingUnit | None = None

    def __post_init__(self) -> None:
        if self.ring is not None and not 3.0 * self.ring.mass_kg < self.mass_kg:
            raise ParameterError(f"the three rings ({3.0 * self.ring.mass_kg:g} kg) outweigh the platform "
                                 f"({self.mass_kg:g} kg)")

    @classmethod
    def from_design(cls, design: Design, tyre: str = "solid") -> VerticalParams:
        """Body, tyres and head position of a design.

        Parameters
        ----------
        design : Design
        tyre : {"solid", "solid-worn", "pneumatic", "design"} or path of a ``.tir``
            ``solid``: the design's static characteristic with its rolling factor (the solid-tyre
            law; for a pneumatic design its spring data); ``solid-worn``: the worn characteristic
            (``worn_static_c1_npm2``, ``worn_static_c2_npm``); ``pneumatic``: rigid rings, the
            design's ``property_file`` or, for a solid-tyre design, the shipped 205/60R15 of the
            thesis's comparison (one per tyre of the unit); ``design``: the design's own tyre
            (rigid rings for ``kind = "pneumatic"``, else the solid law); a ``.tir`` path: rigid
            rings from that MF-Swift file.

        The solid law's damping is set so that the linearised rolling heave mode has the design's
        tyre ``damping_ratio``: 3 d = 2 zeta sqrt(3 k m); rigid rings take their damping from the
        file.
        """
        p, t = design.platform, design.wheel_unit.tyre
        ring = None
        if tyre == "design":
            tyre = "pneumatic" if t.kind == "pneumatic" else "solid"
        if tyre == "solid-worn":
            if t.worn_static_c1_npm2 is None:
                raise ParameterError(f"design {design.name!r} has no worn tyre characteristic: set "
                                     "wheel_unit.tyre.worn_static_c1_npm2 and worn_static_c2_npm")
            n = t.wheels_per_unit
            ch = VerticalCharacteristic(n * t.worn_static_c1_npm2, n * t.worn_static_c2_npm, t.rolling_stiffness_factor)
        elif tyre in ("solid", "linear"):
            ch = VerticalCharacteristic.of(t, per_unit=True)
        else:
            name = (t.property_file or "tno_205_60r15.tir") if tyre == "pneumatic" else tyre
            try:
                ring = RingUnit(RigidRingTyre.load(name), t.wheels_per_unit)
            except ParameterError as exc:
                raise ParameterError(f"tyre {tyre!r}: {exc} (use solid, solid-worn, pneumatic, design or the path "
                                     "of an MF-Swift .tir)") from None
            ch = VerticalCharacteristic.of(t, per_unit=True)
        k = ch.rolling_stiffness_npm(p.mass_kg * G / 3.0)
        d = 2.0 * t.damping_ratio * math.sqrt(3.0 * k * p.mass_kg) / 3.0
        return cls(
            mass_kg=p.mass_kg,
            inertia_roll_kgm2=p.inertia_roll_kgm2,
            inertia_pitch_kgm2=p.inertia_pitch_kgm2,
            wheel_positions_m=tuple(map(tuple, p.wheel_positions_m().tolist())),
            c1_npm2=ch.c1_npm2,
            c2_npm=ch.c2_npm,
            rolling_factor=ch.rolling_factor,
            damping_nspm=d,
            head_position_m=tuple(design.cockpit.head_position_m),
            ring=ring,
        )

    @property
    def static_load_n(self) -> float:
        """Static load per wheel unit on the floor F_s = m g / 3, N (CoG above the centroid)."""
        return self.mass_kg * self.g / 3.0

    @property
    def envelope(self) -> EllipticalCams | None:
        """The enveloping cams of the rigid rings' tyre at the static load per tyre (None for
        solid tyres, which touch the floor at a point)."""
        if self.ring is None:
            return None
        return self.ring.tyre.envelope(self.static_load_n / self.ring.tyres)

    @property
    def body_mass_kg(self) -> float:
        """Mass the tyres (solid) or the sidewalls (rings) carry: m, or m - 3 M_r, kg."""
        return self.mass_kg - (3.0 * self.ring.mass_kg if self.ring else 0.0)

    @property
    def body_inertias_kgm2(self) -> tuple[float, float]:
        """(pitch, roll) inertias of the body without the rings (point masses at the wheels), kg m^2."""
        if self.ring is None:
            return self.inertia_pitch_kgm2, self.inertia_roll_kgm2
        w = np.asarray(self.wheel_positions_m, float)
        mr = self.ring.mass_kg
        return (self.inertia_pitch_kgm2 - mr * float(np.sum(w[:, 0] ** 2)),
                self.inertia_roll_kgm2 - mr * float(np.sum(w[:, 1] ** 2)))

    def deflection_change_m(self, load_n: ArrayLike) -> NDArray[np.float64]:
        """Quasi-static change of a wheel unit's tyre deflection from the static point when its
        load becomes ``load_n`` (the rolling law; rings: sidewall plus residual), m."""
        load = np.asarray(load_n, float)
        if self.ring is None:
            return self.characteristic.rolling_deflection_m(load, self.static_load_n)
        r = self.ring
        residual = VerticalCharacteristic(*r.residual_coefficients).rolling_deflection_m(load, self.static_load_n)
        return (load - self.static_load_n) / r.sidewall_stiffness_npm + residual

    @property
    def characteristic(self) -> VerticalCharacteristic:
        """The tyre law per wheel unit (static characteristic and rolling factor)."""
        return VerticalCharacteristic(self.c1_npm2, self.c2_npm, self.rolling_factor)

    @property
    def static_deflection_m(self) -> float:
        """Static deflection delta_s with c1 d^2 + c2 d = F_s, m (rings: sidewalls plus residual)."""
        if self.ring is not None:
            sidewall = (self.body_mass_kg * self.g / 3.0) / self.ring.sidewall_stiffness_npm
            return sidewall + self.ring.residual_deflection_m(self.static_load_n)
        return self.characteristic.deflection_m(self.static_load_n)

    @property
    def rolling_stiffness_npm(self) -> float:
        """Linearised rolling stiffness per wheel unit k = rho (2 c1 delta_s + c2), N/m (rings: the
        static series stiffness of sidewalls and residual spring)."""
        if self.ring is not None:
            return self.ring.stiffness_npm(self.static_load_n)
        return self.characteristic.rolling_stiffness_npm(self.static_load_n)

    def equivalent_tyre(self, frequency_hz: float) -> tuple[float, float]:
        """Stiffness and damping per wheel unit of the tyre seen by the body at ``frequency_hz``
        (N/m, N s/m): the solid law's (k, d); rings: the massless-ring series of sidewall and
        residual spring-dampers, Z = Z_b Z_r / (Z_b + Z_r) with Z = c + i w d, k = Re Z,
        d = Im Z / w (exact for frequencies well below the ring's own mode)."""
        if self.ring is None:
            return self.rolling_stiffness_npm, self.damping_nspm
        w = 2.0 * math.pi * max(float(frequency_hz), 1e-9)
        r = self.ring
        zb = r.sidewall_stiffness_npm + 1j * w * r.sidewall_damping_nspm
        zr = r.residual_stiffness_npm(self.static_load_n) + 1j * w * r.residual_damping_nspm
        z = zb * zr / (zb + zr)
        return float(z.real), float(z.imag / w)

    def linearised(self) -> VerticalParams:
        """The linear tyre: a linear spring with the rolling stiffness at the static load
        (``c1 = 0``, ``c2 = rho (2 c1 delta_s + c2)``, ``rolling_factor = 1``), contact never lost.
        Same rolling stiffness, damping and modes, and the same forces for small deflections (its
        own ``static_deflection_m``, F_s over that stiffness, differs from the solid tyre's but
        cancels out of the forces); its response is exactly proportional to the floor."""
        if self.ring is not None:  # the rings' residual law replaced by its tangent
            return replace(self, contact_loss=False, ring=replace(self.ring, tyre=_linear_ring(self.ring,
                                                                                             self.static_load_n)))
        return replace(self, c1_npm2=0.0, c2_npm=self.rolling_stiffness_npm, rolling_factor=1.0, contact_loss=False)

    def as_array(self) -> NDArray[np.float64]:
        """Flat parameter array of the kernel (layout ``_kernels.PAR``)."""
        w = np.asarray(self.wheel_positions_m, float)
        jy, jx = self.body_inertias_kgm2
        r = self.ring
        ring = {"ring": 0.0, "ring_mass_kg": 1.0, "sidewall_stiffness_npm": 0.0, "sidewall_damping_nspm": 0.0,
                "residual_c1_npm2": 0.0, "residual_c2_npm": 1.0, "residual_damping_nspm": 0.0,
                "residual_static_load_n": self.static_load_n, "residual_static_deflection_m": 0.0}
        fs_body = self.body_mass_kg * self.g / 3.0
        if r is not None:
            c1, c2 = r.residual_coefficients
            ring = {"ring": 1.0, "ring_mass_kg": r.mass_kg, "sidewall_stiffness_npm": r.sidewall_stiffness_npm,
                    "sidewall_damping_nspm": r.sidewall_damping_nspm, "residual_c1_npm2": c1, "residual_c2_npm": c2,
                    "residual_damping_nspm": r.residual_damping_nspm, "residual_static_load_n": self.static_load_n,
                    "residual_static_deflection_m": r.residual_deflection_m(self.static_load_n)}
        return PAR.pack(
            mass_kg=self.body_mass_kg, inertia_roll_kgm2=jx, inertia_pitch_kgm2=jy, c1_npm2=self.c1_npm2,
            c2_npm=self.c2_npm, rolling_factor=self.rolling_factor, damping_nspm=self.damping_nspm,
            static_load_n=fs_body, static_deflection_m=self.characteristic.deflection_m(fs_body),
            wheel_x_m=w[:, 0], wheel_y_m=w[:, 1], contact_loss=float(self.contact_loss), g_mps2=self.g, **ring,
        )


def _linear_ring(ring: RingUnit, load_n: float) -> RigidRingTyre:
    """The ring's tyre with a linear residual law: Q_FZ2 = 0 and the tangent at ``load_n`` kept."""
    t = ring.tyre
    k_tan = ring.residual_stiffness_npm(load_n) / ring.tyres
    c_z = 1.0 / (1.0 / t.sidewall_stiffness_npm + 1.0 / k_tan)
    # the same residual damping d_r = DAMP_RESIDUAL c_r(FNOMIN), now on the tangent stiffness
    return replace(t, q_fz2=0.0, vertical_stiffness_npm=c_z, damp_residual_s=t.residual_damping_nspm / k_tan,
                   name=f"{t.name} (linearised)")


@dataclass(frozen=True)
class Mode:
    """One mode of the linearised model: name, natural frequency (Hz), damping ratio."""

    name: str
    frequency_hz: float
    damping_ratio: float


def linear_matrices(params: VerticalParams) -> tuple[NDArray, NDArray, NDArray]:
    """Mass, damping and stiffness matrices of the linearised model.

    Solid tyres, DoFs (z, theta, phi): with the wheel-point map T (3 x 3, rows (1, -x_i, y_i)),
    K = k T^T T, C = d T^T T, M = diag(m, J_y, J_x); the floor heights enter as forces
    T^T (k h + d h'). Rigid rings, DoFs (z, theta, phi, r_1, r_2, r_3): the sidewalls give
    c_b [[T^T T, -T^T], [-T, I]] (d_b likewise), the residual springs c_r on the rings (tangent at
    the static load), M = diag(m - 3 M_r, J_y', J_x', M_r, M_r, M_r); the floor enters the rings
    as c_r h + d_r h'.
    """
    t = support_map(params.wheel_positions_m)
    ktt = t.T @ t
    if params.ring is None:
        mass = np.diag([params.mass_kg, params.inertia_pitch_kgm2, params.inertia_roll_kgm2])
        return mass, params.damping_nspm * ktt, params.rolling_stiffness_npm * ktt
    r = params.ring
    jy, jx = params.body_inertias_kgm2
    mass = np.diag([params.body_mass_kg, jy, jx, r.mass_kg, r.mass_kg, r.mass_kg])
    coupling = np.block([[ktt, -t.T], [-t, np.eye(3)]])
    ground = np.zeros((6, 6))
    ground[3:, 3:] = np.eye(3)
    k_r = r.residual_stiffness_npm(params.static_load_n)
    stiff = r.sidewall_stiffness_npm * coupling + k_r * ground
    damp = r.sidewall_damping_nspm * coupling + r.residual_damping_nspm * ground
    return mass, damp, stiff


def _input_matrix(params: VerticalParams) -> tuple[NDArray, NDArray]:
    """Generalised forces per unit floor height and per unit floor rate (n_dof x 3)."""
    t = support_map(params.wheel_positions_m)
    if params.ring is None:
        return t.T * params.rolling_stiffness_npm, t.T * params.damping_nspm
    r = params.ring
    place = np.vstack([np.zeros((3, 3)), np.eye(3)])
    return place * r.residual_stiffness_npm(params.static_load_n), place * r.residual_damping_nspm


def modes(params: VerticalParams) -> list[Mode]:
    """Natural frequencies and damping ratios of heave, pitch and roll (linearised), and with rigid
    rings the three belt modes ("belt heave", "belt pitch", "belt roll").

    The matrices are diagonal for three equal tyres at an equilateral triangle centred under the
    CoG; the eigenvalues of the state matrix are computed anyway, so a design that breaks the
    symmetry is handled too (modes are then named by their dominant DoF: the body's or, where the
    rings carry most of the mode's kinetic energy, the rings' in the body's coordinates).
    """
    mass, damp, stiff = linear_matrices(params)
    nd = mass.shape[0]
    minv = np.linalg.inv(mass)
    a = np.block([[np.zeros((nd, nd)), np.eye(nd)], [-minv @ stiff, -minv @ damp]])
    eig, vec = np.linalg.eig(a)
    names = ("heave", "pitch", "roll")
    t = support_map(params.wheel_positions_m)
    scale = np.sqrt(np.diag(t.T @ t))
    body, belt = [], []  # (lambda, weights of heave, pitch, roll)
    for lam, v in zip(eig, vec.T):
        if lam.imag <= 0 and not np.isclose(lam.imag, 0.0):
            continue
        q = v[:nd]
        energy = np.abs(q) ** 2 * np.diag(mass)
        if params.ring is None or energy[:3].sum() >= energy[3:].sum():
            body.append((lam, np.abs(q[:3]) * np.sqrt(np.diag(mass)[:3])))
        else:
            belt.append((lam, np.abs(np.linalg.solve(t, q[3:])) * scale))
    out = []
    for prefix, group in (("", body), ("belt ", belt)):
        for (lam, _), name in zip(group, _assign(names, [w for _, w in group])):
            wn = abs(lam)
            out.append(Mode(prefix + name, wn / (2 * np.pi), -lam.real / wn if wn else 0.0))
    order = {n: i for i, n in enumerate(names + tuple(f"belt {n}" for n in names))}
    return sorted(out, key=lambda m: (order[m.name], m.frequency_hz))


def _assign(names: tuple[str, ...], weights: list[NDArray]) -> list[str]:
    """Name each mode by its dominant DoF, each name once while names are left (a degenerate pair,
    such as pitch and roll of the symmetric platform, has arbitrary mixed eigenvectors)."""
    pairs = sorted(((float(w[j]), i, j) for i, w in enumerate(weights) for j in range(len(names))), reverse=True)
    got: dict[int, str] = {}
    used: set[int] = set()
    for _, i, j in pairs:
        if i not in got and j not in used:
            got[i] = names[j]
            used.add(j)
    return [got.get(i, names[int(np.argmax(w))]) for i, w in enumerate(weights)]


def state_space(params: VerticalParams):
    """Linear state-space model (A, B, C, D) from floor heights and their rates to accelerations.

    States x = (q, q') with q = (z, theta, phi) (solid tyres) or (z, theta, phi, r_1, r_2, r_3)
    (rigid rings); inputs u = (h_1, h_2, h_3, h_1', h_2', h_3'); outputs y = (z'', theta'',
    phi''). Use ``scipy.signal.StateSpace(*state_space(p))`` or python-control's ``ss`` for
    transfer functions and frequency responses.
    """
    mass, damp, stiff = linear_matrices(params)
    nd = mass.shape[0]
    minv = np.linalg.inv(mass)
    bk, bd = _input_matrix(params)
    a = np.block([[np.zeros((nd, nd)), np.eye(nd)], [-minv @ stiff, -minv @ damp]])
    b = np.block([[np.zeros((nd, 6))], [minv @ bk, minv @ bd]])
    c = a[nd:nd + 3, :]
    dmat = b[nd:nd + 3, :]
    return a, b, c, dmat


def horizontal_state_space(params: VerticalParams, cog_height_m: float):
    """Linear state space (A, B, C, D) from the platform's horizontal acceleration to the body's
    motion on its tyres (transient horizontal-dynamic disturbances, 02-perception.md).

    Accelerating the platform by (a_x, a_y) in P needs horizontal tyre forces m a at the floor,
    ``cog_height_m`` below the centre of gravity; their moments about it, M_y = -m a_x h (pitch,
    positive nose down: accelerating squats the rear) and M_x = m a_y h (roll, positive right side
    down: accelerating to the left leans the body to the right), drive the linearised body
    (:func:`linear_matrices`; the support forces are the tyres' vertical forces). The inertial
    forces of rigid rings are taken at the body's centre of gravity too (their own lever arm,
    the wheel radius, is left out).

    States as :func:`state_space`; inputs u = (a_x, a_y), m/s^2; outputs y = (z'', theta'', phi'',
    theta', phi'): m/s^2, rad/s^2, rad/s^2, rad/s, rad/s. At rest the static tilt solves K q = (0, M_y, M_x).
    """
    if not (math.isfinite(cog_height_m) and cog_height_m > 0.0):
        raise ParameterError(f"cog_height_m = {cog_height_m!r}: give the centre of gravity's height above the floor, m")
    mass, damp, stiff = linear_matrices(params)
    nd = mass.shape[0]
    minv = np.linalg.inv(mass)
    moments = np.zeros((nd, 2))
    mh = params.mass_kg * cog_height_m
    moments[1, 0], moments[2, 1] = -mh, mh
    a = np.block([[np.zeros((nd, nd)), np.eye(nd)], [-minv @ stiff, -minv @ damp]])
    b = np.vstack([np.zeros((nd, 2)), minv @ moments])
    c = np.vstack([a[nd:nd + 3, :], np.eye(2 * nd)[nd + 1:nd + 3, :]])
    dmat = np.vstack([b[nd:nd + 3, :], np.zeros((2, 2))])
    return a, b, c, dmat


def head_acceleration(params: VerticalParams, z_dd: ArrayLike, theta_dd: ArrayLike, phi_dd: ArrayLike,
                      theta: ArrayLike = 0.0, phi: ArrayLike = 0.0) -> dict[str, NDArray[np.float64]]:
    """Accelerations at the driver's head from the body motion (small angles), m/s^2.

    The rotational accelerations act on the head offset r = (x_h, y_h, z_h) as alpha x r with
    alpha = (phi'', theta'', 0) (the centripetal omega x (omega x r) is second order in the small
    rates and neglected), and the tilt adds the gravity component seen in the tilted body frame:
    -g sin(theta) along body x (pitch positive nose down), +g sin(phi) along body y (roll
    positive right side down); small angles.

    Returns ``a_x_mps2``, ``a_y_mps2`` (horizontal specific force in the body frame),
    ``a_z_mps2``, ``pitch_acc_radps2``, ``roll_acc_radps2``.
    """
    xh, yh, zh = params.head_position_m
    z_dd, theta_dd, phi_dd = (np.asarray(v, float) for v in (z_dd, theta_dd, phi_dd))
    alpha = (phi_dd, theta_dd)
    # alpha x r with alpha = (phi'', theta'', 0): (theta'' z_h, -phi'' z_h, phi'' y_h - theta'' x_h)
    ax = alpha[1] * zh - params.g * np.asarray(theta, float)
    ay = -alpha[0] * zh + params.g * np.asarray(phi, float)
    az = z_dd + alpha[0] * yh - alpha[1] * xh
    return {"a_x_mps2": ax, "a_y_mps2": ay, "a_z_mps2": az, "pitch_acc_radps2": theta_dd, "roll_acc_radps2": phi_dd}


def check_heights(h: ArrayLike, name: str = "h", n: int | None = None) -> NDArray[np.float64]:
    """Validate an (n, 3) array of floor heights (or rates) under the wheels."""
    return signal(h, name=name, n=n, columns=3)
