"""The contract of every stepped model (MCA, platform, vertical model, and the stages to come).

A model is a frozen object of parameters built from a design (``Model.from_design(design, ...)``);
its state lives apart from it in a :class:`ModelState` (the Drake system/context split):

- ``model.initial_state(...)`` gives a typed state with named views (``state["v_x_mps"]``);
- ``model.simulate(t_s, inputs, state=None)`` consumes the samples of ``t_s`` in order and returns
  the model's named-signal result (a :class:`wmds._signals.Signals` subclass) whose ``state`` is the
  state after the last sample;
- ``model.step(state, inputs, dt_s)`` is ``simulate`` over one sample, ``dt_s`` after the state.

Resuming from a returned state equals never having stopped: ``simulate(t[:k], u[:k])`` followed by
``simulate(t[k:], u[k:], state=first.state)`` gives the same channels as ``simulate(t, u)``, bit for
bit (a meta-test checks it for every model). A state remembers the time and step of the last sample
it consumed, so a chunk that does not continue it is refused.

Each kernel's arrays are laid out once with :func:`wmds._layout.layout`; a state class names its
layout, and its views are read through it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wmds._errors import ChannelError, ParameterError
from wmds._validate import SIMULATION_STEP_RTOL, time_vector


@dataclass(frozen=True, eq=False)
class ModelState:
    """State of a stepped model after the samples it has consumed.

    Attributes
    ----------
    values : ndarray
        The kernel's state array (layout :attr:`LAYOUT` of the subclass), read-only.
    t_s : float or None, s
        Time of the last sample consumed; None for an initial state (the next run may start at any
        time).
    dt_s : float or None, s
        Step of the samples consumed (None for an initial state).
    steps : int
        Number of samples consumed since the initial state.
    """

    values: NDArray[np.float64] = field(repr=False)
    t_s: float | None = None
    dt_s: float | None = None
    steps: int = 0

    LAYOUT: ClassVar[Any] = None

    def __post_init__(self) -> None:
        arr = np.array(self.values, dtype=np.float64)
        if self.LAYOUT is not None and arr.shape != (self.LAYOUT.size,):
            raise ParameterError(f"{type(self).__name__}: values must have {self.LAYOUT.size} entries, got {arr.shape}")
        arr.setflags(write=False)
        object.__setattr__(self, "values", arr)

    def __getitem__(self, name: str) -> float | NDArray[np.float64]:
        """Named view: a float, or one value per wheel (or other repeated part)."""
        try:
            return self.LAYOUT.read(self.values, name)
        except KeyError:
            raise ChannelError(f"{type(self).__name__} has no field {name!r}; fields: "
                               f"{', '.join(self.names)}") from None

    @property
    def names(self) -> tuple[str, ...]:
        """The named views there are."""
        return self.LAYOUT.all_names

    def to_dict(self) -> dict[str, Any]:
        """Every named view (lists for the repeated parts) and ``t_s``, ``dt_s``, ``steps``."""
        out: dict[str, Any] = {"t_s": self.t_s, "dt_s": self.dt_s, "steps": self.steps}
        for n in self.names:
            v = self[n]
            out[n] = v.tolist() if isinstance(v, np.ndarray) else v
        return out

    def writable(self) -> NDArray[np.float64]:
        """A writable copy of :attr:`values` for a kernel to advance."""
        return np.array(self.values)

    def after(self, values: NDArray[np.float64], t_last_s: float, dt_s: float, samples: int) -> ModelState:
        """The same kind of state with new values, having consumed ``samples`` more samples."""
        return type(self)(values, float(t_last_s), float(dt_s), self.steps + int(samples))


def run_times(t_s: ArrayLike, state: ModelState | None, dt_s: float | None = None) -> tuple[NDArray[np.float64], float]:
    """Check the time vector of a run that continues ``state``; return ``(t, dt)``.

    A run needs two samples to know its step, or one sample and a step (``dt_s``, or the state's).
    A state that has consumed samples must be continued one step after its last one, at its step
    (which is then the step returned: ``t[1] - t[0]`` of a later chunk differs from it by
    round-off, and a resumed run must integrate exactly as one pass would).

    Raises
    ------
    ParameterError
    """
    known = dt_s if dt_s is not None else (state.dt_s if state is not None else None)
    if known is not None and np.size(t_s) == 1:
        t = np.asarray(t_s, dtype=float).reshape(1)
        if not np.isfinite(t[0]):
            raise ParameterError("t_s contains NaN or inf")
        dt = float(known)
    else:
        t, dt = time_vector(t_s)
    if state is not None and state.dt_s is not None:
        if not math.isclose(dt, state.dt_s, rel_tol=SIMULATION_STEP_RTOL):
            raise ParameterError(f"t_s steps by {dt:g} s but the state was reached with steps of {state.dt_s:g} s; "
                                 "resume with the same step")
        dt = state.dt_s  # the step of the whole run, not this chunk's round-off of it
    if state is not None and state.t_s is not None:
        expected = state.t_s + dt
        if abs(t[0] - expected) > SIMULATION_STEP_RTOL * dt + 1e-12 * abs(expected):
            raise ParameterError(f"the state is at t = {state.t_s:.9g} s: the next samples must start one step "
                                 f"later, at {expected:.9g} s, not at {t[0]:.9g} s")
    return t, dt


def one_sample(inputs: Any, names: tuple[str, ...]) -> dict[str, NDArray[np.float64]]:
    """Inputs of one step (scalars, or one-sample arrays) as one-sample arrays."""
    out = {}
    for k in names:
        if k in inputs:
            out[k] = np.asarray(inputs[k], float).reshape(1)
    return out


def step_time(state: ModelState, dt_s: float) -> NDArray[np.float64]:
    """Time of the sample one step of ``dt_s`` after ``state`` (``dt_s`` for an initial state)."""
    dt = float(dt_s)
    if not (math.isfinite(dt) and dt > 0):
        raise ParameterError(f"dt_s = {dt_s!r}: must be a positive time step")
    return np.array([(state.t_s if state.t_s is not None else 0.0) + dt])
