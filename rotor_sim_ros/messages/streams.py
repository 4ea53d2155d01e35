"""The simulator's data topics: one waveform stream per output group.

Both the live simulator node and the offline bag writer turn output-rate chunks
(:class:`~rotor_sim_ros.core.output.OutputStage`) into messages through
:class:`OutputStreams`, so a recorded bag holds exactly what the node publishes.

=================  ==================  ==========================================================
topic              group               channels (SI)
=================  ==================  ==========================================================
``probes``         ``probes``          probe displacements (m)
``keyphasor``      ``keyphasor``       ``shaft_angle`` (rad), ``shaft_speed`` (rad/s)
``journal``        ``journal``         journal centre in each bearing, relative to its housing (m)
``bearing_forces`` ``bearing``         film force on the journal per bearing (N)
``pads``           ``pads``            tilt (rad), pivot (m), force (N), moment (N·m), h_min (m)
``dampers``        ``dampers``         housing x, y (m), film force (N), h_min (m)
``nodes``          ``nodes``           x, y of the recorded shaft nodes (m)
=================  ==================  ==========================================================

A group without channels (no dampers, no recorded nodes) has no topic.  Every stream's chunk
``k`` covers the same output samples, so consumers can join streams on ``first_index``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from std_msgs.msg import Float64MultiArray, String

from ..core.output import OutputStage
from ..core.simulation import Chunk
from ..sensors import Rack
from .waveform import ChannelInfo, pack_waveform

RACK_GROUP = "rack"
"""The group of the transducers' voltages, computed from the ``probes`` and ``keyphasor``."""

GROUP_TOPICS = {
    "probes": "probes",
    "keyphasor": "keyphasor",
    "journal": "journal",
    "bearing": "bearing_forces",
    "pads": "pads",
    "dampers": "dampers",
    "nodes": "nodes",
    "rack": "probe_signals",
}
"""Output group → topic name (relative, remappable)."""


@dataclass(frozen=True)
class Stream:
    """One data topic: its name, the output group it carries and its channel description."""

    topic: str
    group: str
    info: ChannelInfo

    @property
    def info_topic(self) -> str:
        """The latched description topic, ``<topic>/info``."""
        return f"{self.topic}/info"


def probe_pairs(model) -> list[list[str]]:
    """Find the X/Y probe pairs of a model.

    X/Y probe pairs: probes at the same node and mount whose angles differ by +90° (the Y
    probe 90° from the X probe in the direction of rotation), X first.
    """
    pairs = []
    for a in model.probes:
        for b in model.probes:
            same = a.node == b.node and a.mount == b.mount and a.support == b.support
            d = math.remainder(b.angle - a.angle, 2 * math.pi)
            if same and abs(d - math.pi / 2) < 1e-9:
                pairs.append([a.name, b.name])
    return pairs


class OutputStreams:
    """Message packing of a simulation's output groups (sequence numbers kept per stream)."""

    def __init__(self, stage: OutputStage):
        sim = stage.sim
        model = sim.model
        sampling = ("uniform", 0) if stage.sample_rate is not None else (
            "synchronous", stage.samples_per_rev)
        common = (("model", model.name), ("sampling", sampling[0]),
                  ("samples_per_revolution", sampling[1]), ("method", sim.method),
                  ("integrator_dt", sim.dt))
        self.streams: list[Stream] = []
        for group, topic in GROUP_TOPICS.items():
            channels = stage.channels.get(group, ())
            if not channels:
                continue
            extra = common
            if group == "probes":
                extra = common + (
                    ("probe_angles_deg", [round(math.degrees(p.angle), 12) for p in model.probes]),
                    ("pairs", probe_pairs(model)),
                    ("mounts", [p.mount for p in model.probes]),
                    ("nodes", [p.node for p in model.probes]))
            info = ChannelInfo("waveform", tuple(c.name for c in channels),
                               tuple(c.unit for c in channels), stage.dt_out,
                               tuple(sorted(extra)))
            self.streams.append(Stream(topic, group, info))
        self.rack = Rack(model, stage.dt_out, sim.seed) if stage.sample_rate is not None else None
        if self.rack is not None and self.rack.channels:
            info = ChannelInfo("waveform", self.rack.channels, ("V",) * len(self.rack.channels),
                               stage.dt_out, tuple(sorted(common)))
            self.streams.append(Stream(GROUP_TOPICS[RACK_GROUP], RACK_GROUP, info))
        self.sequence = 0

    def _data(self, chunk: Chunk, group: str):
        if group != RACK_GROUP:
            return chunk.data[group]
        return self.rack.process(chunk.first_index, chunk.data["probes"],
                                 chunk.data["keyphasor"][0])

    def info_messages(self) -> list[tuple[str, String]]:
        """``(info_topic, message)`` of every stream, to publish latched."""
        return [(s.info_topic, s.info.to_msg()) for s in self.streams]

    def pack(self, chunk: Chunk) -> list[tuple[str, Float64MultiArray]]:
        """``(topic, message)`` of every stream for one output chunk (none if it is empty)."""
        if chunk.n == 0:
            return []
        out = [(s.topic, pack_waveform(self.sequence, chunk.first_index, chunk.dt,
                                       self._data(chunk, s.group), s.info.info_id))
               for s in self.streams]
        self.sequence += 1
        return out
