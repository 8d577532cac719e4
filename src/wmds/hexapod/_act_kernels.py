"""Numba kernels of the electric linear actuators of the hexapod (06-hexapod.md, "Actuator model").

One outer step (1 kHz in the hexapod model) of all legs at once is :func:`actuator_step`;
:func:`actuator_run` loops it over a record of commands. Both are pure functions of flat float64
arrays (no Python objects, no allocation); the state is updated in place. The Python side
(:class:`wmds.hexapod.ActuatorBank`) builds the matrices and calls them, and the tests check them
against a slow plain-numpy reference.

Per leg and per sub-step (``n_sub`` sub-steps of ``dt_sub`` s per outer step; 4 x 0.25 ms in
the model, i.e. a 4 kHz position loop):

1. position loop: ``v_set = K_x (x_cmd - x)``, clipped to ``[-v_max, v_max]`` (velocity limit),
   then rate-limited: it moves from the previous ``v_set`` by at most ``a_max dt_sub``
   (acceleration limit); ``v_set`` is held over the sub-step;
2. closed speed loop with set-point filter, ``v = v_set / D(s)`` with
   ``D = 1 + a^2 T s + a^3 T^2 s^2 + a^3 T^3 s^3``, and ``x' = v``: the 4th-order linear system
   of the state ``(x, v, a, j)`` (phase variables of the speed loop: velocity, acceleration,
   jerk) advanced EXACTLY for the held ``v_set`` by ``s <- ad s + bd v_set`` (``ad``, ``bd``: the
   zero-order-hold discretisation over ``dt_sub``, from a matrix exponential in Python);
3. end stops: ``x`` is clipped to ``[x_min, x_max]``; a leg that moves into a stop comes to rest
   there (its ``v``, ``a`` and ``j`` set to 0), one moving away keeps its state.

A command beyond the stroke is not clipped: the leg drives into its end stop and rests there.

Arrays
------
``state`` : (n_legs, :data:`LEG`.size)
    One :data:`LEG` record per leg: ``x_m`` (extension from mid-stroke), ``v_mps``,
    ``a_mps2`` (instantaneous), ``j_mps3``, ``v_set_mps`` (the last velocity set value, the
    acceleration limit's memory).
``ad`` : (4, 4), ``bd`` : (4,)
    Discretised ``(x, v, a, j)`` system over one sub-step, rows and columns in that order.
``out_acc`` : (n_legs,)
    Mean acceleration of each leg over the outer step, ``(v_end - v_start) / (n_sub dt_sub)``,
    m/s^2 (consistent with the velocity change, also when a leg hits a stop; the instantaneous
    value is the state's ``a_mps2``).
"""

from __future__ import annotations

from numba import njit

from wmds._layout import layout

LEG = layout(
    "ActuatorLegState",
    "x_m",          # extension from mid-stroke, m
    "v_mps",        # velocity, m/s
    "a_mps2",       # acceleration (speed-loop state), m/s^2
    "j_mps3",       # jerk (speed-loop state), m/s^3
    "v_set_mps",    # last velocity set value (rate limiter memory), m/s
)
"""Layout of one leg's state record (the columns of the kernel's ``state``)."""

N_SPEED = 4
"""Order of the discretised system ``(x, v, a, j)``."""


@njit(cache=True)
def actuator_step(x_cmd, state, ad, bd, kx, v_max, a_max, x_min, x_max, n_sub, dt_sub, out_acc):
    """Advance every leg by one outer step of ``n_sub`` sub-steps (in place).

    Parameters
    ----------
    x_cmd : (n_legs,) float64, m
        Position set values (extension from mid-stroke), held over the outer step.
    state : (n_legs, LEG.size) float64
        Leg states (module doc), updated in place.
    ad : (4, 4) float64; bd : (4,) float64
        Exact discretisation of the ``(x, v, a, j)`` system over ``dt_sub``.
    kx : float, 1/s
        Position gain K_x.
    v_max : float, m/s; a_max : float, m/s^2
        Velocity and acceleration limits of the velocity set value (``inf``: none).
    x_min, x_max : (n_legs,) float64, m
        End stops (``-inf``/``inf``: none).
    n_sub : int
        Sub-steps per outer step.
    dt_sub : float, s
        Sub-step.
    out_acc : (n_legs,) float64, m/s^2
        Written: mean acceleration of each leg over the outer step.
    """
    dv_max = a_max * dt_sub
    for i in range(x_cmd.shape[0]):
        x = state[i, LEG.x_m]
        v = state[i, LEG.v_mps]
        a = state[i, LEG.a_mps2]
        j = state[i, LEG.j_mps3]
        vs = state[i, LEG.v_set_mps]
        v0 = v
        lo = x_min[i]
        hi = x_max[i]
        for _ in range(n_sub):
            target = kx * (x_cmd[i] - x)
            if target > v_max:
                target = v_max
            elif target < -v_max:
                target = -v_max
            dv = target - vs
            if dv > dv_max:
                dv = dv_max
            elif dv < -dv_max:
                dv = -dv_max
            vs = vs + dv
            nx = ad[0, 0] * x + ad[0, 1] * v + ad[0, 2] * a + ad[0, 3] * j + bd[0] * vs
            nv = ad[1, 0] * x + ad[1, 1] * v + ad[1, 2] * a + ad[1, 3] * j + bd[1] * vs
            na = ad[2, 0] * x + ad[2, 1] * v + ad[2, 2] * a + ad[2, 3] * j + bd[2] * vs
            nj = ad[3, 0] * x + ad[3, 1] * v + ad[3, 2] * a + ad[3, 3] * j + bd[3] * vs
            x = nx
            v = nv
            a = na
            j = nj
            if x > hi:
                x = hi
                if v > 0.0:
                    v = 0.0
                    a = 0.0
                    j = 0.0
            elif x < lo:
                x = lo
                if v < 0.0:
                    v = 0.0
                    a = 0.0
                    j = 0.0
        state[i, LEG.x_m] = x
        state[i, LEG.v_mps] = v
        state[i, LEG.a_mps2] = a
        state[i, LEG.j_mps3] = j
        state[i, LEG.v_set_mps] = vs
        out_acc[i] = (v - v0) / (n_sub * dt_sub)


@njit(cache=True)
def actuator_run(x_cmd, state, ad, bd, kx, v_max, a_max, x_min, x_max, n_sub, dt_sub, out_x, out_v, out_acc):
    """:func:`actuator_step` over a record of commands (in place).

    Parameters
    ----------
    x_cmd : (n, n_legs) float64, m
        One row of position set values per outer step.
    state, ad, bd, kx, v_max, a_max, x_min, x_max, n_sub, dt_sub
        As :func:`actuator_step`; ``state`` ends as the state after the last row.
    out_x, out_v, out_acc : (n, n_legs) float64
        Written: position (m) and velocity (m/s) after each step, and the step's mean
        acceleration (m/s^2).
    """
    for k in range(x_cmd.shape[0]):
        actuator_step(x_cmd[k], state, ad, bd, kx, v_max, a_max, x_min, x_max, n_sub, dt_sub, out_acc[k])
        for i in range(x_cmd.shape[1]):
            out_x[k, i] = state[i, LEG.x_m]
            out_v[k, i] = state[i, LEG.v_mps]
