"""Progress of long runs, written once: a rich bar in a terminal, plain log lines otherwise.

A study that runs for minutes must say what it does where the user looks, also when its output
goes to a file or a CI log: there a live bar prints nothing, so :class:`StudyProgress` writes one
line per new step (and at most every ``interval_s`` while a step lasts) instead.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn


class StudyProgress:
    """``with StudyProgress("scaling study") as p: p.update("s = 0.5", 0.1)``.

    Parameters
    ----------
    title : str
        What runs (the first line, and the bar's label until the first update).
    enabled : bool
        False: show nothing (e.g. with ``--json``).
    stream : text stream, optional
        Where to write (default standard error).
    interval_s : float, s
        Without a terminal, the longest time between two log lines of the same step.
    """

    def __init__(self, title: str, *, enabled: bool = True, stream: TextIO | None = None, interval_s: float = 30.0):
        self.title = title
        self.enabled = enabled
        self.stream = stream
        self.interval_s = interval_s
        self._bar: Progress | None = None
        self._task = None
        self._t0 = 0.0
        self._last = ("", -1.0)

    def __enter__(self) -> StudyProgress:
        self._t0 = time.perf_counter()
        if not self.enabled:
            return self
        console = Console(file=self.stream or sys.stderr)
        if console.is_terminal:
            self._bar = Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(), console=console,
                                 transient=True)
            self._bar.__enter__()
            self._task = self._bar.add_task(self.title, total=1.0)
        else:
            self._line(self.title, None)
        return self

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.__exit__(*exc)
        elif self.enabled and exc[0] is None:
            self._line(f"{self.title}: done", 1.0)

    def update(self, description: str, fraction: float | None = None) -> None:
        """Show step ``description`` with ``fraction`` (0 ... 1) of the whole done (None: unknown)."""
        if not self.enabled:
            return
        if self._bar is not None:
            kw = {} if fraction is None else {"completed": min(max(float(fraction), 0.0), 1.0)}
            self._bar.update(self._task, description=description, **kw)
            return
        now = time.perf_counter()
        if description != self._last[0] or now - self._last[1] >= self.interval_s:
            self._line(description, fraction)

    def _line(self, description: str, fraction: float | None) -> None:
        now = time.perf_counter()
        self._last = (description, now)
        pct = "     " if fraction is None else f"{100.0 * min(max(fraction, 0.0), 1.0):3.0f} %"
        stream = self.stream or sys.stderr
        stream.write(f"[{now - self._t0:7.1f} s {pct}] {description}\n")
        stream.flush()
