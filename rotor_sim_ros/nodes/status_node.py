"""Status node: a terminal summary of the running simulation, once per second.

Subscribes to ``probes`` (+ ``probes/info``), ``/diagnostics`` and, if the FFT node runs,
``vectors`` (+ ``vectors/info``); in a namespace (a machine of a fleet, ``nodes/fleet.py``) it
shows the status of the simulator in the same namespace only. Each block shows the simulator's
sim time, achieved and target real-time factor and state on its first line, then a table with
a column per probe: the overall (direct) amplitude in µm peak-to-peak over the last whole
revolutions spanning at least ``window`` s, and the FFT's 1X amplitude in µm peak-to-peak. The
table wraps its columns to the terminal's width (80 when it is unknown), so every probe's
overall and 1X stay visible. µm are display units only; the topics carry metres. On a terminal
the block is redrawn in place; otherwise it is printed once per period.
"""

from __future__ import annotations

import math
import shutil
import sys
import threading
from collections import deque
from typing import TextIO

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import Float64MultiArray, String

from ..messages.diagnostics import ERROR, LEVEL_NAMES, OK, find_simulator_status, status_values
from ..messages.qos import LATCHED, reliable
from ..messages.spectrum import TableInfo, unpack_result
from ..messages.waveform import ChannelInfo, LayoutError, unpack_waveform
from ..monitoring.spectrum import scale_peak
from ..monitoring.vectors import direct_pkpk
from .entry import (
    NODE_OPTIONS,
    declare,
    float_range,
    reject_unknown,
    run_node,
    warn_unknown_overrides,
)

MAX_WINDOW = 2.0  # s of probe samples kept


