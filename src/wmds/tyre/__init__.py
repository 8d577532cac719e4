"""Tyre models (04-platform.md, 05-vertical.md).

- Magic Formula 5.2: :func:`read_tir` reads a TYDEX-style tyre property file;
  :class:`MagicFormula` holds the parameters (``from_tir``, ``morpheus_solid``, ``for_tyre``) and
  evaluates steady-state forces and moments (:class:`TyreForces`, ISO-W axes as in MFeval).
- Transient slip: :class:`RelaxedSlip` relaxes the slips through contact-patch deflections so
  the model stays well behaved through standstill (:class:`TransientSlip` holds its output);
  :func:`constant_torque_response` is the isolated-wheel rig.
- Vertical characteristic: :class:`VerticalCharacteristic` (static law F = c1 d^2 + c2 d, its
  inverse and slope, the rolling law about the static point).
- Compiled building blocks for other packages' numba kernels (scalar arguments, no allocation):
  :func:`mf52_all` (all Magic Formula outputs over :meth:`MagicFormula.as_array`, index map
  :data:`PARAMETER_INDEX`; :func:`mf52_eval` is its plain-Python twin for reference
  implementations), :func:`relaxed_slip_step` (one step of the contact-patch
  deflections), :func:`rolling_vertical_force` (the rolling law with damping and contact loss).

See ``docs/tyre.md``.
"""

from wmds.tyre._kernels import (
    PARAMETER_DEFAULTS,
    PARAMETER_INDEX,
    PARAMETER_NAMES,
    mf52_all,
    mf52_eval,
    relaxed_slip_step,
    rolling_vertical_force,
)
from wmds.tyre._magic import MagicFormula, TyreForces
from wmds.tyre._relax import RelaxedSlip, TransientSlip
from wmds.tyre._rig import constant_torque_response
from wmds.tyre._tir import read_tir
from wmds.tyre._vertical import VerticalCharacteristic

MORPHEUS_SOLID_TIR = "morpheus_solid.tir"
"""File name of the shipped MORPHEUS solid-tyre estimate (package data)."""

__all__ = [
    # Magic Formula
    "MORPHEUS_SOLID_TIR",
    "MagicFormula",
    "PARAMETER_DEFAULTS",
    "PARAMETER_INDEX",
    "PARAMETER_NAMES",
    "TyreForces",
    "read_tir",
    # transient slip
    "RelaxedSlip",
    "TransientSlip",
    "constant_torque_response",
    # vertical
    "VerticalCharacteristic",
    # compiled building blocks
    "mf52_all",
    "mf52_eval",
    "relaxed_slip_step",
    "rolling_vertical_force",
]
