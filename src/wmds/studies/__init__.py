"""Studies that combine the models: floor overview, the horizontal chain, the acceptable surface."""

from wmds.studies._acceptable import (
    ASPHALT_DEPTH_GAUGE_M,
    AcceptableSurfaceParams,
    acceptable_surface,
    acceptable_surface_grid,
    exceedance_level,
    floor_excitation,
    head_vibration,
    indirect_disturbances,
    running_total_vibration,
    search_roughness,
    static_disturbances,
    vertical_response,
)
from wmds.studies._horizontal import HorizontalRun, horizontal_run
from wmds.studies._floor import (
    DEFAULT_FLOOR_ROUGHNESS_M3,
    DEFAULT_FLOOR_WAVINESS,
    FloorOverview,
    floor_overview,
)

__all__ = [
    "ASPHALT_DEPTH_GAUGE_M",
    "AcceptableSurfaceParams",
    "acceptable_surface",
    "acceptable_surface_grid",
    "exceedance_level",
    "floor_excitation",
    "head_vibration",
    "indirect_disturbances",
    "running_total_vibration",
    "search_roughness",
    "static_disturbances",
    "vertical_response",
    "DEFAULT_FLOOR_ROUGHNESS_M3",
    "DEFAULT_FLOOR_WAVINESS",
    "FloorOverview",
    "HorizontalRun",
    "floor_overview",
    "horizontal_run",
]

from wmds.studies._scaling import DEFAULT_SCALES, power_law_fit, scaling_study  # noqa: E402

__all__ += ["DEFAULT_SCALES", "power_law_fit", "scaling_study"]

from wmds.studies._energy import SESSION_H_DEFAULT, EnergyStudy, energy_study  # noqa: E402

__all__ += ["SESSION_H_DEFAULT", "EnergyStudy", "energy_study"]