def amplitude_window(window: float, speed: float | None) -> tuple[float, int]:
    """Return the span (s) to evaluate the overall amplitude over, and its whole revolutions.

    The span is the fewest whole revolutions lasting at least ``window`` s (at least one), or
    ``window`` itself (0 revolutions) when the speed (rad/s) is unknown or not positive; it is
    capped at :data:`MAX_WINDOW`.
    """
    if speed is None or not speed > 0:
        return window, 0
    period = 2.0 * math.pi / speed
    revolutions = max(1, math.ceil(window / period - 1e-9))
    span = revolutions * period
    if span > MAX_WINDOW:
        revolutions = max(1, int(MAX_WINDOW // period))
        span = min(revolutions * period, MAX_WINDOW)
    return span, revolutions


def overall_pk_pk(samples: np.ndarray) -> np.ndarray:
    """Return the peak-to-peak value of every row of ``samples`` (channels × samples)."""
    if samples.shape[1] == 0:
        return np.full(samples.shape[0], math.nan)
    return direct_pkpk(samples)


WIDTH = 80
"""Columns of the status block when the terminal's width is unknown (not a terminal)."""
_VALUE = 7  # characters of one amplitude column, "12345.6"


def _cell(value: float | None, width: int) -> str:
    text = "n/a" if value is None or not math.isfinite(value) else f"{value * 1e6:.1f}"
    return text.rjust(width)


def probe_table(pk_pk: dict[str, float], one_x: dict[str, float] | None,
                over: str, width: int = WIDTH) -> list[str]:
    """Lay out the overall and 1X amplitude (m pk-pk) of every probe in ``width`` columns.

    A header row of probe names, then the ``overall`` and ``1X`` rows in µm pk-pk (display
    units), one column per probe; probes that do not fit the width continue in another such
    block below. ``over`` names the span of the overall amplitude (``5 rev``); a probe without
    an FFT 1X reads ``n/a``.
    """
    label = f"µm pk-pk ({over})"
    rows = ("overall", "1X")
    lw = max(len(label), *(len(r) for r in rows))
    names = list(pk_pk)
    lines: list[str] = []
    start = 0
    while start < len(names):
        group, used = [], lw
        for name in names[start:]:
            w = 1 + max(_VALUE, len(name))
            if group and used + w > width:
                break
            group.append((name, w))
            used += w
        lines.append(label.ljust(lw) + "".join(n.rjust(w) for n, w in group))
        lines.append("overall".ljust(lw) + "".join(_cell(pk_pk[n], w) for n, w in group))
        lines.append("1X".ljust(lw) + "".join(
            _cell(None if one_x is None else one_x.get(n), w) for n, w in group))
        start += len(group)
    return lines


def format_status(simulator: dict[str, str] | None, pk_pk: dict[str, float] | None,
                  window: tuple[float, int], one_x: dict[str, float] | None,
                  width: int = WIDTH) -> list[str]:
    """Compose the status block: a line on the run, then the probes' amplitude table.

    Parameters
    ----------
    simulator : dict or None
        The simulator's status: its key/values plus ``level`` and ``message``; ``None`` if no
        diagnostics arrived yet.
    pk_pk : dict or None
        Probe name → overall amplitude, m pk-pk; ``None`` while waiting for probe data.
    window : (float, int)
        The span (s) and whole revolutions the amplitudes were computed over.
    one_x : dict or None
        Probe name → 1X amplitude, m pk-pk, from the FFT node (``None``: not available).
    width : int
        Terminal columns; the table wraps its probe columns to fit (:func:`probe_table`).

    Returns
    -------
    list of str
        The lines, amplitudes in µm pk-pk (display units).

    """
    parts = []
    if simulator is None:
        parts.append("waiting for the simulator's /diagnostics")
    else:
        parts.append(f"t {float(simulator.get('sim_time', 'nan')):.3f} s")
        parts.append(f"RTF {simulator.get('real_time_factor', 'n/a')} "
                     f"(target {simulator.get('target_real_time_factor', '?')})")
        state, level = simulator.get("state", "?"), simulator.get("level", "?")
        if level == LEVEL_NAMES[ERROR]:
            state += f" ({simulator.get('message', '')})"
        elif level != LEVEL_NAMES[OK]:
            state += f" ({level})"
        parts.append(state)
    if pk_pk is None:
        parts.append("waiting for probes")
        return ["  ".join(parts)]
    span, revolutions = window
    over = f"last {revolutions} rev" if revolutions else f"last {span:.2f} s"
    return ["  ".join(parts)] + probe_table(pk_pk, one_x, over, width)


class Display:
    """Writes the status block: redrawn in place on a terminal, printed otherwise.

    :meth:`message` prints other text (e.g. child process output) above the block.
    Thread-safe.
    """

    def __init__(self, stream: TextIO | None = None):
        self.stream = stream or sys.stdout
        self.tty = self.stream.isatty()
        self._lines: list[str] = []
        self._lock = threading.Lock()

    @property
    def width(self) -> int:
        """Columns to lay the block out in: the terminal's, else :data:`WIDTH`."""
        return shutil.get_terminal_size().columns if self.tty else WIDTH

    def _home(self) -> str:
        """Escape sequence back to the start of the drawn block, clearing it."""
        up = len(self._lines) - 1
        return ("\r" if up <= 0 else f"\x1b[{up}F") + "\x1b[J" if self._lines else ""

    def _draw(self) -> str:
        width = self.width
        return "\n".join(line if len(line) < width else line[:max(width - 2, 1)] + "…"
                         for line in self._lines)

    def status(self, lines: list[str]) -> None:
        """Show a new status block."""
        with self._lock:
            if self.tty:
                home = self._home()
                self._lines = list(lines)
                self.stream.write(home + self._draw())
            else:
                self.stream.write("\n".join(lines) + "\n")
            self.stream.flush()

    def message(self, text: str) -> None:
        """Print a line of other output without garbling the status block."""
        with self._lock:
            if self.tty and self._lines:
                self.stream.write(self._home() + text + "\n" + self._draw())
            else:
                self.stream.write(text + "\n")
            self.stream.flush()

    def close(self) -> None:
        """End the status block on a terminal."""
        with self._lock:
            if self.tty and self._lines:
                self.stream.write("\n")
                self.stream.flush()
            self._lines = []


class StatusNode(Node):
    """Prints the state of the simulation once per ``period`` (node ``status``)."""

    def __init__(self, display: Display | None = None, **kwargs) -> None:
        super().__init__("status", **NODE_OPTIONS, **kwargs)
        declare(self, "period", 1.0, ParameterDescriptor(
            description="seconds (wall clock) between status lines", read_only=True,
            floating_point_range=float_range(0.1, 60.0)))
        declare(self, "window", 0.1, ParameterDescriptor(
            description="minimum span of the overall amplitude, s (whole revolutions)",
            read_only=True,
            floating_point_range=float_range(0.001, MAX_WINDOW)))
        self.add_on_set_parameters_callback(
            lambda params: reject_unknown(self, params) or SetParametersResult(successful=True))
        warn_unknown_overrides(self)
        self.display = display or Display()
        self._window = self.get_parameter("window").value
        self._probe_info: ChannelInfo | None = None
        self._chunks: deque[np.ndarray] = deque()
        self._samples = 0
        self._next_index: int | None = None
        self._simulator: dict[str, str] | None = None
        ns = self.get_namespace()
        self._simulator_id = None if ns == "/" else f"{ns}/simulator"
        self._vectors_info: TableInfo | None = None
        self._one_x: dict[str, float] | None = None
        # a display may drop chunks: sensor-data QoS never holds the simulator back
        self.create_subscription(Float64MultiArray, "probes", self._on_probes,
                                 qos_profile_sensor_data)
        self.create_subscription(String, "probes/info", self._on_probes_info, LATCHED)
        self.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 10)
        self.create_subscription(Float64MultiArray, "vectors", self._on_vectors,
                                 reliable(10))
        self.create_subscription(String, "vectors/info", self._on_vectors_info, LATCHED)
        self.create_timer(self.get_parameter("period").value, self._show,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _on_probes_info(self, msg: String) -> None:
        try:
            info = ChannelInfo.from_msg(msg)
        except LayoutError as exc:
            self.get_logger().warning(f"probes/info: {exc}", throttle_duration_sec=10.0)
            return
        if info != self._probe_info:
            self._probe_info = info
            self._chunks.clear()
            self._samples, self._next_index = 0, None

    def _on_probes(self, msg: Float64MultiArray) -> None:
        if self._probe_info is None:
            return
        try:
            chunk = unpack_waveform(msg, self._probe_info)
        except LayoutError as exc:
            self.get_logger().warning(f"probes: {exc}", throttle_duration_sec=10.0)
            return
        if chunk.first_index != self._next_index:  # start, lost chunk or reset: start over
            self._chunks.clear()
            self._samples = 0
        self._next_index = chunk.first_index + chunk.data.shape[1]
        self._chunks.append(chunk.data.copy())
        self._samples += chunk.data.shape[1]
        keep = MAX_WINDOW / chunk.dt
        while self._chunks and self._samples - self._chunks[0].shape[1] >= keep:
            self._samples -= self._chunks.popleft().shape[1]

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        status = find_simulator_status(msg, self._simulator_id)
        if status is not None:
            values = status_values(status)
            values.update(level=LEVEL_NAMES.get(status.level, "?"), message=status.message)
            self._simulator = values

    def _on_vectors_info(self, msg: String) -> None:
        try:
            self._vectors_info = TableInfo.from_msg(msg)
        except LayoutError as exc:
            self.get_logger().warning(f"vectors/info: {exc}", throttle_duration_sec=10.0)

    def _on_vectors(self, msg: Float64MultiArray) -> None:
        info = self._vectors_info
        if info is None or "1X_amplitude" not in info.fields:
            return
        try:
            frame = unpack_result("vectors", msg, info)
        except LayoutError:
            return
        column = info.fields.index("1X_amplitude")
        try:  # the vectors' scaling to pk-pk (sinusoidal components)
            factor = 2.0 / float(scale_peak(1.0, info.scaling))
        except ValueError:
            factor = math.nan
        self._one_x = {name: float(frame.values[r, column]) * factor
                       for r, name in enumerate(info.channels)}

    def pk_pk(self) -> tuple[dict[str, float] | None, tuple[float, int]]:
        """Overall amplitude per probe (m pk-pk) over the recent samples, and the span used."""
        speed = None
        if self._simulator is not None:
            try:
                speed = float(self._simulator.get("speed", "nan"))
            except ValueError:
                speed = None
        window = amplitude_window(self._window, speed)
        if self._probe_info is None or not self._chunks:
            return None, window
        data = np.concatenate(list(self._chunks), axis=1)
        n = max(1, min(data.shape[1], round(window[0] / self._probe_info.sample_interval)))
        values = overall_pk_pk(data[:, -n:])
        return dict(zip(self._probe_info.channels, values.tolist(), strict=True)), window

    def _show(self) -> None:
        pk_pk, window = self.pk_pk()
        self.display.status(format_status(self._simulator, pk_pk, window, self._one_x,
                                          self.display.width))

    def destroy_node(self) -> None:
        """End the status line, then destroy the node."""
        self.display.close()
        super().destroy_node()


def main(args: list[str] | None = None) -> None:
    """Run the status node until Ctrl-C."""
    run_node(StatusNode, "status", args)


if __name__ == "__main__":
    main()
