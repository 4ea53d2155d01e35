"""ROS 2 bags in MCAP: writing them with embedded message definitions, reading streams back.

Files written by :class:`BagWriter` are what ``ros2 bag record`` (rosbag2's ``mcap`` storage
plugin) writes, so ``ros2 bag play``/``info``, ``rosbags``, ``mcap_ros2`` and Foxglove read them:

* profile ``ros2``; one schema per message type, named ``pkg/msg/Type``, encoding ``ros2msg``:
  the ``.msg`` text from the package's share directory with every nested type appended the
  rosbag2 way (a line of 80 ``=``, ``MSG: pkg/Type``, its text; depth-first, each type once);
* one channel per topic, message encoding ``cdr``, with the ``offered_qos_profiles`` metadata
  rosbag2 uses to re-create the publisher on playback (latched topics ``transient_local``);
  the QoS is written in the integer form of bag metadata version 8, which the ``rosbag2``
  metadata record (``serialized_metadata`` empty, ``ROS_DISTRO``) tells rosbag2 to expect;
* messages are ``rclpy.serialization.serialize_message`` bytes; ``log_time`` and
  ``publish_time`` are given by the caller in nanoseconds;
* optional MCAP metadata records (name → string map) for provenance; players ignore them.

:func:`read_streams` reads the waveform topics of such a bag (or of any bag holding the
simulator's topics) back into one array per topic, checked with
:func:`~rotor_sim_ros.messages.waveform.unpack_waveform` against the latched descriptions, and
the ground truth (``ground_truth``, ``ground_truth/schedule``) back into dicts.
"""

from __future__ import annotations

import importlib
import json
import math
import re
import struct
import sys
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from types import TracebackType

import numpy as np
from mcap.exceptions import InvalidMagic, McapError
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import Float64MultiArray, String

from ..messages.ground_truth import (
    SCHEDULE_TOPIC,
    TRUTH_TOPIC,
    GroundTruthError,
    truth_span,
    unpack_schedule,
    unpack_truth,
)
from ..messages.spectrum import KINDS
from ..messages.waveform import H_DT, H_FIRST, H_NS, ChannelInfo, LayoutError, unpack_waveform
from ..paths import ament_share

DELIMITER = "=" * 80
PRIMITIVE_TYPES = frozenset({"bool", "byte", "char", "float32", "float64", "int8", "uint8",
                             "int16", "uint16", "int32", "uint32", "int64", "uint64", "string",
                             "wstring"})
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_BOUNDED = re.compile(r"^(w?string)<=\d+$")
ROS_DISTRO = "jazzy"
RUN_METADATA = "rotor_sim_ros"
"""Name of the MCAP metadata record describing the run (model summary, method, seed, ...)."""
RESULT_METADATA = "rotor_sim_ros/result"
"""Name of the MCAP metadata record written at the end of a run (status, last sim time)."""

RESULT_LABELS = frozenset(KINDS.values())
"""Dimension labels of the FFT node's result messages, which are not waveforms."""

QOS_HISTORY_KEEP_LAST = 1
QOS_RELIABLE = 1
QOS_TRANSIENT_LOCAL = 1
QOS_VOLATILE = 2
QOS_LIVELINESS_AUTOMATIC = 1


class BagError(RuntimeError):
    """A bag that cannot be written or read as expected."""


