"""Diagnostics and clock messages of the simulator, shared by the node and offline writers.

Pure builders: no node and no ``rclpy.init`` are needed. The simulator publishes one
``diagnostic_msgs/DiagnosticStatus`` named ``simulator: <model>`` (keys in
``docs/topics.md``) and ``rosgraph_msgs/Clock`` with the sim time of the last published
sample.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rosgraph_msgs.msg import Clock

OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR
STALE = DiagnosticStatus.STALE
LEVEL_NAMES = {OK: "OK", WARN: "WARN", ERROR: "ERROR", STALE: "STALE"}
"""Level byte → name."""

STATUS_PREFIX = "simulator: "
"""Start of the name of the simulator's status (followed by the model name)."""

_NS_PER_S = 1_000_000_000


def time_message(t: float) -> Time:
    """Return ``builtin_interfaces/Time`` for ``t`` seconds, rounded to the nearest nanosecond.

    The split is exact: ``sec = floor(t)``, ``nanosec`` in ``[0, 1e9)`` (a fraction that
    rounds up to a whole second carries into ``sec``); negative times keep ``nanosec >= 0``.

    Parameters
    ----------
    t : float
        Time, s (finite, within the ``int32`` range of ``sec``).

    Returns
    -------
    builtin_interfaces.msg.Time
        The stamp.

    """
    if not math.isfinite(t):
        raise ValueError(f"time {t} s is not finite")
    sec = math.floor(t)
    nanosec = round((t - sec) * _NS_PER_S)  # t - floor(t) is exact for |t| < 2**52
    if nanosec >= _NS_PER_S:
        sec, nanosec = sec + 1, nanosec - _NS_PER_S
    if not -(2**31) <= sec < 2**31:
        raise ValueError(f"time {t} s is outside the int32 seconds of builtin_interfaces/Time")
    return Time(sec=int(sec), nanosec=int(nanosec))


def stamp_seconds(stamp: Time) -> float:
    """Return the time of a ``builtin_interfaces/Time`` in seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def clock_message(t: float) -> Clock:
    """Return the ``rosgraph_msgs/Clock`` for sim time ``t`` (s); see :func:`time_message`."""
    return Clock(clock=time_message(t))


def simulator_status(model_name: str, level: bytes, message: str,
                     values: Mapping[str, object], hardware_id: str = "") -> DiagnosticStatus:
    """Build the simulator's status ``simulator: <model_name>``.

    Parameters
    ----------
    model_name : str
        Name of the simulated model.
    level : bytes
        ``OK``, ``WARN``, ``ERROR`` or ``STALE`` (``DiagnosticStatus`` constants).
    message : str
        One-line summary.
    values : mapping
        Key → value; values are converted with ``str`` (floats: ``repr``-exact via ``str``).
    hardware_id : str
        The publisher's identity (the node's fully qualified name).

    Returns
    -------
    diagnostic_msgs.msg.DiagnosticStatus
        The status.

    """
    return status(STATUS_PREFIX + model_name, level, message, values, hardware_id)


def run_status(model_name: str, status, hardware_id: str = "") -> DiagnosticStatus:
    """Return the simulator status message of a run's :class:`~..core.run.RunStatus`."""
    return simulator_status(model_name, bytes([status.level]), status.message, status.values,
                            hardware_id)


def status(name: str, level: bytes, message: str, values: Mapping[str, object],
           hardware_id: str = "") -> DiagnosticStatus:
    """Build a ``DiagnosticStatus``; values are converted with ``str``.

    Raises ``ValueError`` for a level that is not ``OK``, ``WARN``, ``ERROR`` or ``STALE``.
    """
    if level not in LEVEL_NAMES:
        raise ValueError(f"level {level!r}: allowed {sorted(LEVEL_NAMES.values())}")
    return DiagnosticStatus(level=level, name=name, message=message, hardware_id=hardware_id,
                            values=[KeyValue(key=str(k), value=str(v)) for k, v in values.items()])


def diagnostic_array(stamp_sec: float, statuses: Iterable[DiagnosticStatus]) -> DiagnosticArray:
    """Return a ``DiagnosticArray`` of ``statuses`` stamped ``stamp_sec`` (s, node clock)."""
    array = DiagnosticArray(status=list(statuses))
    array.header.stamp = time_message(stamp_sec)
    return array


def status_values(status: DiagnosticStatus) -> dict[str, str]:
    """Return the key/value pairs of a status as a dict."""
    return {kv.key: kv.value for kv in status.values}


def find_simulator_status(array: DiagnosticArray,
                          hardware_id: str | None = None) -> DiagnosticStatus | None:
    """Return the first simulator status (``simulator: <model>``) of an array, or ``None``.

    ``hardware_id``: only the status of that simulator (its fully qualified node name, e.g.
    ``/machine_2/simulator`` in a fleet); ``None``: any simulator's.
    """
    for status in array.status:
        if status.name.startswith(STATUS_PREFIX) and hardware_id in (None, status.hardware_id):
            return status
    return None
