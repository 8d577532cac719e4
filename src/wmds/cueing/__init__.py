"""Motion cueing (03-scenario-cueing.md).

- The WMDS "ideal" MCA (no translational high-pass, tilt coordination, washout below the
  perception threshold): the stepped model :class:`IdealMca` (``from_design``, ``initial_state``,
  ``step``, ``simulate``; state :class:`IdealMcaState`) and the array shortcut :func:`ideal_mca`.
- The classical washout MCA as the baseline (:func:`classical_mca`) and the frequency-gap
  analysis (:func:`frequency_gap`); :func:`head_specific_force` in the tilted cockpit.
"""

from wmds.cueing._classical import ClassicalMcaParams, classical_mca, frequency_gap
from wmds.cueing._ideal import (
    COLUMNS,
    INPUTS,
    TILT_TIME_CONSTANTS_S,
    IdealMca,
    IdealMcaParams,
    IdealMcaState,
    McaResult,
    head_specific_force,
    ideal_mca,
    tilt_time_constants,
)

__all__ = [
    "COLUMNS",
    "INPUTS",
    "TILT_TIME_CONSTANTS_S",
    "ClassicalMcaParams",
    "IdealMca",
    "IdealMcaParams",
    "IdealMcaState",
    "McaResult",
    "classical_mca",
    "frequency_gap",
    "head_specific_force",
    "ideal_mca",
    "tilt_time_constants",
]
