"""The virtual car's response to a steering-wheel step, with tyre relaxation, for campaign 2b.

``wmds.scenario.steering_step`` is the linear single-track model without tyre lag: at the
step its front axle force jumps to c_f delta, so at low speed the car's lateral acceleration
spikes to c_f delta / m (6.4 m/s^2 for a 90 deg steering-wheel step, whatever the speed) for a
few milliseconds. A latency read on that spike is meaningless, so this module adds the
first-order relaxation of the axle forces, sigma dF_y/dt = v (c alpha - F_y), which makes the
forces build up over a travelled distance sigma as real tyres do.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from wmds._errors import ParameterError
from wmds.scenario import SingleTrackParams

#: Relaxation length of the virtual car's tyres, m [chosen: a typical passenger-car tyre value
#: of the order of its rolling radius to twice it; not from the theses].
CAR_RELAXATION_LENGTH_M = 0.5


def relaxed_steering_step(
    speed_mps: float,
    steering_wheel_angle_rad: float,
    t_s: NDArray[np.float64],
    t_step_s: float,
    *,
    params: SingleTrackParams | None = None,
    relaxation_length_m: float = CAR_RELAXATION_LENGTH_M,
) -> dict[str, NDArray[np.float64]]:
    """Linear single-track car with relaxed axle forces after a steering-wheel step.

    State (beta, r, F_yf, F_yr) of ``SingleTrackParams.state_matrices`` with the relaxation
    length: m v (beta' + r) = F_yf + F_yr, J r' = l_f F_yf - l_r F_yr,
    sigma F_y' = v (c alpha - F_y) with alpha_f = delta - beta - l_f r / v,
    alpha_r = -beta + l_r r / v; exact zero-order-hold discretisation
    (``SingleTrackParams.response``). Steady state as the unrelaxed model:
    r / delta = v / (l + K v^2).

    Returns
    -------
    dict
        ``a_x_mps2`` (-beta a_y, as ``steering_step``), ``a_y_mps2`` ((F_yf + F_yr) / m),
        ``yaw_rate_radps``, ``psi_rad`` (trapezoidal integral of r).
    """
    p = params or SingleTrackParams()
    v = float(speed_mps)
    sig = float(relaxation_length_m)
    if not (v > 0 and math.isfinite(v) and sig > 0 and math.isfinite(sig)):
        raise ParameterError("relaxed_steering_step: speed and relaxation length must be positive")
    t = np.asarray(t_s, float)
    dt = float(t[1] - t[0])
    delta = np.where(t >= t_step_s - 1e-9 * dt, steering_wheel_angle_rad / p.steering_ratio, 0.0)
    x = p.response(v, dt, delta, relaxation_length_m=sig)
    beta, r = x[:, 0], x[:, 1]
    a_y = (x[:, 2] + x[:, 3]) / p.mass_kg
    psi = np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * dt)])
    return {"a_x_mps2": -beta * a_y, "a_y_mps2": a_y, "yaw_rate_radps": r, "psi_rad": psi}
