"""wmds: virtual prototype of a wheeled mobile driving simulator (WMDS).

The packages follow the signal chain (see ``docs/architecture.md``): ``design`` (validated
simulator designs and presets), ``scenario`` (the virtual vehicle's motion), ``cueing`` (motion
cueing), ``platform`` (motion control, wheel-unit drives, platform dynamics), ``tyre`` (Magic
Formula, transient slip, vertical characteristic), ``powertrain`` (power and energy),
``surface`` (ISO 8608 driving surfaces), ``vertical`` (vertical dynamics), ``perception``
(ISO 2631 vibration evaluation and thresholds), ``latency`` (motion-cue latency), ``studies``
(analyses combining the models) and ``report`` (figures, HTML report, the main job). Every user
error is a :class:`WmdsError`.
"""

from wmds._errors import DesignError, InputFileError, ParameterError, WmdsError

__version__ = "0.1.0"

__all__ = ["DesignError", "InputFileError", "ParameterError", "WmdsError", "__version__"]
