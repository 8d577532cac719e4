"""Reading seat-surface vibration records (CSV or Parquet)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from wmds._errors import InputFileError
from wmds._io import check_time_vector, read_table

#: File column -> evaluation direction, for the accelerations read as they are.
ACCELERATION_COLUMNS: dict[str, str] = {
    "a_x_mps2": "x",
    "a_y_mps2": "y",
    "a_z_mps2": "z",
    "roll_acc_radps2": "roll",
    "pitch_acc_radps2": "pitch",
    "yaw_acc_radps2": "yaw",
}
#: File column -> direction, for angular rates that are differentiated to accelerations.
RATE_COLUMNS: dict[str, str] = {
    "roll_rate_radps": "roll",
    "pitch_rate_radps": "pitch",
    "yaw_rate_radps": "yaw",
}


def load_vibration_file(
    path: str | os.PathLike,
) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]]]:
    """Read a vibration record for :func:`evaluate_vibration`.

    The file (``.csv`` with a header row, or ``.parquet``) holds a time column ``t_s`` (s,
    strictly increasing, uniform step) and at least one of

    - ``a_x_mps2``, ``a_y_mps2``, ``a_z_mps2``: translational acceleration, m/s^2;
    - ``roll_acc_radps2``, ``pitch_acc_radps2``, ``yaw_acc_radps2``: rotational acceleration,
      rad/s^2; or instead
    - ``roll_rate_radps``, ``pitch_rate_radps``, ``yaw_rate_radps``: angular rate, rad/s,
      differentiated here to rotational acceleration with second-order finite differences
      (``numpy.gradient``: central in the interior, one-sided at the two ends). The central
      difference has gain ``sin(w dt)/(w dt)``, i.e. under 1 % error below ``fs/13``.

    If both the rate and the acceleration of one rotation are present, the acceleration is used
    and the rate ignored. Other columns are ignored.

    Parameters
    ----------
    path : path-like
        CSV or Parquet file.

    Returns
    -------
    t_s : ndarray, shape (n,), s
        Time.
    channels : dict of str to ndarray, shape (n,)
        Directions ``x``, ``y``, ``z`` (m/s^2) and ``roll``, ``pitch``, ``yaw`` (rad/s^2) found in
        the file.

    Raises
    ------
    InputFileError
        Unreadable file, unknown format, ragged rows, missing ``t_s`` or no signal column,
        non-numeric or missing values, fewer than 3 rows, non-monotonic or non-uniform time.
    """
    path = Path(path)
    table = read_table(
        path,
        required=("t_s",),
        any_of=(*ACCELERATION_COLUMNS, *RATE_COLUMNS),
        min_rows=3,
    )
    t = table["t_s"]
    check_time_vector(t, source=f"{path}: column t_s")
    channels: dict[str, NDArray[np.float64]] = {}
    for column, direction in ACCELERATION_COLUMNS.items():
        if column in table:
            channels[direction] = table[column]
    for column, direction in RATE_COLUMNS.items():
        if column in table and direction not in channels:
            channels[direction] = np.gradient(table[column], t, edge_order=2)
    if not channels:  # pragma: no cover - read_table's any_of already guarantees one
        raise InputFileError(f"{path}: no vibration column found.")
    order = ("x", "y", "z", "roll", "pitch", "yaw")
    return t, {d: channels[d] for d in order if d in channels}
