"""Studies that combine the models: floor overview (more with later capabilities)."""

from wmds.studies._floor import (
    DEFAULT_FLOOR_ROUGHNESS_M3,
    DEFAULT_FLOOR_WAVINESS,
    FloorOverview,
    floor_overview,
)

__all__ = ["DEFAULT_FLOOR_ROUGHNESS_M3", "DEFAULT_FLOOR_WAVINESS", "FloorOverview", "floor_overview"]
