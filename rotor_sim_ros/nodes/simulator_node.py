"""Simulator node: the rotor model integrated live and streamed as waveform chunks.

Wiring only (``docs/topics.md``): parameters → :class:`~rotor_sim_ros.core.run.Run` (the
core's run loop state, with :class:`~rotor_sim_ros.messages.streams.OutputStreams` packing)
driven by a :class:`~rotor_sim_ros.core.worker.RunWorker` thread → publishers.  The node is
the worker's sink; services and parameter changes reach the worker as commands run between
chunks.  Data topics (and ``ground_truth``, ``ground_truth/schedule``) are relative
(remappable); ``/clock`` and ``/diagnostics`` are absolute.
"""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import Float64MultiArray, String
from std_srvs.srv import Trigger

from ..core import run_config
from ..core.controls import MAX_SPEED, Controls, control_problem
from ..core.modelfile import load_model
from ..core.run import ChunkResult, Run, RunStatus, open_run
from ..core.scenario import check_scenario
from ..core.schema import ModelFileError
from ..core.worker import RunWorker
from ..messages import qos
from ..messages.diagnostics import clock_message, diagnostic_array, run_status
from ..messages.ground_truth import (
    SCHEDULE_TOPIC,
    TRUTH_TOPIC,
    schedule_message,
    truth_message,
)
from ..messages.streams import OutputStreams
from .entry import (
    NODE_OPTIONS,
    ConfigurationError,
    declare,
    float_range,
    reject_unknown,
    run_node,
    warn_unknown_overrides,
)
from .simulator_parameters import CONTROLS, PARAMETERS, RUN_LABELS, load_inputs


def _plain(value: object) -> object:
    """Return a parameter value for a log line (arrays as lists)."""
    return value if isinstance(value, str | int | float | bool) else list(value)