class MissingDataError(KeyError):
    """A topic or channel a reader asked for is not in the bag (message shown unquoted)."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


def type_name(msg_type: type) -> str:
    """Return the ROS name ``pkg/msg/Type`` of a generated Python message class."""
    package = msg_type.__module__.split(".")[0]
    return f"{package}/msg/{msg_type.__name__}"


def share_directory(package: str) -> Path:
    """Return the share directory of a message package.

    The ament index is asked first (needs ``AMENT_PREFIX_PATH``); then the install prefix of
    the package's Python module (``<prefix>/lib/pythonX.Y/site-packages/<pkg>`` →
    ``<prefix>/share/<pkg>``) and ``sys.prefix``.
    """
    share = ament_share(package)
    if share is not None:
        return share
    candidates = []
    try:
        module = importlib.import_module(package)
        if module.__file__:
            candidates.append(Path(module.__file__).resolve().parents[4] / "share" / package)
    except (ImportError, IndexError):
        pass
    candidates.append(Path(sys.prefix) / "share" / package)
    for path in candidates:
        if path.is_dir():
            return path
    raise BagError(f"no share directory found for package {package!r} "
                   f"(looked in the ament index and {', '.join(map(str, candidates))})")


@cache
def _msg_text(package: str, name: str) -> str:
    path = share_directory(package) / "msg" / f"{name}.msg"
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise BagError(f"cannot read the definition of {package}/msg/{name}: {exc}") from exc


def _dependencies(text: str, package: str) -> list[str]:
    deps = set()
    for match in _FIELD_TYPE.finditer(text):
        field_type = match.group(1)
        if field_type in PRIMITIVE_TYPES or _BOUNDED.match(field_type):
            continue
        deps.add(field_type if "/" in field_type else f"{package}/{field_type}")
    return sorted(deps)


@cache
def message_definition(name: str) -> str:
    """Return the complete ``ros2msg`` definition of ``pkg/msg/Type`` as rosbag2 stores it.

    The type's own ``.msg`` text comes first; each nested type follows once, depth-first in
    sorted order, after a line of 80 ``=`` and ``MSG: pkg/Type``.
    """
    parts = name.split("/")
    package, short = parts[0], parts[-1]
    seen: set[str] = set()

    def text_of(pkg: str, typ: str) -> str:
        text = _msg_text(pkg, typ)
        out = text
        for dep in _dependencies(text, pkg):
            if dep in seen:
                continue
            seen.add(dep)
            dep_pkg, dep_typ = dep.split("/")[0], dep.split("/")[-1]
            out += f"\n{DELIMITER}\nMSG: {dep}\n" + text_of(dep_pkg, dep_typ)
        return out

    return text_of(package, short)


def qos_profiles_yaml(latched: bool, depth: int) -> str:
    """Return the ``offered_qos_profiles`` channel metadata of one reliable publisher.

    Integer policies (bag metadata version 8): history keep-last ``depth``, reliable,
    ``transient_local`` when ``latched`` else volatile, automatic liveliness, durations
    unspecified (0).
    """
    durability = QOS_TRANSIENT_LOCAL if latched else QOS_VOLATILE
    zero = "\n    sec: 0\n    nsec: 0"
    return (f"- history: {QOS_HISTORY_KEEP_LAST}\n  depth: {int(depth)}\n"
            f"  reliability: {QOS_RELIABLE}\n  durability: {durability}\n"
            f"  deadline:{zero}\n  lifespan:{zero}\n  liveliness: {QOS_LIVELINESS_AUTOMATIC}\n"
            f"  liveliness_lease_duration:{zero}\n  avoid_ros_namespace_conventions: false\n")


class BagWriter:
    """Write a ROS 2 MCAP bag (a context manager; :meth:`close` finishes the file).

    Parameters
    ----------
    path : str or Path
        The ``.mcap`` file to create.
    overwrite : bool
        Replace an existing file; otherwise an existing file raises :class:`FileExistsError`
        and is left untouched.
    compression : {"zstd", "lz4", "none"}
        Chunk compression.
    chunk_size : int
        Target uncompressed chunk size, bytes.

    """

    def __init__(self, path: str | Path, overwrite: bool = False, compression: str = "zstd",
                 chunk_size: int = 4 * 1024 * 1024):
        kinds = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                 "none": CompressionType.NONE}
        if compression not in kinds:
            raise ValueError(f"compression {compression!r}: allowed {', '.join(kinds)}")
        self.path = Path(path)
        self._file = open(self.path, "wb" if overwrite else "xb")  # noqa: SIM115 (closed in close)
        self._writer = Writer(self._file, chunk_size=chunk_size, compression=kinds[compression])
        self._writer.start(profile="ros2", library="rotor_sim_ros")
        self._writer.add_metadata("rosbag2", {"serialized_metadata": "", "ROS_DISTRO": ROS_DISTRO})
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, tuple[int, type]] = {}
        self._sequence: dict[str, int] = {}
        self.counts: dict[str, int] = {}
        self.closed = False

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def add_topic(self, topic: str, msg_type: type, latched: bool = False,
                  depth: int = 10) -> None:
        """Register ``topic`` (an absolute name) carrying ``msg_type``.

        ``latched`` topics are recorded as offered ``transient_local`` (depth 1 is usual).
        """
        if topic in self._channels:
            if self._channels[topic][1] is not msg_type:
                raise BagError(f"topic {topic!r} already registered with another type")
            return
        name = type_name(msg_type)
        if name not in self._schemas:
            self._schemas[name] = self._writer.register_schema(
                name=name, encoding="ros2msg", data=message_definition(name).encode())
        channel = self._writer.register_channel(
            topic=topic, message_encoding="cdr", schema_id=self._schemas[name],
            metadata={"offered_qos_profiles": qos_profiles_yaml(latched, depth),
                      "topic_type_hash": ""})
        self._channels[topic] = (channel, msg_type)
        self._sequence[topic] = 0
        self.counts[topic] = 0

    def write(self, topic: str, msg: object, log_time: int,
              publish_time: int | None = None) -> None:
        """Serialize and write ``msg`` on a registered topic at ``log_time`` (ns)."""
        if topic not in self._channels:
            self.add_topic(topic, type(msg))
        msg_type = self._channels[topic][1]
        if not isinstance(msg, msg_type):
            raise BagError(f"topic {topic!r} carries {type_name(msg_type)}, "
                           f"not {type_name(type(msg))}")
        self.write_serialized(topic, serialize_message(msg), log_time, publish_time)

    def write_serialized(self, topic: str, data: bytes, log_time: int,
                         publish_time: int | None = None) -> None:
        """Write CDR bytes (e.g. of a ``raw=True`` subscription) on a registered topic."""
        if self.closed:
            raise BagError(f"{self.path}: bag already closed")
        if topic not in self._channels:
            raise BagError(f"topic {topic!r} is not registered (add_topic first)")
        channel = self._channels[topic][0]
        self._writer.add_message(channel_id=channel, log_time=int(log_time),
                                 publish_time=int(log_time if publish_time is None
                                                  else publish_time),
                                 data=bytes(data), sequence=self._sequence[topic])
        self._sequence[topic] += 1
        self.counts[topic] += 1

    def flush(self) -> None:
        """Hand the MCAP chunks completed so far to the operating system.

        A process killed later leaves them readable (:func:`read_streams` recovers a truncated
        bag up to its last complete chunk).
        """
        self._file.flush()

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """Write an MCAP metadata record (string → string)."""
        self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    def close(self) -> None:
        """Write the summary and close the file (idempotent)."""
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.finish()
        finally:
            self._file.close()


# -- reading ------------------------------------------------------------------------------------

@dataclass
class StreamData:
    """One waveform topic read back: ``data[c, n]`` (SI) at sample indices ``index``."""

    topic: str
    info: ChannelInfo | None
    dt: float
    index: np.ndarray
    data: np.ndarray
    chunks: int

    @property
    def times(self) -> np.ndarray:
        """Sim time of every sample, s."""
        return self.index * self.dt

    @property
    def channels(self) -> tuple[str, ...]:
        """Channel names (from the description), or ``ch0 …``."""
        if self.info is not None:
            return self.info.channels
        return tuple(f"ch{i}" for i in range(self.data.shape[0]))

    @property
    def units(self) -> tuple[str, ...]:
        """Channel units (from the description), or empty strings."""
        if self.info is not None:
            return self.info.units
        return ("",) * self.data.shape[0]

    def channel(self, name: str) -> np.ndarray:
        """Return the samples of one channel, by name."""
        try:
            return self.data[self.channels.index(name)]
        except ValueError:
            raise MissingDataError(f"{self.topic}: no channel {name!r} "
                           f"(channels: {', '.join(self.channels)})") from None

    @property
    def gaps(self) -> int:
        """Number of discontinuities in the sample indices (lost or filtered chunks)."""
        return int(np.count_nonzero(np.diff(self.index) != 1)) if self.index.size > 1 else 0


@dataclass
class Recording:
    """What :func:`read_streams` found in a bag."""

    path: Path
    streams: dict[str, StreamData]
    texts: dict[str, str]
    topics: dict[str, tuple[str, int]]
    metadata: dict[str, dict[str, str]]
    truncated: str | None = None
    """``None`` for a complete bag; else what was recovered from a file cut short."""
    truths: dict[str, list[dict]] = field(default_factory=dict)
    """``ground_truth`` topic → its truths (:func:`~..messages.ground_truth.unpack_truth`),
    in file order."""
    schedules: dict[str, dict] = field(default_factory=dict)
    """``ground_truth/schedule`` topic → its (first) fault schedule."""

    @property
    def truth(self) -> list[dict]:
        """The truths of the bag's ``ground_truth`` topic (``[]`` if it has none).

        Raises :class:`MissingDataError` if the bag holds several (several namespaces): pick
        one from :attr:`truths`.
        """
        return _only(self.truths, [], self.path, "ground_truth")

    @property
    def schedule(self) -> dict | None:
        """The fault schedule of the bag's ``ground_truth/schedule`` (``None`` if none)."""
        return _only(self.schedules, None, self.path, "ground_truth/schedule")

    def stream(self, name: str) -> StreamData:
        """Return the stream of topic ``name`` (absolute, or its last component: ``probes``)."""
        if name in self.streams:
            return self.streams[name]
        matches = [s for t, s in self.streams.items() if t.rsplit("/", 1)[-1] == name]
        if len(matches) == 1:
            return matches[0]
        raise MissingDataError(f"{self.path}: no waveform topic {name!r} "
                       f"(topics: {', '.join(self.streams) or 'none'})")

    def has(self, name: str) -> bool:
        """Whether a waveform topic ``name`` exists (as for :meth:`stream`)."""
        try:
            self.stream(name)
        except KeyError:
            return False
        return True


