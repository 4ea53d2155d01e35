"""A one-line progress display for long offline runs (sim time, real-time factor, ETA)."""

from __future__ import annotations

import sys
import time
from abc import ABC, abstractmethod
from typing import TextIO


def format_seconds(seconds: float) -> str:
    """Format a duration for people: ``42.0 s``, ``3 min 05 s``, ``1 h 02 min``."""
    if seconds != seconds or seconds == float("inf"):
        return "?"
    if seconds < 60:
        return f"{seconds:.1f} s"
    minutes, sec = divmod(int(round(seconds)), 60)
    if minutes < 60:
        return f"{minutes} min {sec:02d} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min"


class StatusLine(ABC):
    """One status line on ``stream`` (stderr by default), rewritten in place as work advances.

    Drawn when ``enabled`` (by default only on a terminal), at most every ``min_interval`` s
    of wall time unless forced; subclasses give :meth:`line` the text of their state.
    """

    def __init__(self, enabled: bool | None = None, stream: TextIO | None = None,
                 min_interval: float = 0.2):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else bool(enabled)
        self.min_interval = float(min_interval)
        self.start = time.monotonic()
        self._last_draw = -float("inf")
        self._width = 0

    @abstractmethod
    def line(self, *state: object, now: float | None = None) -> str:
        """Return the status text of ``state`` at wall time ``now``."""

    def update(self, *state: object, force: bool = False) -> None:
        """Redraw the line (at most every ``min_interval`` s unless ``force``)."""
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last_draw < self.min_interval:
            return
        self._last_draw = now
        text = self.line(*state, now=now)
        pad = " " * max(self._width - len(text), 0)
        self._width = len(text)
        self.stream.write("\r" + text + pad)
        self.stream.flush()

    def finish(self, *state: object) -> None:
        """Draw the final state and end the line."""
        if not self.enabled:
            return
        self.update(*state, force=True)
        self.stream.write("\n")
        self.stream.flush()


class Progress(StatusLine):
    """The progress of one run: sim time reached, real-time factor, ETA.

    Parameters
    ----------
    total : float
        Sim time the run will reach, s.
    enabled : bool, optional
        Show the line; default: only when the stream is a terminal.
    stream : file, optional
        Where to write (default ``sys.stderr``).
    min_interval : float
        Minimum wall time between redraws, s.

    """

    def __init__(self, total: float, enabled: bool | None = None, stream: TextIO | None = None,
                 min_interval: float = 0.2):
        super().__init__(enabled, stream, min_interval)
        self.total = float(total)

    def line(self, sim_time: float, now: float | None = None) -> str:
        """Return the status text for ``sim_time`` (s) reached at wall time ``now``."""
        now = time.monotonic() if now is None else now
        wall = max(now - self.start, 1e-9)
        rtf = sim_time / wall
        frac = min(sim_time / self.total, 1.0) if self.total > 0 else 1.0
        eta = (self.total - sim_time) / rtf if rtf > 0 else float("inf")
        return (f"sim t = {sim_time:.3f} / {self.total:.3f} s ({100 * frac:5.1f} %)  "
                f"real-time factor {rtf:.3g}  elapsed {format_seconds(wall)}  "
                f"ETA {format_seconds(max(eta, 0.0))}")
