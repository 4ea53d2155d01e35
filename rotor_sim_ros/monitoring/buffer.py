"""Joining chunked streams and cutting contiguous analysis blocks out of them.

Continuity and reset on gap
---------------------------
A chunk *continues* its stream when its ``sequence`` is the previous chunk's plus one, its
``first_index`` the previous ``first_index`` plus the previous sample count, and its sample
interval the same. Anything else is a discontinuity (:class:`Continuity`):

* ``GAP``: the sequence or the sample index jumped forward (chunks were lost);
* ``REWIND``: either went backwards (a duplicate, a reordered chunk, a restarted publisher);
* ``RATE_CHANGE``: the sample interval changed.

On any discontinuity :class:`BlockBuffer` **drops everything it holds and restarts** from the
new chunk: a block never spans a gap, and the first block after a reset ends ``block`` samples
after the new chunk's first sample. Nothing is interpolated or re-ordered; the caller counts
the discontinuities and flags them (the FFT node raises a WARN diagnostic and restarts its
averages). :class:`~rotor_sim_ros.monitoring.ConditionMonitor` never feeds a rate change: its
block length depends on the sample rate, so it rejects a chunk at another sample interval
before it reaches the buffer, and it counts only ``GAP`` and ``REWIND``.

Plain numpy; nothing imports ROS.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np


class Continuity(enum.Enum):
    """How a chunk relates to the one before it in its stream."""

    START = "start"
    CONTIGUOUS = "contiguous"
    GAP = "gap"
    REWIND = "rewind"
    RATE_CHANGE = "rate_change"

    @property
    def is_reset(self) -> bool:
        """True for the discontinuities that reset a buffer."""
        return self in (Continuity.GAP, Continuity.REWIND, Continuity.RATE_CHANGE)


@dataclass(frozen=True, eq=False)
class Chunk:
    """Samples ``data[c, n]`` with sample indices ``first_index + n``."""

    sequence: int
    first_index: int
    sample_interval: float
    data: np.ndarray


@dataclass(frozen=True, eq=False)
class Block:
    """A contiguous analysis block ``data[c, n]`` starting at sample ``first_index``."""

    first_index: int
    sample_interval: float
    data: np.ndarray

    @property
    def t_start(self) -> float:
        """Sim time of the first sample, s."""
        return self.first_index * self.sample_interval

    @property
    def t_end(self) -> float:
        """Sim time of the last sample, s."""
        return (self.first_index + self.data.shape[1] - 1) * self.sample_interval


def _same_interval(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=0.0)


class BlockBuffer:
    """Ring buffer of ``n_channels`` that yields blocks of ``block`` samples every ``hop``.

    Block starts are ``s₀ + k·hop`` with ``s₀`` the first sample after the last reset;
    ``hop = block`` means no overlap. The ring holds ``block`` samples, so memory is
    ``n_channels × block`` doubles whatever the chunk size.
    """

    def __init__(self, n_channels: int, block: int, hop: int) -> None:
        if n_channels < 1 or block < 1 or not 1 <= hop <= block:
            raise ValueError(f"need n_channels >= 1, block >= 1 and 1 <= hop <= block, got "
                             f"{n_channels}, {block}, {hop}")
        self.n_channels = n_channels
        self.block = block
        self.hop = hop
        self._ring = np.empty((n_channels, block))
        self._start = 0
        self._end = 0
        self._sequence: int | None = None
        self._dt = 0.0

    @property
    def expected_index(self) -> int | None:
        """Sample index the next contiguous chunk must start at (``None`` after a reset)."""
        return None if self._sequence is None else self._end

    @property
    def pending(self) -> int:
        """Samples held towards the next block."""
        return self._end - self._start

    def reset(self) -> None:
        """Drop everything held; the next chunk starts afresh."""
        self._sequence = None
        self._start = self._end = 0

    def classify(self, sequence: int, first_index: int, sample_interval: float) -> Continuity:
        """How a chunk with these header values would continue the stream."""
        if self._sequence is None:
            return Continuity.START
        if not _same_interval(sample_interval, self._dt):
            return Continuity.RATE_CHANGE
        if sequence == self._sequence + 1 and first_index == self._end:
            return Continuity.CONTIGUOUS
        if sequence <= self._sequence or first_index < self._end:
            return Continuity.REWIND
        return Continuity.GAP

    def push(self, sequence: int, first_index: int, sample_interval: float,
             data: np.ndarray) -> tuple[Continuity, list[Block]]:
        """Append a chunk ``data[c, n]``; return its continuity and the blocks it completes.

        Raises ``ValueError`` (leaving the buffer untouched) for a chunk of the wrong shape.
        """
        data = np.asarray(data, dtype=np.float64)
        if data.ndim != 2 or data.shape[0] != self.n_channels or data.shape[1] < 1:
            raise ValueError(f"chunk of shape {data.shape}, expected ({self.n_channels}, n>0)")
        continuity = self.classify(sequence, first_index, sample_interval)
        if continuity != Continuity.CONTIGUOUS:
            self._start = self._end = first_index
            self._dt = float(sample_interval)
        self._sequence = sequence
        blocks: list[Block] = []
        n, done = data.shape[1], 0
        while done < n:
            take = min(self.block - self.pending, n - done)
            self._write(data[:, done:done + take])
            done += take
            while self.pending >= self.block:
                blocks.append(Block(self._start, self._dt, self._read(self._start)))
                self._start += self.hop
        return continuity, blocks

    def _write(self, part: np.ndarray) -> None:
        pos = self._end % self.block
        first = min(part.shape[1], self.block - pos)
        self._ring[:, pos:pos + first] = part[:, :first]
        self._ring[:, :part.shape[1] - first] = part[:, first:]
        self._end += part.shape[1]

    def _read(self, start: int) -> np.ndarray:
        pos = start % self.block
        return np.concatenate([self._ring[:, pos:], self._ring[:, :pos]], axis=1)


class StreamJoiner:
    """Joins chunks of streams sampled together (same sample indices) into one chunk.

    A chunk waits until every stream has delivered the chunk with the same ``first_index``;
    the joined chunk stacks the streams' channels in stream order and takes stream 0's
    ``sequence``. When a join happens, older waiting chunks (whose partners were lost) are
    dropped; at most ``max_pending`` chunks wait per stream (the oldest go first). A lost
    chunk therefore shows up downstream as a gap in the joined stream.
    """

    def __init__(self, n_streams: int, max_pending: int = 64) -> None:
        if n_streams < 1 or max_pending < 1:
            raise ValueError("need n_streams >= 1 and max_pending >= 1")
        self._pending: list[dict[int, Chunk]] = [{} for _ in range(n_streams)]
        self.max_pending = max_pending
        self.dropped = 0

    def reset(self) -> None:
        """Forget every waiting chunk."""
        for p in self._pending:
            p.clear()

    def push(self, stream: int, chunk: Chunk) -> list[Chunk]:
        """Add ``chunk`` of ``stream``; return the joined chunk it completes, if any.

        Raises ``ValueError`` if the chunk at the same index of another stream has a different
        length or sample interval (the new chunk is then discarded).
        """
        index = chunk.first_index
        for other, pending in enumerate(self._pending):
            mate = pending.get(index)
            if other != stream and mate is not None and (
                    mate.data.shape[1] != chunk.data.shape[1]
                    or not _same_interval(mate.sample_interval, chunk.sample_interval)):
                raise ValueError(f"chunk at sample {index}: {chunk.data.shape[1]} samples at "
                                 f"{chunk.sample_interval} s, stream {other} has "
                                 f"{mate.data.shape[1]} at {mate.sample_interval} s")
        mine = self._pending[stream]
        mine[index] = chunk
        if len(mine) > self.max_pending:
            del mine[min(mine)]
            self.dropped += 1
        if not all(index in p for p in self._pending):
            return []
        parts = [p.pop(index) for p in self._pending]
        for p in self._pending:
            for stale in [k for k in p if k < index]:
                del p[stale]
                self.dropped += 1
        return [Chunk(parts[0].sequence, index, parts[0].sample_interval,
                      np.vstack([c.data for c in parts]))]
