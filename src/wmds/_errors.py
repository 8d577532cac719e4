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


class ChannelError(ParameterError, KeyError):
    """A named signal or state field that does not exist (also a ``KeyError``, so mapping-style
    code can catch it as such)."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""
