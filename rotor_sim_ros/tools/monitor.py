"""``rotor-sim monitor``: a bag through the FFT node's monitoring code, without a ROS graph.

:func:`monitor_scan` feeds a bag's ``probes`` and ``keyphasor`` chunks, in file order, to the
code the FFT node runs (:class:`~rotor_sim_ros.monitoring.ConditionMonitor`, the result
packing of :mod:`~rotor_sim_ros.messages.spectrum` and the statuses of
:mod:`~rotor_sim_ros.messages.monitor_status`) and yields the messages the node would publish:
the latched descriptions, then per analysed block ``spectrum``, ``full_spectrum``, ``vectors``,
``orbits`` and ``/diagnostics``. :func:`cmd_monitor` writes them to a bag.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from ..messages.diagnostics import OK, diagnostic_array, status
from ..messages.monitor_status import input_values, probe_statuses
from ..messages.spectrum import result_descriptions, result_messages
from ..messages.waveform import ChannelInfo, LayoutError, unpack_waveform
from ..monitoring import PARAMETER_RANGES, ConditionMonitor, MonitorConfig, ProbeSetup
from ..monitoring.alarms import Level
from .bag import RUN_METADATA, BagError, BagScan, BagWriter, scan_bag
from .bag_output import DIAGNOSTICS_QOS_DEPTH, check_out
from .common import EXIT_OK, UsageError

NODE_NAME = "fft"
"""Name of the FFT node whose statuses the bag holds (``fft: input``, ``fft: probe …``)."""
RESULT_QOS_DEPTH = 10
"""History depth of the FFT node's result publishers."""
MONITOR_METADATA = "rotor_sim_ros/monitor"
"""Name of the MCAP metadata record with the source bag and the settings."""
OPTION_NAMES = {"lines": "--lines", "fmax": "--fmax", "window": "--window",
                "overlap": "--overlap", "averaging": "--averaging", "averages": "--averages",
                "scaling": "--scaling", "orders": "--orders", "alarm_limit": "--alarm-limit",
                "danger_limit": "--danger-limit"}
"""The command-line option of each :class:`MonitorConfig` field (the FFT node's parameter)."""


@dataclass
class MonitorRun:
    """What :func:`monitor_scan` did: counts, the last levels, its input topics."""

    probes_topic: str = ""
    block: int = 0
    counts: dict[str, int] = field(default_factory=lambda: {"accepted": 0, "rejected": 0,
                                                             "unprocessed": 0})
    last_rejection: str = ""
    result_sets: int = 0
    levels: dict[str, Level] = field(default_factory=dict)


def find_input(scan: BagScan) -> tuple[str, str]:
    """Return the ``probes`` and ``keyphasor`` topics of a bag (one namespace).

    Raises :class:`UsageError` if the bag has no probe topic, several, or no keyphasor beside it.
    """
    probes = [t for t in scan.arrays if t.rsplit("/", 1)[-1] == "probes"]
    if len(probes) != 1:
        raise UsageError(f"{scan.path}: needs exactly one probes topic, found "
                         f"{', '.join(probes) or 'none'}")
    keyphasor = probes[0][:-len("probes")] + "keyphasor"
    if keyphasor not in scan.arrays:
        raise UsageError(f"{scan.path}: no {keyphasor} topic beside {probes[0]} (the vectors "
                         "need the keyphasor angle)")
    for topic in (probes[0], keyphasor):
        if f"{topic}/info" not in scan.strings:
            raise UsageError(f"{scan.path}: no {topic}/info description")
    return probes[0], keyphasor


def _monitor_for(scan: BagScan, probes_topic: str, keyphasor_topic: str,
                 config: MonitorConfig) -> tuple[ConditionMonitor, ChannelInfo, ChannelInfo]:
    """Build the monitor the FFT node builds from the two descriptions (its ``_rebuild``)."""
    try:
        info = ChannelInfo.from_json(scan.strings[f"{probes_topic}/info"][0][1])
        keyphasor = ChannelInfo.from_json(scan.strings[f"{keyphasor_topic}/info"][0][1])
        probes = ProbeSetup.from_description(info.channels, dict(info.extra))
        if len(set(info.units)) != 1:
            raise ValueError(f"probe channels must share one unit, got {list(info.units)}")
        dt, dt_k = info.sample_interval, keyphasor.sample_interval
        if not math.isclose(dt, dt_k, rel_tol=1e-9):
            raise ValueError(f"keyphasor sampled every {dt_k} s, probes every {dt} s")
        return ConditionMonitor(config, probes, keyphasor.channels, dt), info, keyphasor
    except (LayoutError, ValueError) as exc:
        raise UsageError(f"{scan.path}: cannot monitor this input: {exc}") from None