@dataclass
class BagScan:
    """Every message of a bag's ``Float64MultiArray`` and ``String`` topics, in file order."""

    path: Path
    arrays: dict[str, list[tuple[int, Float64MultiArray]]]
    """Topic → ``(log_time ns, message)`` of each ``Float64MultiArray`` message."""
    strings: dict[str, list[tuple[int, str]]]
    """Topic → ``(log_time ns, text)`` of each ``String`` message."""
    topics: dict[str, tuple[str, int]]
    metadata: dict[str, dict[str, str]]
    truncated: str | None

    @property
    def texts(self) -> dict[str, str]:
        """The first text of every ``String`` topic (the latched descriptions)."""
        return {topic: texts[0][1] for topic, texts in self.strings.items()}


def scan_bag(path: str | Path) -> BagScan:
    """Read a bag front to back: its array and text messages, topics and metadata records.

    A file cut short keeps everything before its unfinished last record
    (:attr:`BagScan.truncated` says so). Raises :class:`BagError` for a file that is not MCAP.
    """
    path = Path(path)
    try:
        handle = open(path, "rb")  # noqa: SIM115 (closed below)
    except OSError as exc:
        raise BagError(f"cannot open {path}: {exc}") from exc
    arrays: dict[str, list[tuple[int, Float64MultiArray]]] = {}
    strings: dict[str, list[tuple[int, str]]] = {}
    topics: dict[str, tuple[str, int]] = {}
    metadata: dict[str, dict[str, str]] = {}
    schemas: dict[int, str] = {}
    channels: dict[int, tuple[str, str]] = {}  # id → (topic, schema name)
    truncated = None
    try:
        for record in StreamReader(handle).records:
            if isinstance(record, Schema):
                schemas[record.id] = record.name
            elif isinstance(record, Channel):
                channels[record.id] = (record.topic, schemas.get(record.schema_id, ""))
            elif isinstance(record, Metadata):
                metadata[record.name] = dict(record.metadata)
            elif isinstance(record, Message):
                topic, name = channels[record.channel_id]
                kind, count = topics.get(topic, (name, 0))
                topics[topic] = (kind, count + 1)
                if name == "std_msgs/msg/Float64MultiArray":
                    msg = deserialize_message(record.data, Float64MultiArray)
                    arrays.setdefault(topic, []).append((record.log_time, msg))
                elif name == "std_msgs/msg/String":
                    text = deserialize_message(record.data, String).data
                    strings.setdefault(topic, []).append((record.log_time, text))
    except InvalidMagic as exc:
        raise BagError(f"{path}: not a readable MCAP bag (not MCAP at all: {exc})") from exc
    except (McapError, KeyError, ValueError, EOFError, struct.error) as exc:  # cut short
        if not schemas:
            raise BagError(f"{path}: not a readable MCAP bag: {exc}") from exc
        truncated = f"{path} is truncated ({type(exc).__name__} at its end)"
    finally:
        handle.close()
    return BagScan(path, arrays, strings, topics, metadata, truncated)


