"""What every module of the ``wmds`` command shares: the consoles, the ``--json`` option and the
JSON printer. Imported by ``cli.py`` and the ``_cli_*`` command groups, never the other way round,
so the groups register on the app without an import cycle."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console

from wmds._errors import ParameterError
from wmds._io import json_default

out = Console(soft_wrap=True)
"""Standard output (human-readable text)."""
err = Console(stderr=True)
"""Standard error (progress, errors)."""

JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object instead of text.")]
TyreOpt = Annotated[str, typer.Option(
    "--tire", "--tyre", help="Tyre: design (the design's own) | solid | solid-worn | pneumatic (rigid ring; the "
                             "shipped 205/60R15 unless the design names a file) | linear (the design's tyre "
                             "linearised) | PATH of an MF-Swift .tir.")]
"""The ``--json`` option of every command."""
ResampleOpt = Annotated[bool, typer.Option(
    "--resample-irregular", help="Accept a scenario file with irregular time steps (CAN, phone logs): "
                                 "interpolate it linearly onto a uniform grid at its median step "
                                 "(default: refuse it).")]
"""``--resample-irregular`` of every command that reads a drive file."""
MaxGapOpt = Annotated[float, typer.Option(
    "--max-gap-s", help="With --resample-irregular: longest time step bridged, s (a longer one is "
                        "refused).")]
"""``--max-gap-s`` of every command that reads a drive file."""


def print_json(data: Any) -> None:
    """Print one JSON object (a typed result's ``to_dict()``, or plain data) on standard output."""
    if hasattr(data, "to_dict"):
        data = data.to_dict()
    sys.stdout.write(json.dumps(data, indent=2, allow_nan=False, default=json_default) + "\n")


def parse_floats(text: str, option: str) -> list[float]:
    """Comma-separated finite numbers of option ``option`` (ParameterError otherwise)."""
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ParameterError(f"{option} {text!r}: give comma-separated numbers, e.g. 0,0.1,0.5") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise ParameterError(f"{option} {text!r}: give at least one finite number")
    return values


def check_out_dir(path: Path, option: str = "--out") -> Path:
    """Create the output folder ``path`` (and its parents) and check it can be written, before any
    work is done; a one-line :class:`ParameterError` otherwise."""
    import tempfile

    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ParameterError(f"{option} {path}: is a file, not a folder; give a folder (it is created if needed)")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path):
            pass
    except OSError as exc:
        raise ParameterError(f"{option} {path}: cannot write there ({exc.strerror or exc}); "
                             "choose a writable folder") from None
    return path


def check_out_file(path: Path, suffixes: tuple[str, ...] | None = None, option: str = "--out") -> Path:
    """Check before any work that the output file ``path`` can be written: not a folder, one of
    ``suffixes`` (lower case, with the dot) if given, its folder created and writable."""
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"{option} {path}: is a folder; give a file name"
                             + (f" ending in {' or '.join(suffixes)}" if suffixes else ""))
    if suffixes is not None and path.suffix.lower() not in suffixes:
        raise ParameterError(f"{option} {path}: give a file ending in {' or '.join(suffixes)}")
    check_out_dir(path.parent if str(path.parent) else Path("."), option=f"{option} {path}: its folder")
    return path
