"""Named signals: a time vector with named, unit-suffixed channels (ARCHITECTURE.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray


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
        try:
            return self.channels[name]
        except KeyError:
            raise KeyError(f"no channel {name!r}; channels: {', '.join(self.channels)}") from None

    def to_frame(self):
        """The channels as a pandas DataFrame with a ``t_s`` column."""
        import pandas as pd

        return pd.DataFrame({"t_s": self.t_s, **self.channels})
