"""Motion cueing: the WMDS "ideal" MCA (no translational high-pass, tilt coordination, washout
below the perception threshold), the classical washout MCA as the baseline, and the frequency-gap
analysis (03-scenario-cueing.md)."""

from wmds.cueing._classical import ClassicalMcaParams, classical_mca, frequency_gap
from wmds.cueing._ideal import (
    COLUMNS,
    TILT_TIME_CONSTANTS_S,
    IdealMcaParams,
    McaResult,
    head_specific_force,
    ideal_mca,
    tilt_time_constants,
)

__all__ = [
    "COLUMNS",
    "TILT_TIME_CONSTANTS_S",
    "ClassicalMcaParams",
    "IdealMcaParams",
    "McaResult",
    "classical_mca",
    "frequency_gap",
    "head_specific_force",
    "ideal_mca",
    "tilt_time_constants",
]
