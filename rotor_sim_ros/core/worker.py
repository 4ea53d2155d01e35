"""The thread that owns a live run: chunks paced to the wall clock, commands between chunks.

:class:`RunWorker` integrates, resamples and packs one chunk, hands it to its :class:`Sink`
(the simulator node publishes it), records it, then waits until the wall clock has caught up
with the sim time at the target factor.  Everything else that touches the run — pause,
resume, reset, triggering an event, a parameter change — is a command that the worker runs
between two chunks, so the stream stays gap-free and in order whatever is changed live.
ROS-free: the node is the sink; the tests drive the worker with a recording one.
"""

from __future__ import annotations

import threading
import time
import traceback
from collections.abc import Callable
from typing import Protocol

from .run import WARN, ChunkResult, Run, RunStatus
from .scenario import Event

COMMAND_TIMEOUT = 60.0  # s a caller waits for the worker (at most one chunk in progress)
SUBSCRIBER_POLL = 0.05  # s between checks of the matched subscriptions (wait_for_subscribers)


class Sink(Protocol):
    """Where a worker's chunks, status changes and log lines go."""

    def publish_chunk(self, result: ChunkResult) -> None:
        """Publish a computed chunk's messages (and the time of its last sample)."""

    def run_restarted(self) -> None:
        """Announce that the run went back to t = 0 (the sim time jumps back)."""

    def run_state_changed(self, status: RunStatus) -> None:
        """Publish a new status at once (start, pause, event, failure, …)."""

    def probe_subscriptions(self) -> int:
        """How many subscriptions have matched the probes stream."""

    def worker_log(self, level: str, text: str) -> None:
        """Log a line (``level``: info, warning, error)."""


class Command:
    """A function run by the worker between chunks; the caller may wait for its result."""

    def __init__(self, fn: Callable[[], object]):
        self.fn = fn
        self.done = threading.Event()
        self.result: object = None
        self.error: BaseException | None = None

    def run(self) -> None:
        """Run the function, keeping its result or exception for the caller."""
        try:
            self.result = self.fn()
        except Exception as exc:  # handed back to the waiting caller
            self.error = exc
        self.done.set()


