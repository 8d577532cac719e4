"""Energy study: scenario -> horizontal chain -> powertrain energy, with the energy criterion
of the feasibility thesis (07-power-latency.md: a useful session length, [chosen] 4 h)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from wmds._errors import ParameterError
from wmds._results import Result, json_field
from wmds.design import Design
from wmds.powertrain import EnergyResult, PowertrainParams, evaluate_energy
from wmds.studies._horizontal import HorizontalRun, horizontal_run

SESSION_H_DEFAULT = 4.0
"""[chosen] Session length of the energy criterion, h (the source says "at least 4", unit
illegible)."""


@dataclass(frozen=True)
class EnergyCriterion(Result):
    """The energy criterion: the accumulator lasts a session.

    Attributes
    ----------
    passed : bool
        Run time full to empty (the scenario repeated) >= ``session_h``; also True when the run
        did not discharge the accumulator measurably (``run_time_h`` None).
    run_time_h : float or None, h
        Run time full to empty.
    session_h : float, h
        Required session length.
    margin_h : float or None, h
        Run time minus session.
    margin_ratio : float or None
        Run time / session - 1.
    """

    passed: bool
    run_time_h: float | None
    session_h: float
    margin_h: float | None
    margin_ratio: float | None


@dataclass(frozen=True)
class EnergySummary(Result):
    """Headline numbers of :func:`energy_study` (``to_dict()``: the ``wmds energy --json`` core).

    Attributes
    ----------
    energy : mapping
        The powertrain's energy summary (``wmds.powertrain.EnergyResult.summary``: ``energy_kwh``,
        ``energy_per_hour_kwh``, ``mean_power_w``, ``peak_power_w``, ``run_time_h`` ..., keys
        with units); its keys come first in the JSON, at top level.
    scale : float
        Motion scaling factor s.
    session_h : float, h
        Session length of the criterion.
    energy_criterion : EnergyCriterion
    tracking_rms_mps2 : float, m/s^2
        Tracking error of the horizontal run.
    max_speed_mps : float, m/s
        Top platform speed.
    beyond_friction_s : float, s
        Time with the demand beyond friction.
    """

    energy: Mapping[str, Any] = json_field(flatten=True)
    scale: float
    session_h: float
    energy_criterion: EnergyCriterion
    tracking_rms_mps2: float
    max_speed_mps: float
    beyond_friction_s: float


@dataclass(frozen=True, eq=False)
class EnergyStudy:
    """Result of :func:`energy_study`: the horizontal run, its energy evaluation and the
    :class:`EnergySummary`."""

    run: HorizontalRun
    energy: EnergyResult
    summary: EnergySummary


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
    crit = EnergyCriterion(passed=bool(rt is None or rt >= session_h), run_time_h=rt, session_h=session_h,
                           margin_h=None if rt is None else rt - session_h,
                           margin_ratio=None if rt is None else rt / session_h - 1.0)
    summary = EnergySummary(energy=s, scale=float(scale), session_h=session_h, energy_criterion=crit,
                            tracking_rms_mps2=run.summary.tracking_rms_mps2, max_speed_mps=run.summary.max_speed_mps,
                            beyond_friction_s=run.summary.beyond_friction_s)
    return EnergyStudy(run, energy, summary)
