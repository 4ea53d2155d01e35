"""Fleets: several simulated machines in namespaces (``nodes/fleet.py``, the bring-up)."""

import signal
import sys
from pathlib import Path

import pytest

pytest.importorskip("rclpy")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from rosutil import (  # noqa: E402
    FIRST_CHUNK_TIMEOUT,
    LATCHED,
    TIMEOUT,
    Domain,
    Listener,
    NodeProcess,
    processes_in_domain,
    wait_until,
)
from std_msgs.msg import Float64MultiArray, String  # noqa: E402

from rotor_sim_ros.messages.diagnostics import (  # noqa: E402
    find_simulator_status,
    status_values,
)
from rotor_sim_ros.messages.waveform import ChannelInfo  # noqa: E402
from rotor_sim_ros.nodes import fleet  # noqa: E402
from rotor_sim_ros.tools import bringup  # noqa: E402


def test_machines_of_the_command_line():
    args = bringup.parse_args(["--model", "jeffcott", "--machine", "compressor8_tpb:api_baseline",
                               "--machine", ":jeffcott_step", "--machine", "jeffcott_linear:"])
    assert bringup.machines(args) == [
        fleet.Machine("/machine_1", "compressor8_tpb", "api_baseline"),
        fleet.Machine("/machine_2", "jeffcott", "jeffcott_step"),
        fleet.Machine("/machine_3", "jeffcott_linear", "")]
    args = bringup.parse_args(["--machines", "2", "--scenario", "jeffcott_step"])
    assert [m.namespace for m in bringup.machines(args)] == ["/machine_1", "/machine_2"]
    assert bringup.machines(bringup.parse_args([])) == [fleet.Machine("/")]
    argv = bringup.child_command("m", Path("p.yaml"), {"scenario": ""}, "/machine_2")
    assert argv[-6:] == ["-r", "__ns:=/machine_2", "-r", "/clock:=/machine_2/clock",
                         "-p", "scenario:=''"]
    assert fleet.per_machine("a, b", 2, "models") == ["a", "b"]
    assert fleet.per_machine("a", 3, "models") == ["a", "a", "a"]
    assert fleet.per_machine("", 2, "models") == [None, None]
    for bad in (["--machines", "0"], ["--machines", "2", "--machine", "jeffcott"]):
        with pytest.raises(SystemExit):
            bringup.parse_args(bad)


def test_a_namespaced_status_follows_its_own_simulator_only():
    array = DiagnosticArray(status=[
        DiagnosticStatus(name="simulator: a", hardware_id="/machine_1/simulator"),
        DiagnosticStatus(name="simulator: b", hardware_id="/machine_2/simulator")])
    assert find_simulator_status(array, "/machine_2/simulator").name == "simulator: b"
    assert find_simulator_status(array).name == "simulator: a"
    assert find_simulator_status(array, "/machine_3/simulator") is None


@pytest.mark.ros
@pytest.mark.slow
def test_a_fleet_of_two_machines_with_their_own_models_and_fft_nodes():
    with Domain() as domain:
        argv = [sys.executable, "-m", "rotor_sim_ros.tools.bringup",
                "--machine", "jeffcott:jeffcott_step", "--machine", "jeffcott_linear:"]
        with NodeProcess(argv, domain.env) as process:
            listener = Listener(domain)
            try:
                for ns in ("/machine_1", "/machine_2"):
                    listener.subscribe(f"{ns}/probes/info", String, LATCHED)
                    listener.subscribe(f"{ns}/vectors", Float64MultiArray)
                    listener.subscribe(f"{ns}/clock", Clock)
                listener.subscribe("/diagnostics", DiagnosticArray)
                for ns in ("/machine_1", "/machine_2"):
                    wait_until(f"FFT vectors of {ns}", lambda ns=ns: listener.count(
                        f"{ns}/vectors") >= 2, timeout=FIRST_CHUNK_TIMEOUT, process=process)
                models = {ns: ChannelInfo.from_msg(listener.get(f"{ns}/probes/info")[0]).extra
                          for ns in ("/machine_1", "/machine_2")}
                assert dict(models["/machine_1"])["model"] == "jeffcott"
                assert dict(models["/machine_2"])["model"] == "jeffcott_linear"
                assert wait_until("both machines discovered", lambda: fleet.discover(
                    listener.node) == ["/machine_1", "/machine_2"], timeout=TIMEOUT)
                statuses = {}

                def both_statuses():
                    for array in listener.get("/diagnostics"):
                        for status in array.status:
                            if status.name.startswith("simulator: "):
                                statuses[status.hardware_id] = status_values(status)
                    return {"/machine_1/simulator", "/machine_2/simulator"} <= set(statuses)

                wait_until("a status of each simulator", both_statuses, timeout=TIMEOUT,
                           process=process)
                assert statuses["/machine_1/simulator"]["scenario"] == "jeffcott_step"
                assert statuses["/machine_2/simulator"]["scenario"] == "none"
                for ns in ("/machine_1", "/machine_2"):  # each machine has its own sim time
                    stamps = [c.clock.sec + 1e-9 * c.clock.nanosec
                              for c in listener.get(f"{ns}/clock")]
                    assert stamps and stamps == sorted(stamps)
                assert listener.node.count_publishers("/clock") == 0
                wait_until("status lines of both machines", lambda: all(
                    f"[machine_{k}] t " in process.output() for k in (1, 2)), process=process)
            finally:
                listener.close()
            process.proc.send_signal(signal.SIGINT)
            assert process.wait(timeout=2 * TIMEOUT) == 0, process.output()
            output = process.output()
        assert ("bringup: stopped machine_2/fft (status 0), machine_2/simulator (status 0), "
                "machine_1/fft (status 0), machine_1/simulator (status 0)") in output, output
        assert "Traceback" not in output
        wait_until("no process left in the domain", lambda: not processes_in_domain(domain),
                   timeout=5)