class SimulatorNode(Node):
    """Live simulation of one machine model (node ``simulator``, ``docs/topics.md``)."""

    def __init__(self, **kwargs) -> None:
        started = time.monotonic()
        super().__init__("simulator", **NODE_OPTIONS, **kwargs)
        try:
            p = self._configure()
        except ConfigurationError:
            self.destroy_node()
            raise
        self.run.start(started)
        self._log_start(p)
        warn_unknown_overrides(self)
        self.worker.start()

    # -- configuration --------------------------------------------------------------------------
    def _configure(self) -> dict[str, object]:
        for name, (default, descriptor) in PARAMETERS.items():
            declare(self, name, default, descriptor)
        p = {name: self.get_parameter(name).value for name in PARAMETERS}
        if p["method"] not in run_config.METHOD_NAMES:
            raise ConfigurationError(f"parameter method = {p['method']!r}: allowed "
                                     f"{' | '.join(sorted(run_config.METHOD_NAMES))}")
        self.scenario, model_path, self.model_origin = load_inputs(p["model"], p["scenario"])
        try:
            model = load_model(model_path)
            if self.scenario is not None:
                check_scenario(self.scenario, model, f"scenario {p['scenario']!r}")
            config = run_config.RunConfig(**{k: p[k] for k in (
                "method", "dt", "tolerance", "sample_rate", "samples_per_rev", "chunk_duration",
                "real_time_factor", "seed")})
            self.run: Run = open_run(model, self.scenario, config, OutputStreams, RUN_LABELS,
                                     history=p["qos_depth"])
        except (ModelFileError, run_config.RunConfigError) as exc:
            raise ConfigurationError(str(exc)) from None
        self.run.start_with(self._declare_controls(), p["speed_rate"])
        streams = self.run.packer
        data_qos = qos.reliable(p["qos_depth"])
        self._data_pub = {s.topic: self.create_publisher(Float64MultiArray, s.topic, data_qos)
                          for s in streams.streams}
        for topic, msg in streams.info_messages():
            self.create_publisher(String, topic, qos.LATCHED).publish(msg)
        self._truth_pub = self.create_publisher(String, TRUTH_TOPIC, data_qos)
        self._schedule_pub = self.create_publisher(String, SCHEDULE_TOPIC, qos.LATCHED)
        self._schedule_pub.publish(schedule_message(self.run.sim))
        self._clock_pub = self.create_publisher(ClockMsg, "/clock", qos.CLOCK)
        self._diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.worker = RunWorker(self.run, self, p["start_paused"], p["wait_for_subscribers"])
        # services wait for the worker (at most the chunk in progress): in their own group, a
        # multi-threaded executor keeps diagnostics and parameters served meanwhile
        services = MutuallyExclusiveCallbackGroup()
        for name, command in (("pause", self.worker.pause), ("resume", self.worker.resume),
                              ("reset", self.worker.reset),
                              ("trigger_event", self.worker.trigger)):
            self.create_service(Trigger, f"~/{name}", self._service(command),
                                callback_group=services)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self.create_timer(1.0, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._sync_guard = self.create_guard_condition(self._sync_parameters)
        self._syncing = False  # executor thread: a parameter update made by the node itself
        return p

    def _declare_controls(self) -> Controls:
        """Declare the model-dependent parameters; returns the controls to start with."""
        initial = self.run.model_controls
        declare(self, "unbalance_nodes", list(self.run.nodes) or Parameter.Type.INTEGER_ARRAY,
                ParameterDescriptor(description="shaft nodes of the unbalance table (0-based; "
                                    "the model's and the scenario's), reported",
                                    read_only=True), ignore_override=True)
        defaults = {"unbalance_magnitudes": list(initial.magnitudes),
                    "unbalance_phases_deg": list(initial.phases_deg), "speed": initial.speed}
        for name, default in defaults.items():
            descriptor = ParameterDescriptor(description=CONTROLS[name])
            if name == "speed":
                descriptor.floating_point_range = float_range(0.0, MAX_SPEED)
            # rclpy cannot infer the type of an empty list: declare it typed and unset
            declare(self, name, default if default != [] else Parameter.Type.DOUBLE_ARRAY,
                    descriptor)
        values = {n: self._value(n) for n in CONTROLS}
        problem = self._problem(values, self.get_parameter("speed_rate").value)
        if problem:
            raise ConfigurationError(problem)
        return self._controls()

    def _controls(self) -> Controls:
        """Return the controls the parameters hold now."""
        return Controls(tuple(self._value("unbalance_magnitudes")),
                        tuple(self._value("unbalance_phases_deg")),
                        self.get_parameter("speed").value)

    def _value(self, name: str) -> object:
        """Return a control parameter's value (the unbalance arrays as lists, unset: empty)."""
        value = self.get_parameter(name).value
        return list(value or ()) if name.startswith("unbalance_") else value

    def _problem(self, values: dict[str, object], speed_rate: float) -> str | None:
        sampling = RUN_LABELS["samples_per_rev" if self.run.stage.samples_per_rev else
                              "sample_rate"]
        return control_problem(values, speed_rate, self.run.stage, self.run.nodes, sampling)

    def _log_start(self, p: dict[str, object]) -> None:
        run, sim = self.run, self.run.sim
        sampling = (f"{p['samples_per_rev']} samples/rev" if p["samples_per_rev"]
                    else f"{run.stage.sample_rate:g} Hz")
        rtf = p["real_time_factor"]
        self.get_logger().info(
            f"model {sim.model.name} (from the {self.model_origin}), scenario "
            f"{self.scenario.name if self.scenario else 'none'}, method {sim.method}, "
            f"dt {sim.dt:.6g} s, output {sampling}, chunk {run.chunk_sim_time:.6g} s "
            f"({run.n_steps} steps), real-time factor {rtf:g}"
            f"{' (as fast as possible)' if rtf == 0 else ''}; streams: "
            + ", ".join(f"{s.topic} ({len(s.info.channels)})" for s in run.packer.streams))
        if p["start_paused"]:
            self.get_logger().info("started paused (start_paused): the first chunk waits for "
                                   "~/resume")

    # -- parameters and services (executor threads) ---------------------------------------------
    def _check_parameters(self, params: list[Parameter]) -> SetParametersResult:
        unknown = reject_unknown(self, params)
        if unknown is not None:
            return unknown
        values = {p.name: (list(p.value or ()) if p.name.startswith("unbalance_") else p.value)
                  for p in params if p.name in CONTROLS}
        rate = next((p.value for p in params if p.name == "speed_rate"),
                    self.get_parameter("speed_rate").value)
        problem = self._problem(values, rate)
        return SetParametersResult(successful=problem is None, reason=problem or "")

    def _apply_parameters(self, params: list[Parameter]) -> None:
        if self._syncing:
            return
        names = {p.name for p in params}
        rtf = self.get_parameter("real_time_factor").value
        controls = self._controls()
        rate = self.get_parameter("speed_rate").value
        changed = {"unbalance"} if names & {"unbalance_magnitudes", "unbalance_phases_deg"} \
            else set()
        changed |= {"speed"} if names & {"speed", "speed_rate"} else set()

        def apply() -> None:
            try:
                if "real_time_factor" in names:
                    self.run.pacer.set_target(rtf, time.monotonic())
                self.run.set_controls(controls, changed, rate)
            finally:
                self.worker.parameter_done()
            text = ", ".join(f"{p.name} = {_plain(p.value)}" for p in params)
            self.get_logger().info(f"applied at t = {self.run.sim.t:.6f} s: {text}")
            self.worker.changed()

        self.worker.submit(apply, parameter=True)

    def _sync_parameters(self) -> None:
        """Make the parameters show what events and resets changed."""
        if self.worker.parameters_pending:
            return  # a user change is still queued; the worker signals again after it
        wanted, shown = self.run.controls, self._controls()
        changes = [Parameter(name, value=list(v) if isinstance(v, tuple) else v)
                   for name, v, now in (
                       ("unbalance_magnitudes", wanted.magnitudes, shown.magnitudes),
                       ("unbalance_phases_deg", wanted.phases_deg, shown.phases_deg),
                       ("speed", wanted.speed, shown.speed))
                   if v != now and v != ()]
        if changes:
            self._syncing = True
            try:
                self.set_parameters(changes)
            finally:
                self._syncing = False

    def _service(self, command):
        def handle(_request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
            response.success, response.message = self.worker.call(command)
            return response
        return handle

    def _publish_diagnostics(self, status: RunStatus | None = None) -> None:
        status = run_status(self.run.sim.model.name, status or self.worker.status,
                            self.get_fully_qualified_name())
        stamp = self.get_clock().now().nanoseconds * 1e-9
        self._diag_pub.publish(diagnostic_array(stamp, [status]))

    # -- the worker's sink (worker thread) --------------------------------------------------------
    def publish_chunk(self, result: ChunkResult) -> None:
        """Publish every stream of a chunk, its ground truth, then ``/clock`` at its last sample."""
        for topic, msg in result.messages:
            self._data_pub[topic].publish(msg)
        truth = truth_message(result)
        if truth is not None:
            self._truth_pub.publish(truth)
        if result.messages:
            self._clock_pub.publish(clock_message(self.run.sample_time(result.out)))

    def run_restarted(self) -> None:
        """Publish ``/clock`` = 0 and the fault schedule (latched) again after a reset."""
        self._clock_pub.publish(clock_message(0.0))
        self._schedule_pub.publish(schedule_message(self.run.sim))

    def run_state_changed(self, status: RunStatus) -> None:
        """Publish the new status at once and bring the control parameters up to date."""
        self._publish_diagnostics(status)
        self._sync_guard.trigger()

    def probe_subscriptions(self) -> int:
        """Return the subscriptions matched on ``probes``."""
        return self._data_pub["probes"].get_subscription_count()

    def worker_log(self, level: str, text: str) -> None:
        """Log one of the worker's lines (one call site per level: rclpy requires it)."""
        logger = self.get_logger()
        if level == "error":
            logger.error(text)
        elif level == "warning":
            logger.warning(text)
        else:
            logger.info(text)

    def destroy_node(self) -> None:
        """Stop the worker after the chunk in progress, then destroy the node."""
        worker = getattr(self, "worker", None)
        if worker is not None:
            worker.stop()
        super().destroy_node()


def main(args: list[str] | None = None) -> None:
    """Run the simulator node until shutdown; exit status 1 if it cannot start."""
    run_node(SimulatorNode, "simulator", args, lambda: MultiThreadedExecutor(num_threads=2))


if __name__ == "__main__":
    main()
