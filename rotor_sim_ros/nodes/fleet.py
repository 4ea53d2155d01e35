"""Fleets: several simulated machines on one ROS graph, each in its own namespace.

Machine ``k`` (1-based) runs its ``simulator`` and ``fft`` nodes in the namespace
``/machine_<k>``: its data topics are ``/machine_<k>/probes`` and so on, its services
``/machine_<k>/simulator/pause``, its ``/clock`` is remapped to ``/machine_<k>/clock`` (every
machine has its own sim time) and its status on the shared ``/diagnostics`` has the
``hardware_id`` ``/machine_<k>/simulator``.  The bring-up (``tools/bringup.py``) and the launch
file (``launch/rotor_sim.launch.py``) both build their fleets from :func:`namespace`,
:func:`remaps` and :func:`parse_machine`; a consumer finds the machines with :func:`discover`
(``docs/topics.md``).
"""

from __future__ import annotations

from dataclasses import dataclass

PREFIX = "machine_"
DISCOVERY_TOPIC = "probes/info"
"""The latched topic every simulator publishes at start: a fleet member is a namespace with one."""
INFO_TYPE = "std_msgs/msg/String"


@dataclass(frozen=True)
class Machine:
    """One machine of a fleet: its namespace and the model and scenario it runs.

    ``model`` and ``scenario`` are names or files as the simulator's parameters of the same
    names take them; ``None`` keeps the parameter file's value (``''`` for the scenario: none).
    """

    namespace: str
    model: str | None = None
    scenario: str | None = None

    def overrides(self) -> dict[str, str]:
        """Return the simulator parameters this machine sets."""
        return {k: v for k, v in (("model", self.model), ("scenario", self.scenario))
                if v is not None}


def namespace(k: int) -> str:
    """Return the namespace of machine ``k`` (1-based): ``/machine_<k>``."""
    if k < 1:
        raise ValueError(f"machine {k}: machines are numbered from 1")
    return f"/{PREFIX}{k}"


def clock_topic(ns: str) -> str:
    """Return the topic of machine ``ns``'s ``/clock`` (``<ns>/clock``)."""
    return f"{ns}/clock"


def remaps(ns: str) -> list[str]:
    """Return the ``--ros-args`` remappings that put a node into the machine ``ns``."""
    return ["-r", f"__ns:={ns}", "-r", f"/clock:={clock_topic(ns)}"]


def per_machine(text: str, n: int, what: str) -> list[str | None]:
    """Split a comma-separated launch argument into one value per machine.

    ``''``: ``None`` for every machine (the default applies); one value: every machine; else
    exactly ``n`` values.  Raises ``ValueError`` naming ``what``.
    """
    values = [v.strip() for v in text.split(",")] if text.strip() else []
    if not values:
        return [None] * n
    if len(values) == 1:
        return values * n
    if len(values) != n:
        raise ValueError(f"{what}:={text}: give one value, or one per machine ({n}), "
                         "separated by commas")
    return values


def parse_machine(text: str, k: int) -> Machine:
    """Read ``[MODEL][:SCENARIO]`` as machine ``k`` (an empty part keeps the default).

    ``jeffcott:jeffcott_step``, ``compressor8_tpb``, ``:case1_16x``; ``jeffcott:`` runs no
    scenario (as the parameter ``scenario:=''``).
    """
    model, sep, scenario = text.partition(":")
    return Machine(namespace(k), model or None, scenario if sep else None)


def discover(node) -> list[str]:
    """Return the namespaces of the simulated machines on ``node``'s graph, sorted.

    A machine is a namespace with a publisher of ``probes/info`` (``std_msgs/msg/String``;
    ``/`` for a single machine without namespace).  Discovery is eventual: ask again after a
    few seconds, or watch ``/diagnostics`` for new ``hardware_id`` values.
    """
    found = set()
    suffix = "/" + DISCOVERY_TOPIC
    for name, types in node.get_topic_names_and_types():
        if name.endswith(suffix) and INFO_TYPE in types and node.count_publishers(name):
            found.add(name[:-len(suffix)] or "/")
    return sorted(found)
