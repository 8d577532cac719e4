"""Powertrain: driving resistance, drives, steering, hexapod, auxiliaries, accumulator and the
energy of a platform run; identification experiments (07-power-latency.md, docs/powertrain.md).

- :func:`evaluate_energy` (:class:`PowertrainParams`, :class:`EnergyResult`): electric power per
  consumer and the accumulator over a simulated platform run.
- :class:`EfficiencyMap` (grid map of motor + controller), :class:`MotorLossModel` (the virtual
  prototype's physical losses).
- :class:`Accumulator`, :func:`simulate_accumulator`: ideal or equivalent circuit with limits.
- Identification (virtual prototype or CSV logs): :func:`identify_experiment` (one experiment
  end to end: :data:`EXPERIMENTS`), :func:`identify_coasting`, :func:`identify_holding`,
  :func:`identify_efficiency_map`, the virtual experiments :func:`run_coasting`,
  :func:`run_holding`, :func:`run_acceleration`, :func:`read_log` for measured CSV logs, and the
  wheels' rotating mass (:func:`rotating_mass_kg`, :func:`virtual_rotating_mass_kg`).
"""

from wmds.powertrain._accumulator import Accumulator, AccumulatorResult, simulate_accumulator
from wmds.powertrain._efficiency import EfficiencyMap, MotorLossModel
from wmds.powertrain._energy import (
    EnergyResult,
    PowertrainParams,
    evaluate_energy,
    hexapod_power_w,
    holding_coefficients,
    holding_power_w,
)
from wmds.powertrain._identify import (
    EXPERIMENTS,
    identify_coasting,
    identify_efficiency_map,
    identify_experiment,
    identify_holding,
    read_log,
    rotating_mass_kg,
    run_acceleration,
    run_coasting,
    run_holding,
    virtual_rotating_mass_kg,
)

__all__ = [
    # energy of a run
    "Accumulator",
    "AccumulatorResult",
    "EfficiencyMap",
    "EnergyResult",
    "MotorLossModel",
    "PowertrainParams",
    "evaluate_energy",
    "hexapod_power_w",
    "holding_coefficients",
    "holding_power_w",
    "simulate_accumulator",
    # identification
    "EXPERIMENTS",
    "identify_coasting",
    "identify_efficiency_map",
    "identify_experiment",
    "identify_holding",
    "read_log",
    "rotating_mass_kg",
    "run_acceleration",
    "run_coasting",
    "run_holding",
    "virtual_rotating_mass_kg",
]
