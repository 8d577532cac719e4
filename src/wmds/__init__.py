"""wmds: virtual prototype of a wheeled mobile driving simulator (WMDS).

The packages follow the signal chain (see ``docs/architecture.md``): ``design`` (validated
simulator designs and presets), ``surface`` (ISO 8608 driving surfaces), ``perception``
(ISO 2631 vibration evaluation and perception thresholds) and ``report``.
"""

from wmds._errors import DesignError, InputFileError, ParameterError, WmdsError

__version__ = "0.1.0"

__all__ = ["DesignError", "InputFileError", "ParameterError", "WmdsError", "__version__"]
