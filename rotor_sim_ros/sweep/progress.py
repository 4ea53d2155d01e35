"""The progress line of a sweep: runs done of the total, simulated seconds per wall second, ETA."""

from __future__ import annotations

import time
from typing import TextIO

from ..tools.progress import StatusLine, format_seconds


class SweepProgress(StatusLine):
    """The progress of a sweep as runs finish (a :class:`~..tools.progress.StatusLine`).

    ``total`` runs are planned, ``before`` of them were done by an earlier sweep (resumed);
    the line is drawn when ``enabled``, by default only on a terminal, at most every
    ``min_interval`` s.
    """

    def __init__(self, total: int, before: int, enabled: bool | None = None,
                 stream: TextIO | None = None, min_interval: float = 0.5):
        super().__init__(enabled, stream, min_interval)
        self.total, self.before = total, before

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
