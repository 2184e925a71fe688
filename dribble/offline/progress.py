"""The offline tools' progress line on stderr (sweeps, training, the results campaign).

One line: `LABEL: [#####    ] 3/8 tasks, 41 s elapsed, ~68 s left  last: scene1-001002 goal in 31.2 s`. On a
terminal it is redrawn in place (at most every 0.5 s); otherwise (logs, CI, a pipe) a new line every 10 s and at
the end, so a log stays short. Retries are announced on their own line.
"""

from __future__ import annotations

import sys
import time
from typing import Callable, TextIO


class Progress:
    """A progress line over `total` units of work (`unit`: "tasks", "targets", ...)."""

    def __init__(self, label: str, total: int, enabled: bool = True, stream: TextIO | None = None,
                 clock: Callable[[], float] = time.perf_counter, unit: str = "tasks"):
        self.label, self.total, self.unit = label, total, unit
        self.enabled = enabled and total > 0
        self.stream = stream if stream is not None else sys.stderr
        self.clock = clock
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval_s = 0.5 if self.tty else 10.0
        self.t0 = clock()
        self.done = self.failed = self.retried = 0
        self.last = ""
        self._last_draw = -1e9
        self._drawn_n = -1      # units counted in the last line drawn
        self._drawn = False

    def finished(self, what: str) -> None:
        """A unit finished; `what` names it (and may say how it ended)."""
        self.done += 1
        self.last = what
        self.draw()

    def failure(self, what: str) -> None:
        self.failed += 1
        self.last = f"{what} failed"
        self.draw()

    def retry(self, name: str, attempt: int, attempts: int, reason: str) -> None:
        self.retried += 1
        if self.enabled:
            self._newline()
            self.stream.write(f"{self.label}: {name} failed ({reason}); running it again "
                              f"(attempt {attempt} of {attempts})\n")
            self.stream.flush()

    def draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = self.clock()
        n = self.done + self.failed
        if n == self._drawn_n and not (self.tty and now - self._last_draw >= self.interval_s):
            return  # nothing new (on a terminal the clock still ticks)
        if not force and n < self.total and now - self._last_draw < self.interval_s:
            return
        if not self.tty and n == 0 and not force:
            return  # a log gets lines of progress, not of a start
        self._last_draw, self._drawn_n = now, n
        el = now - self.t0
        eta = f", ~{el / n * (self.total - n):.0f} s left" if 0 < n < self.total else ""
        bar = "#" * int(30 * n / self.total)
        failed = f", {self.failed} failed" if self.failed else ""
        last = f"  last: {self.last}" if self.last else ""
        line = f"{self.label}: [{bar:<30s}] {n}/{self.total} {self.unit}{failed}, {el:.0f} s elapsed{eta}{last}"
        if self.tty:
            self.stream.write("\r" + line + "\x1b[K")
            self._drawn = True
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def _newline(self) -> None:
        if self.tty and self._drawn:
            self.stream.write("\n")
            self._drawn = False

    def close(self) -> None:
        if self.enabled:
            self.draw(force=True)
            self._newline()
            self.stream.flush()
