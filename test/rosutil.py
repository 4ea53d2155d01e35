"""Shared helpers of the DDS tests: isolated ROS domains, node subprocesses, waiting.

Every test that talks DDS runs in its own ``ROS_DOMAIN_ID`` (reserved with a lock file, so
concurrent test runs on one machine never share a domain) with
``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``. Discovery can take ~3 s, so every wait has a
timeout of :data:`TIMEOUT` or more and fails with a message saying what it waited for.
"""

from __future__ import annotations

import fcntl
import os
import random
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import rclpy
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue, SetParametersResult
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from std_srvs.srv import Trigger

from rotor_sim_ros.messages.qos import LATCHED, reliable  # noqa: F401  (LATCHED: for the tests)

TIMEOUT = 20.0
FIRST_CHUNK_TIMEOUT = 300.0
"""Wait for a node's first data: it includes loading the numba kernels, or compiling them
(15–60 s) when their cache is stale (fresh checkout without warm-up, edited core files)."""
RELIABLE = reliable(200)
BIN = Path(sys.executable).parent
REPO = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
_LOCK_DIR = Path(tempfile.gettempdir()) / "rotor_sim_ros_domains"


class Domain:
    """A ROS domain id reserved for one test (lock file held until :meth:`release`)."""

    def __init__(self) -> None:
        _LOCK_DIR.mkdir(exist_ok=True)
        ids = list(range(1, 200))
        random.SystemRandom().shuffle(ids)
        for domain in ids:
            # the lock lives as long as the open handle
            handle = open(_LOCK_DIR / f"{domain}.lock", "w")
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                handle.close()
                continue
            self.id, self._handle = domain, handle
            break
        else:
            raise RuntimeError("no free ROS domain id")
        self.env = dict(os.environ, ROS_DOMAIN_ID=str(self.id),
                        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")

    def release(self) -> None:
        """Give the domain id back."""
        self._handle.close()

    def __enter__(self) -> Domain:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


class NodeProcess:
    """A node (or any command) run as a subprocess with its output in a temporary file."""

    def __init__(self, argv: Sequence[str], env: dict[str, str], cwd: Path | None = None,
                 new_session: bool = False) -> None:
        self.argv = list(argv)
        self.log = tempfile.TemporaryFile("w+")
        self.proc = subprocess.Popen(self.argv, env=env, cwd=cwd, stdout=self.log,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                     start_new_session=new_session)

    @property
    def pid(self) -> int:
        """Process id."""
        return self.proc.pid

    def alive(self) -> bool:
        """Whether the process is still running."""
        return self.proc.poll() is None

    def output(self) -> str:
        """Everything the process wrote so far (stdout and stderr)."""
        self.log.flush()
        with open(self.log.fileno(), closefd=False) as f:
            f.seek(0)
            return f.read()

    def wait(self, timeout: float = TIMEOUT) -> int:
        """Wait for the process to exit; returns its exit status."""
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{self.argv[0]} still running after {timeout} s:\n"
                                 f"{self.output()}") from None

    def stop(self, timeout: float = 10.0) -> int:
        """Stop with SIGINT (Ctrl-C), then SIGKILL if it does not exit in ``timeout`` s."""
        if self.alive():
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode

    def __enter__(self) -> NodeProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
        self.log.close()


def simulator(domain: Domain, *ros_args: str, executable: Path | None = None) -> NodeProcess:
    """Start the ``simulator`` executable with ``--ros-args`` followed by ``ros_args``."""
    exe = executable or BIN / "simulator"
    return NodeProcess([str(exe), "--ros-args", *ros_args], domain.env)


def wait_until(what: str, predicate: Callable[[], object], timeout: float = TIMEOUT,
               process: NodeProcess | None = None, interval: float = 0.02) -> object:
    """Poll ``predicate`` until it returns something true; fail after ``timeout`` s (or at
    once, with its output, if ``process`` exits meanwhile)."""
    end = time.monotonic() + timeout
    while True:
        found = predicate()
        if found:
            return found
        if process is not None and not process.alive():
            raise AssertionError(f"{process.argv[0]} exited (status {process.proc.returncode}) "
                                 f"while waiting for {what}:\n{process.output()}")
        if time.monotonic() > end:
            detail = f":\n{process.output()}" if process is not None else ""
            raise AssertionError(f"timed out after {timeout} s waiting for {what}{detail}")
        time.sleep(interval)


