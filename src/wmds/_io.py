"""File helpers shared by all packages: atomic writes and validated table reading.

Outputs are written to a temporary file in the destination folder and renamed into place, so
an interrupted run never leaves a half-written file behind. Tables (CSV or Parquet) are read
with checks that turn every problem into an :class:`~wmds.InputFileError` whose message names
the file, the column and what to do.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from wmds._errors import InputFileError
from wmds._validate import MEASURED_STEP_RTOL, time_vector


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    The temporary file keeps the destination's suffix (writers such as ``np.savez`` and
    ``DataFrame.to_parquet`` look at it). On an exception the temporary file is removed and
    ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".part{path.suffix}", dir=path.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)  # mkstemp makes the file private; give it normal rights
        os.replace(tmp_path, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def read_table(
    path: str | os.PathLike,
    *,
    required: Sequence[str] = (),
    any_of: Sequence[str] = (),
    allow_nan: Sequence[str] = (),
    min_rows: int = 2,
) -> dict[str, np.ndarray]:
    """Read a CSV or Parquet table of numeric columns with user-facing checks.

    Parameters
    ----------
    path : path-like
        ``.csv`` (comma separated, header row) or ``.parquet`` file.
    required : sequence of str
        Columns that must be present.
    any_of : sequence of str
        If given, at least one of these columns must be present.
    allow_nan : sequence of str
        Columns in which missing values (NaN, empty cells) are allowed, e.g. gaps in a
        measured profile. Everywhere else a missing value is an error.
    min_rows : int
        Fewest data rows accepted.

    Returns
    -------
    dict of str to ndarray
        Every column of the file as a float64 array (column names stripped of blanks).

    Raises
    ------
    InputFileError
        Unreadable file, unknown format, ragged rows, missing columns, non-numeric cells, NaNs
        where they are not allowed, or too few rows.
    """
    import pandas as pd

    path = Path(path)
    if not path.exists():
        raise InputFileError(f"{path}: file not found; check the path.")
    if path.is_dir():
        raise InputFileError(f"{path}: is a folder, expected a .csv or .parquet file.")
    suffix = path.suffix.lower()
    try:
        if suffix == ".csv":
            frame = pd.read_csv(path, skipinitialspace=True, comment="#")
        elif suffix in (".parquet", ".pq"):
            frame = pd.read_parquet(path)
        else:
            raise InputFileError(
                f"{path}: unknown file type '{path.suffix}'; use .csv (with a header row) or .parquet."
            )
    except InputFileError:
        raise
    except pd.errors.EmptyDataError:
        raise InputFileError(f"{path}: the file is empty; it needs a header row and data rows.") from None
    except pd.errors.ParserError as exc:
        first = str(exc).strip().splitlines()[0]
        raise InputFileError(
            f"{path}: cannot parse the table ({first}); every row needs as many comma-separated "
            "values as the header."
        ) from None
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path}: cannot read the file ({exc}).") from None

    frame.columns = [str(c).strip() for c in frame.columns]
    missing = [c for c in required if c not in frame.columns]
    if missing:
        raise InputFileError(
            f"{path}: missing column(s) {', '.join(missing)}; found {', '.join(frame.columns) or 'none'}."
        )
    if any_of and not any(c in frame.columns for c in any_of):
        raise InputFileError(
            f"{path}: needs at least one of the columns {', '.join(any_of)}; "
            f"found {', '.join(frame.columns) or 'none'}."
        )
    if len(frame) < min_rows:
        raise InputFileError(f"{path}: has {len(frame)} data row(s); at least {min_rows} are needed.")

    out: dict[str, np.ndarray] = {}
    for name in frame.columns:
        column = pd.to_numeric(frame[name], errors="coerce")
        bad = column.isna() & frame[name].notna()
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise InputFileError(
                f"{path}: column '{name}' has a non-numeric value {frame[name].iloc[row]!r} "
                f"in data row {row + 1}."
            )
        values = column.to_numpy(dtype=float)
        if name not in allow_nan:
            nan_rows = np.flatnonzero(~np.isfinite(values))
            if nan_rows.size:
                raise InputFileError(
                    f"{path}: column '{name}' has {nan_rows.size} missing or non-finite value(s), "
                    f"first in data row {nan_rows[0] + 1}; fill or remove those rows."
                )
        out[name] = values
    return out


def check_time_vector(t: np.ndarray, *, source: str = "t_s") -> float:
    """Check a measured time (or position) column: strictly increasing and uniformly sampled
    within 1 % of the median step (``wmds._validate.MEASURED_STEP_RTOL``); return the median step.

    Raises
    ------
    InputFileError
        If time does not increase, or the sampling varies by more than 1 % of the median step.
    """
    arr, _ = time_vector(t, name=source, rtol=MEASURED_STEP_RTOL, error=InputFileError)
    return float(np.median(np.diff(arr)))


def json_default(obj):
    """``json.dumps(default=...)`` hook: numpy scalars and arrays as plain Python values."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")
