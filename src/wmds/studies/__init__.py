"""Studies that combine the models: floor overview, the horizontal chain (more to come)."""

from wmds.studies._horizontal import HorizontalRun, horizontal_run
from wmds.studies._floor import (
    DEFAULT_FLOOR_ROUGHNESS_M3,
    DEFAULT_FLOOR_WAVINESS,
    FloorOverview,
    floor_overview,
)

__all__ = [
    "DEFAULT_FLOOR_ROUGHNESS_M3",
    "DEFAULT_FLOOR_WAVINESS",
    "FloorOverview",
    "HorizontalRun",
    "floor_overview",
    "horizontal_run",
]
