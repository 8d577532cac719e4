"""Named signals: a time vector with named, unit-suffixed channels (ARCHITECTURE.md).

:class:`Signals` is the one container for time series in wmds: model outputs (MCA, platform,
vertical model, energy) and the virtual vehicle's motion (``wmds.scenario.VehicleMotion``
subclasses it) all read the same way, ``signals["a_x_mps2"]``, and convert the same way
(:meth:`Signals.to_frame`, :meth:`Signals.write`).

>>> import numpy as np
>>> s = Signals(np.arange(3) * 0.5, {"v_mps": np.array([0.0, 1.0, 2.0])})
>>> s["v_mps"][-1], s.dt_s, s.names
(np.float64(2.0), 0.5, ('v_mps',))
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from wmds._errors import ChannelError, ParameterError
from wmds._io import atomic_path


@dataclass(frozen=True, eq=False)
class Signals:
    """Time series with named channels; subclasses add their summaries.

    Attributes
    ----------
    t_s : ndarray, s
    channels : dict of str to ndarray
        Channel name (with its unit suffix, e.g. ``a_x_mps2``) to values at ``t_s``.
    """

    t_s: NDArray[np.float64]
    channels: dict[str, NDArray[np.float64]] = field(repr=False)

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        """Channel ``name`` (``t_s`` included).

        Raises
        ------
        ChannelError
            (a ``ParameterError`` and a ``KeyError``) naming the channels there are.
        """
        if name == "t_s":
            return self.t_s
        try:
            return self.channels[name]
        except KeyError:
            raise ChannelError(f"no channel {name!r}; channels: t_s, {', '.join(self.channels)}") from None

    def __contains__(self, name: object) -> bool:
        return name == "t_s" or name in self.channels

    def channel(self, name: str) -> NDArray[np.float64]:
        """The same as ``signals[name]``."""
        return self[name]

    @property
    def names(self) -> tuple[str, ...]:
        """Channel names (without ``t_s``)."""
        return tuple(self.channels)

    @property
    def dt_s(self) -> float:
        """Mean sample step, s."""
        return float((self.t_s[-1] - self.t_s[0]) / (self.t_s.size - 1)) if self.t_s.size > 1 else float("nan")

    @property
    def sample_rate_hz(self) -> float:
        """Sample rate, Hz."""
        return 1.0 / self.dt_s

    @property
    def duration_s(self) -> float:
        """``t_s[-1] - t_s[0]``, s."""
        return float(self.t_s[-1] - self.t_s[0]) if self.t_s.size else 0.0

    def to_frame(self):
        """The channels as a pandas DataFrame with a ``t_s`` column first."""
        import pandas as pd

        return pd.DataFrame({"t_s": self.t_s, **self.channels})

    def write(self, path: str | os.PathLike) -> Path:
        """Write ``t_s`` and the channels to ``.csv`` or ``.parquet`` (by extension), atomically.

        Returns the path.
        """
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in (".csv", ".parquet", ".pq"):
            raise ParameterError(f"{path}: unknown file type '{path.suffix}'; use .csv or .parquet.")
        frame = self.to_frame()
        with atomic_path(path) as tmp:
            if suffix == ".csv":
                frame.to_csv(tmp, index=False, float_format="%.17g")
            else:
                frame.to_parquet(tmp, index=False)
        return path
