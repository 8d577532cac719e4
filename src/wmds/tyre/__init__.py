"""Tyre models: MF 5.2 Magic Formula from ``.tir`` files and transient slip (04-platform.md).

- :func:`read_tir` reads a TYDEX-style tyre property file; :class:`MagicFormula` holds MF 5.2
  parameters (``from_tir``, ``morpheus_solid``) and evaluates steady-state forces and moments
  (:class:`TyreForces`, ISO-W axes as in MFeval).
- :class:`RelaxedSlip` relaxes the slip quantities through contact-patch deflections so the
  model stays well behaved through standstill; :class:`TransientSlip` holds its output.
- Fast scalar kernels for the platform loop: ``wmds.tyre._kernels.mf52_forces`` and
  ``relaxed_slip_step`` over the array of :meth:`MagicFormula.as_array`
  (index map :data:`PARAMETER_INDEX`).

See ``docs/tyre.md``.
"""

from wmds.tyre._kernels import PARAMETER_DEFAULTS, PARAMETER_INDEX, PARAMETER_NAMES
from wmds.tyre._magic import MagicFormula, TyreForces
from wmds.tyre._relax import RelaxedSlip, TransientSlip
from wmds.tyre._rig import constant_torque_response
from wmds.tyre._tir import read_tir

MORPHEUS_SOLID_TIR = "morpheus_solid.tir"

__all__ = [
    "MORPHEUS_SOLID_TIR",
    "PARAMETER_DEFAULTS",
    "PARAMETER_INDEX",
    "PARAMETER_NAMES",
    "MagicFormula",
    "RelaxedSlip",
    "TransientSlip",
    "TyreForces",
    "constant_torque_response",
    "read_tir",
]
