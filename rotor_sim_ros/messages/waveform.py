"""Multi-channel waveform chunks as ``std_msgs/Float64MultiArray``.

Layout (``docs/topics.md``):

* ``layout.dim[0] = ("channel", C, C·N)``, ``layout.dim[1] = ("sample", N, N)``;
* ``layout.data_offset = HEADER_LEN``: the first ``HEADER_LEN`` values of ``data`` are the
  header ``(layout_version, sequence, first_sample_index, sample_interval, t0, n_channels,
  n_samples, info_id)``; then the samples, channel-major (``data[H + c·N + n]``);
* ``t0 = first_sample_index · sample_interval`` is the sim time (s) of the first sample;
  consecutive chunks have consecutive ``sequence`` numbers and contiguous sample indices, so a
  consumer detects a lost or reordered chunk from either;
* ``info_id`` is the CRC-32 of the JSON channel description published (latched) on
  ``<topic>/info``: channel names, SI units and the sample rate.
"""

from __future__ import annotations

import array
import json
import zlib
from abc import ABC, abstractmethod
from dataclasses import dataclass
from functools import cached_property
from typing import Self

import numpy as np
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, String

LAYOUT_VERSION = 1
HEADER_LEN = 8
H_VERSION, H_SEQ, H_FIRST, H_DT, H_T0, H_NCH, H_NS, H_INFO = range(HEADER_LEN)


class LayoutError(ValueError):
    """A message does not follow the documented layout."""


class TopicDescription(ABC):
    """A data topic's description, sent latched as JSON on ``<topic>/info``.

    Every data message carries the description's :attr:`info_id`, so a consumer can tell
    whether the description it holds is the one the message follows.
    """

    @abstractmethod
    def to_json(self) -> str:
        """Canonical JSON text of the description."""

    @classmethod
    @abstractmethod
    def from_json(cls, text: str) -> Self:
        """Parse a description; raises :class:`LayoutError` if fields are missing."""

    @cached_property
    def info_id(self) -> int:
        """CRC-32 of :meth:`to_json`, carried in every message's header."""
        return zlib.crc32(self.to_json().encode())

    def to_msg(self) -> String:
        """Return the ``std_msgs/String`` for the latched info topic."""
        return String(data=self.to_json())

    @classmethod
    def from_msg(cls, msg: String) -> Self:
        """Parse the ``std_msgs/String`` of an info topic."""
        return cls.from_json(msg.data)


