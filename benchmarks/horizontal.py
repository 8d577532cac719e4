"""Benchmark of the horizontal virtual prototype; prints one JSON object.

An hour of the synthetic urban parcours at 1 kHz (seed 0, scale 0.7, preset morpheus) through
motion cueing, motion control and platform dynamics (`wmds.studies.horizontal_run`, platform
output kept every 10th step), timed on one core: the real-time factor (target >= 200). Baseline
in the same process: the plain-Python reference of the same platform step
(`wmds.platform._dynamics.reference_step`, which the tests compare the kernel against) against the
compiled step `wmds.platform._kernels.platform_step`, per step. Both address the arrays through the
same named layouts (`_kernels.PAR`, `STATE`, `REF`, `OUT`).

    python benchmarks/horizontal.py [--minutes 60] [--reference-steps 2000]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from wmds.design import load_design
from wmds.platform import PlatformModel
from wmds.platform import _kernels as K
from wmds.platform._dynamics import reference_step
from wmds.scenario import urban_parcours
from wmds.studies import horizontal_run
from wmds.tyre import MagicFormula


def step_speedup(n_ref: int) -> dict[str, float]:
    design = load_design("morpheus")
    tyre = MagicFormula.morpheus_solid()
    model = PlatformModel.from_design(design, tyre=tyre)
    tp = model.tyre_array()
    par = model.parameter_array(1e-3)
    st0 = model.initial_state(v_x_mps=3.0, v_y_mps=-1.0, yaw_rate_radps=0.2, steering_rad=[0.1, 0.5, -0.3]).writable()
    ref = K.REF.pack(a_ff_x_mps2=1.0, a_ff_y_mps2=-0.5, v_x_mps=3.1, v_y_mps=-0.9, x_m=0.0, y_m=0.0, psi_rad=0.0,
                     yaw_rate_radps=0.2, yaw_acc_radps2=0.0)
    out = np.empty(K.OUT.size)
    work = np.empty(K.WORK.size)
    st = st0.copy()
    K.platform_step(par, tp, st, ref, 1e-3, out, work)  # compile
    n_fast = 200 * n_ref
    st = st0.copy()
    t0 = time.perf_counter()
    for _ in range(n_fast):
        K.platform_step(par, tp, st, ref, 1e-3, out, work)
    fast = (time.perf_counter() - t0) / n_fast
    st = st0.copy()
    t0 = time.perf_counter()
    for _ in range(n_ref):
        st, _row = reference_step(par, tp, st, ref, 1e-3)
    slow = (time.perf_counter() - t0) / n_ref
    return {"compiled_step_s": fast, "python_reference_step_s": slow, "speedup_compiled_over_python": slow / fast,
            "note": "compiled step called from Python (call overhead included); the loop kernel is faster"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--minutes", type=float, default=60.0)
    ap.add_argument("--reference-steps", type=int, default=2000)
    args = ap.parse_args()
    design = load_design("morpheus")
    warm = urban_parcours(0.5, seed=1)
    horizontal_run(design, warm, scale=0.7, record_every=10)  # compile everything
    t0 = time.perf_counter()
    motion = urban_parcours(args.minutes, seed=0)
    t_scenario = time.perf_counter() - t0
    run = horizontal_run(design, motion, scale=0.7, record_every=10)
    s = run.summary.to_dict()
    result = {
        "benchmark": "horizontal",
        "machine": platform.processor() or platform.machine(),
        "simulated_s": s["duration_s"],
        "steps": int(motion.t_s.size),
        "wall_time_s": s["wall_time_s"],
        "realtime_factor": s["realtime_factor"],
        "steps_per_s": motion.t_s.size / s["wall_time_s"],
        "target_realtime_factor": 200.0,
        "scenario_generation_s": t_scenario,
        "tracking_rms_mps2": s["tracking_rms_mps2"],
        "max_distance_from_origin_m": s["max_distance_from_origin_m"],
        **step_speedup(args.reference_steps),
    }
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