def read_streams(path: str | Path, t0: float | None = None, t1: float | None = None,
                 ground_truth: bool = True) -> Recording:
    """Read the waveform topics of a bag, each concatenated over its chunks.

    A waveform topic is a ``std_msgs/msg/Float64MultiArray`` topic other than the FFT node's
    results (spectra, vectors, orbits: :func:`scan_bag` reads those); its description is the
    first message on ``<topic>/info``, and every chunk must carry its ``info_id``.  Samples are
    kept when their time is in ``[t0, t1]`` (s; ``None``: unbounded).  Other
    ``std_msgs/msg/String`` topics are returned as text (their first message), except the
    per-chunk ``ground_truth``: its messages, unpacked and checked, are in
    :attr:`Recording.truths` (:attr:`Recording.truth` for a bag of one simulator), and the
    ``ground_truth/schedule`` also in :attr:`Recording.schedules` (:attr:`Recording.schedule`).
    The truths follow the sample window: those whose samples overlap ``[t0, t1]`` are kept.
    ``ground_truth=False`` leaves both out (empty), unread: a reader of the waveforms only
    (``rotor-sim plot``) is then not stopped by a malformed ground-truth message.

    The file is read front to back, so a bag cut short (its writer killed, a full disk) is
    recovered up to its last complete MCAP chunk; the streams are then trimmed to the
    simulator chunks every stream holds, and :attr:`Recording.truncated` says so.

    Raises
    ------
    BagError
        If the file is not a readable MCAP file.
    LayoutError
        If a chunk does not follow the waveform layout or contradicts its description, or a
        ground-truth message is malformed (naming the topic and field).

    """
    scan = scan_bag(path)
    raw = {topic: chunks for topic, chunks in scan.arrays.items()
           if not _is_result(chunks[0][1])}
    texts, truncated = scan.texts, scan.truncated
    if truncated is not None:
        raw, truncated = _complete_chunks(raw, truncated)
    streams = {topic: _concatenate(topic, chunks, texts.get(f"{topic}/info"), t0, t1)
               for topic, chunks in raw.items()}
    truth_topics = [t for t in scan.strings if _is_truth_topic(t)]
    kept = ({int(m.data[H_FIRST]) for chunks in raw.values() for _, m in chunks}
            if scan.truncated is not None else None)
    truths = {t: _truths(t, scan.strings[t], kept, t0, t1) for t in truth_topics} \
        if ground_truth else {}
    schedules = {}
    for topic in scan.strings if ground_truth else ():
        if topic == f"/{SCHEDULE_TOPIC}" or topic.endswith(f"/{SCHEDULE_TOPIC}"):
            try:
                schedules[topic] = unpack_schedule(texts[topic])
            except GroundTruthError as exc:
                raise LayoutError(f"{topic}: {exc}") from None
    texts = {t: text for t, text in texts.items() if t not in truth_topics}
    return Recording(scan.path, streams, texts, scan.topics, scan.metadata, truncated, truths,
                     schedules)


