"""The package as a ROS 2 package: colcon builds it (PyPI colcon), the installed executable runs
over DDS, and the launch file builds a LaunchDescription.

The repository is symlinked into ``<tmp>/src/rotor_sim_ros`` (builds write only under ``<tmp>``).
A regular build checks the installed layout. The executable is run from a ``--symlink-install``
build, whose modules are the source files themselves, so the numba kernels load from the source
tree's warm cache (a copied install compiles them again, ~50 s on this machine kind).
"""

import os
import py_compile
import subprocess
import sys
import types
from pathlib import Path

import pytest
import yaml

rclpy = pytest.importorskip("rclpy")

from rosutil import (  # noqa: E402
    BIN,
    FIRST_CHUNK_TIMEOUT,
    LATCHED,
    REPO,
    TIMEOUT,
    Domain,
    Listener,
    NodeProcess,
    wait_until,
)
from std_msgs.msg import Float64MultiArray, String  # noqa: E402

from rotor_sim_ros.messages.waveform import ChannelInfo, unpack_waveform  # noqa: E402

PACKAGE = "rotor_sim_ros"
COLCON = BIN / "colcon"


def colcon_build(ws: Path, name: str, *extra: str) -> Path:
    """Build ``ws/src`` into ``ws/build-<name>``, ``ws/install-<name>``; returns the install."""
    install = ws / f"install-{name}"
    result = subprocess.run(
        [str(COLCON), "--log-base", str(ws / f"log-{name}"), "build", "--base-paths",
         str(ws / "src"), "--build-base", str(ws / f"build-{name}"), "--install-base",
         str(install), *extra], cwd=ws, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    return install


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    if not COLCON.exists():
        pytest.skip(f"colcon is not installed in {BIN}")
    ws = tmp_path_factory.mktemp("colcon_ws")
    (ws / "src").mkdir()
    (ws / "src" / PACKAGE).symlink_to(REPO, target_is_directory=True)
    return ws


def installed_env(install: Path, domain: Domain) -> dict[str, str]:
    """The environment of ``source install/setup.bash`` plus the venv prefix in the ament path."""
    script = f"source {install / 'setup.bash'} && env -0"
    dump = subprocess.run(["bash", "-c", script], env=domain.env, capture_output=True,
                          check=True, timeout=60).stdout
    env = dict(item.split("=", 1) for item in dump.decode().split("\0") if "=" in item)
    env["AMENT_PREFIX_PATH"] = f"{env['AMENT_PREFIX_PATH']}{os.pathsep}{sys.prefix}"
    return env


def test_colcon_identifies_an_ament_python_package(workspace):
    """``colcon list`` reports a ROS ament_python package (an invalid package.xml would make
    colcon fall back to plain Python silently)."""
    from colcon_core.package_identification import get_package_identification_extensions, identify

    desc = identify(get_package_identification_extensions(), str(workspace / "src" / PACKAGE))
    assert desc is not None and (desc.name, desc.type) == (PACKAGE, "ros.ament_python")
    listed = subprocess.run([str(COLCON), "list", "--base-paths", str(workspace / "src")],
                            cwd=workspace, capture_output=True, text=True, timeout=120)
    assert listed.returncode == 0, listed.stderr
    assert listed.stdout.split() == [PACKAGE, str(workspace / "src" / PACKAGE),
                                     "(ros.ament_python)"]


@pytest.mark.slow
def test_colcon_build_installs_executables_and_share_files(workspace):
    install = colcon_build(workspace, "copy")
    log = (workspace / "log-copy" / "latest_build" / "logger_all.log").read_text()
    assert f"with type 'ros.ament_python' and name '{PACKAGE}'" in log
    prefix = install / PACKAGE
    for exe in ("simulator", "fft", "status"):
        assert os.access(prefix / "lib" / PACKAGE / exe, os.X_OK), exe
    share = prefix / "share" / PACKAGE
    for rel in ("package.xml", "config/simulator.yaml", "config/models/jeffcott.yaml",
                "config/scenarios/jeffcott_step.yaml", "launch/rotor_sim.launch.py"):
        assert (share / rel).is_file(), rel
    assert (prefix / "share/ament_index/resource_index/packages" / PACKAGE).is_file()
    site = prefix / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}"
    for rel in ("simulator_node.py", "fastdds_profile.xml"):
        assert (site / "site-packages" / PACKAGE / "nodes" / rel).is_file(), rel


