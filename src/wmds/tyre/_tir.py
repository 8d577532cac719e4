"""Reader of TYDEX-style tyre property files (``.tir``).

A ``.tir`` file is a list of ``[SECTION]`` headers and ``KEY = value`` lines; ``$`` and ``!``
start a comment (outside quotes), string values are quoted with ``'`` or ``"``. Tables such as
``[SHAPE]`` (rows of numbers, a ``{...}`` header) are skipped. Keys are case-insensitive and
returned upper case. Numbers may use a Fortran ``D`` exponent (``1.0D-3``).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from wmds._errors import InputFileError
from wmds.tyre._kernels import PARAMETER_DEFAULTS, PARAMETER_NAMES

# FITTYP numbering as in MFeval: 6 and 21 are MF 5.2, 61 MF 6.1, 62 MF 6.2.
MF52_FITTYPS = (6, 21)
_MF6_FITTYPS = (61, 62)

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")
_SECTION = re.compile(r"^\[\s*([A-Za-z0-9_ ]+?)\s*\]$")


def _strip_comment(line: str) -> str:
    """Remove a ``$`` or ``!`` comment that is not inside a quoted string."""
    quote = ""
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = ""
        elif ch in "'\"":
            quote = ch
        elif ch in "$!":
            return line[:i]
    return line


def _parse_value(raw: str) -> float | str:
    text = raw.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"":
        return text[1:-1]
    if _NUMBER.match(text):
        return float(text.replace("D", "e").replace("d", "e"))
    return text


def parse_tir_text(text: str, source: str = "<string>") -> tuple[dict[str, float | str], dict[str, int]]:
    """Parse the text of a ``.tir`` file into values and the line number of each key.

    Returns ``(values, lines)``: ``values`` maps upper-case keys to a float (numbers) or a str
    (quoted strings and anything that is not a number); ``lines`` the 1-based line of each key.
    Raises :class:`~wmds.InputFileError` for a line that is neither a section header, a
    ``KEY = value`` pair, a comment nor a table row.
    """
    values: dict[str, float | str] = {}
    lines: dict[str, int] = {}
    for number, full in enumerate(text.splitlines(), start=1):
        line = _strip_comment(full).strip()
        if not line:
            continue
        if line.startswith("["):
            if not _SECTION.match(line):
                raise InputFileError(f"{source}, line {number}: malformed section header {full.strip()!r}")
            continue
        if "=" not in line:
            # table rows ({header} and numbers, e.g. in [SHAPE]) carry no MF coefficients
            if line.startswith("{") or all(_NUMBER.match(tok) for tok in line.split()):
                continue
            raise InputFileError(
                f"{source}, line {number}: expected 'KEY = value', got {full.strip()!r}"
            )
        key, _, raw = line.partition("=")
        key = key.strip().upper()
        if not key or not re.match(r"^[A-Z_][A-Z0-9_]*$", key):
            raise InputFileError(f"{source}, line {number}: invalid key {key!r}")
        values[key] = _parse_value(raw)
        lines[key] = number
    return values, lines


def fittyp_of(values: dict[str, float | str], lines: dict[str, int], source: str) -> int:
    """The ``FITTYP`` of a parsed file; raise for a missing, non-numeric or unsupported one."""
    if "FITTYP" not in values:
        raise InputFileError(f"{source}: no FITTYP in [MODEL]; an MF 5.2 file has FITTYP = 6")
    raw = values["FITTYP"]
    if not isinstance(raw, float) or raw != int(raw):
        raise InputFileError(f"{source}, line {lines['FITTYP']}: FITTYP must be an integer, got {raw!r}")
    fittyp = int(raw)
    if fittyp in _MF6_FITTYPS:
        raise InputFileError(
            f"{source}: FITTYP = {fittyp} is MF 6.1/6.2, which wmds does not support yet; "
            "use an MF 5.2 file (FITTYP = 6 or 21)"
        )
    if fittyp not in MF52_FITTYPS:
        raise InputFileError(
            f"{source}: unknown FITTYP = {fittyp}; supported: MF 5.2 (FITTYP = 6 or 21 in MFeval's "
            "numbering)"
        )
    return fittyp


def read_tir(path: str | os.PathLike) -> dict[str, float | str]:
    """Read an MF 5.2 tyre property file (``.tir``) into a dictionary.

    Parameters
    ----------
    path : path-like
        The ``.tir`` file.

    Returns
    -------
    dict
        Upper-case keys; numbers as float, strings (``TYRESIDE = 'LEFT'``) as str.

    Raises
    ------
    wmds.InputFileError
        The file is missing or unreadable, a line is malformed, ``FITTYP`` is not MF 5.2
        (6 or 21; MF 6.1/6.2 are not supported yet), a required MF 5.2 coefficient is missing
        or a coefficient is not a number. The message names the file, the key and the line.
    """
    p = Path(path)
    source = str(p)
    try:
        text = p.read_text(encoding="utf-8", errors="replace")
    except FileNotFoundError:
        raise InputFileError(f"{source}: tyre property file not found") from None
    except OSError as exc:
        raise InputFileError(f"{source}: cannot read tyre property file ({exc.strerror or exc})") from None
    values, lines = parse_tir_text(text, source)
    fittyp_of(values, lines, source)
    required = [k for k in PARAMETER_NAMES if k not in PARAMETER_DEFAULTS]
    missing = [k for k in required if k not in values]
    if missing:
        raise InputFileError(
            f"{source}: required MF 5.2 coefficient(s) missing: {', '.join(missing)}"
        )
    for key in PARAMETER_NAMES:
        if key in values and not isinstance(values[key], float):
            raise InputFileError(
                f"{source}, line {lines[key]}: {key} must be a number, got {values[key]!r}"
            )
    return values
