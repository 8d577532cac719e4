"""Powertrain: driving resistance, drives, steering, hexapod, auxiliaries, accumulator and the
energy of a platform run; identification experiments (07-power-latency.md, docs/powertrain.md).

- :func:`evaluate_energy` (:class:`PowertrainParams`, :class:`EnergyResult`): electric power per
  consumer and the accumulator over a simulated platform run.
- :class:`EfficiencyMap` (grid map of motor + controller), :class:`MotorLossModel` (the virtual
  prototype's physical losses).
- :class:`Accumulator`, :func:`simulate_accumulator`: ideal or equivalent circuit with limits.
- Identification (virtual prototype or CSV logs): :func:`identify_coasting`,
  :func:`identify_holding`, :func:`identify_efficiency_map` and the ``run_*`` experiments.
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

__all__ = [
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
]
