"""Time-domain simulation of the tyre-sprung vertical model (numba RK4 kernel)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ParameterError
from wmds._signals import Signals
from wmds.vertical._kernels import vertical_run
from wmds.vertical._model import VerticalParams, check_heights, head_acceleration

CHANNELS = (
    "z_m", "pitch_rad", "roll_rad", "z_rate_mps", "pitch_rate_radps", "roll_rate_radps",
    "z_acc_mps2", "pitch_acc_radps2", "roll_acc_radps2", "f1_n", "f2_n", "f3_n",
)


@dataclass(frozen=True, eq=False)
class VerticalResult(Signals):
    """Body motion (from static equilibrium), tyre forces and the accelerations at the head.

    Channels: :data:`CHANNELS` plus ``head_a_x_mps2``, ``head_a_y_mps2``, ``head_a_z_mps2``
    (see :func:`head_acceleration`). ``contact_lost`` counts samples with a tyre force of zero (or
    below, for a tyre without contact loss).
    """

    contact_lost: int = 0


class VerticalModel:
    """Stateful stepper: ``step(h, h_dot)`` over consecutive chunks equals one ``simulate``.

    Parameters
    ----------
    params : VerticalParams
    dt_s : float, s
        Sample step of the floor heights.
    """

    def __init__(self, params: VerticalParams, dt_s: float) -> None:
        if not (dt_s > 0 and np.isfinite(dt_s)):
            raise ParameterError("dt_s must be a positive time step")
        self.params = params
        self.dt_s = float(dt_s)
        self._p = params.as_array()
        self.reset()

    def reset(self, state: ArrayLike | None = None) -> None:
        """Back to static equilibrium (or a given state z, theta, phi and their rates)."""
        self._x = np.zeros(6) if state is None else np.array(state, dtype=float).reshape(6)
        self._last: tuple[np.ndarray, np.ndarray] | None = None

    def step(self, h: ArrayLike, h_dot: ArrayLike | None = None) -> NDArray[np.float64]:
        """Advance over the next chunk of floor heights (n, 3); returns rows (n, 12) of CHANNELS."""
        h = check_heights(h)
        hd = np.gradient(h, self.dt_s, axis=0) if h_dot is None else check_heights(h_dot, "h_dot")
        if hd.shape != h.shape:
            raise ParameterError("h_dot must have the shape of h")
        if self._last is not None:
            h = np.vstack([self._last[0], h])
            hd = np.vstack([self._last[1], hd])
        out = np.empty((h.shape[0], len(CHANNELS)))
        vertical_run(self._p, h, hd, self.dt_s, self._x, out)
        rows = out if self._last is None else out[1:]
        self._last = (h[-1:].copy(), hd[-1:].copy())
        return rows


def floor_state(params: VerticalParams, h0: ArrayLike, h_dot0: ArrayLike | None = None) -> NDArray[np.float64]:
    """State (z, theta, phi and rates) in which the body rests on the floor plane through the three
    contact points ``h0`` (m) and moves with it (``h_dot0``, m/s): no additional tyre deflection.

    Starting a run there avoids the start-up transient of a body released at z = 0 above a floor
    that is not at its mean height under the wheels.
    """
    w = np.asarray(params.wheel_positions_m, float)
    t = np.column_stack([np.ones(3), -w[:, 0], w[:, 1]])  # z_i = z - x_i theta + y_i phi
    h0 = np.asarray(h0, float).reshape(3)
    hd0 = np.zeros(3) if h_dot0 is None else np.asarray(h_dot0, float).reshape(3)
    return np.concatenate([np.linalg.solve(t, h0), np.linalg.solve(t, hd0)])


def simulate_vertical(params: VerticalParams, t_s: ArrayLike, h: ArrayLike,
                      h_dot: ArrayLike | None = None, *,
                      initial_state: ArrayLike | None = None) -> VerticalResult:
    """Simulate the nonlinear tyre-sprung model over floor heights under the three wheels.

    Parameters
    ----------
    params : VerticalParams
    t_s : ndarray (n,), s
        Uniform time vector.
    h : ndarray (n, 3), m
        Floor height under each wheel (relative to the mean floor).
    h_dot : ndarray (n, 3), m/s, optional
        Its rate; default a central difference of ``h``. Pass the exact rate when you have it
        (e.g. ``wmds.surface.wheel_track_heights``).
    initial_state : array_like (6,), optional
        z (m), theta, phi (rad) and their rates at ``t_s[0]``; default static equilibrium on the
        mean floor (zeros). :func:`floor_state` rests the body on the floor under the wheels.

    Returns
    -------
    VerticalResult
    """
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0) or np.ptp(np.diff(t)) > 1e-6 * (t[1] - t[0]):
        raise ParameterError("t_s must be a uniform, increasing time vector with at least two samples")
    h = check_heights(h)
    if h.shape[0] != t.size:
        raise ParameterError(f"h has {h.shape[0]} rows but t_s has {t.size} samples")
    model = VerticalModel(params, float(t[1] - t[0]))
    if initial_state is not None:
        model.reset(initial_state)
    rows = model.step(h, h_dot)
    ch = {name: rows[:, j] for j, name in enumerate(CHANNELS)}
    head = head_acceleration(params, ch["z_acc_mps2"], ch["pitch_acc_radps2"], ch["roll_acc_radps2"],
                             ch["pitch_rad"], ch["roll_rad"])
    ch["head_a_x_mps2"], ch["head_a_y_mps2"], ch["head_a_z_mps2"] = head["a_x_mps2"], head["a_y_mps2"], head["a_z_mps2"]
    lost = int(np.count_nonzero((rows[:, 9:12] <= 0.0).any(axis=1)))
    return VerticalResult(t, ch, contact_lost=lost)