@pytest.mark.ros
def test_installed_simulator_starts_and_publishes_probes(workspace):
    install = colcon_build(workspace, "symlink", "--symlink-install")
    exe = install / PACKAGE / "lib" / PACKAGE / "simulator"
    with Domain() as domain:
        env = installed_env(install, domain)
        argv = [str(exe), "--ros-args", "-p", "scenario:=jeffcott_step", "-p",
                "real_time_factor:=0.0"]
        with NodeProcess(argv, env, cwd=workspace) as process:
            listener = Listener(domain)
            try:
                listener.subscribe("probes", Float64MultiArray)
                listener.subscribe("probes/info", String, LATCHED)
                wait_until("probes from the installed simulator", lambda: listener.count(
                    "probes") >= 3 and listener.count("probes/info"),
                    timeout=FIRST_CHUNK_TIMEOUT, process=process)
                info = ChannelInfo.from_msg(listener.get("probes/info")[-1])
                chunk = unpack_waveform(listener.get("probes")[-1], info)
                assert chunk.data.shape[0] == 4 and dict(info.extra)["model"] == "jeffcott"
            finally:
                listener.close()
            output = process.output()
        assert "model jeffcott (from the scenario jeffcott_step)" in output, output
    # the installed package finds its share through the ament index, not the source tree
    check = subprocess.run(
        [sys.executable, "-c", "from rotor_sim_ros.paths import config_dir; print(config_dir())"],
        env=env, capture_output=True, text=True, timeout=TIMEOUT)
    assert Path(check.stdout.strip()) == install / PACKAGE / "share" / PACKAGE / "config", \
        check.stdout + check.stderr


def test_launch_file_builds_a_launch_description():
    path = REPO / "launch" / "rotor_sim.launch.py"
    py_compile.compile(str(path), doraise=True)
    try:
        import launch
        import launch_ros  # noqa: F401
    except ImportError:
        launch = None
    if launch is None or not hasattr(launch, "LaunchDescription"):
        pytest.skip("launch / launch_ros are not installable from PyPI here (no ROS 2 install)")
    import importlib.util

    spec = importlib.util.spec_from_file_location("rotor_sim_launch", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    assert isinstance(description, launch.LaunchDescription)
    names = {getattr(e, "name", None) for e in description.entities}
    assert {"model", "scenario", "method"} <= names


def test_launch_arguments_default_to_the_parameter_file(monkeypatch):
    # launch / launch_ros replaced by recorders: what the launch file builds, without ROS
    class Recorder:
        def __init__(self, *args, **kwargs):
            self.args, self.kwargs = args, kwargs

    fakes = {"launch": {"LaunchDescription": Recorder},
             "launch.actions": {"DeclareLaunchArgument": Recorder, "OpaqueFunction": Recorder},
             "launch.substitutions": {"LaunchConfiguration": Recorder,
                                      "PathJoinSubstitution": Recorder},
             "launch_ros.actions": {"Node": Recorder},
             "launch_ros.parameter_descriptions": {"ParameterValue": Recorder},
             "launch_ros.substitutions": {"FindPackageShare": Recorder}}
    for name, attrs in {"launch_ros": {}, **fakes}.items():
        module = types.ModuleType(name)
        module.__dict__.update(attrs)
        monkeypatch.setitem(sys.modules, name, module)
    import importlib.util

    spec = importlib.util.spec_from_file_location("rotor_sim_launch_stubbed",
                                                  REPO / "launch" / "rotor_sim.launch.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    (entities,) = module.generate_launch_description().args
    declared = {e.args[0]: e.kwargs["default_value"] for e in entities if e.args}
    with open(REPO / "config" / "simulator.yaml") as f:
        params = yaml.safe_load(f)["simulator"]["ros__parameters"]
    assert declared == {**{name: str(params[name]) for name in (
        "model", "scenario", "method", "start_paused", "wait_for_subscribers")},
        "machines": "0", "models": "", "scenarios": ""}
    (build,) = [e.kwargs["function"] for e in entities if not e.args]

    def nodes(**values):
        context = types.SimpleNamespace(launch_configurations={
            "machines": "0", "models": "", "scenarios": "", **values})
        return [(e.kwargs["executable"], e.kwargs.get("namespace"), e.kwargs.get("remappings"),
                 e.kwargs["parameters"][-1]) for e in build(context)]

    assert [n[:3] for n in nodes()] == [("simulator", None, None), ("fft", None, None)]
    fleet = nodes(machines="2", models="jeffcott, jeffcott_linear", scenarios="jeffcott_step")
    assert [n[:3] for n in fleet] == [
        ("simulator", "/machine_1", [("/clock", "/machine_1/clock")]), ("fft", "/machine_1", None),
        ("simulator", "/machine_2", [("/clock", "/machine_2/clock")]), ("fft", "/machine_2", None)]
    sims = [n[3] for n in fleet if n[0] == "simulator"]
    assert [(p["model"].args, p["scenario"].args) for p in sims] == [
        (("jeffcott",), ("jeffcott_step",)), (("jeffcott_linear",), ("jeffcott_step",))]
    with pytest.raises(ValueError, match="models:=a,b,c: give one value, or one per machine"):
        nodes(machines="2", models="a,b,c")
