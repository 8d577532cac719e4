"""Energy study: scenario -> horizontal chain -> powertrain energy, with the energy criterion
of the feasibility thesis (07-power-latency.md: a useful session length, [chosen] 4 h)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from wmds._errors import ParameterError
from wmds.design import Design
from wmds.powertrain import EnergyResult, PowertrainParams, evaluate_energy
from wmds.studies._horizontal import HorizontalRun, horizontal_run

SESSION_H_DEFAULT = 4.0
"""[chosen] Session length of the energy criterion, h (the source says "at least 4", unit
illegible)."""


@dataclass(frozen=True, eq=False)
class EnergyStudy:
    """Result of :func:`energy_study`: the horizontal run, its energy evaluation and a
    JSON-ready ``summary`` (the energy summary plus ``scale``, ``session_h``,
    ``energy_criterion`` {``passed``, ``run_time_h``, ``session_h``, ``margin_h``,
    ``margin_ratio``}, ``tracking_rms_mps2``, ``max_speed_mps``)."""

    run: HorizontalRun
    energy: EnergyResult
    summary: dict


def energy_study(
    design: Design,
    motion,
    *,
    scale: float = 1.0,
    session_h: float = SESSION_H_DEFAULT,
    record_every: int = 10,
    params: PowertrainParams | None = None,
    progress: Callable[[int, int, str], None] | None = None,
) -> EnergyStudy:
    """Run ``horizontal_run`` on ``motion`` and evaluate its energy.

    Parameters
    ----------
    design : Design
    motion : wmds.scenario.VehicleMotion
    scale : float
        Motion scaling factor s [chosen default 1: the energy criterion of the thesis is stated
        for unscaled driving].
    session_h : float, h
        Required session length of the energy criterion [chosen 4 h].
    record_every : int
        Platform output kept every n-th step (10: 100 Hz at 1 kHz), which is what the energy
        integrals use.
    params : PowertrainParams, optional
    progress : callable, optional
        ``progress(done, total, label)`` after each of the two stages.

    Returns
    -------
    EnergyStudy
        The criterion passes when the run time full to empty (the scenario repeated) is at
        least ``session_h``; ``margin_h`` = run time - session, ``margin_ratio`` = run time /
        session - 1.
    """
    if not session_h > 0:
        raise ParameterError(f"session_h = {session_h}: must be positive")
    run = horizontal_run(design, motion, scale=scale, record_every=record_every)
    if progress is not None:
        progress(1, 2, "motion cueing + platform")
    energy = evaluate_energy(design, run.platform, mca=run.mca, params=params)
    if progress is not None:
        progress(2, 2, "energy")
    s = dict(energy.summary)
    rt = s["run_time_h"]
    crit = {"passed": bool(rt is None or rt >= session_h), "run_time_h": rt, "session_h": session_h,
            "margin_h": None if rt is None else rt - session_h,
            "margin_ratio": None if rt is None else rt / session_h - 1.0}
    s.update({"scale": float(scale), "session_h": session_h, "energy_criterion": crit,
              "tracking_rms_mps2": run.summary["tracking_rms_mps2"], "max_speed_mps": run.summary["max_speed_mps"],
              "beyond_friction_s": run.summary["beyond_friction_s"]})
    return EnergyStudy(run, energy, s)
