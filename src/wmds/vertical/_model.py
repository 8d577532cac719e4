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
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._geometry import support_map
from wmds._validate import signal
from wmds.design import G, Design
from wmds.tyre import VerticalCharacteristic
from wmds.vertical._kernels import PAR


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

    @classmethod
    def from_design(cls, design: Design) -> VerticalParams:
        """Body, tyres and head position of a design.

        The damping is set so that the linearised rolling heave mode has the design's tyre
        ``damping_ratio``: 3 d = 2 zeta sqrt(3 k m).
        """
        p, t = design.platform, design.wheel_unit.tyre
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
        )

    @property
    def static_load_n(self) -> float:
        """Static load per tyre F_s = m g / 3, N (CoG above the centroid)."""
        return self.mass_kg * self.g / 3.0

    @property
    def characteristic(self) -> VerticalCharacteristic:
        """The tyre law per wheel unit (static characteristic and rolling factor)."""
        return VerticalCharacteristic(self.c1_npm2, self.c2_npm, self.rolling_factor)

    @property
    def static_deflection_m(self) -> float:
        """Static deflection delta_s with c1 d^2 + c2 d = F_s, m."""
        return self.characteristic.deflection_m(self.static_load_n)

    @property
    def rolling_stiffness_npm(self) -> float:
        """Linearised rolling stiffness per tyre k = rho (2 c1 delta_s + c2), N/m."""
        return self.characteristic.rolling_stiffness_npm(self.static_load_n)

    def linearised(self) -> VerticalParams:
        """The linear tyre: the static characteristic replaced by its tangent at the static load
        (``c1 = 0``, ``c2 = 2 c1 delta_s + c2``), contact never lost. Same rolling stiffness,
        damping and modes, and the same forces for small deflections (its own
        ``static_deflection_m``, F_s over the tangent stiffness, differs from the solid tyre's
        but cancels out of the forces); its response is exactly proportional to the floor."""
        k_static = self.characteristic.stiffness_npm(self.static_load_n)
        return replace(self, c1_npm2=0.0, c2_npm=k_static, contact_loss=False)

    def as_array(self) -> NDArray[np.float64]:
        """Flat parameter array of the kernel (layout ``_kernels.PAR``)."""
        w = np.asarray(self.wheel_positions_m, float)
        return PAR.pack(
            mass_kg=self.mass_kg, inertia_roll_kgm2=self.inertia_roll_kgm2,
            inertia_pitch_kgm2=self.inertia_pitch_kgm2, c1_npm2=self.c1_npm2, c2_npm=self.c2_npm,
            rolling_factor=self.rolling_factor, damping_nspm=self.damping_nspm, static_load_n=self.static_load_n,
            static_deflection_m=self.static_deflection_m, wheel_x_m=w[:, 0], wheel_y_m=w[:, 1],
            contact_loss=float(self.contact_loss),
        )


@dataclass(frozen=True)
class Mode:
    """One mode of the linearised model: name, natural frequency (Hz), damping ratio."""

    name: str
    frequency_hz: float
    damping_ratio: float


def linear_matrices(params: VerticalParams) -> tuple[NDArray, NDArray, NDArray]:
    """Mass, damping and stiffness matrices of the linearised model, DoFs (z, theta, phi).

    With the wheel-point map T (3 x 3, rows (1, -x_i, y_i)): K = k T^T T, C = d T^T T,
    M = diag(m, J_y, J_x); the floor heights enter as forces T^T (k h + d h').
    """
    t = support_map(params.wheel_positions_m)
    mass = np.diag([params.mass_kg, params.inertia_pitch_kgm2, params.inertia_roll_kgm2])
    ktt = t.T @ t
    return mass, params.damping_nspm * ktt, params.rolling_stiffness_npm * ktt


def modes(params: VerticalParams) -> list[Mode]:
    """Natural frequencies and damping ratios of heave, pitch and roll (linearised).

    The matrices are diagonal for three equal tyres at an equilateral triangle centred under the
    CoG; the eigenvalues of the state matrix are computed anyway, so a design that breaks the
    symmetry is handled too (modes are then named by their dominant DoF).
    """
    mass, damp, stiff = linear_matrices(params)
    minv = np.linalg.inv(mass)
    a = np.block([[np.zeros((3, 3)), np.eye(3)], [-minv @ stiff, -minv @ damp]])
    eig, vec = np.linalg.eig(a)
    out = []
    names = ("heave", "pitch", "roll")
    for lam, v in zip(eig, vec.T):
        if lam.imag <= 0 and not np.isclose(lam.imag, 0.0):
            continue
        wn = abs(lam)
        out.append(Mode(names[int(np.argmax(np.abs(v[:3])))], wn / (2 * np.pi), -lam.real / wn if wn else 0.0))
    order = {n: i for i, n in enumerate(names)}
    return sorted(out, key=lambda m: order[m.name])


def state_space(params: VerticalParams):
    """Linear state-space model (A, B, C, D) from floor heights and their rates to accelerations.

    States x = (z, theta, phi, z', theta', phi'); inputs u = (h_1, h_2, h_3, h_1', h_2', h_3');
    outputs y = (z'', theta'', phi''). Use ``scipy.signal.StateSpace(*state_space(p))`` or
    python-control's ``ss`` for transfer functions and frequency responses.
    """
    mass, damp, stiff = linear_matrices(params)
    t = support_map(params.wheel_positions_m)
    minv = np.linalg.inv(mass)
    k, d = params.rolling_stiffness_npm, params.damping_nspm
    a = np.block([[np.zeros((3, 3)), np.eye(3)], [-minv @ stiff, -minv @ damp]])
    b = np.block([[np.zeros((3, 6))], [minv @ t.T * k, minv @ t.T * d]])
    c = a[3:, :]
    dmat = b[3:, :]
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