def monitor_scan(scan: BagScan, config: MonitorConfig, run: MonitorRun | None = None
                 ) -> Iterator[tuple[str, int, object]]:
    """Yield ``(topic, log_time ns, message)`` of what the FFT node publishes on this bag.

    The result topics are beside the input's (``/ns/probes`` → ``/ns/spectrum``). The
    descriptions come at the log time of ``probes/info``; each result set and its
    ``/diagnostics`` at the log time of the chunk that completed the block, the array stamped
    with that time (the node's clock under ``use_sim_time``). Chunks that do not follow their
    description are counted and skipped, as the node rejects them. ``run`` collects counts.
    """
    run = run if run is not None else MonitorRun()
    probes_topic, keyphasor_topic = find_input(scan)
    monitor, probe_info, keyphasor_info = _monitor_for(scan, probes_topic, keyphasor_topic,
                                                       config)
    run.probes_topic, run.block = probes_topic, monitor.block
    ns = probes_topic[:-len("probes")]
    infos = result_descriptions(monitor, probe_info)
    info_ids = {kind: info.info_id for kind, info in infos.items()}
    info_time = scan.strings[f"{probes_topic}/info"][0][0]
    for kind, info in infos.items():
        yield f"{ns}{kind}/info", info_time, info.to_msg()
    chunks = sorted([(t, 0, m) for t, m in scan.arrays[probes_topic]]
                    + [(t, 1, m) for t, m in scan.arrays[keyphasor_topic]],
                    key=lambda c: (c[0], c[1]))
    for log_time, stream, msg in chunks:
        info = (probe_info, keyphasor_info)[stream]
        push = (monitor.push_probes, monitor.push_keyphasor)[stream]
        try:
            chunk = unpack_waveform(msg, info)
            results = push(chunk.sequence, chunk.first_index, chunk.dt, chunk.data)
        except (LayoutError, ValueError) as exc:
            run.counts["rejected"] += 1
            run.last_rejection = f"{('probes', 'keyphasor')[stream]}: {exc}"
            continue
        run.counts["accepted"] += 1
        for result in results:
            for kind, out in result_messages(result, config.scaling, run.result_sets,
                                             info_ids).items():
                yield f"{ns}{kind}", log_time, out
            run.result_sets += 1
            hardware_id = f"{ns}{NODE_NAME}"
            statuses = [status(f"{NODE_NAME}: input", OK, f"{monitor.blocks} blocks",
                               input_values(monitor, run.counts, run.last_rejection),
                               hardware_id)]
            statuses += probe_statuses(NODE_NAME, hardware_id, monitor.probes.channels, result,
                                       config.scaling, config.orders)
            yield "/diagnostics", log_time, diagnostic_array(log_time * 1e-9, statuses)
            run.levels = {name: a.level for name, a in
                          zip(monitor.probes.channels, result.alarms, strict=True)}


def config_from_args(args: argparse.Namespace) -> MonitorConfig:
    """Return the :class:`MonitorConfig` of the command line (the FFT node's ranges).

    Raises :class:`UsageError` naming the option and its allowed range or choices.
    """
    values = {}
    defaults = MonitorConfig()
    for name, option in OPTION_NAMES.items():
        value = getattr(args, name)
        value = getattr(defaults, name) if value is None else value
        if name in PARAMETER_RANGES:
            lo, hi = PARAMETER_RANGES[name]
            if not lo <= value <= hi:
                raise UsageError(f"{option} {value:g}: must be in [{lo:g}, {hi:g}]")
        values[name] = tuple(value) if name == "orders" else value
    try:
        return MonitorConfig(**values)
    except ValueError as exc:
        raise UsageError(f"{_option_of(str(exc))}: {exc}") from None


def _option_of(reason: str) -> str:
    """Return the option a :class:`MonitorConfig` message is about (its first word)."""
    word = reason.split()[0]
    return OPTION_NAMES.get(word, "/".join(OPTION_NAMES.values()))


def cmd_monitor(args: argparse.Namespace) -> int:
    """Run ``rotor-sim monitor``."""
    path = Path(args.bag)
    if not path.is_file():
        raise UsageError(f"bag {path} does not exist (or is not a file)")
    out = check_out(Path(args.out), args.force)
    if out.resolve() == path.resolve():
        raise UsageError(f"--out {out} is the input bag")
    config = config_from_args(args)
    try:
        scan = scan_bag(path)
    except BagError as exc:
        raise UsageError(str(exc)) from None
    if scan.truncated:
        print(f"rotor-sim monitor: note: {scan.truncated}", file=sys.stderr)
    run = MonitorRun()
    messages = monitor_scan(scan, config, run)
    first = next(messages)  # the input's checks run before the file is created
    with BagWriter(out, overwrite=args.force) as bag:
        bag.add_metadata(MONITOR_METADATA, {
            "source": str(path.resolve()), "node": NODE_NAME, "block_samples": run.block,
            **{name: getattr(config, name) for name in OPTION_NAMES}})
        if RUN_METADATA in scan.metadata:
            bag.add_metadata(RUN_METADATA, scan.metadata[RUN_METADATA])
        for topic, log_time, msg in itertools.chain([first], messages):
            latched = topic.endswith("/info")
            depth = 1 if latched else (DIAGNOSTICS_QOS_DEPTH if topic == "/diagnostics"
                                       else RESULT_QOS_DEPTH)
            bag.add_topic(topic, type(msg), latched=latched, depth=depth)
            bag.write(topic, msg, log_time)
    levels = ", ".join(f"{n} {lv.name}" for n, lv in run.levels.items()) or "no block complete"
    print(f"{out}: {run.result_sets} result sets from {run.counts['accepted']} chunks of "
          f"{run.probes_topic} and its keyphasor ({run.counts['rejected']} rejected); "
          f"last levels: {levels}")
    return EXIT_OK
