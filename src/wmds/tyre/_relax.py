"""Transient slip through contact-patch deflections, well behaved through standstill.

State: the longitudinal and lateral deflections u, v (m) of the contact patch relative to the
wheel (ISO-W axes). With the slip velocities of the wheel at the contact point,
Vsx = Vx - Omega·Re and Vsy (lateral velocity of the contact centre),

    du/dt = -Vsx - |Vx| u / sigma_x,      kappa'      =  u / sigma_x
    dv/dt = -Vsy - |Vx| v / sigma_y,      tan alpha'  = -v / sigma_y

(Pacejka, Tyre and Vehicle Dynamics, §7.2; Besselink's low-speed form). In steady state
u = sigma_x·kappa and -v = sigma_y·tan(alpha), the MF slips; nothing is divided by Vx, so at
standstill the deflection integrates the slip velocity (the patch sticks) until the patch is
taken as fully sliding: |kappa'| <= kappa_max, |tan alpha'| <= tan(alpha_max). Each step is
integrated exactly for inputs held over the step (exponential integrator), so it is stable for any
dt and converges as dt -> 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds.tyre._kernels import relaxed_slip_run


@dataclass(frozen=True)
class TransientSlip:
    """Output of :class:`RelaxedSlip`, one entry per sample (state after each step).

    Attributes
    ----------
    kappa : ndarray, -
        Transient longitudinal slip kappa' (feed to ``MagicFormula.forces`` as kappa).
    alpha : ndarray, rad
        Transient slip angle alpha' = atan(-v/sigma_y) (feed as alpha).
    u, v : ndarray, m
        Longitudinal and lateral contact-patch deflection.
    """

    kappa: NDArray[np.float64]
    alpha: NDArray[np.float64]
    u: NDArray[np.float64]
    v: NDArray[np.float64]


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (value > 0.0 and math.isfinite(value)):
        raise ParameterError(f"RelaxedSlip: {name} must be positive and finite, got {value!r}")
    return value


class RelaxedSlip:
    """First-order transient slip of one tyre, stepped or run over whole signals.

    Parameters
    ----------
    sigma_x, sigma_y : float, m
        Default relaxation lengths (e.g. ``MagicFormula.forces(...).sigmax``); per-sample
        values can be passed to :meth:`step` and :meth:`simulate` (they depend on the load).
    kappa_max : float, -
        Longitudinal slip at which the patch is taken as fully sliding [chosen: 1.0, a locked
        wheel]; bounds the deflection at standstill.
    alpha_max : float, rad
        Slip angle at which the patch is taken as fully sliding [chosen: pi/3].
    sigma_min : float, m
        Floor of the relaxation lengths (they vanish with the load) [chosen: 1e-4 m].
    u0, v0 : float, m
        Initial deflections.
    """

    def __init__(self, sigma_x: float, sigma_y: float, *, kappa_max: float = 1.0,
                 alpha_max: float = math.pi / 3, sigma_min: float = 1e-4,
                 u0: float = 0.0, v0: float = 0.0) -> None:
        self.sigma_x = _positive("sigma_x", sigma_x)
        self.sigma_y = _positive("sigma_y", sigma_y)
        self.kappa_max = _positive("kappa_max", kappa_max)
        self.alpha_max = _positive("alpha_max", alpha_max)
        if self.alpha_max >= math.pi / 2:
            raise ParameterError(f"RelaxedSlip: alpha_max must be below pi/2, got {alpha_max!r}")
        self.sigma_min = _positive("sigma_min", sigma_min)
        self.u0 = float(u0)
        self.v0 = float(v0)
        self.u = self.u0
        self.v = self.v0

    def __repr__(self) -> str:
        return f"RelaxedSlip(sigma_x={self.sigma_x:g}, sigma_y={self.sigma_y:g}, u={self.u:g}, v={self.v:g})"

    def reset(self) -> None:
        """Return to the initial deflections u0, v0."""
        self.u, self.v = self.u0, self.v0

    def _run(self, u0: float, v0: float, vsx: ArrayLike, vsy: ArrayLike, vx: ArrayLike, dt: float,
             sigma_x: ArrayLike | None, sigma_y: ArrayLike | None) -> TransientSlip:
        dt = _positive("dt", dt)
        arrs = [np.asarray(a, dtype=np.float64) for a in (vsx, vsy, vx)]
        sx = np.asarray(self.sigma_x if sigma_x is None else sigma_x, dtype=np.float64)
        sy = np.asarray(self.sigma_y if sigma_y is None else sigma_y, dtype=np.float64)
        try:
            b = np.broadcast_arrays(*arrs, sx, sy)
        except ValueError:
            raise ParameterError("RelaxedSlip: vsx, vsy, vx, sigma_x, sigma_y must broadcast to one 1-D shape") from None
        if b[0].ndim > 1:
            raise ParameterError(f"RelaxedSlip: inputs must be scalars or 1-D, got shape {b[0].shape}")
        b = [np.ascontiguousarray(np.atleast_1d(x), dtype=np.float64) for x in b]
        if not all(np.all(np.isfinite(x)) for x in b) or np.any(b[3] <= 0) or np.any(b[4] <= 0):
            raise ParameterError("RelaxedSlip: inputs must be finite and relaxation lengths positive")
        u, v, k, ta = relaxed_slip_run(float(u0), float(v0), b[0], b[1], b[2], b[3], b[4], dt,
                                       self.kappa_max, math.tan(self.alpha_max), self.sigma_min)
        return TransientSlip(kappa=k, alpha=np.arctan(ta), u=u, v=v)

    def step(self, vsx: ArrayLike, vsy: ArrayLike, vx: ArrayLike, dt: float, *,
             sigma_x: ArrayLike | None = None, sigma_y: ArrayLike | None = None) -> TransientSlip:
        """Advance the state by one sample or a chunk of samples, each of length dt.

        Parameters
        ----------
        vsx : float or 1-D array, m/s
            Longitudinal slip velocity Vx - Omega·Re.
        vsy : float or 1-D array, m/s
            Lateral slip velocity of the contact centre (ISO-W: positive gives positive alpha).
        vx : float or 1-D array, m/s
            Longitudinal speed of the wheel centre.
        dt : float, s
            Time step.
        sigma_x, sigma_y : float or 1-D array, m, optional
            Relaxation lengths for these samples (default: the constructor's).
        """
        out = self._run(self.u, self.v, vsx, vsy, vx, dt, sigma_x, sigma_y)
        self.u, self.v = float(out.u[-1]), float(out.v[-1])
        return out

    def simulate(self, vsx: ArrayLike, vsy: ArrayLike, vx: ArrayLike, dt: float, *,
                 sigma_x: ArrayLike | None = None, sigma_y: ArrayLike | None = None) -> TransientSlip:
        """Run whole signals from the initial state u0, v0 (the stepping state is not changed)."""
        return self._run(self.u0, self.v0, vsx, vsy, vx, dt, sigma_x, sigma_y)