class RunWorker:
    """Runs ``run`` on a thread of its own, for ``sink``.

    ``start_paused``: compute nothing until :meth:`resume`; ``wait_for_subscribers``: hold the
    first chunk until the sink reports that many subscriptions.
    """

    def __init__(self, run: Run, sink: Sink, start_paused: bool = False,
                 wait_for_subscribers: int = 0):
        self.run, self.sink = run, sink
        self.paused = bool(start_paused)
        self.error: str | None = None
        self._wait_for = int(wait_for_subscribers)
        self._waiting: str | None = None
        self._cond = threading.Condition()  # guards _commands, _stopping, _param_changes
        self._commands: list[Command] = []
        self._stopping = False
        self._param_changes = 0  # queued parameter commands not yet applied
        self.status = run.status(paused=self.paused)
        self._thread = threading.Thread(target=self._loop, name="simulator-worker", daemon=True)

    # -- caller side ------------------------------------------------------------------------
    def start(self) -> None:
        """Start the thread."""
        self._thread.start()

    def stop(self, timeout: float = COMMAND_TIMEOUT) -> None:
        """Stop after the chunk in progress and wait for the thread."""
        with self._cond:
            self._stopping = True
            self._cond.notify_all()
        if self._thread.is_alive():
            self._thread.join(timeout=timeout)

    def submit(self, fn: Callable[[], object], parameter: bool = False) -> Command:
        """Queue ``fn`` to run between chunks; ``parameter``: a parameter change (counted)."""
        command = Command(fn)
        with self._cond:
            self._commands.append(command)
            if parameter:
                self._param_changes += 1
            self._cond.notify_all()
        return command

    def parameter_done(self) -> None:
        """Worker: a queued parameter change has been applied."""
        with self._cond:
            self._param_changes -= 1

    @property
    def parameters_pending(self) -> bool:
        """Whether parameter changes are queued and not yet applied."""
        with self._cond:
            return self._param_changes > 0

    def call(self, fn: Callable[[], tuple[bool, str]]) -> tuple[bool, str]:
        """Run ``fn`` between chunks and wait for its ``(success, message)``."""
        command = self.submit(fn)
        if not command.done.wait(COMMAND_TIMEOUT):
            return False, f"the simulator did not answer within {COMMAND_TIMEOUT:g} s"
        if command.error is not None:
            return False, f"failed: {command.error}"
        return command.result

    # -- commands (run by the worker) -----------------------------------------------------------
    @property
    def failed(self) -> bool:
        """Whether the run stopped on a failure or an internal error."""
        return self.run.failure is not None or self.error is not None

    def failure_text(self) -> str:
        """Return what stopped the run."""
        if self.run.failure is not None:
            return f"simulation failed: {self.run.failure.describe()}"
        return f"internal error: {self.error}"

    def pause(self) -> tuple[bool, str]:
        """Stop computing chunks after the one published last."""
        was, self.paused = self.paused, True
        self.changed()
        return True, (f"{'already ' if was else ''}paused at t = {self.run.sim.t:.6f} s "
                      f"(last sample published: {self.run.last_sample_time:.6f} s)")

    def resume(self) -> tuple[bool, str]:
        """Continue from where the run paused; pacing restarts from now."""
        if self.failed:
            return False, f"cannot resume: {self.failure_text()}; call ~/reset"
        was, self.paused = self.paused, False
        self.run.pacer.restart(time.monotonic(), self.run.sim.t)
        self.changed()
        return True, f"{'resumed' if was else 'already running'} at t = {self.run.sim.t:.6f} s"

    def reset(self) -> tuple[bool, str]:
        """Back to the static equilibrium at t = 0; a paused run stays paused."""
        t = self.run.sim.t
        self.run.reset(time.monotonic())
        self.error = None
        self.sink.run_restarted()
        self.sink.worker_log("info", f"reset at t = {t:.6f} s: back to the static equilibrium "
                                     "at t = 0 (the data restarts at sample 0, /clock jumps "
                                     "back)")
        self.changed()
        return True, (f"reset at t = {t:.6f} s to t = 0"
                      f"{' (still paused: call ~/resume)' if self.paused else ''}")

    def trigger(self) -> tuple[bool, str]:
        """Apply the scenario's next pending event now."""
        if self.failed:
            return False, f"cannot apply an event: {self.failure_text()}; call ~/reset"
        sim = self.run.sim
        event = sim.trigger_next_event()
        if event is None:
            what = f"scenario {sim.scenario.name}" if sim.scenario else "no scenario"
            return False, f"no pending scenario event ({what})"
        self.run.event_applied(event, sim.t, "triggered")
        self._log_event(event, sim.t, "triggered")
        self.changed()
        return True, (f"applied {event.name} (scheduled for t = {event.time:g} s) at "
                      f"t = {sim.t:.6f} s")

    def changed(self) -> None:
        """Worker: rebuild the status and hand it to the sink at once."""
        self._update_status()
        self.sink.run_state_changed(self.status)

    # -- the loop ----------------------------------------------------------------------------
    def _loop(self) -> None:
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
                if self.paused or self.failed:
                    self._cond.wait()
                    continue
                if self._waiting_for_subscribers():
                    self._cond.wait(SUBSCRIBER_POLL)
                    continue
                delay = self.run.pacer.delay(time.monotonic())
                if delay > 0:
                    self._cond.wait(delay)
                    continue
            try:
                self._step()
            except Exception as exc:  # keep the node alive and report it
                if self._stopping:
                    return
                self.error = f"{type(exc).__name__}: {exc}"
                self.sink.worker_log("error", "simulation stopped by an internal error:\n"
                                              f"{traceback.format_exc()}")
                self.changed()

    def _waiting_for_subscribers(self) -> bool:
        if not self._wait_for:
            return False
        matched = self.sink.probe_subscriptions()
        if matched < self._wait_for:
            text = (f"waiting for {self._wait_for} subscriptions on probes before the first "
                    f"chunk ({matched} matched)")
            if text != self._waiting:
                self._waiting = text
                self.sink.worker_log("info", text)
                self.changed()
            return True
        self.sink.worker_log("info", f"{matched} subscriptions matched on probes: starting")
        self._wait_for, self._waiting = 0, None
        self.run.pacer.restart(time.monotonic(), self.run.sim.t)
        return False

    def _step(self) -> None:
        """Integrate, resample and publish one chunk."""
        run = self.run
        result = run.compute()
        if self._stopping:
            return
        self.sink.publish_chunk(result)
        first = run.first_latency is None and bool(result.messages)
        behind = run.pacer.behind
        run.record(result, time.monotonic())
        if first:
            self.sink.worker_log(
                "info", f"first chunk published {run.first_latency:.3f} s after the node was "
                        f"created ({result.out.n} samples to t = {run.last_sample_time:.6f} s, "
                        f"computed in {result.compute_time:.3f} s)")
        for t, event in result.events:
            self._log_event(event, t, "scheduled")
        if result.failure is not None:
            self.sink.worker_log("error", f"simulation stopped: {result.failure.describe()}; "
                                          "the node keeps running, call ~/reset to restart")
            self.changed()
        elif result.events or (not first and run.pacer.behind != behind):
            self.changed()
        else:
            self._update_status()

    def _update_status(self) -> None:
        status = self.run.status(self.error, self.paused, self._waiting)
        if status.level == WARN and self.status.level != WARN:
            self.sink.worker_log("warning", status.message)
        self.status = status

    def _log_event(self, event: Event, t: float, how: str) -> None:
        self.sink.worker_log("info", f"event {event.name} at t = {t:.6f} s ({how})")
