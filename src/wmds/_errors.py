"""User-facing errors.

Every error a user can cause (a bad design, file or argument) raises a subclass of
:class:`WmdsError` whose message says what is wrong and how to fix it. The CLI prints the
message without a traceback and exits non-zero.
"""

from __future__ import annotations


class WmdsError(Exception):
    """Base class of all user-facing wmds errors."""


class DesignError(WmdsError, ValueError):
    """A simulator design (preset or user TOML file) is invalid."""


class InputFileError(WmdsError, ValueError):
    """An input file cannot be read or does not hold what is needed."""


class ParameterError(WmdsError, ValueError):
    """A function or command argument is out of its allowed range."""
