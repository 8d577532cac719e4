"""The contract of every stepped model (``wmds._model``): chunked simulation equals one pass.

For each model: one ``simulate`` over the whole record, the same record in chunks (one of a
single sample) each resuming from the state the previous one returned, and the first samples one
``step`` at a time must give the same channels and the same final state, bit for bit. A chunk that
does not continue its state is refused. The list of models is checked against the public API, so
a new stepped model cannot skip this test.
"""

from __future__ import annotations

import importlib
import inspect
import math
import pkgutil

import numpy as np
import pytest
from scipy import signal

import wmds
from wmds import ParameterError
from wmds._model import ModelState
from wmds.cueing import IdealMca
from wmds.design import load_design
from wmds.hexapod import HexapodVerticalModel
from wmds.platform import PlatformModel, SteeringDrive
from wmds.vertical import VerticalModel

DT = 1e-3
N = 1200
CHUNKS = ((0, 300), (300, 301), (301, 777), (777, N))
T = np.arange(1, N + 1) * DT


def _smooth(n, amp, seed):
    b, a = signal.butter(2, 5.0, fs=1 / DT)
    return amp * signal.lfilter(b, a, np.random.default_rng(seed).normal(size=n)) / 0.1


def _mca_case():
    d = load_design("morpheus")
    model = IdealMca.from_design(d, scale=0.7)
    u = {"a_x_mps2": 2.0 * np.sin(T) + _smooth(N, 0.5, 1), "a_y_mps2": _smooth(N, 1.0, 2),
         "yaw_rate_radps": 0.2 * np.sin(0.7 * T)}
    return model, u, model.initial_state(a_x_mps2=u["a_x_mps2"][0], a_y_mps2=u["a_y_mps2"][0])


def _platform_case():
    d = load_design("morpheus")
    model = PlatformModel.from_design(d)
    u = {"a_cmd_x_mps2": 1.0 + _smooth(N, 0.5, 3), "a_cmd_y_mps2": np.sin(2 * T),
         "a_washout_x_mps2": np.full(N, 0.05), "psi_rad": 0.1 * T**2}
    return model, u, model.initial_state(v_x_mps=0.5, steering_rad=[0.2, 0.0, -0.1])


def _vertical_case():
    model = VerticalModel.from_design(load_design("morpheus-vd2019"))
    h = {f"h{i}_m": _smooth(N, 1e-3, 10 + i) for i in (1, 2, 3)}
    return model, h, model.floor_state([h["h1_m"][0], h["h2_m"][0], h["h3_m"][0]])


def _vertical_rates_case():
    model, h, _ = _vertical_case()
    u = dict(h, **{f"h_dot{i}_mps": np.gradient(h[f"h{i}_m"], DT) for i in (1, 2, 3)})
    return model, u, model.initial_state(z_m=1e-4)


def _steering_case():
    model = SteeringDrive.from_design(load_design("morpheus"))
    u = {"delta_ref_rad": np.where(T > 0.1, math.pi / 2, 0.0) + 0.1 * np.sin(5 * T),
         "external_torque_nm": 50.0 * np.sin(3 * T)}
    return model, u, model.initial_state(delta_rad=0.1)


def _hexapod_case():
    # CLC with sample and hold (500 Hz) and the dead time, nonlinear tyres, limits on
    model = HexapodVerticalModel.from_design(load_design("morpheus-vd2019"), control="clc-ideal")
    h = {f"h{i}_m": _smooth(N, 3e-3, 20 + i) for i in (1, 2, 3)}
    return model, h, model.floor_state([h["h1_m"][0], h["h2_m"][0], h["h3_m"][0]])


CASES = {
    "HexapodVerticalModel": _hexapod_case,
    "IdealMca": _mca_case,
    "PlatformModel": _platform_case,
    "VerticalModel": _vertical_case,
    "VerticalModel (given rates)": _vertical_rates_case,
    "SteeringDrive": _steering_case,
}


def _stepped_models():
    """Every public class of wmds with the contract's three methods."""
    found = set()
    for info in pkgutil.walk_packages(wmds.__path__, "wmds."):
        if info.name.rsplit(".", 1)[-1].startswith("_") or info.name == "wmds.cli":
            continue
        mod = importlib.import_module(info.name)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name)
            if inspect.isclass(obj) and all(callable(getattr(obj, m, None))
                                            for m in ("initial_state", "step", "simulate")):
                found.add(obj.__name__)
    return found


def test_every_stepped_model_is_covered():
    covered = {name.split(" ")[0] for name in CASES}
    assert _stepped_models() <= covered, f"stepped models without a chunking case: {_stepped_models() - covered}"
    assert covered <= _stepped_models(), "a case names a model that is not in the public API"


def _table(res):
    return np.column_stack([res[c] for c in res.names])


@pytest.mark.parametrize("name", sorted(CASES))
def test_chunked_simulation_equals_one_pass(name):
    model, u, start = CASES[name]()
    whole = model.simulate(T, u, start)
    assert isinstance(whole.state, ModelState) and whole.state.steps == N
    assert whole.state.t_s == T[-1] and whole.state.dt_s == pytest.approx(DT)
    state, parts = start, []
    for a, b in CHUNKS:
        part = model.simulate(T[a:b], {k: v[a:b] for k, v in u.items()}, state)
        assert part.names == whole.names
        np.testing.assert_array_equal(part.t_s, T[a:b])
        parts.append(_table(part))
        state = part.state
    np.testing.assert_array_equal(np.vstack(parts), _table(whole))
    np.testing.assert_array_equal(state.values, whole.state.values)
    assert state.steps == N


@pytest.mark.parametrize("name", sorted(CASES))
def test_step_by_step_equals_one_pass(name):
    model, u, start = CASES[name]()
    k = 40
    whole = model.simulate(T[:k], {c: v[:k] for c, v in u.items()}, start)
    state, rows = start, []
    for j in range(k):
        res = model.step(state, {c: v[j] for c, v in u.items()}, DT)
        rows.append(_table(res))
        state = res.state
    np.testing.assert_array_equal(np.vstack(rows), _table(whole))
    np.testing.assert_array_equal(state.values, whole.state.values)


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_chunk_that_does_not_continue_its_state_is_refused(name):
    model, u, start = CASES[name]()
    first = model.simulate(T[:100], {c: v[:100] for c, v in u.items()}, start)
    with pytest.raises(ParameterError, match="one step"):
        model.simulate(T[150:200], {c: v[150:200] for c, v in u.items()}, first.state)
    with pytest.raises(ParameterError, match="same step"):
        t2 = T[99] + 2 * DT * np.arange(1, 51)
        model.simulate(t2, {c: v[100:150] for c, v in u.items()}, first.state)


@pytest.mark.parametrize("name", sorted(CASES))
def test_states_have_named_views(name):
    model, _, start = CASES[name]()
    assert start.names and set(start.to_dict()) >= set(start.names)
    for n in start.names:
        v = start[n]
        assert np.all(np.isfinite(v))
    with pytest.raises(KeyError):
        start["no_such_field"]
    with pytest.raises(ValueError):
        start.values[0] = 1.0  # read-only: a state is never changed behind its back