def parameter_value(value: object) -> ParameterValue:
    """Return the ``ParameterValue`` of a Python value (float, int, str, bool or list)."""
    if isinstance(value, bool):
        return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
    if isinstance(value, int):
        return ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=value)
    if isinstance(value, float):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
    if isinstance(value, str):
        return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
    if all(isinstance(v, float) for v in value):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY,
                              double_array_value=list(value))
    return ParameterValue(type=ParameterType.PARAMETER_INTEGER_ARRAY,
                          integer_array_value=list(value))


class Listener:
    """A test-side node in its own context: records messages, calls services and parameters.

    An executor spins it in a background thread; ``messages[key]`` lists what arrived.
    """

    def __init__(self, domain: Domain, name: str = "test_listener") -> None:
        previous = os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE")
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        try:
            self.context = rclpy.context.Context()
            rclpy.init(context=self.context, domain_id=domain.id)
        finally:
            if previous is None:
                del os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"]
            else:
                os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = previous
        self.node = rclpy.create_node(name, context=self.context)
        self.messages: dict[str, list] = {}
        self._lock = threading.Lock()
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self.executor.spin, daemon=True)
        self._thread.start()

    def subscribe(self, topic: str, msg_type: type, qos: QoSProfile = RELIABLE,
                  key: str | None = None) -> None:
        """Record every message of ``topic`` in ``messages[key or topic]``."""
        store = self.messages.setdefault(key or topic, [])

        def keep(msg: object) -> None:
            with self._lock:
                store.append(msg)

        self.node.create_subscription(msg_type, topic, keep, qos)

    def get(self, key: str) -> list:
        """A copy of the messages received on ``key`` so far."""
        with self._lock:
            return list(self.messages.get(key, []))

    def count(self, key: str) -> int:
        """How many messages arrived on ``key``."""
        with self._lock:
            return len(self.messages.get(key, []))

    def _call(self, client: rclpy.client.Client, request: object, what: str) -> object:
        assert client.wait_for_service(timeout_sec=TIMEOUT), f"no service {what}"
        future = client.call_async(request)
        wait_until(f"the answer of {what}", future.done, timeout=2 * TIMEOUT)
        return future.result()

    def trigger(self, service: str) -> Trigger.Response:
        """Call a ``std_srvs/Trigger`` service."""
        client = self.node.create_client(Trigger, service)
        try:
            return self._call(client, Trigger.Request(), service)
        finally:
            self.node.destroy_client(client)

    def set_parameters(self, node: str, values: dict[str, object]) -> list[SetParametersResult]:
        """Set parameters of a remote node one by one (``<node>/set_parameters``)."""
        client = self.node.create_client(SetParameters, f"{node}/set_parameters")
        try:
            request = SetParameters.Request(parameters=[
                Parameter(name=k, value=parameter_value(v)) for k, v in values.items()])
            return list(self._call(client, request, f"{node}/set_parameters").results)
        finally:
            self.node.destroy_client(client)

    def get_parameters(self, node: str, names: Sequence[str]) -> list[ParameterValue]:
        """Read parameters of a remote node."""
        client = self.node.create_client(GetParameters, f"{node}/get_parameters")
        try:
            request = GetParameters.Request(names=list(names))
            return list(self._call(client, request, f"{node}/get_parameters").values)
        finally:
            self.node.destroy_client(client)

    def close(self) -> None:
        """Stop spinning and shut the context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        self.context.try_shutdown()
        self._thread.join(timeout=5)


def processes_in_domain(domain: Domain) -> list[int]:
    """Pids of running processes (other than this one) whose environment has the domain id."""
    marker = f"ROS_DOMAIN_ID={domain.id}".encode()
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            environ = (entry / "environ").read_bytes().split(b"\0")
            state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if marker in environ and state != "Z":
            pids.append(int(entry.name))
    return pids