def _is_truth_topic(topic: str) -> bool:
    """Whether a topic is a simulator's per-chunk ``ground_truth`` (any namespace)."""
    return topic.rsplit("/", 1)[-1] == TRUTH_TOPIC


def _truths(topic: str, texts: list[tuple[int, str]], kept: set[int] | None,
            t0: float | None, t1: float | None) -> list[dict]:
    """Unpack a ``ground_truth`` topic's messages, checked.

    Keeps those of the kept chunks (``kept``: their first indices, ``None``: all) whose samples
    overlap ``[t0, t1]``.
    """
    out = []
    for k, (_, text) in enumerate(texts):
        try:
            truth = unpack_truth(text)
        except GroundTruthError as exc:
            raise LayoutError(f"{topic} message {k}: {exc}") from None
        if kept is not None and truth["first_index"] not in kept:
            continue
        start, end = truth_span(truth)
        if (t0 is not None and end < t0 - 1e-12) or (t1 is not None and start > t1 + 1e-12):
            continue
        out.append(truth)
    return out


def _only(by_topic: dict, empty: object, path: Path, what: str) -> object:
    if not by_topic:
        return empty
    if len(by_topic) > 1:
        raise MissingDataError(f"{path}: several {what} topics ({', '.join(by_topic)}); "
                               f"pick one by topic")
    return next(iter(by_topic.values()))


def _is_result(msg: Float64MultiArray) -> bool:
    """Whether a message is one of the FFT node's results (``rotor-sim monitor`` bags)."""
    labels = tuple(d.label for d in msg.layout.dim)
    return labels in RESULT_LABELS


