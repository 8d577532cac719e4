"""Simulator designs as validated data, and the shipped presets.

>>> from wmds.design import load_design
>>> design = load_design("morpheus")
>>> round(design.platform.circumradius_m, 3)
1.328
"""

from wmds.design._load import (
    design_from_dict,
    design_to_toml,
    load_design,
    preset_names,
    preset_text,
)
from wmds.design._schema import (
    G,
    SCHEMA_VERSION,
    Accumulator,
    Cockpit,
    Design,
    Drive,
    DrivingArea,
    Hexapod,
    Operation,
    Platform,
    Powertrain,
    Steering,
    Tyre,
    WheelUnit,
)
from wmds.design._thresholds import PerceptionThresholds

__all__ = [
    "G",
    "SCHEMA_VERSION",
    "Accumulator",
    "Cockpit",
    "Design",
    "Drive",
    "DrivingArea",
    "Hexapod",
    "Operation",
    "PerceptionThresholds",
    "Platform",
    "Powertrain",
    "Steering",
    "Tyre",
    "WheelUnit",
    "design_from_dict",
    "design_to_toml",
    "load_design",
    "preset_names",
    "preset_text",
]
