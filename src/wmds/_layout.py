"""Named layouts of the flat float64 arrays that numba kernels work on.

A :class:`Layout` is defined once per array (parameters, state, input row, output row) and is the
only way the kernel, the Python packer and the plain-Python reference address it: the layout is
a namedtuple of offsets, so ``par[P.mass_kg]`` in a kernel compiles to a constant index (numba
freezes global tuples), exactly as fast as a literal, and a field added or moved in the layout
moves everywhere at once. Fields are scalars or fixed-size blocks (``("wheel_x_m", 3)`` reserves
three slots; address them as ``par[P.wheel_x_m + i]``); a block can also repeat a sub-layout
(``("wheels", WHEEL, 3)``: three wheel records of ``WHEEL.size`` slots each, addressed as
``st[S.wheels + W.size * i + W.omega_radps]``, where ``W.size`` is a field of the sub-layout).

>>> BODY = layout("Body", "x_m", "v_mps", ("f_n", 2))
>>> BODY.x_m, BODY.v_mps, BODY.f_n, BODY.size
(0, 1, 2, 4)
>>> arr = BODY.pack(x_m=1.0, v_mps=2.0, f_n=[3.0, 4.0])
>>> BODY.read(arr, "f_n")
array([3., 4.])
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


class _LayoutMixin:
    """Methods of every layout (the namedtuple fields are the offsets)."""

    __slots__ = ()
    _sizes: dict[str, int]
    _sub: dict[str, Any]

    @property
    def names(self) -> tuple[str, ...]:
        """Field names in order (``size`` excluded)."""
        return tuple(n for n in self._fields if n != "size")

    def block(self, name: str) -> slice:
        """Slots of field ``name``."""
        i = getattr(self, name)
        return slice(i, i + self._sizes[name])

    def empty(self) -> NDArray[np.float64]:
        """A zero-filled array of this layout."""
        return np.zeros(self.size)

    def pack(self, values: Mapping[str, ArrayLike] | None = None, /, **kwargs: ArrayLike) -> NDArray[np.float64]:
        """Array with the given fields set (every field must be given exactly once).

        Raises
        ------
        KeyError
            Missing or unknown field names (a programming error, not a user error).
        """
        vals = {**(values or {}), **kwargs}
        missing = [n for n in self.names if n not in vals]
        unknown = [n for n in vals if n not in self.names]
        if missing or unknown:
            raise KeyError(f"{type(self).__name__}.pack: missing {missing}, unknown {unknown}")
        arr = self.empty()
        for n in self.names:
            arr[self.block(n)] = np.broadcast_to(np.asarray(vals[n], float), (self._sizes[n],))
        return arr

    def read(self, arr: NDArray[np.float64], name: str) -> float | NDArray[np.float64]:
        """Field ``name`` of ``arr``: a float for a scalar field, a copy of the block otherwise. A name
        of a repeated sub-layout (``"omega_radps"`` of ``("wheels", WHEEL, 3)``) gives one value per
        repetition."""
        if name in self._sizes:
            sl = self.block(name)
            return float(arr[sl.start]) if self._sizes[name] == 1 else np.array(arr[sl])
        for block, (sub, count) in self._sub.items():
            if name in sub.names:
                start = getattr(self, block)
                vals = [sub.read(arr[start + sub.size * k:start + sub.size * (k + 1)], name) for k in range(count)]
                return np.array(vals)
        raise KeyError(f"{type(self).__name__} has no field {name!r}; fields: {', '.join(self.all_names)}")

    @property
    def all_names(self) -> tuple[str, ...]:
        """Field names including those of repeated sub-layouts (not their block names)."""
        out = [n for n in self.names if n not in self._sub]
        for sub, _ in self._sub.values():
            out.extend(sub.all_names)
        return tuple(out)


def layout(name: str, *fields: str | tuple) -> Any:
    """Define a layout: field names in order; ``(name, n)`` for a block of n slots and
    ``(name, sub_layout, n)`` for n repetitions of a sub-layout. Returns the namedtuple of offsets
    (with ``size``, the number of slots, as its last field)."""
    names: list[str] = []
    offsets: list[int] = []
    sizes: dict[str, int] = {}
    sub: dict[str, Any] = {}
    pos = 0
    for f in fields:
        if isinstance(f, str):
            fname, n = f, 1
        elif len(f) == 2:
            fname, n = f
        else:
            fname, s, count = f
            n = s.size * count
            sub[fname] = (s, count)
        if fname in sizes or fname == "size" or not fname.isidentifier():
            raise ValueError(f"layout {name}: bad or repeated field {fname!r}")
        names.append(fname)
        offsets.append(pos)
        sizes[fname] = int(n)
        pos += int(n)
    base = namedtuple(name, [*names, "size"])
    cls = type(name, (_LayoutMixin, base), {"__slots__": (), "_sizes": sizes, "_sub": sub})
    return cls(*offsets, pos)
