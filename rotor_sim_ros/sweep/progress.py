"""The progress line of a sweep: runs done of the total, simulated seconds per wall second, ETA."""

from __future__ import annotations

import sys
import time
from typing import TextIO

from ..tools.progress import format_seconds


class SweepProgress:
    """Rewrite one status line on ``stream`` (stderr by default) as runs finish.

    ``total`` runs are planned, ``before`` of them were done by an earlier sweep (resumed);
    the line is drawn when ``enabled``, by default only on a terminal, at most every
    ``min_interval`` s.
    """

    def __init__(self, total: int, before: int, enabled: bool | None = None,
                 stream: TextIO | None = None, min_interval: float = 0.5):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else bool(enabled)
        self.total, self.before = total, before
        self.min_interval = min_interval
        self.start = time.monotonic()
        self._last_draw = -float("inf")
        self._width = 0

    def line(self, counts: dict[str, int], sim_seconds: float, now: float | None = None) -> str:
        """Return the status text for this session's outcome ``counts`` and sim seconds."""
        now = time.monotonic() if now is None else now
        wall = max(now - self.start, 1e-9)
        done = sum(counts.values())
        remaining = self.total - self.before - done
        eta = remaining * wall / done if done else float("inf")
        before = f", {self.before} done before" if self.before else ""
        return (f"runs {self.before + done}/{self.total} ({counts.get('contact', 0)} contact, "
                f"{counts.get('failed', 0)} failed{before})  {sim_seconds / wall:.3g} sim s "
                f"per wall s  elapsed {format_seconds(wall)}  ETA "
                f"{format_seconds(max(eta, 0.0))}")

    def update(self, counts: dict[str, int], sim_seconds: float, force: bool = False) -> None:
        """Redraw the line (at most every ``min_interval`` s unless ``force``)."""
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last_draw < self.min_interval:
            return
        self._last_draw = now
        text = self.line(counts, sim_seconds, now)
        self.stream.write("\r" + text + " " * max(self._width - len(text), 0))
        self._width = len(text)
        self.stream.flush()

    def finish(self, counts: dict[str, int], sim_seconds: float) -> None:
        """Draw the final state and end the line."""
        if not self.enabled:
            return
        self.update(counts, sim_seconds, force=True)
        self.stream.write("\n")
        self.stream.flush()
