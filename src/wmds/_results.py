"""Typed results: frozen dataclasses that studies return, with ``to_dict()`` for ``--json``.

A study's result is a frozen dataclass whose field names are the JSON keys (with their unit
suffixes, ``_m``, ``_s``, ``_m3`` ...). :meth:`Result.to_dict` turns it, recursively, into plain
JSON-ready Python: nested results become dicts, tuples become lists, numpy scalars become
floats, ints or bools, non-finite floats become ``None`` (JSON has no NaN). Fields declared with
``field(metadata={"json": False})`` (arrays, figures' inputs, whole signal records) are left out
of the dict but stay on the object for the caller. :func:`json_field` covers the few other
cases: a JSON key that cannot be the field's name (``pass``, a Python keyword), a field left out
while it is None (an optional part of the output), and a field whose mapping is merged into
the parent (a dict owned by another package, e.g. the powertrain's energy summary).

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Point(Result):
...     x_m: float
...     y_m: float
>>> Point(1.0, float("nan")).to_dict()
{'x_m': 1.0, 'y_m': None}
>>> @dataclass(frozen=True)
... class Verdict(Result):
...     passed: bool = json_field(key="pass")
...     note: str | None = json_field(omit_if_none=True, default=None)
>>> Verdict(True).to_dict()
{'pass': True}
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def to_jsonable(value: Any) -> Any:
    """Plain JSON-ready Python for ``value`` (results, mappings, sequences, numpy scalars)."""
    if isinstance(value, Result):
        return value.to_dict()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        to_dict = getattr(value, "to_dict", None)
        if callable(to_dict):  # a dataclass with its own JSON form (e.g. surface.DepthGaugeRelation)
            return to_jsonable(to_dict())
        return _fields_to_dict(value)
    if callable(getattr(value, "model_dump", None)):  # pydantic models (design parts)
        return to_jsonable(value.model_dump())
    if isinstance(value, Mapping):
        return {str(k) if not isinstance(k, str) else k: to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return v if math.isfinite(v) else None
    return value


@dataclasses.dataclass(frozen=True)
class Result:
    """Base of typed results: ``to_dict()`` gives the JSON-ready content (see module doc)."""

    def to_dict(self) -> dict[str, Any]:
        """The result as plain JSON-ready Python, keys as the field names (see :func:`json_field`)."""
        return _fields_to_dict(self)


def _fields_to_dict(obj: Any) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        meta = f.metadata
        if not meta.get("json", True):
            continue
        value = getattr(obj, f.name)
        if value is None and meta.get("omit_if_none", False):
            continue
        if meta.get("flatten", False):
            out.update(to_jsonable(value))
        else:
            out[meta.get("json_key", f.name)] = to_jsonable(value)
    return out


def not_json(**kwargs: Any) -> Any:
    """A dataclass field kept on the object but left out of :meth:`Result.to_dict`."""
    metadata = dict(kwargs.pop("metadata", {}) or {})
    metadata["json"] = False
    return dataclasses.field(metadata=metadata, **kwargs)


def json_field(*, key: str | None = None, omit_if_none: bool = False, flatten: bool = False,
               **kwargs: Any) -> Any:
    """A dataclass field with a special place in :meth:`Result.to_dict`.

    Parameters
    ----------
    key : str, optional
        The JSON key, where it cannot be the field's name (``"pass"``).
    omit_if_none : bool
        Leave the key out while the value is None (an optional part of the output).
    flatten : bool
        The value (a mapping, or a result) is merged into the parent dict at this place.
    **kwargs
        Passed to :func:`dataclasses.field` (``default``, ``repr`` ...).
    """
    metadata = dict(kwargs.pop("metadata", {}) or {})
    if key is not None:
        metadata["json_key"] = key
    metadata["omit_if_none"] = omit_if_none
    metadata["flatten"] = flatten
    return dataclasses.field(metadata=metadata, **kwargs)
