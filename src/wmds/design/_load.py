"""Reading designs: presets shipped as TOML package data and users' TOML files."""

from __future__ import annotations

import os
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from wmds._errors import DesignError
from wmds.design._schema import Design

_PRESET_PACKAGE = "wmds.design"
_PRESET_FOLDER = "presets"


def preset_names() -> list[str]:
    """Names of the shipped presets, sorted (e.g. ``['full-scale', 'morpheus', ...]``)."""
    folder = resources.files(_PRESET_PACKAGE) / _PRESET_FOLDER
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """The TOML text of a preset, with its source tags as comments.

    Raises
    ------
    DesignError
        If there is no such preset.
    """
    if name not in preset_names():
        raise DesignError(
            f"no preset named '{name}'; available: {', '.join(preset_names())} "
            "(or pass the path of a .toml design file)"
        )
    return (resources.files(_PRESET_PACKAGE) / _PRESET_FOLDER / f"{name}.toml").read_text("utf-8")


def _merge(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _describe_errors(exc: ValidationError, data: dict[str, Any]) -> list[str]:
    lines = []
    for err in exc.errors(include_url=False):
        loc = ".".join(str(p) for p in err["loc"])
        msg = err["msg"]
        kind = err["type"]
        if kind == "missing":
            lines.append(f"{loc}: missing; add it (see `wmds design show morpheus` for the layout)")
            continue
        if kind == "extra_forbidden":
            lines.append(f"{loc}: unknown field (check its spelling against `wmds design show morpheus`)")
            continue
        msg = msg.replace("Input should be", "must be").replace("Value error, ", "")
        if "input" in err and not isinstance(err["input"], dict) and err["loc"]:
            lines.append(f"{loc} = {err['input']!r}: {msg}")
        else:
            lines.append(f"{loc or 'design'}: {msg}")
    return lines


def design_from_dict(data: dict[str, Any], *, source: str = "design") -> Design:
    """Validate a design given as nested dictionaries (the TOML layout).

    A top-level key ``extends = "<preset>"`` starts from that preset and overrides only the
    values given.

    Raises
    ------
    DesignError
        Listing every problem as ``field = value: what is allowed``.
    """
    data = dict(data)
    base_name = data.pop("extends", None)
    if base_name is not None:
        if not isinstance(base_name, str):
            raise DesignError(f"{source}: extends must be a preset name such as 'morpheus'")
        base = tomllib.loads(preset_text(base_name))
        data = _merge(base, data)
    try:
        return Design.model_validate(data)
    except ValidationError as exc:
        problems = _describe_errors(exc, data)
        raise DesignError(
            f"{source}: {len(problems)} problem(s): " + "; ".join(problems)
        ) from None


def load_design(name_or_path: str | os.PathLike) -> Design:
    """Load a preset by name or a user's design from a TOML file.

    Parameters
    ----------
    name_or_path : str or path-like
        A preset name (``wmds design list``) or the path of a ``.toml`` file.

    Raises
    ------
    DesignError
        Unknown preset, unreadable or malformed TOML, or values outside their ranges.
    """
    text = str(name_or_path)
    if text in preset_names():
        return design_from_dict(tomllib.loads(preset_text(text)), source=f"preset {text}")
    path = Path(name_or_path)
    if not path.exists():
        raise DesignError(
            f"'{text}' is neither a preset ({', '.join(preset_names())}) nor an existing file"
        )
    try:
        data = tomllib.loads(path.read_text("utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise DesignError(f"{path}: not valid TOML ({exc})") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DesignError(f"{path}: cannot read the file ({exc})") from None
    return design_from_dict(data, source=str(path))


def design_to_toml(design: Design) -> str:
    """Write a design as TOML (without source comments); round-trips through load_design."""
    return tomli_w.dumps(design.model_dump(mode="json", exclude_none=True))
