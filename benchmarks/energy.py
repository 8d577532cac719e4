"""Benchmark of the energy evaluation; prints one JSON line.

An hour of the synthetic urban parcours at 1 kHz (seed 0, scale 0.7, preset morpheus): wall
time of the platform simulation (`wmds.studies.horizontal_run`: motion cueing, motion control,
platform; output kept every 10th step, as the energy study does), wall time of
`wmds.powertrain.evaluate_energy` on its result, and their ratio (energy / platform).

    python benchmarks/energy.py [--minutes 60]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

from wmds.design import load_design
from wmds.powertrain import evaluate_energy
from wmds.scenario import urban_parcours
from wmds.studies import horizontal_run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--minutes", type=float, default=60.0)
    args = ap.parse_args()
    design = load_design("morpheus")
    warm = urban_parcours(0.5, seed=1)
    w = horizontal_run(design, warm, scale=0.7, record_every=10)  # compile everything
    evaluate_energy(design, w.platform, mca=w.mca)
    motion = urban_parcours(args.minutes, seed=0)
    t0 = time.perf_counter()
    run = horizontal_run(design, motion, scale=0.7, record_every=10)
    t_platform = time.perf_counter() - t0
    t0 = time.perf_counter()
    energy = evaluate_energy(design, run.platform, mca=run.mca)
    t_energy = time.perf_counter() - t0
    s = energy.summary
    result = {
        "benchmark": "energy",
        "machine": platform.processor() or platform.machine(),
        "simulated_s": run.summary.duration_s,
        "steps": int(motion.t_s.size),
        "record_every": 10,
        "platform_wall_s": t_platform,
        "energy_wall_s": t_energy,
        "energy_over_platform": t_energy / t_platform,
        "energy_per_hour_kwh": s["energy_per_hour_kwh"],
        "peak_power_w": s["peak_power_w"],
        "run_time_h": s["run_time_h"],
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
