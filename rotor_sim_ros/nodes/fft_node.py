"""FFT / condition-monitoring node (``docs/fft.md``).

Probe and keyphasor waveforms in; spectra, order vectors, orbits and diagnostics out. Wiring
only: parameters → :class:`~rotor_sim_ros.monitoring.ConditionMonitor` → publishers.
All topic names are relative (remappable) except ``/diagnostics``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import fields

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import (
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_msgs.msg import Float64MultiArray, String

from ..messages.diagnostics import OK, STALE, WARN, status
from ..messages.monitor_status import input_values, probe_statuses
from ..messages.qos import LATCHED, reliable
from ..messages.spectrum import result_descriptions, result_messages
from ..messages.waveform import ChannelInfo, LayoutError, unpack_waveform
from ..monitoring import (
    ANGLE_CHANNEL,
    PARAMETER_RANGES,
    SPEED_CHANNEL,
    ConditionMonitor,
    MonitorConfig,
    MonitorResult,
    ProbeSetup,
)
from ..monitoring.alarms import DANGER_FACTOR, Level
from ..monitoring.spectrum import AVERAGING, SCALINGS, WINDOWS
from .entry import (
    NODE_OPTIONS,
    ConfigurationError,
    declare,
    float_range,
    int_range,
    reject_unknown,
    run_node,
    warn_unknown_overrides,
)

#: Parameters that make up :class:`MonitorConfig`; changing any but the limits restarts it.
CONFIG_PARAMETERS = tuple(f.name for f in fields(MonitorConfig))
_DEFAULTS = MonitorConfig()
_RANGES = PARAMETER_RANGES
LIMIT_PARAMETERS = frozenset({"alarm_limit", "danger_limit"})


PARAMETERS = {
    "lines": (_DEFAULTS.lines, ParameterDescriptor(
        description="spectral lines from DC to fmax (block = lines·fs/fmax samples)",
        integer_range=int_range(*_RANGES["lines"]))),
    "fmax": (_DEFAULTS.fmax, ParameterDescriptor(
        description="upper frequency of the spectra, Hz (below the input's Nyquist frequency)",
        floating_point_range=float_range(*_RANGES["fmax"]))),
    "window": (_DEFAULTS.window, ParameterDescriptor(
        description=f"FFT window: {' | '.join(WINDOWS)} (flattop = HFT90D)")),
    "overlap": (_DEFAULTS.overlap, ParameterDescriptor(
        description="fraction of a block shared with the next one",
        floating_point_range=float_range(*_RANGES["overlap"]))),
    "averaging": (_DEFAULTS.averaging, ParameterDescriptor(
        description=f"spectrum averaging: {' | '.join(AVERAGING)}")),
    "averages": (_DEFAULTS.averages, ParameterDescriptor(
        description="spectra per linear average / exponential time constant in blocks",
        integer_range=int_range(*_RANGES["averages"]))),
    "scaling": (_DEFAULTS.scaling, ParameterDescriptor(
        description=f"amplitude scaling on the wire (metres): {' | '.join(SCALINGS)}")),
    "orders": (list(_DEFAULTS.orders), ParameterDescriptor(
        description="orders of running speed for the synchronous vectors and orbits")),
    "alarm_limit": (_DEFAULTS.alarm_limit, ParameterDescriptor(
        description="direct pk-pk alarm (WARN) limit, m; 0 = API 617 limit at running speed",
        floating_point_range=float_range(*_RANGES["alarm_limit"]))),
    "danger_limit": (_DEFAULTS.danger_limit, ParameterDescriptor(
        description=f"direct pk-pk danger (ERROR) limit, m; 0 = {DANGER_FACTOR}× alarm limit",
        floating_point_range=float_range(*_RANGES["danger_limit"]))),
    "diagnostic_period": (1.0, ParameterDescriptor(
        description="period of /diagnostics, s", read_only=True,
        floating_point_range=float_range(0.05, 60.0))),
    "qos_depth": (50, ParameterDescriptor(
        description="history depth of the reliable probes/keyphasor subscriptions",
        read_only=True, integer_range=int_range(1, 10000))),
}


class FftNode(Node):
    """Condition monitoring of the ``probes`` and ``keyphasor`` waveform topics."""

    def __init__(self, **kwargs) -> None:
        super().__init__("fft", **NODE_OPTIONS, **kwargs)
        for name, (default, descriptor) in PARAMETERS.items():
            declare(self, name, default, descriptor)
        try:
            self._config = self._config_with({})
        except (ValueError, TypeError) as exc:
            raise ConfigurationError(f"parameters: {exc}") from None
        self._probe_info: ChannelInfo | None = None
        self._probes: ProbeSetup | None = None
        self._keyphasor_info: ChannelInfo | None = None
        self._monitor: ConditionMonitor | None = None
        self._last: MonitorResult | None = None
        # why no monitor runs: (level, text); STALE while waiting for input descriptions
        self._problem: tuple[bytes, str] = (STALE, "waiting for probes/info and keyphasor/info")
        self._warning = ""  # last input problem since the last published block
        self._counts = {"accepted": 0, "rejected": 0, "unprocessed": 0}
        self._last_rejection = ""
        self._sequence = 0
        self._info_ids: dict[str, int] = {}  # of the descriptions this node publishes
        data_qos = reliable(self.get_parameter("qos_depth").value)
        kinds = ("spectrum", "full_spectrum", "vectors", "orbits")
        self._pub = {k: self.create_publisher(Float64MultiArray, k, 10) for k in kinds}
        self._info_pub = {k: self.create_publisher(String, f"{k}/info", LATCHED) for k in kinds}
        self._diagnostics = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.create_subscription(Float64MultiArray, "probes", self._on_probes, data_qos)
        self.create_subscription(String, "probes/info", self._on_probes_info, LATCHED)
        self.create_subscription(Float64MultiArray, "keyphasor", self._on_keyphasor, data_qos)
        self.create_subscription(String, "keyphasor/info", self._on_keyphasor_info, LATCHED)
        self.create_timer(self.get_parameter("diagnostic_period").value,
                          self._publish_diagnostics)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        warn_unknown_overrides(self)

    # -- parameters ---------------------------------------------------------------------------
    def _config_with(self, changes: dict[str, object]) -> MonitorConfig:
        values = {n: changes.get(n, self.get_parameter(n).value) for n in CONFIG_PARAMETERS}
        values["orders"] = tuple(float(o) for o in values["orders"])
        return MonitorConfig(**values)

    def _check_parameters(self, params: list[Parameter]) -> SetParametersResult:
        unknown = reject_unknown(self, params)
        if unknown is not None:
            return unknown
        try:
            config = self._config_with({p.name: p.value for p in params})
            if self._probe_info is not None:
                config.block_length(self._probe_info.sample_interval)
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, params: list[Parameter]) -> None:
        names = {p.name for p in params} & set(CONFIG_PARAMETERS)
        if not names:
            return
        self._config = self._config_with({})
        if names <= LIMIT_PARAMETERS and self._monitor is not None:
            self._monitor.set_limits(self._config.limits())
        else:
            self._rebuild()

    # -- input descriptions ---------------------------------------------------------------------
    def _on_probes_info(self, msg: String) -> None:
        try:
            info = ChannelInfo.from_msg(msg)
            probes = ProbeSetup.from_description(info.channels, dict(info.extra))
            if len(set(info.units)) != 1:
                raise ValueError(f"probe channels must share one unit, got {list(info.units)}")
        except (LayoutError, ValueError, TypeError) as exc:
            self._reject(f"probes/info: {exc}")
            return
        if info == self._probe_info:
            return  # a republished description changes nothing
        self._probe_info, self._probes = info, probes
        self._rebuild()

    def _on_keyphasor_info(self, msg: String) -> None:
        try:
            info = ChannelInfo.from_msg(msg)
            missing = {ANGLE_CHANNEL, SPEED_CHANNEL} - set(info.channels)
            if missing:
                raise ValueError(f"lacks channels {sorted(missing)}")
        except (LayoutError, ValueError) as exc:
            self._reject(f"keyphasor/info: {exc}")
            return
        if info == self._keyphasor_info:
            return
        self._keyphasor_info = info
        self._rebuild()

    def _rebuild(self) -> None:
        self._monitor, self._last = None, None
        if self._probe_info is None or self._keyphasor_info is None:
            return
        dt, dt_k = self._probe_info.sample_interval, self._keyphasor_info.sample_interval
        try:
            if not math.isclose(dt, dt_k, rel_tol=1e-9):
                raise ValueError(f"keyphasor sampled every {dt_k} s, probes every {dt} s")
            self._monitor = ConditionMonitor(self._config, self._probes,
                                             self._keyphasor_info.channels, dt)
        except ValueError as exc:
            self._problem = (WARN, f"cannot monitor this input: {exc}")
            self.get_logger().error(self._problem[1])
            return
        self._problem = (OK, "")
        self._publish_infos()
        m = self._monitor
        self.get_logger().info(
            f"monitoring {len(self._probes.channels)} probes at {1.0 / dt:g} Hz: blocks of "
            f"{m.block} samples every {m.hop}, df {m.df:g} Hz, {self._config.window} window, "
            f"{self._config.scaling} scaling")

    def _publish_infos(self) -> None:
        infos = result_descriptions(self._monitor, self._probe_info)
        self._info_ids = {kind: info.info_id for kind, info in infos.items()}
        for kind, info in infos.items():
            self._info_pub[kind].publish(info.to_msg())

    # -- data -----------------------------------------------------------------------------------
    def _on_probes(self, msg: Float64MultiArray) -> None:
        self._on_chunk("probes", msg, self._probe_info, ConditionMonitor.push_probes)

    def _on_keyphasor(self, msg: Float64MultiArray) -> None:
        self._on_chunk("keyphasor", msg, self._keyphasor_info, ConditionMonitor.push_keyphasor)

    def _on_chunk(self, topic: str, msg: Float64MultiArray, info: ChannelInfo | None,
                  push: Callable[[ConditionMonitor, int, int, float, np.ndarray],
                                 list[MonitorResult]]) -> None:
        if self._monitor is None:
            self._counts["unprocessed"] += 1
            return
        resets = sum(self._monitor.discontinuities.values())
        try:
            chunk = unpack_waveform(msg, info)
            results = push(self._monitor, chunk.sequence, chunk.first_index, chunk.dt,
                           chunk.data)
        except (LayoutError, ValueError) as exc:
            self._reject(f"{topic}: {exc}")
            return
        self._counts["accepted"] += 1
        if sum(self._monitor.discontinuities.values()) > resets:
            self._warn(f"{topic}: discontinuity at sample {chunk.first_index} (sequence "
                       f"{chunk.sequence}): buffer and averages reset")
        for result in results:
            self._publish(result)

    def _reject(self, reason: str) -> None:
        self._counts["rejected"] += 1
        self._last_rejection = reason
        self._warn(f"rejected {reason}")

    def _warn(self, text: str) -> None:
        self.get_logger().warning(text, throttle_duration_sec=5.0)
        first = not self._warning
        self._warning = text
        if first:
            self._publish_diagnostics()

    def _publish(self, r: MonitorResult) -> None:
        messages = result_messages(r, self._config.scaling, self._sequence, self._info_ids)
        self._sequence += 1
        for kind, msg in messages.items():
            self._pub[kind].publish(msg)
        changed = self._last is None or any(
            a.level != b.level for a, b in zip(r.alarms, self._last.alarms, strict=True))
        self._last, self._warning = r, ""
        if changed:
            for name, a in zip(self._probes.channels, r.alarms, strict=True):
                text = f"{name}: {a.level.name}: {a.message}"
                if a.level == Level.OK:
                    self.get_logger().info(text)
                else:
                    self.get_logger().warning(text)
            self._publish_diagnostics()

    # -- diagnostics ----------------------------------------------------------------------------
    def _publish_diagnostics(self) -> None:
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status = [self._input_status()] + self._probe_statuses()
        self._diagnostics.publish(array)

    def _status(self, name: str, level: bytes, message: str,
                values: dict[str, object]) -> DiagnosticStatus:
        return status(f"{self.get_name()}: {name}", level, message, values,
                      self.get_fully_qualified_name())

    def _input_status(self) -> DiagnosticStatus:
        m = self._monitor
        values = input_values(m, self._counts, self._last_rejection)
        if self._warning:
            level, message = WARN, self._warning
        elif m is None:
            level, message = self._problem
        elif self._last is None:
            level, message = STALE, "waiting for the first block"
        else:
            level, message = OK, f"{m.blocks} blocks"
        return self._status("input", level, message, values)

    def _probe_statuses(self) -> list[DiagnosticStatus]:
        if self._last is None:
            return []
        return probe_statuses(self.get_name(), self.get_fully_qualified_name(),
                              self._probes.channels, self._last, self._config.scaling,
                              self._config.orders)


def main(args: list[str] | None = None) -> None:
    """Run the FFT node until shutdown; exit status 1 if it cannot start."""
    run_node(FftNode, "fft", args)


if __name__ == "__main__":
    main()
