"""Simulator node: the rotor model integrated live and streamed as waveform chunks.

Wiring only (``docs/topics.md``): parameters → :class:`~rotor_sim_ros.core.simulation.Simulation`
+ :class:`~rotor_sim_ros.core.output.OutputStage` + :class:`~rotor_sim_ros.messages.streams.
OutputStreams` → publishers. A worker thread owns the simulation: it integrates one chunk, resamples
it, publishes every stream and ``/clock``, and paces itself to the wall clock. Services and
parameter changes reach it as commands that it runs between chunks, so the stream stays gap-free
and in order whatever is changed live. Data topics are relative (remappable); ``/clock`` and
``/diagnostics`` are absolute.
"""

from __future__ import annotations

import math
import threading
import time
import traceback
from collections.abc import Callable

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import (
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import Float64MultiArray, String
from std_srvs.srv import Trigger

from ..core.modelfile import load_model
from ..core.output import OutputStage
from ..core.scenario import Event, Scenario, check_scenario, check_speed
from ..core.scenariofile import load_scenario
from ..core.schema import ModelFileError
from ..core.simulation import METHODS, Simulation
from ..messages import qos
from ..messages.diagnostics import (
    OK,
    WARN,
    clock_message,
    diagnostic_array,
    simulator_status,
)
from ..messages.session import SimulatorSession
from ..messages.status import Controls
from ..paths import resolve_model, resolve_scenario
from .entry import ConfigurationError, declare, float_range, int_range, run_node
from .transport import use_package_transport_profile

DEFAULT_MODEL = "compressor8_tpb"  # when neither the parameter nor the scenario names one
MAX_SPEED = 1.0e4  # rad/s
MAX_SPEED_RATE = 1.0e5  # rad/s²
COMMAND_TIMEOUT = 60.0  # s a service waits for the worker (at most one chunk in progress)



PARAMETERS = {
    "model": ("", ParameterDescriptor(
        description="model name in <config>/models or path to a model file; '' = the "
                    f"scenario's model if it names one, else {DEFAULT_MODEL}",
        read_only=True)),
    "scenario": ("api_baseline", ParameterDescriptor(
        description="scenario name in <config>/scenarios or path; '' = none (no events)",
        read_only=True)),
    "method": ("rosw", ParameterDescriptor(
        description="integration method: rosw (fast: Craig-Bampton + Rosenbrock-W) | rk4 "
                    "(the paper's: full model, RK4 at the model's dt)", read_only=True)),
    "dt": (0.0, ParameterDescriptor(
        description="integrator step, s; 0 = the method's default (rosw 1/6400 s, rk4 the "
                    "model's)", read_only=True, floating_point_range=float_range(0.0, 1.0e-3))),
    "sample_rate": (25600.0, ParameterDescriptor(
        description="output sample rate, Hz (uniform sampling)", read_only=True,
        floating_point_range=float_range(1.0, 1.0e6))),
    "samples_per_rev": (0, ParameterDescriptor(
        description="synchronous sampling: samples per revolution (>= 4); 0 = uniform at "
                    "sample_rate", read_only=True, integer_range=int_range(0, 4096))),
    "chunk_duration": (0.05, ParameterDescriptor(
        description="sim time per published chunk, s (rounded to whole integrator steps)",
        read_only=True, floating_point_range=float_range(0.005, 1.0))),
    "real_time_factor": (1.0, ParameterDescriptor(
        description="target sim time per wall time; 0 = as fast as possible",
        floating_point_range=float_range(0.0, 100.0))),
    "qos_depth": (50, ParameterDescriptor(
        description="history depth of the reliable data publishers", read_only=True,
        integer_range=int_range(1, 10000))),
    "seed": (0, ParameterDescriptor(
        description="seed of the probe noise", read_only=True,
        integer_range=int_range(0, 2**31 - 1))),
    "speed_rate": (100.0, ParameterDescriptor(
        description="ramp rate of speed changes made with the speed parameter, rad/s² (> 0)",
        floating_point_range=float_range(0.0, MAX_SPEED_RATE))),
}
"""Parameters known before the model is loaded: name → (default, descriptor)."""

CONTROL_DESCRIPTIONS = {
    "unbalance_nodes": "shaft nodes of the unbalance table (0-based; the model's and the "
                       "scenario's), reported",
    "unbalance_magnitudes": "unbalance per node of unbalance_nodes, kg·m (each >= 0)",
    "unbalance_phases_deg": "unbalance phase per node of unbalance_nodes, degrees",
    "speed": f"target shaft speed, rad/s (0, {MAX_SPEED:g}]; reached at speed_rate",
}


def _plain(value: object) -> object:
    """Return a parameter value for a log line (arrays as lists)."""
    return value if isinstance(value, str | int | float | bool) else list(value)


class _Command:
    """A function run by the worker between chunks; the caller may wait for its result."""

    def __init__(self, fn: Callable[[], object]):
        self.fn = fn
        self.done = threading.Event()
        self.result: object = None
        self.error: BaseException | None = None

    def run(self) -> None:
        try:
            self.result = self.fn()
        except Exception as exc:  # handed back to the waiting caller
            self.error = exc
        self.done.set()


class SimulatorNode(Node):
    """Live simulation of one machine model (node ``simulator``, ``docs/topics.md``)."""

    def __init__(self, **kwargs) -> None:
        self._started = time.monotonic()
        super().__init__("simulator", **kwargs)
        try:
            self._configure()
        except ConfigurationError:
            self.destroy_node()
            raise
        self._worker.start()

    # -- configuration --------------------------------------------------------------------------
    def _configure(self) -> None:
        for name, (default, descriptor) in PARAMETERS.items():
            declare(self, name, default, descriptor)
        p = {name: self.get_parameter(name).value for name in PARAMETERS}
        if p["method"] not in METHODS:
            raise ConfigurationError(f"parameter method = {p['method']!r}: allowed "
                                     f"{' | '.join(sorted(METHODS))}")
        self.scenario, model_path, self.model_origin = self._load_scenario(p["model"],
                                                                           p["scenario"])
        try:
            model = load_model(model_path)
            if self.scenario is not None:
                check_scenario(self.scenario, model, f"scenario {p['scenario']!r}")
        except ModelFileError as exc:
            raise ConfigurationError(str(exc)) from None
        try:
            self.sim = Simulation(model, self.scenario, method=p["method"],
                                  dt=p["dt"] or None, seed=p["seed"])
        except ValueError as exc:
            raise ConfigurationError(f"parameter dt or model {model.name!r}: {exc}") from None
        try:
            if p["samples_per_rev"] > 0:
                self.stage = OutputStage(self.sim, None, samples_per_rev=p["samples_per_rev"])
            else:
                self.stage = OutputStage(self.sim, p["sample_rate"])
        except ValueError as exc:
            raise ConfigurationError(f"parameter samples_per_rev/sample_rate: {exc}") from None
        self.session = SimulatorSession(self.sim, self.stage, p["chunk_duration"],
                                        p["real_time_factor"])
        self.session.start(self._started)
        initial, self._overrides = self._declare_controls()
        self.session.initial = self.session.controls = initial

        data_qos = qos.reliable(p["qos_depth"])
        self._data_pub = {s.topic: self.create_publisher(Float64MultiArray, s.topic, data_qos)
                          for s in self.session.streams.streams}
        for topic, msg in self.session.streams.info_messages():
            self.create_publisher(String, topic, qos.LATCHED).publish(msg)
        self._clock_pub = self.create_publisher(ClockMsg, "/clock", qos.CLOCK)
        self._diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        # services wait for the worker (at most the chunk in progress): in their own group, a
        # multi-threaded executor keeps diagnostics and parameters served meanwhile
        services = MutuallyExclusiveCallbackGroup()
        for name, handler in (("pause", self._on_pause), ("resume", self._on_resume),
                              ("reset", self._on_reset), ("trigger_event", self._on_trigger)):
            self.create_service(Trigger, f"~/{name}", handler, callback_group=services)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self.create_timer(1.0, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._sync_guard = self.create_guard_condition(self._sync_parameters)

        # worker state (touched by the worker thread only, except where noted)
        self._cond = threading.Condition()  # guards _commands, _stopping, _param_changes
        self._commands: list[_Command] = []
        self._stopping = False
        self._param_changes = 0  # queued parameter commands not yet applied
        self._syncing = False  # executor thread: a parameter update made by the node itself
        self._paused = False
        self._error: str | None = None
        self._status = simulator_status(model.name, OK, "starting", {})
        self._apply_overrides()
        self._update_status()
        self._worker = threading.Thread(target=self._run, name="simulator-worker", daemon=True)
        self._log_start(p)

    def _load_scenario(self, model: str, scenario: str) -> tuple[Scenario | None, str, str]:
        """Return the scenario, the model file to run and where that choice came from."""
        loaded = None
        if scenario:
            try:
                loaded = load_scenario(resolve_scenario(scenario), resolve_model)
            except FileNotFoundError as exc:
                raise ConfigurationError(f"parameter scenario: {exc}") from None
            except ModelFileError as exc:
                raise ConfigurationError(str(exc)) from None
        if not model:
            if loaded is not None and loaded.model is not None:
                return loaded, loaded.model, f"scenario {loaded.name}"
            model = DEFAULT_MODEL
        try:
            return loaded, str(resolve_model(model)), "parameter model"
        except FileNotFoundError as exc:
            raise ConfigurationError(f"parameter model: {exc}") from None

    def _declare_controls(self) -> tuple[Controls, dict[str, object]]:
        """Declare the model-dependent parameters.

        Returns the initial controls and the start-up values that differ from the model's or
        scenario's (applied again after every reset).
        """
        initial = self.session.initial  # the model's and scenario's
        defaults = {"unbalance_nodes": list(self.session.nodes),
                    "unbalance_magnitudes": list(initial.magnitudes),
                    "unbalance_phases_deg": list(initial.phases_deg), "speed": initial.speed}
        kinds = {"unbalance_nodes": Parameter.Type.INTEGER_ARRAY,
                 "unbalance_magnitudes": Parameter.Type.DOUBLE_ARRAY,
                 "unbalance_phases_deg": Parameter.Type.DOUBLE_ARRAY}
        for name, default in defaults.items():
            descriptor = ParameterDescriptor(description=CONTROL_DESCRIPTIONS[name],
                                             read_only=name == "unbalance_nodes")
            if name == "speed":
                descriptor.floating_point_range = float_range(0.0, MAX_SPEED)
            # rclpy cannot infer the type of an empty list: declare it typed and unset
            value = default if default != [] else kinds[name]
            declare(self, name, value, descriptor, ignore_override=name == "unbalance_nodes")
        values = {n: self._value(n) for n in defaults if n != "unbalance_nodes"}
        problem = self._control_problem(values, self.get_parameter("speed_rate").value)
        if problem:
            raise ConfigurationError(problem)
        overrides = {n: v for n, v in values.items() if v != defaults[n]}
        started = Controls(tuple(values["unbalance_magnitudes"]),
                           tuple(values["unbalance_phases_deg"]), values["speed"])
        return started, overrides

    def _value(self, name: str) -> object:
        """Return a control parameter's value (the unbalance arrays as lists, unset: empty)."""
        value = self.get_parameter(name).value
        return list(value or ()) if name.startswith("unbalance_") else value

    def _control_problem(self, values: dict[str, object], speed_rate: float) -> str | None:
        """Why live control values are not acceptable (``None``: they are)."""
        n = len(self.session.nodes)
        for name in ("unbalance_magnitudes", "unbalance_phases_deg"):
            if name not in values:
                continue
            v = list(values[name] or [])
            if len(v) != n:
                return (f"{name} has {len(v)} values: must have one per unbalance node "
                        f"{list(self.session.nodes)} ({n} values, see unbalance_nodes)")
            for i, x in enumerate(v):
                if not math.isfinite(x) or (name == "unbalance_magnitudes" and x < 0):
                    allowed = ">= 0 kg·m, finite" if name == "unbalance_magnitudes" else \
                        "a finite angle in degrees"
                    return f"{name}[{i}] = {x}: must be {allowed}"
        if not speed_rate > 0:
            return f"speed_rate = {speed_rate}: must be in (0, {MAX_SPEED_RATE:g}] rad/s²"
        if "speed" in values:
            speed = values["speed"]
            if not 0 < speed <= MAX_SPEED:
                return f"speed = {speed}: must be in (0, {MAX_SPEED:g}] rad/s"
            try:
                check_speed(self.sim.model, speed, "parameter", "speed")
            except ModelFileError as exc:
                return str(exc)
        return None

    def _log_start(self, p: dict[str, object]) -> None:
        sim, stage = self.sim, self.stage
        sampling = (f"{p['samples_per_rev']} samples/rev" if p["samples_per_rev"]
                    else f"{stage.sample_rate:g} Hz")
        rtf = p["real_time_factor"]
        self.get_logger().info(
            f"model {sim.model.name} (from the {self.model_origin}), scenario "
            f"{self.scenario.name if self.scenario else 'none'}, method {sim.method}, "
            f"dt {sim.dt:.6g} s, output {sampling}, chunk {self.session.chunk_sim_time:.6g} s "
            f"({self.session.n_steps} steps), real-time factor {rtf:g}"
            f"{' (as fast as possible)' if rtf == 0 else ''}; streams: "
            + ", ".join(f"{s.topic} ({len(s.info.channels)})"
                        for s in self.session.streams.streams))

    # -- commands: executor thread → worker ------------------------------------------------------
    def _submit(self, fn: Callable[[], object], parameter: bool = False) -> _Command:
        command = _Command(fn)
        with self._cond:
            self._commands.append(command)
            if parameter:
                self._param_changes += 1
            self._cond.notify_all()
        return command

    def _call(self, fn: Callable[[], tuple[bool, str]]) -> tuple[bool, str]:
        command = self._submit(fn)
        if not command.done.wait(COMMAND_TIMEOUT):
            return False, f"the simulator did not answer within {COMMAND_TIMEOUT:g} s"
        if command.error is not None:
            return False, f"failed: {command.error}"
        return command.result

    # -- parameters --------------------------------------------------------------------------
    def _check_parameters(self, params: list[Parameter]) -> SetParametersResult:
        values = {p.name: (list(p.value or ()) if p.name.startswith("unbalance_") else p.value)
                  for p in params if p.name in CONTROL_DESCRIPTIONS}
        rate = next((p.value for p in params if p.name == "speed_rate"),
                    self.get_parameter("speed_rate").value)
        problem = self._control_problem(values, rate)
        if problem:
            return SetParametersResult(successful=False, reason=problem)
        return SetParametersResult(successful=True)

    def _apply_parameters(self, params: list[Parameter]) -> None:
        if self._syncing:
            return
        names = {p.name for p in params}
        rtf = self.get_parameter("real_time_factor").value
        controls = Controls(tuple(self._value("unbalance_magnitudes")),
                            tuple(self._value("unbalance_phases_deg")),
                            self.get_parameter("speed").value)
        rate = self.get_parameter("speed_rate").value

        def apply() -> None:
            try:
                if "real_time_factor" in names:
                    self.session.pacer.set_target(rtf, time.monotonic())
                if names & {"unbalance_magnitudes", "unbalance_phases_deg"}:
                    self.sim.set_unbalance(controls.unbalance(self.session.nodes))
                if names & {"speed", "speed_rate"}:
                    self.sim.set_speed(controls.speed, rate)
                self.session.controls = controls
            finally:
                with self._cond:
                    self._param_changes -= 1
            changed = ", ".join(f"{p.name} = {_plain(p.value)}" for p in params)
            self.get_logger().info(f"applied at t = {self.sim.t:.6f} s: {changed}")
            self._state_changed()

        self._submit(apply, parameter=True)

    def _sync_parameters(self) -> None:
        """Executor thread: make the parameters show what events and resets changed."""
        with self._cond:
            if self._param_changes:
                return  # a user change is still queued; the worker signals again after it
        c = self.session.controls
        current = {"unbalance_magnitudes": tuple(self._value("unbalance_magnitudes")),
                   "unbalance_phases_deg": tuple(self._value("unbalance_phases_deg")),
                   "speed": self.get_parameter("speed").value}
        wanted = {"unbalance_magnitudes": c.magnitudes, "unbalance_phases_deg": c.phases_deg,
                  "speed": c.speed}
        changes = [Parameter(n, value=list(v) if isinstance(v, tuple) else v)
                   for n, v in wanted.items() if v != current[n] and v != ()]
        if changes:
            self._syncing = True
            try:
                self.set_parameters(changes)
            finally:
                self._syncing = False

    # -- services ---------------------------------------------------------------------------
    def _respond(self, response: Trigger.Response, fn: Callable[[], tuple[bool, str]]
                 ) -> Trigger.Response:
        response.success, response.message = self._call(fn)
        return response

    def _on_pause(self, _request: Trigger.Request, response: Trigger.Response
                  ) -> Trigger.Response:
        def pause() -> tuple[bool, str]:
            was = self._paused
            self._paused = True
            self._state_changed()
            return True, (f"{'already ' if was else ''}paused at t = {self.sim.t:.6f} s "
                          f"(last sample published: {self.session.last_sample_time:.6f} s)")
        return self._respond(response, pause)

    def _on_resume(self, _request: Trigger.Request, response: Trigger.Response
                   ) -> Trigger.Response:
        def resume() -> tuple[bool, str]:
            if self._failed():
                return False, f"cannot resume: {self._failure_text()}; call ~/reset"
            was = self._paused
            self._paused = False
            self.session.pacer.restart(time.monotonic(), self.sim.t)
            self._state_changed()
            return True, f"{'resumed' if was else 'already running'} at t = {self.sim.t:.6f} s"
        return self._respond(response, resume)

    def _on_reset(self, _request: Trigger.Request, response: Trigger.Response
                  ) -> Trigger.Response:
        def reset() -> tuple[bool, str]:
            t = self.sim.t
            self.session.reset(time.monotonic())
            self._error = None
            self._apply_overrides()
            self._clock_pub.publish(clock_message(0.0))
            self.get_logger().info(f"reset at t = {t:.6f} s: back to the static equilibrium at "
                                   "t = 0 (the data restarts at sample 0, /clock jumps back)")
            self._state_changed()
            return True, (f"reset at t = {t:.6f} s to t = 0"
                          f"{' (still paused: call ~/resume)' if self._paused else ''}")
        return self._respond(response, reset)

    def _on_trigger(self, _request: Trigger.Request, response: Trigger.Response
                    ) -> Trigger.Response:
        def trigger() -> tuple[bool, str]:
            if self._failed():
                return False, f"cannot apply an event: {self._failure_text()}; call ~/reset"
            event = self.sim.trigger_next_event()
            if event is None:
                what = f"scenario {self.scenario.name}" if self.scenario else "no scenario"
                return False, f"no pending scenario event ({what})"
            self.session.event_applied(event, self.sim.t, "triggered")
            self._log_event(event, self.sim.t, "triggered")
            self._state_changed()
            return True, (f"applied {event.name} (scheduled for t = {event.time:g} s) at "
                          f"t = {self.sim.t:.6f} s")
        return self._respond(response, trigger)

    # -- worker ------------------------------------------------------------------------------
    def _failed(self) -> bool:
        return self.session.failure is not None or self._error is not None

    def _failure_text(self) -> str:
        if self.session.failure is not None:
            return f"simulation failed: {self.session.failure.describe()}"
        return f"internal error: {self._error}"

    def _apply_overrides(self) -> None:
        """Apply the start-up parameter values that differ from the model's/scenario's."""
        if {"unbalance_magnitudes", "unbalance_phases_deg"} & set(self._overrides):
            self.sim.set_unbalance(self.session.initial.unbalance(self.session.nodes))
        if "speed" in self._overrides:
            self.sim.set_speed(self.session.initial.speed, self.get_parameter("speed_rate").value)

    def _log_event(self, event: Event, t: float, how: str) -> None:
        self.get_logger().info(f"event {event.name} at t = {t:.6f} s ({how})")

    def _state_changed(self) -> None:
        self._update_status()
        self._publish_diagnostics()
        self._sync_guard.trigger()

    def _run(self) -> None:
        while True:
            with self._cond:
                commands, self._commands = self._commands, []
            for command in commands:
                command.run()
            with self._cond:
                if self._stopping:
                    return
                if self._commands:
                    continue
                if self._paused or self._failed():
                    self._cond.wait()
                    continue
                delay = self.session.pacer.delay(time.monotonic())
                if delay > 0:
                    self._cond.wait(delay)
                    continue
            try:
                self._step()
            except Exception as exc:  # keep the node alive and report it
                if self._stopping or not self.context.ok():
                    return
                self._error = f"{type(exc).__name__}: {exc}"
                self.get_logger().error(f"simulation stopped by an internal error:\n"
                                        f"{traceback.format_exc()}")
                self._state_changed()

    def _step(self) -> None:
        """Integrate, resample and publish one chunk."""
        session = self.session
        result = session.compute()
        if self._stopping:
            return
        for topic, msg in result.messages:
            self._data_pub[topic].publish(msg)
        if result.messages:
            self._clock_pub.publish(clock_message(session.sample_time(result.out)))
        first = session.first_latency is None and bool(result.messages)
        behind = session.pacer.behind
        session.record(result, time.monotonic())
        if first:
            self.get_logger().info(
                f"first chunk published {session.first_latency:.3f} s after the node was "
                f"created ({result.out.n} samples to t = {session.last_sample_time:.6f} s, "
                f"computed in {result.compute_time:.3f} s)")
        for t, event in result.events:
            self._log_event(event, t, "scheduled")
        if result.failure is not None:
            self.get_logger().error(f"simulation stopped: {result.failure.describe()}; the node "
                                    "keeps running, call ~/reset to restart")
            self._state_changed()
        elif result.events or (not first and session.pacer.behind != behind):
            self._state_changed()
        else:
            self._update_status()

    # -- diagnostics ---------------------------------------------------------------------------
    def _update_status(self) -> None:
        """Worker: rebuild the status published by :meth:`_publish_diagnostics`."""
        status = self.session.status(self.get_fully_qualified_name(), self._error, self._paused)
        if status.level == WARN and self._status.level != WARN:
            self.get_logger().warning(status.message, throttle_duration_sec=10.0)
        self._status = status

    def _publish_diagnostics(self) -> None:
        stamp = self.get_clock().now().nanoseconds * 1e-9
        self._diag_pub.publish(diagnostic_array(stamp, [self._status]))

    # -- lifecycle ----------------------------------------------------------------------------
    def destroy_node(self) -> None:
        """Stop the worker after the chunk in progress, then destroy the node."""
        worker = getattr(self, "_worker", None)
        if worker is not None:
            with self._cond:
                self._stopping = True
                self._cond.notify_all()
            if worker.is_alive():
                worker.join(timeout=COMMAND_TIMEOUT)
        super().destroy_node()


def main(args: list[str] | None = None) -> None:
    """Run the simulator node until shutdown; exit status 1 if it cannot start."""
    use_package_transport_profile()
    run_node(SimulatorNode, "simulator", args, lambda: MultiThreadedExecutor(num_threads=2))


if __name__ == "__main__":
    main()
