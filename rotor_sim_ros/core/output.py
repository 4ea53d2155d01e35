"""The output stage: integrator-rate chunks to output-rate chunks.

Every group of a :class:`~.simulation.Chunk` except the keyphasor goes through a streaming
anti-alias :class:`~.resample.Resampler`; the keyphasor (rotor angle and speed) is evaluated
exactly at the output times from the speed profile.  Two samplings:

* uniform at ``sample_rate`` (Hz): output sample ``m`` is at ``t = m / sample_rate``;
* synchronous at ``samples_per_rev``: sample ``m`` is where the rotor angle is
  ``φ = 2π m / samples_per_rev``; the keyphasor group then also carries each sample's
  ``sample_time`` (s), and the chunk's ``dt`` is the angle step (rad).
"""

from __future__ import annotations

import math

import numpy as np

from . import run_config
from .resample import Resampler
from .simulation import Chunk, Simulation
from .system import Channel


class OutputStage:
    """Resample a simulation's chunks to the output sampling (state kept across chunks)."""

    def __init__(self, sim: Simulation,
                 sample_rate: float | None = run_config.default("sample_rate"),
                 samples_per_rev: int | None = None):
        if (sample_rate is None) == (samples_per_rev is None):
            raise ValueError("give exactly one of sample_rate (Hz) or samples_per_rev")
        self.sim = sim
        self.sample_rate = sample_rate
        self.samples_per_rev = samples_per_rev
        if sample_rate is not None:
            if not sample_rate > 0:
                raise ValueError(f"sample_rate = {sample_rate}: must be > 0 Hz")
            ratio = sample_rate * sim.dt
            self.dt_out = 1.0 / sample_rate
        else:
            if samples_per_rev < 4:
                raise ValueError(f"samples_per_rev = {samples_per_rev}: must be >= 4")
            ratio = samples_per_rev * sim.speed / (2 * math.pi) * sim.dt
            self.dt_out = 2 * math.pi / samples_per_rev
        self.channels = dict(sim.channels)
        if samples_per_rev is not None:
            self.channels["keyphasor"] = sim.channels["keyphasor"] + (
                Channel("sample_time", "s", "keyphasor"),)
        self._groups = [g for g in sim.channels if g != "keyphasor"]
        self._sizes = [len(sim.channels[g]) for g in self._groups]
        self._res = Resampler(sum(self._sizes), sim.dt, ratio)
        self.next_index = 0

    @property
    def latency(self) -> float:
        """Delay of the output behind the integration, s: the lowpass's half window."""
        return self._res.w * self.sim.dt

    def reset(self) -> None:
        """Forget buffered input (after the simulation was reset)."""
        self.__init__(self.sim, self.sample_rate, self.samples_per_rev)

    def _times(self, first: int, n: int) -> np.ndarray:
        idx = first + np.arange(n)
        if self.sample_rate is not None:
            return idx / self.sample_rate
        return self.sim.time_of_angle(idx * self.dt_out)

    def process(self, chunk: Chunk) -> Chunk:
        """Feed one integrator chunk; returns the output samples now complete (maybe none)."""
        stacked = np.concatenate([chunk.data[g] for g in self._groups], axis=0)
        self._res.push(chunk.first_index, stacked)
        until = self._res.available_until
        if self.sample_rate is not None:
            last = int(math.floor(until * self.sample_rate + 1e-9))
        else:
            phi, _ = self.sim.speed_state(np.array([max(until, 0.0)]))
            last = int(math.floor(phi[0] / self.dt_out + 1e-9))
        n = max(last - self.next_index + 1, 0)
        times = self._times(self.next_index, n)
        out = self._res.take(times)
        data, i = {}, 0
        for g, size in zip(self._groups, self._sizes, strict=True):
            data[g] = out[i:i + size]
            i += size
        phi, om = self.sim.speed_state(times)
        kp = [phi, om] + ([times] if self.samples_per_rev is not None else [])
        data["keyphasor"] = np.vstack(kp)
        res = Chunk(self.next_index, self.dt_out, data, list(chunk.events))
        self.next_index += n
        return res