@dataclass(frozen=True)
class ChannelInfo(TopicDescription):
    """Description of the channels of a data topic (sent on ``<topic>/info``)."""

    kind: str
    channels: tuple[str, ...]
    units: tuple[str, ...]
    sample_interval: float = 0.0
    extra: tuple[tuple[str, object], ...] = ()

    def to_json(self) -> str:
        """Canonical JSON text of the description."""
        d = {"kind": self.kind, "layout_version": LAYOUT_VERSION, "channels": list(self.channels),
             "units": list(self.units), "sample_interval": self.sample_interval,
             "sample_rate": 1.0 / self.sample_interval if self.sample_interval > 0 else 0.0}
        d.update(dict(self.extra))
        return json.dumps(d, sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> ChannelInfo:
        """Parse a description; raises :class:`LayoutError` if fields are missing."""
        try:
            d = json.loads(text)
            kind, ch, un = d.pop("kind"), tuple(d.pop("channels")), tuple(d.pop("units"))
            dt = float(d.pop("sample_interval"))
        except (ValueError, KeyError, TypeError) as exc:
            raise LayoutError(f"bad channel description: {exc}") from exc
        d.pop("layout_version", None)
        d.pop("sample_rate", None)
        if len(ch) != len(un):
            raise LayoutError(f"{len(ch)} channels but {len(un)} units")
        return cls(kind, ch, un, dt, tuple(sorted(d.items())))


@dataclass(frozen=True)
class WaveformChunk:
    """An unpacked waveform chunk: ``data[c, n]`` in SI units at times ``t0 + n·dt``."""

    sequence: int
    first_index: int
    dt: float
    data: np.ndarray
    info_id: int

    @property
    def t0(self) -> float:
        """Sim time of the first sample, s."""
        return self.first_index * self.dt

    @property
    def times(self) -> np.ndarray:
        """Sim time of every sample, s."""
        return (self.first_index + np.arange(self.data.shape[1])) * self.dt


def pack_array(labels: tuple[str, str], header: list[float],
               values: np.ndarray) -> Float64MultiArray:
    """Pack ``header`` then ``values[r, k]`` (row-major) into a ``Float64MultiArray``.

    ``layout.dim = (labels[0], r, r·k), (labels[1], k, k)`` and ``data_offset = len(header)``.
    ``msg.data`` is an ``array.array('d')`` filled from the buffer, once: assigning a numpy
    array directly copies element by element (about 100× slower).
    """
    values = np.ascontiguousarray(values, dtype=np.float64)
    if values.ndim != 2:
        raise LayoutError(f"values must be 2-D ({labels[0]}, {labels[1]}), got {values.shape}")
    r, k = values.shape
    msg = Float64MultiArray()
    msg.layout.dim = [MultiArrayDimension(label=labels[0], size=r, stride=r * k),
                      MultiArrayDimension(label=labels[1], size=k, stride=k)]
    msg.layout.data_offset = len(header)
    data = array.array("d", header)
    data.frombytes(memoryview(values).cast("B"))
    msg.data = data
    return msg


def pack_waveform(sequence: int, first_index: int, dt: float, data: np.ndarray,
                  info_id: int) -> Float64MultiArray:
    """Pack ``data[c, n]`` (channels × samples) into a ``Float64MultiArray``."""
    data = np.asarray(data, dtype=np.float64)
    c, n = data.shape if data.ndim == 2 else (0, 0)
    header = [LAYOUT_VERSION, sequence, first_index, dt, first_index * dt, c, n, info_id]
    return pack_array(("channel", "sample"), header, data)


def unpack_array(msg: Float64MultiArray, labels: tuple[str, str],
                 counts_at: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Check the layout of a :func:`pack_array` message; return ``(header, values[r, k])``.

    The header is ``data[:8]``, its first value the layout version and ``header[counts_at]``
    the row and column counts; raises :class:`LayoutError` on any mismatch.
    """
    dims = msg.layout.dim
    if len(dims) != 2 or (dims[0].label, dims[1].label) != labels:
        raise LayoutError(f"expected dims {labels}")
    if msg.layout.data_offset != HEADER_LEN:
        raise LayoutError(f"data_offset {msg.layout.data_offset}, expected {HEADER_LEN}")
    raw = np.asarray(msg.data, dtype=np.float64)
    r, k = int(dims[0].size), int(dims[1].size)
    if raw.size != HEADER_LEN + r * k:
        raise LayoutError(f"{raw.size} values for {r} {labels[0]} × {k} {labels[1]} + header")
    h = raw[:HEADER_LEN]
    if h[0] != LAYOUT_VERSION or h[counts_at[0]] != r or h[counts_at[1]] != k:
        raise LayoutError("header does not match the layout")
    return h, raw[HEADER_LEN:].reshape(r, k)


def unpack_waveform(msg: Float64MultiArray, info: ChannelInfo | None = None) -> WaveformChunk:
    """Unpack and check a waveform chunk.

    Unpack and check a waveform chunk; raises :class:`LayoutError` on any mismatch
    (layout, sizes, header; channel count and ``info_id`` against ``info``) or on non-finite
    samples.
    """
    h, data = unpack_array(msg, ("channel", "sample"), (H_NCH, H_NS))
    c = data.shape[0]
    if not (np.all(np.isfinite(h)) and np.all(np.isfinite(data))):
        raise LayoutError("non-finite values in the chunk")
    if info is not None and len(info.channels) != c:
        raise LayoutError(f"{c} channels, the description lists {len(info.channels)}")
    if info is not None and int(h[H_INFO]) != info.info_id:
        raise LayoutError(f"info_id {int(h[H_INFO])} does not match the description's "
                          f"({info.info_id})")
    if not h[H_DT] > 0:
        raise LayoutError(f"sample interval {h[H_DT]} must be > 0")
    return WaveformChunk(int(h[H_SEQ]), int(h[H_FIRST]), float(h[H_DT]), data, int(h[H_INFO]))
