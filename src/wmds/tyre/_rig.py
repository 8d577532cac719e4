"""An isolated wheel on a drum at constant drive torque: how load variations become force variations."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds.tyre._kernels import constant_torque_run
from wmds.tyre._magic import MagicFormula


def constant_torque_response(
    tyre: MagicFormula,
    dt_s: float,
    fz_n: ArrayLike,
    torque_nm: float,
    speed_mps: float,
    *,
    wheel_inertia_kgm2: float,
    settle_s: float = 1.0,
    sigma_min_m: float = 1e-4,
    kappa_max: float = 1.0,
    substeps: int = 8,
) -> NDArray[np.float64]:
    """Longitudinal tyre force of a wheel driven at constant torque while its load varies.

    The wheel rolls on a surface moving at ``speed_mps`` (a drum: the platform's mass keeps its
    speed nearly constant over the short load variations), its drive torque is held, and the
    vertical load follows ``fz_n``. Transient slip (contact-patch deflection relaxed over the
    relaxation length) and wheel spin inertia are modelled, so the force deviates from
    ``torque / Re`` when the load changes quickly and saturates at the friction limit. Before the
    record the wheel runs ``settle_s`` at the first load to reach the steady state.

    Parameters
    ----------
    tyre : MagicFormula
    dt_s : float, s
        Sample step of ``fz_n``.
    fz_n : array_like (n,), N
        Vertical load of this wheel.
    torque_nm : float, N m
        Drive torque at the wheel (positive: driving).
    speed_mps : float, m/s
        Rolling speed (> 0).
    wheel_inertia_kgm2 : float, kg m^2
        Rotational inertia reduced to the wheel.
    settle_s : float, s
    sigma_min_m, kappa_max : float
        Transient-slip bounds as in :class:`~wmds.tyre.RelaxedSlip`.
    substeps : int
        Integration sub-steps per sample, the load held [chosen 8: the scheme is first order; at
        1 kHz the response at the wheel-slip mode of the MORPHEUS tyre (about 26 Hz, damping
        ratio 0.13) then comes out about 6 % low, 0.5 % at 7 Hz; one step per 1 ms sample
        under-reads the resonance by 40 %].

    Returns
    -------
    ndarray (n,), N
        Longitudinal force Fx (ISO-W, positive driving).
    """
    fz = np.ascontiguousarray(fz_n, dtype=float)
    if fz.ndim != 1 or fz.size < 1 or not np.all(np.isfinite(fz)):
        raise ParameterError("fz_n must be a finite 1-D array of loads (N)")
    for name, v in (("dt_s", dt_s), ("speed_mps", speed_mps), ("wheel_inertia_kgm2", wheel_inertia_kgm2)):
        if not (math.isfinite(v) and v > 0.0):
            raise ParameterError(f"{name} = {v!r}: must be positive")
    if not (math.isfinite(torque_nm) and math.isfinite(settle_s) and settle_s >= 0.0):
        raise ParameterError("torque_nm must be finite and settle_s >= 0")
    if int(substeps) != substeps or substeps < 1:
        raise ParameterError(f"substeps = {substeps!r}: must be a whole number >= 1")
    p = tyre.as_array()
    omega0 = speed_mps / tyre["UNLOADED_RADIUS"]
    n_settle = int(round(settle_s / dt_s))
    scratch = np.empty(max(n_settle, 1))
    omega, u = constant_torque_run(p, np.full(max(n_settle, 1), fz[0]), float(torque_nm), float(speed_mps),
                                   float(dt_s), float(wheel_inertia_kgm2), omega0, 0.0, sigma_min_m, kappa_max,
                                   scratch, int(substeps))
    out = np.empty(fz.size)
    constant_torque_run(p, fz, float(torque_nm), float(speed_mps), float(dt_s), float(wheel_inertia_kgm2),
                        omega, u, sigma_min_m, kappa_max, out, int(substeps))
    return out
