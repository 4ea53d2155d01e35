"""QoS profiles of the suite's topics (``docs/topics.md``, "QoS").

* data topics: reliable, keep last ``depth``, volatile — lossless for a subscriber that keeps
  up, and matched by sensor-data (best-effort) subscribers too;
* ``<topic>/info`` descriptions: the same, transient local with depth 1 (latched), so a late
  subscriber gets the current description;
* ``/clock``: reliable keep-last-1, matched by the ROS time source's best-effort subscription
  and by reliable recorders alike.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def reliable(depth: int, latched: bool = False) -> QoSProfile:
    """Reliable keep-last ``depth``; transient local when ``latched``, else volatile."""
    return QoSProfile(depth=depth, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


LATCHED = reliable(1, latched=True)
CLOCK = reliable(1)
