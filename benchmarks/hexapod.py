"""Benchmark of the nonlinear vertical model with hexapod; prints one JSON line.

`steps_per_s` of `wmds.hexapod._sim_kernels.hexapod_vertical_run` (morpheus-vd2019, CLC ideal,
nonlinear solid tyres, six actuators with 4 sub-steps and limits, inverse and forward kinematics,
500 Hz sample and hold, 20 ms dead time; 1 kHz; random floor of 1 mm r.m.s. under the wheels;
one core), `real_time_factor` (target >= 200: one hour in <= 18 s), and `speedup_vs_python`
against the same kernel run as plain Python (`py_func`, the slow reference) in the same process.
`control_design_s`: one `wmds.hexapod.design_control` (CLC for three DoFs with margins and
Lambda, OLC analysis; target < 2 s); `control_design_pneumatic_s` the same on the rigid rings
(fourth-order plant, seven positions of the second zero scanned) and its ratio to the solid one. With `--point-minutes M` (default 60; 0 skips it) also one
acceptable-floor point with control (`acceptable_surface`, control clc-ideal, one seed, an
M-minute parcours at s = 0.7, the solid tyre, exceedance 0, no disturbances; target < 60 s) and
the same point without control as the baseline.

    python benchmarks/hexapod.py [--seconds 600] [--python-seconds 2] [--point-minutes 60]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from scipy import signal

from wmds.design import load_design
from wmds.hexapod import HexapodVerticalModel, design_control
from wmds.hexapod._sim_kernels import HOUT, hexapod_vertical_run

DT = 1e-3


def _run(fn, model, h, arrays):
    hp, base, top, bank, ca, cb, cc, cd = arrays
    st = model.initial_state().writable()
    out = np.empty((h.shape[0], HOUT.size))
    t0 = time.perf_counter()
    fn(model.vertical.as_array(), hp, base, top, bank.ad, bank.bd, ca, cb, cc, cd, h, h, True, DT, st, out)
    return time.perf_counter() - t0


def _point(minutes: float, control: str) -> float:
    from wmds.studies import AcceptableSurfaceParams, acceptable_surface

    t0 = time.perf_counter()
    acceptable_surface(load_design("morpheus-vd2019"), minutes=minutes, seeds=1, disturbances=False,
                       params=AcceptableSurfaceParams(control=control))
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=600.0, help="simulated time for the kernel")
    ap.add_argument("--python-seconds", type=float, default=2.0, help="simulated time for the Python reference")
    ap.add_argument("--point-minutes", type=float, default=60.0, help="scenario of the acceptable-floor point")
    args = ap.parse_args()
    d = load_design("morpheus-vd2019")
    t0 = time.perf_counter()
    design_control(d)
    control_design_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    design_control(d, tire="pneumatic")
    control_design_pneumatic_s = time.perf_counter() - t0
    model = HexapodVerticalModel.from_design(d, control="clc-ideal")
    arrays = model._arrays(DT)
    n = int(args.seconds / DT)
    b, a = signal.butter(2, 30.0, fs=1 / DT)
    h = signal.lfilter(b, a, np.random.default_rng(0).normal(size=(n, 3)), axis=0)
    h = np.ascontiguousarray(h * 1e-3 / h.std())
    _run(hexapod_vertical_run, model, h[:10], arrays)  # compile
    kernel_s = _run(hexapod_vertical_run, model, h, arrays)
    m = int(args.python_seconds / DT)
    python_s = _run(hexapod_vertical_run.py_func, model, np.ascontiguousarray(h[:m]), arrays)
    steps_per_s = n / kernel_s
    result = {
        "benchmark": "hexapod",
        "steps_per_s": steps_per_s,
        "real_time_factor": steps_per_s * DT,
        "simulated_s": args.seconds,
        "kernel_wall_s": kernel_s,
        "python_steps_per_s": m / python_s,
        "speedup_vs_python": steps_per_s / (m / python_s),
        "control_design_s": control_design_s,
        "control_design_pneumatic_s": control_design_pneumatic_s,
        "control_design_pneumatic_ratio_vs_solid": control_design_pneumatic_s / control_design_s,
        "target_real_time_factor": 200.0,
        "target_control_design_s": 2.0,
    }
    if args.point_minutes > 0:
        result["point_minutes"] = args.point_minutes
        result["point_s"] = _point(args.point_minutes, "clc-ideal")
        result["point_no_control_s"] = _point(args.point_minutes, "none")
        result["point_ratio_vs_no_control"] = result["point_s"] / result["point_no_control_s"]
        result["target_point_s"] = 60.0
    print(json.dumps(result))


if __name__ == "__main__":
    main()
