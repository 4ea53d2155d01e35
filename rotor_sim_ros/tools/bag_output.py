"""What ``rotor-sim simulate`` and ``record`` share: the bag's ``--out`` path and topics.

:func:`check_out` checks the path before anything runs, :func:`record_topics` lists the topics
of the live simulator, and :class:`Interrupt` lets either run loop close its bag properly on
SIGINT or SIGTERM.
"""

from __future__ import annotations

import signal
from collections.abc import Sequence
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray, String

from ..core import run_config
from ..messages.ground_truth import SCHEDULE_TOPIC, TRUTH_TOPIC
from ..messages.streams import GROUP_TOPICS
from .common import UsageError

DATA_QOS_DEPTH = run_config.default("qos_depth")
"""History depth of the live node's data publishers (its ``qos_depth`` default)."""
CLOCK_QOS_DEPTH = 1
DIAGNOSTICS_QOS_DEPTH = 10


def check_out(out: Path, force: bool) -> Path:
    """Validate the ``--out`` bag path (raises :class:`UsageError`)."""
    if out.suffix != ".mcap":
        raise UsageError(f"--out {out}: the file name must end in .mcap")
    if out.is_dir():
        raise UsageError(f"--out {out} is a directory; give a file name ending in .mcap")
    if not out.parent.is_dir():
        existing = next((p for p in out.parents if p.exists()), None)
        if existing is not None and not existing.is_dir():
            raise UsageError(f"--out {out}: {existing} is a file, not a directory")
        raise UsageError(f"--out {out}: directory {out.parent} does not exist")
    if out.exists() and not force:
        raise UsageError(f"--out {out} exists; refusing to overwrite it (use --force)")
    return out


def record_topics(namespace: str = "", data_topics: Sequence[str] | None = None
                  ) -> list[tuple[str, type, bool, int]]:
    """Return the simulator's topics as ``(name, type, latched, depth)``.

    ``data_topics``: the waveform topics (default: every output group's); they, their
    ``/info``, ``ground_truth`` and the latched ``ground_truth/schedule`` are under
    ``namespace``; ``/clock`` and ``/diagnostics`` are absolute.
    """
    ns = "/" + namespace.strip("/") if namespace.strip("/") else ""
    data = list(GROUP_TOPICS.values()) if data_topics is None else list(data_topics)
    topics = [(f"{ns}/{t}/info", String, True, 1) for t in data]
    topics.append((f"{ns}/{SCHEDULE_TOPIC}", String, True, 1))
    topics += [(f"{ns}/{t}", Float64MultiArray, False, DATA_QOS_DEPTH) for t in data]
    topics.append((f"{ns}/{TRUTH_TOPIC}", String, False, DATA_QOS_DEPTH))
    topics += [("/clock", Clock, False, CLOCK_QOS_DEPTH),
               ("/diagnostics", DiagnosticArray, False, DIAGNOSTICS_QOS_DEPTH)]
    return topics


class Interrupt:
    """SIGINT and SIGTERM handler for the run loops (``simulate``, ``record``).

    The first signal asks the loop to stop after the chunk in progress, so the bag is closed
    with every complete chunk and its result record; later signals only repeat the request
    (a compiled kernel cannot be interrupted anyway).  ``signum`` is the first signal received,
    ``count`` the number of signals (``rotor-sim sweep`` abandons its runs at the second).
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.signum: int | None = None
        self.count = 0
        self._previous: dict[int, object] = {}

    @property
    def requested(self) -> bool:
        """Whether a stop was asked for."""
        return self.signum is not None

    def __enter__(self) -> Interrupt:
        try:
            for sig in self.SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handle)
        except ValueError:  # not the main thread: leave the handlers alone
            self._previous = {}
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, previous in self._previous.items():
            signal.signal(sig, previous)

    def _handle(self, signum: int, frame: object) -> None:
        self.count += 1
        if self.signum is None:
            self.signum = signum
