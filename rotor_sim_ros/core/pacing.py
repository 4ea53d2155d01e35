"""Wall-clock pacing of a run's chunks and the achieved real-time factor.

ROS-free; the simulator node and ``rotor-sim simulate`` pace and measure their chunks with it
(the offline run with target 0: as fast as possible).
"""

from __future__ import annotations

import math
import time
from collections import deque

RTF_WINDOW = 40  # chunks over which the achieved real-time factor is measured
MAX_LAG = 0.5  # s of wall time the pacing may catch up after slow chunks (in bursts)
RTF_WARN, RTF_OK = 0.95, 0.98  # WARN below 95 % of the target factor, OK again from 98 %
PHASES = ("integrate", "resample", "pack", "publish")
"""Where a chunk's wall time goes: integration, anti-alias resampling, message packing, and
publishing (or writing to the bag)."""


def fmt_measure(value: float | None, spec: str) -> str:
    """Format a measurement for a status value (``n/a`` when unknown)."""
    return "n/a" if value is None or math.isnan(value) else format(value, spec)


class Pacer:
    """Wall-clock pacing of the chunks and the achieved real-time factor.

    A chunk may start when the wall clock has caught up with the sim time already computed,
    scaled by the target factor (0: at once). After slow chunks the following ones start at
    once until the schedule is met again; falling more than ``MAX_LAG`` s (or one chunk) behind
    moves the reference to now instead of catching up further.
    """

    def __init__(self, target: float, chunk_duration: float):
        self.target = target
        self.chunk_duration = chunk_duration
        self.history: deque[tuple[float, float]] = deque(maxlen=RTF_WINDOW + 1)
        self.compute: deque[float] = deque(maxlen=RTF_WINDOW)
        self.phases: deque[dict[str, float]] = deque(maxlen=RTF_WINDOW)
        self.behind = False
        self.restart(time.monotonic(), 0.0)

    def restart(self, now: float, sim_t: float) -> None:
        """Take a new reference (start, resume, reset, target change) and forget the history."""
        self.anchor = (now, sim_t)
        self.sim_t = sim_t
        self.history.clear()
        self.history.append((now, sim_t))
        self.behind = False

    def set_target(self, target: float, now: float) -> None:
        """Change the target factor from now on."""
        self.target = target
        self.restart(now, self.sim_t)

    def delay(self, now: float) -> float:
        """Seconds to wait before the next chunk may start (<= 0: start now)."""
        if self.target <= 0:
            return 0.0
        return self.anchor[0] + (self.sim_t - self.anchor[1]) / self.target - now

    def record(self, now: float, sim_t: float, compute_time: float,
               phases: dict[str, float] | None = None) -> None:
        """Note a published chunk: it ends at ``sim_t`` and took ``compute_time`` s.

        ``phases``: where the chunk's time went, s (:data:`PHASES`).
        """
        self.sim_t = sim_t
        self.history.append((now, sim_t))
        self.compute.append(compute_time)
        if phases:
            self.phases.append(phases)
        if self.target > 0 and -self.delay(now) > max(MAX_LAG, self.chunk_duration / self.target):
            self.anchor = (now, sim_t)
        achieved = self.achieved()
        if self.target > 0 and achieved is not None and self.intervals >= 5:
            limit = RTF_OK if self.behind else RTF_WARN
            self.behind = achieved < limit * self.target
        else:
            self.behind = False

    @property
    def intervals(self) -> int:
        """Number of chunk intervals in the measurement window."""
        return len(self.history) - 1

    def achieved(self) -> float | None:
        """Sim time over wall time across the window (``None`` before two chunks)."""
        (w0, s0), (w1, s1) = self.history[0], self.history[-1]
        if self.intervals < 1 or w1 <= w0:
            return None
        return (s1 - s0) / (w1 - w0)

    def mean_phases(self) -> dict[str, float]:
        """Mean time of each phase (:data:`PHASES`) over the window, s (NaN before a chunk)."""
        n = len(self.phases)
        return {p: sum(x.get(p, 0.0) for x in self.phases) / n if n else math.nan
                for p in PHASES}

    def phase_text(self) -> str:
        """Where a chunk's time goes, e.g. ``0.061 s: integrate 0.020 s, … publish 0.033 s``."""
        mean = self.mean_phases()
        total = sum(mean.values())
        slowest = max(mean, key=mean.get) if self.phases else "n/a"
        return (f"{fmt_measure(total, '.3f')} s: " + ", ".join(
            f"{p} {fmt_measure(v, '.3f')} s" for p, v in mean.items())
            + f"; the slowest phase is {slowest}")

    def mean_compute_time(self) -> float:
        """Mean compute time of the chunks in the window, s (NaN before the first)."""
        return sum(self.compute) / len(self.compute) if self.compute else math.nan

    def capacity(self) -> float:
        """Real-time factor the chunk loop allows: chunk duration / (compute + publish time)."""
        mean = self.mean_compute_time()
        if self.phases:
            mean += self.mean_phases()["publish"]
        return self.chunk_duration / mean if mean > 0 else math.nan
