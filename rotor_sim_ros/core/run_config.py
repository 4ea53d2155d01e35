"""Settings of a simulator run: defaults, allowed ranges, and the checks that need the model.

One table (:data:`SETTINGS`) serves the live simulator node (parameter defaults and descriptor
ranges) and ``rotor-sim simulate`` (argument defaults and checks), so both refuse the same
values with the same words; only the name differs (``parameter sample_rate`` or
``--sample-rate``).

Two checks need the model and are made before anything is published or written:

* **anti-aliasing** (:func:`check_band`): the output stage's lowpass passes up to
  ``CUTOFF · f_s / 2`` (:mod:`.resample`; with synchronous sampling ``CUTOFF · N / 2`` orders).
  A running speed whose :data:`MONITORED_ORDER` component (2X, the highest order of the
  monitoring vectors) lies above the passband would be published attenuated or flat, so the
  sampling is refused;
* **memory** (:func:`check_memory`): the buffers one chunk needs at its peak (integrator
  records, the resampler's input, output samples and their packed messages, plus the data
  publishers' history) must fit in :data:`MEMORY_FRACTION` of the memory available.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass

MONITORED_ORDER = 2.0
"""Highest running-speed order the output must pass: the 2X vector of the monitoring."""
MEMORY_FRACTION = 0.5
"""Share of the available memory one chunk (and the publishers' history) may take."""
BYTES = 8  # float64


class RunConfigError(ValueError):
    """A run setting outside its range or not suited to the model; the message names it."""


@dataclass(frozen=True)
class Setting:
    """One run setting: its default, closed range ``[lo, hi]``, unit and description."""

    name: str
    default: float | int | str
    lo: float | int
    hi: float | int
    unit: str
    description: str

    def range_text(self) -> str:
        """Return the allowed range as written in messages, e.g. ``[1, 1e+06] Hz``."""
        unit = f" {self.unit}" if self.unit else ""
        return f"[{self.lo:g}, {self.hi:g}]{unit}"

    def rule(self) -> str:
        """Return what a value must be, e.g. ``must be in [1, 1e+06] Hz (output sample …)``."""
        return f"must be in {self.range_text()} ({self.description})"

    def problem(self, value: float | int) -> str | None:
        """Why ``value`` is not allowed (``None``: it is), without the setting's name."""
        if math.isfinite(value) and self.lo <= value <= self.hi:
            return None
        return self.rule()

    def check(self, value: float | int, label: str) -> None:
        """Raise :class:`RunConfigError` naming ``label`` if ``value`` is not allowed."""
        problem = self.problem(value)
        if problem:
            raise RunConfigError(f"{label} = {value:g}: {problem}")


SETTINGS = {s.name: s for s in (
    Setting("dt", 0.0, 0.0, 1.0e-3, "s",
            "integrator step; 0 = the method's default (rosw 1/6400 s, rk4 the model's)"),
    Setting("tolerance", 1.0e-3, 1.0e-8, 0.1, "",
            "fast method's error tolerance per step, a fraction of each film's clearance "
            "(rosw only)"),
    Setting("sample_rate", 25600.0, 1.0, 1.0e6, "Hz", "output sample rate, uniform sampling"),
    Setting("samples_per_rev", 0, 0, 4096, "",
            "synchronous sampling: samples per revolution; 0 = uniform at sample_rate"),
    Setting("chunk_duration", 0.05, 0.005, 1.0, "s",
            "sim time per published chunk, rounded to whole integrator steps"),
    Setting("real_time_factor", 1.0, 0.0, 100.0, "",
            "target sim time per wall time; 0 = as fast as possible"),
    Setting("qos_depth", 50, 1, 10000, "", "history depth of the reliable data publishers"),
    Setting("seed", 0, 0, 2**31 - 1, "", "seed of the probe noise"),
    Setting("speed_rate", 100.0, 0.0, 1.0e5, "rad/s²",
            "ramp rate of live speed changes (> 0)"),
)}
"""Every run setting by name (the node's parameter names)."""

DEFAULT_METHOD = "rosw"
METHOD_NAMES = ("rosw", "rk4")
"""The integration methods (the keys of :data:`~.simulation.METHODS`, named here so that
command lines can list them without loading the kernels)."""
TOLERANCE_METHODS = ("rosw",)
"""The methods with an error tolerance (the ``tolerance`` setting); the others refuse one
other than the default."""


def default(name: str) -> float | int:
    """Return the default of a run setting."""
    return SETTINGS[name].default


def check(name: str, value: float | int, label: str | None = None) -> None:
    """Check one setting against its range; ``label`` names it in the message."""
    SETTINGS[name].check(value, label or name)


def passband_order(sample_rate: float | None, samples_per_rev: int, speed: float) -> float:
    """Highest running-speed order (multiple of 1X) the output lowpass passes at ``speed``.

    Uniform sampling passes up to ``CUTOFF · f_s / 2`` Hz, i.e. ``CUTOFF · f_s / 2 / (Ω/2π)``
    orders; synchronous sampling ``CUTOFF · N / 2`` orders at any speed.
    """
    from .resample import CUTOFF  # the kernels load only when a run is checked

    if samples_per_rev:
        return CUTOFF * samples_per_rev / 2.0
    return CUTOFF * sample_rate / 2.0 / (speed / (2.0 * math.pi)) if speed > 0 else math.inf


def check_band(sample_rate: float | None, samples_per_rev: int, speeds: Iterable[float],
               label: str) -> None:
    """Refuse a sampling whose passband does not reach :data:`MONITORED_ORDER` at ``speeds``.

    ``speeds`` are the running speeds of the run (rad/s: the model's and every scenario or live
    target); ``label`` names the sampling setting in the message.
    """
    top = max((s for s in speeds if s > 0), default=0.0)
    if top == 0.0:
        return
    order = passband_order(sample_rate, samples_per_rev, top)
    if order >= MONITORED_ORDER:
        return
    from .resample import CUTOFF

    f1 = top / (2.0 * math.pi)
    if samples_per_rev:
        need = math.ceil(2.0 * MONITORED_ORDER / CUTOFF + 1e-9)
        raise RunConfigError(
            f"{label} = {samples_per_rev}: the output filter passes only up to "
            f"{order:.2f}X; at least {need} samples per revolution pass the "
            f"{MONITORED_ORDER:g}X component")
    need = 2.0 * MONITORED_ORDER * f1 / CUTOFF
    raise RunConfigError(
        f"{label} = {sample_rate:g} Hz: the output filter passes only up to "
        f"{CUTOFF * sample_rate / 2:.4g} Hz ({order:.2f}X at the running speed "
        f"{top:.4g} rad/s, 1X = {f1:.4g} Hz), so the probes would be attenuated or flat; "
        f"give at least {need:.4g} Hz to pass {MONITORED_ORDER:g}X")


def available_memory() -> int:
    """Memory available to a new allocation, bytes (``MemAvailable``, else free pages)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def chunk_bytes(n_steps: int, n_out: int, n_channels: int, history: int = 0) -> int:
    """Peak bytes of one chunk of ``n_steps`` integrator steps and ``n_out`` output samples.

    Integrator records and the resampler's input copy (``2 · n_steps · n_channels``), the
    output samples, their per-group views and the packed messages (``3 · n_out · n_channels``),
    and ``history`` packed chunks held by the publishers (their QoS depth).
    """
    packed = n_out * n_channels
    return BYTES * (2 * n_steps * n_channels + 3 * packed + history * packed)


def check_memory(n_steps: int, n_out: int, n_channels: int, labels: str, history: int = 0,
                 available: int | None = None) -> int:
    """Refuse a chunk whose buffers exceed :data:`MEMORY_FRACTION` of the available memory.

    ``labels`` names the settings that size it (e.g. ``--sample-rate 1e+06 Hz with
    --chunk-duration 1 s``).  Returns the estimate in bytes.
    """
    need = chunk_bytes(n_steps, n_out, n_channels, history)
    have = available_memory() if available is None else available
    if need > MEMORY_FRACTION * have:
        raise RunConfigError(
            f"{labels} needs about {need / 2**30:.3g} GiB per chunk ({n_out} output samples "
            f"of {n_channels} channels{f', {history} chunks of history' if history else ''}), "
            f"more than {MEMORY_FRACTION:.0%} of the {have / 2**30:.3g} GiB available: lower "
            "the sample rate or the chunk duration")
    return need


def run_speeds(sim) -> list[float]:
    """Return the running speeds of a run of ``sim`` (the model's, every scenario target), rad/s."""
    speeds = [float(sim.model.speed)]
    if sim.scenario is not None:
        speeds += [float(e.set_speed[0]) for e in sim.scenario.events if e.set_speed is not None]
    return speeds


def check_run(stage, n_steps: int, labels: dict[str, str], history: int = 0,
              available: int | None = None) -> int:
    """Check an output stage and chunk size against the model before a run starts.

    ``stage`` is the run's :class:`~.output.OutputStage`, ``n_steps`` the integrator steps per
    chunk, ``labels`` the names of ``sample_rate`` / ``samples_per_rev`` / ``chunk_duration``
    in the caller's words (``samples_per_rev`` only for synchronous sampling), ``history`` the
    chunks a publisher keeps; the running speeds are :func:`run_speeds`.  Raises
    :class:`RunConfigError`; returns the chunk's memory estimate, bytes.
    """
    sim = stage.sim
    spr = stage.samples_per_rev or 0
    rate_label = labels["samples_per_rev" if spr else "sample_rate"]
    speeds = run_speeds(sim)
    check_band(stage.sample_rate, spr, speeds, rate_label)
    span = n_steps * sim.dt
    if spr:
        top = max(speeds)
        n_out = math.ceil(span * top / stage.dt_out) + 1
        sizing = f"{rate_label} {spr}"
    else:
        n_out = math.ceil(span * stage.sample_rate) + 1
        sizing = f"{rate_label} {stage.sample_rate:g} Hz"
    n_channels = sum(len(c) for c in stage.channels.values())
    return check_memory(n_steps, n_out, n_channels,
                        f"{sizing} with {labels['chunk_duration']} {span:g} s", history,
                        available)


@dataclass(frozen=True)
class RunConfig:
    """The settings of one run, defaults from :data:`SETTINGS` (the node's parameters).

    ``dt`` 0 is the method's default step; ``samples_per_rev`` 0 is uniform sampling at
    ``sample_rate``.
    """

    method: str = DEFAULT_METHOD
    dt: float = SETTINGS["dt"].default
    tolerance: float = SETTINGS["tolerance"].default
    sample_rate: float = SETTINGS["sample_rate"].default
    samples_per_rev: int = SETTINGS["samples_per_rev"].default
    chunk_duration: float = SETTINGS["chunk_duration"].default
    real_time_factor: float = SETTINGS["real_time_factor"].default
    seed: int = SETTINGS["seed"].default