def _complete_chunks(raw: dict[str, list[tuple[int, Float64MultiArray]]], note: str
                     ) -> tuple[dict[str, list[tuple[int, Float64MultiArray]]], str]:
    """Keep the simulator chunks (by first sample index) that every waveform stream holds."""
    firsts = {topic: {int(msg.data[H_FIRST]) for _, msg in chunks}
              for topic, chunks in raw.items()}
    common = set.intersection(*firsts.values()) if firsts else set()
    kept = {topic: [(t, m) for t, m in chunks if int(m.data[H_FIRST]) in common]
            for topic, chunks in raw.items()}
    last = max((m for chunks in kept.values() for _, m in chunks),
               key=lambda m: m.data[H_FIRST], default=None)
    if last is None:
        return kept, f"{note}: no complete chunk recovered"
    end = (last.data[H_FIRST] + last.data[H_NS] - 1) * last.data[H_DT]
    return kept, (f"{note}: recovered {len(common)} complete chunks of every stream, up to "
                  f"t = {end:.6f} s")


def _concatenate(topic: str, chunks: list[tuple[int, Float64MultiArray]], info_text: str | None,
                 t0: float | None, t1: float | None) -> StreamData:
    info = ChannelInfo.from_json(info_text) if info_text is not None else None
    parts, index = [], []
    dt = 0.0
    for _, msg in chunks:
        try:
            wf = unpack_waveform(msg, info)
        except LayoutError as exc:
            raise LayoutError(f"{topic}: {exc}") from None
        if dt and abs(wf.dt - dt) > 1e-12 * dt:
            raise LayoutError(f"{topic}: sample interval changes from {dt} to {wf.dt}")
        dt = wf.dt
        idx = wf.first_index + np.arange(wf.data.shape[1])
        keep = np.ones(idx.size, dtype=bool)
        if t0 is not None:
            keep &= idx * dt >= t0 - 1e-12
        if t1 is not None:
            keep &= idx * dt <= t1 + 1e-12
        if np.any(keep):
            parts.append(wf.data[:, keep])
            index.append(idx[keep])
    n_channels = len(info.channels) if info is not None else (
        parts[0].shape[0] if parts else 0)
    data = np.concatenate(parts, axis=1) if parts else np.zeros((n_channels, 0))
    idx = np.concatenate(index) if index else np.zeros(0, dtype=np.int64)
    order = np.argsort(idx, kind="stable")
    return StreamData(topic, info, dt, idx[order], data[:, order], len(chunks))


# -- model summary ------------------------------------------------------------------------------

def model_summary(model) -> dict:
    """Plain-data facts about a model that plots need and the streams do not carry.

    Keys: ``model`` (name), ``source`` (file), ``bearings`` (support → ``node``,
    ``bearing_clearance``, ``pad_clearance`` (m), ``pivot_angles_deg``; a journal bearing's
    lobes as its pads), ``dampers`` (support → ``node``, ``clearance`` (m)), ``disks`` (name →
    node), ``record_nodes``.
    """
    bearings = {}
    for s in model.film_supports:
        tp = s.film_bearing
        bearings[s.name] = {"node": tp.node, "bearing_clearance": tp.bearing_clearance,
                            "pad_clearance": tp.pad_clearance,
                            "pivot_angles_deg": [round(math.degrees(p.pivot_angle), 9)
                                                 for p in tp.pads]}
    dampers = {s.name: {"node": s.damper.node, "clearance": s.damper.clearance}
               for s in model.damper_supports}
    return {"model": model.name, "source": model.source,
            "bearings": bearings, "dampers": dampers,
            "disks": {k: int(v) for k, v in model.disk_names},
            "record_nodes": [int(n) for n in model.record_nodes]}


def model_summary_of(rec: Recording) -> dict:
    """Return the model summary of a recording.

    It is read from the :data:`RUN_METADATA` record, else built from the shipped model named in
    the stream descriptions; ``{}`` if neither is available.
    """
    text = rec.metadata.get(RUN_METADATA, {}).get("model_summary")
    if text:
        try:
            return json.loads(text)
        except ValueError:
            pass
    from ..core.modelfile import load_model
    from ..core.schema import ModelFileError
    from ..paths import resolve_model
    for stream in rec.streams.values():
        name = dict(stream.info.extra).get("model") if stream.info is not None else None
        if name:
            try:
                return model_summary(load_model(resolve_model(name)))
            except (FileNotFoundError, ModelFileError):
                return {}
    return {}
