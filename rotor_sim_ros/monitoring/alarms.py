"""Shaft-vibration alarm levels: the API 617 limit and OK / WARN / ERROR evaluation.

API 617 (axial and centrifugal compressors, mechanical running test) limits the unfiltered
peak-to-peak shaft vibration relative to each radial bearing to
``A = 25.4·sqrt(12000/N)`` µm, N the maximum continuous speed in rpm, and never more than
25.4 µm. Here it is evaluated at the running speed; below 12000 rpm (and when stopped) the cap
applies.

Levels: ``OK`` below the alarm limit, ``WARN`` from the alarm limit, ``ERROR`` from the danger
limit. An explicit limit of 0 means the default: the alarm limit defaults to the API 617 limit
at the running speed, the danger limit to :data:`DANGER_FACTOR` times the alarm limit in use.
The values match ``diagnostic_msgs/DiagnosticStatus`` levels. Values in metres pk-pk; µm only
in the human-readable text. Nothing here imports ROS.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

API617_MAX_M = 25.4e-6
API617_REF_RPM = 12000.0
DANGER_FACTOR = 1.5


def api617_limit(speed_rpm: float) -> float:
    """Return the API 617 pk-pk limit (m) at ``speed_rpm``: ``25.4 µm·min(1, sqrt(12000/N))``."""
    if speed_rpm <= API617_REF_RPM:
        return API617_MAX_M
    return API617_MAX_M * math.sqrt(API617_REF_RPM / speed_rpm)


class Level(enum.IntEnum):
    """Alarm level, numerically equal to the ``DiagnosticStatus`` level."""

    OK = 0
    WARN = 1
    ERROR = 2


@dataclass(frozen=True)
class AlarmLimits:
    """Configured limits in m pk-pk; 0 selects the default (see the module docstring)."""

    alarm: float = 0.0
    danger: float = 0.0

    def __post_init__(self) -> None:
        if not (self.alarm >= 0.0 and self.danger >= 0.0):
            raise ValueError(f"limits must be >= 0 m (0 = default), got {self.alarm}, "
                             f"{self.danger}")
        if self.alarm > 0.0 and self.danger > 0.0 and self.danger <= self.alarm:
            raise ValueError(f"danger_limit {self.danger} m must exceed alarm_limit "
                             f"{self.alarm} m")

    def resolve(self, speed_rpm: float) -> tuple[float, float, str]:
        """``(alarm, danger, source)`` in force at ``speed_rpm``; ``source`` names the alarm's."""
        if self.alarm > 0.0:
            alarm, source = self.alarm, "parameter"
        else:
            alarm, source = api617_limit(speed_rpm), "API 617"
        danger = self.danger if self.danger > 0.0 else DANGER_FACTOR * alarm
        return alarm, danger, source


@dataclass(frozen=True)
class AlarmStatus:
    """The outcome of one evaluation: level, the value and the limits behind it."""

    level: Level
    value: float
    alarm: float
    danger: float
    source: str
    speed_rpm: float

    @property
    def message(self) -> str:
        """Human-readable summary in µm pk-pk."""
        um = 1e6
        if self.level == Level.ERROR:
            rel = f">= danger {self.danger * um:.1f}"
        elif self.level == Level.WARN:
            rel = f">= alarm {self.alarm * um:.1f}"
        else:
            rel = f"< alarm {self.alarm * um:.1f}"
        return (f"direct {self.value * um:.2f} um pk-pk {rel} um pk-pk "
                f"({self.source} at {self.speed_rpm:.0f} rpm)")


def evaluate(value_pkpk: float, speed_rpm: float, limits: AlarmLimits) -> AlarmStatus:
    """Level of a direct pk-pk value (m) against ``limits`` at ``speed_rpm``."""
    alarm, danger, source = limits.resolve(speed_rpm)
    if value_pkpk >= danger:
        level = Level.ERROR
    elif value_pkpk >= alarm:
        level = Level.WARN
    else:
        level = Level.OK
    return AlarmStatus(level, float(value_pkpk), alarm, danger, source, float(speed_rpm))
