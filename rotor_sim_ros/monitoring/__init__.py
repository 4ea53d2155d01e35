"""Condition monitoring of proximity-probe signals: spectra, order vectors, orbits, alarms.

Plain numpy/scipy in SI units; nothing in this package imports ROS (``docs/fft.md``).

=================  ==========================================================================
Module             Responsibility
=================  ==========================================================================
:mod:`.spectrum`   windows and their corrections, one-sided and full spectra (mean-square
                   lines, scalings, Parseval RMS), averaging, probe pairs and orbit ellipses
:mod:`.vectors`    synchronous vectors from the keyphasor angle (API phase lag), direct pk-pk,
                   sub-synchronous RMS
:mod:`.alarms`     API 617 limit and OK / WARN / ERROR levels
:mod:`.buffer`     joining the probe and keyphasor streams, ring buffer of contiguous blocks
                   with gap / reorder detection and reset on gap
this module        :class:`ConditionMonitor`, the pipeline that ties them together
=================  ==========================================================================
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .alarms import AlarmLimits, AlarmStatus, evaluate
from .buffer import Block, BlockBuffer, Chunk, Continuity, StreamJoiner
from .spectrum import (
    AVERAGING,
    SCALINGS,
    WINDOWS,
    Averager,
    Orbit,
    Spectrum,
    full_power_spectrum,
    make_window,
    orbit_from_phasors,
    pair_matrix,
    pair_to_complex,
    pair_to_fixed,
    power_spectrum,
)
from .vectors import (
    DEFAULT_ORDERS,
    SyncVectors,
    direct_pkpk,
    subsynchronous_rms,
    synchronous_vectors,
)

#: Longest analysis block, samples per channel (2**20: 41 s at 25.6 kHz, 8 MiB per channel).
MAX_BLOCK = 2**20
#: Most orders per vector set.
MAX_ORDERS = 16
#: Names of the keyphasor channels the monitor reads.
ANGLE_CHANNEL, SPEED_CHANNEL = "shaft_angle", "shaft_speed"
#: Allowed ``[lo, hi]`` of the numeric settings, shared by the FFT node's parameters and
#: ``rotor-sim monitor`` (wider values are refused there before a :class:`MonitorConfig`).
PARAMETER_RANGES: dict[str, tuple[float, float]] = {
    "lines": (100, 6400), "fmax": (1.0, 1.0e6), "overlap": (0.0, 0.9), "averages": (1, 1000),
    "alarm_limit": (0.0, 0.01), "danger_limit": (0.0, 0.01)}


@dataclass(frozen=True)
class MonitorConfig:
    """Analysis settings (the FFT node's parameters); invalid values raise ``ValueError``.

    The block is ``N = round(lines·fs/fmax)`` samples of the input (no decimation), so
    ``df = fs/N ≈ fmax/lines``; blocks start every ``hop = N − round(overlap·N)`` samples.
    """

    lines: int = 800
    fmax: float = 1000.0
    window: str = "hann"
    overlap: float = 0.5
    averaging: str = "none"
    averages: int = 8
    scaling: str = "peak_to_peak"
    orders: tuple[float, ...] = DEFAULT_ORDERS
    alarm_limit: float = 0.0
    danger_limit: float = 0.0

    def __post_init__(self) -> None:
        checks = [
            (1 <= self.lines, f"lines {self.lines} must be >= 1"),
            (self.fmax > 0 and math.isfinite(self.fmax), f"fmax {self.fmax} Hz must be > 0"),
            (self.window in WINDOWS, f"window must be one of {', '.join(WINDOWS)}, "
                                     f"not {self.window!r}"),
            (0.0 <= self.overlap < 1.0, f"overlap {self.overlap} must be in [0, 1)"),
            (self.averaging in AVERAGING, f"averaging must be one of {', '.join(AVERAGING)}, "
                                          f"not {self.averaging!r}"),
            (self.averages >= 1, f"averages {self.averages} must be >= 1"),
            (self.scaling in SCALINGS, f"scaling must be one of {', '.join(SCALINGS)}, "
                                       f"not {self.scaling!r}"),
            (1 <= len(self.orders) <= MAX_ORDERS,
             f"orders needs 1..{MAX_ORDERS} values, got {len(self.orders)}"),
            (all(o > 0 and math.isfinite(o) for o in self.orders),
             f"orders {list(self.orders)} must be positive"),
            (len(set(self.orders)) == len(self.orders),
             f"orders {list(self.orders)} must be distinct"),
        ]
        for ok, reason in checks:
            if not ok:
                raise ValueError(reason)
        self.limits()

    def limits(self) -> AlarmLimits:
        """Return the alarm limits (raises ``ValueError`` if inconsistent)."""
        return AlarmLimits(self.alarm_limit, self.danger_limit)

    def block_length(self, sample_interval: float) -> int:
        """Block length ``N`` for input sampled every ``sample_interval`` s.

        Raises ``ValueError`` unless ``fmax`` is below the Nyquist frequency (the block must
        hold more than ``2·lines`` samples) and ``N`` is at most :data:`MAX_BLOCK`.
        """
        fs = 1.0 / sample_interval
        n = round(self.lines * fs / self.fmax)
        if n <= 2 * self.lines:
            raise ValueError(f"fmax {self.fmax:g} Hz with {self.lines} lines must stay below the "
                             f"input's Nyquist frequency {0.5 * fs:g} Hz")
        if n > MAX_BLOCK:
            raise ValueError(f"{self.lines} lines to {self.fmax:g} Hz need blocks of {n} samples "
                             f"at {fs:g} Hz, more than {MAX_BLOCK}: raise fmax or lower lines")
        return n

    def hop(self, block: int) -> int:
        """Return the samples between block starts for a block of ``block`` samples."""
        return max(1, block - round(self.overlap * block))


@dataclass(frozen=True)
class ProbeSetup:
    """The probe channels, their angles (deg from ``+x`` towards ``+y``) and X/Y pairs."""

    channels: tuple[str, ...]
    angles_deg: tuple[float, ...]
    pairs: tuple[tuple[int, int], ...]

    @classmethod
    def from_description(cls, channels: Sequence[str], extra: Mapping[str, object]) -> ProbeSetup:
        """Build from a channel list and the extra keys of the ``probes/info`` description.

        ``pairs`` lists ``[X, Y]`` channel names (Y 90° from X in the direction of rotation);
        ``probe_angles_deg`` is parallel to ``channels``. Without angles each pair is taken as
        X at 0° and Y at 90°, so orbits come out in the probes' own frame. Raises
        ``ValueError`` for unknown names, wrong lengths or parallel probes.
        """
        channels = tuple(str(c) for c in channels)
        try:
            pairs = tuple((channels.index(str(x)), channels.index(str(y)))
                          for x, y in extra.get("pairs", ()))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"bad probe pairs {extra.get('pairs')!r}: {exc}") from exc
        if "probe_angles_deg" in extra:
            angles = tuple(float(a) for a in extra["probe_angles_deg"])
            if len(angles) != len(channels):
                raise ValueError(f"{len(angles)} probe angles for {len(channels)} channels")
        else:
            angle = [0.0] * len(channels)
            for _, y in pairs:
                angle[y] = 90.0
            angles = tuple(angle)
        setup = cls(channels, angles, pairs)
        setup.pair_matrices()
        return setup

    @property
    def pair_names(self) -> tuple[str, ...]:
        """``"X/Y"`` name of each pair."""
        return tuple(f"{self.channels[x]}/{self.channels[y]}" for x, y in self.pairs)

    def pair_matrices(self) -> list[np.ndarray]:
        """Probe-reading to fixed-frame matrix of each pair (:func:`.spectrum.pair_matrix`)."""
        return [pair_matrix(self.angles_deg[x], self.angles_deg[y]) for x, y in self.pairs]


@dataclass(frozen=True, eq=False)
class MonitorResult:
    """Everything computed when a block completes.

    ``spectrum`` and ``full_spectrum`` are averaged (:class:`.spectrum.Averager`) and cover
    ``t_start … t_end``; the vectors, direct pk-pk, sub-synchronous RMS, orbits and alarms are
    of the newest block alone, ``block_t_start … t_end``.
    """

    t_start: float
    block_t_start: float
    t_end: float
    spectrum: Spectrum
    full_spectrum: Spectrum
    vectors: SyncVectors
    direct_pkpk: np.ndarray
    subsync_rms: np.ndarray
    orbits: Orbit
    alarms: tuple[AlarmStatus, ...]

    @property
    def speed_rpm(self) -> float:
        """Mean shaft speed over the newest block, rpm."""
        return self.vectors.speed_rpm


class ConditionMonitor:
    """Streaming pipeline: probe + keyphasor chunks in, :class:`MonitorResult` per block out.

    The two streams are joined by sample index (:class:`.buffer.StreamJoiner`) and cut into
    blocks (:class:`.buffer.BlockBuffer`); a gap or rewind resets the buffer and the averages
    (counted in :attr:`discontinuities`). Input is checked before it touches any state: a chunk
    of the wrong shape, with non-finite samples or at another sample interval than the one the
    monitor was built for (the block length depends on it) raises ``ValueError`` and is
    dropped, so the buffer never sees a rate change.
    """

    def __init__(self, config: MonitorConfig, probes: ProbeSetup,
                 keyphasor_channels: Sequence[str], sample_interval: float) -> None:
        keyphasor_channels = tuple(keyphasor_channels)
        missing = {ANGLE_CHANNEL, SPEED_CHANNEL} - set(keyphasor_channels)
        if missing:
            raise ValueError(f"keyphasor channels {list(keyphasor_channels)} lack "
                             f"{sorted(missing)}")
        self.config = config
        self.probes = probes
        self.sample_interval = float(sample_interval)
        self.block = config.block_length(sample_interval)
        self.hop = config.hop(self.block)
        self.window = make_window(config.window, self.block)
        self._n_probes = len(probes.channels)
        self._n_keyphasor = len(keyphasor_channels)
        self._angle = self._n_probes + keyphasor_channels.index(ANGLE_CHANNEL)
        self._speed = self._n_probes + keyphasor_channels.index(SPEED_CHANNEL)
        self._pairs = tuple(zip(probes.pairs, probes.pair_matrices(), strict=True))
        self._limits = config.limits()
        self._joiner = StreamJoiner(2)
        self._buffer = BlockBuffer(self._n_probes + self._n_keyphasor, self.block, self.hop)
        self._averagers = (Averager(config.averaging, config.averages),
                           Averager(config.averaging, config.averages))
        self._t_start = 0.0
        self.discontinuities: dict[Continuity, int] = {Continuity.GAP: 0, Continuity.REWIND: 0}
        self.blocks = 0

    @property
    def unmatched(self) -> int:
        """Chunks dropped because the other stream never delivered their sample range."""
        return self._joiner.dropped

    @property
    def df(self) -> float:
        """Line spacing, Hz."""
        return 1.0 / (self.block * self.sample_interval)

    def set_limits(self, limits: AlarmLimits) -> None:
        """Change the alarm limits (takes effect from the next block; nothing is reset)."""
        self._limits = limits

    def reset(self) -> None:
        """Drop buffered data, waiting chunks and averages."""
        self._joiner.reset()
        self._buffer.reset()
        for avg in self._averagers:
            avg.reset()

    def push_probes(self, sequence: int, first_index: int, sample_interval: float,
                    data: np.ndarray) -> list[MonitorResult]:
        """Add a probe chunk ``data[channel, n]`` (channels as in :attr:`probes`)."""
        return self._push(0, self._n_probes, sequence, first_index, sample_interval, data)

    def push_keyphasor(self, sequence: int, first_index: int, sample_interval: float,
                       data: np.ndarray) -> list[MonitorResult]:
        """Add a keyphasor chunk ``data[channel, n]`` (channels as given at construction)."""
        return self._push(1, self._n_keyphasor, sequence, first_index, sample_interval, data)

    def _push(self, stream: int, n_channels: int, sequence: int, first_index: int,
              sample_interval: float, data: np.ndarray) -> list[MonitorResult]:
        data = np.asarray(data, dtype=np.float64)
        if data.ndim != 2 or data.shape[0] != n_channels or data.shape[1] < 1:
            raise ValueError(f"chunk of shape {data.shape}, expected ({n_channels}, n>0)")
        if not math.isclose(sample_interval, self.sample_interval, rel_tol=1e-9):
            raise ValueError(f"sample interval {sample_interval} s, configured for "
                             f"{self.sample_interval} s")
        if not np.all(np.isfinite(data)):
            raise ValueError("non-finite samples")
        # Within rounding of the configured interval: pass that on, so that neither the joiner
        # nor the buffer can see a rate change.
        chunk = Chunk(int(sequence), int(first_index), self.sample_interval, data)
        results = []
        for joined in self._joiner.push(stream, chunk):
            continuity, blocks = self._buffer.push(joined.sequence, joined.first_index,
                                                   joined.sample_interval, joined.data)
            if continuity.is_reset:
                self.discontinuities[continuity] += 1
                for avg in self._averagers:
                    avg.reset()
            results.extend(self._analyse(b) for b in blocks)
        return results

    def _analyse(self, block: Block) -> MonitorResult:
        cfg, dt = self.config, self.sample_interval
        x = block.data[:self._n_probes]
        angle, speed = block.data[self._angle], block.data[self._speed]
        raw = power_spectrum(x, self.window, dt, cfg.lines)
        spectrum = self._averagers[0].update(raw)
        z = np.array([pair_to_complex(x[i], x[j], m) for (i, j), m in self._pairs])
        full = full_power_spectrum(z.reshape(-1, self.block), self.window, dt, cfg.lines)
        full = self._averagers[1].update(full)
        if spectrum.n_averages == 1:
            self._t_start = block.t_start
        vectors = synchronous_vectors(x, angle, speed, cfg.orders)
        pkpk = direct_pkpk(x)
        subsync = subsynchronous_rms(raw, vectors.speed / (2.0 * math.pi))
        c = np.reshape([pair_to_fixed(vectors.phasor[i], vectors.phasor[j], m)
                        for (i, j), m in self._pairs], (-1, 2, len(cfg.orders)))
        orbits = orbit_from_phasors(c[:, 0], c[:, 1])
        alarms = tuple(evaluate(float(v), vectors.speed_rpm, self._limits) for v in pkpk)
        self.blocks += 1
        return MonitorResult(self._t_start, block.t_start, block.t_end, spectrum, full, vectors,
                             pkpk, subsync, orbits, alarms)


__all__ = [
    "ANGLE_CHANNEL",
    "MAX_BLOCK",
    "MAX_ORDERS",
    "PARAMETER_RANGES",
    "SPEED_CHANNEL",
    "ConditionMonitor",
    "MonitorConfig",
    "MonitorResult",
    "ProbeSetup",
]
