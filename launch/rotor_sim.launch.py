"""Launch the simulator and the FFT node with the package's ``config/simulator.yaml``.

``ros2 launch rotor_sim_ros rotor_sim.launch.py [model:=M] [scenario:=S] [method:=rosw|rk4]
[start_paused:=true] [wait_for_subscribers:=N] [machines:=N [models:=M1,M2,…]
[scenarios:=S1,S2,…]]``.  The arguments override the parameter file; their defaults are read
from it (``model`` '' runs the scenario's model, else compressor8_tpb; see docs/topics.md).
``wait_for_subscribers:=1`` (the FFT node) or more holds the first chunk until that many
subscriptions on ``probes`` have matched, so no subscriber misses the start.

``machines:=N`` (N >= 1) starts a fleet: N simulators, each with its FFT node, in the
namespaces ``/machine_1`` … ``/machine_N`` with their own ``/clock`` (``nodes/fleet.py``);
``models`` and ``scenarios`` give each machine its model and scenario (one value: every
machine; empty: ``model`` / ``scenario``).
"""

import yaml
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

from rotor_sim_ros.nodes import fleet
from rotor_sim_ros.paths import config_dir

PACKAGE = "rotor_sim_ros"
ARGUMENTS = {
    "model": ("model name in config/models or path; '' = the scenario's, else compressor8_tpb",
              str),
    "scenario": ("scenario name in config/scenarios or path; '' for none", str),
    "method": ("integration method: rosw (fast) or rk4 (the paper's)", str),
    "start_paused": ("true: publish nothing until the simulator's ~/resume service", bool),
    "wait_for_subscribers": ("hold the first chunk until this many subscriptions on probes "
                             "have matched (0: start at once)", int),
}
"""Launch argument → (description, parameter type)."""
FLEET_ARGUMENTS = {
    "machines": ("a fleet of N machines in /machine_1 … /machine_N, each with its FFT node "
                 "(0: one machine without namespace)", "0"),
    "models": ("the model of each fleet machine, comma-separated (one: every machine; '': "
               "model)", ""),
    "scenarios": ("the scenario of each fleet machine, comma-separated (one: every machine; "
                  "'': scenario)", ""),
}
"""Launch argument of the fleet → (description, default)."""


def machine_nodes(config, overrides: dict, machines: int, models: str,
                  scenarios: str) -> list:
    """Return the simulator and FFT nodes: of one machine (``machines`` 0) or of a fleet."""
    if machines == 0:
        return [Node(package=PACKAGE, executable="simulator", name="simulator",
                     parameters=[config, overrides], output="screen", emulate_tty=True),
                Node(package=PACKAGE, executable="fft", name="fft", parameters=[config],
                     output="screen", emulate_tty=True)]
    nodes = []
    for k, model, scenario in zip(range(1, machines + 1),
                                  fleet.per_machine(models, machines, "models"),
                                  fleet.per_machine(scenarios, machines, "scenarios"),
                                  strict=True):
        machine = fleet.Machine(fleet.namespace(k), model, scenario)
        own = {name: ParameterValue(value, value_type=str)
               for name, value in machine.overrides().items()}
        nodes += [Node(package=PACKAGE, executable="simulator", name="simulator",
                       namespace=machine.namespace,
                       remappings=[("/clock", fleet.clock_topic(machine.namespace))],
                       parameters=[config, {**overrides, **own}], output="screen",
                       emulate_tty=True),
                  Node(package=PACKAGE, executable="fft", name="fft",
                       namespace=machine.namespace, parameters=[config], output="screen",
                       emulate_tty=True)]
    return nodes


def generate_launch_description() -> LaunchDescription:
    """Return the launch arguments and the nodes they configure."""
    config = PathJoinSubstitution([FindPackageShare(PACKAGE), "config", "simulator.yaml"])
    with open(config_dir() / "simulator.yaml") as f:
        defaults = yaml.safe_load(f)["simulator"]["ros__parameters"]
    arguments = [DeclareLaunchArgument(name, default_value=str(defaults[name]),
                                       description=description)
                 for name, (description, _) in ARGUMENTS.items()]
    arguments += [DeclareLaunchArgument(name, default_value=default, description=description)
                  for name, (description, default) in FLEET_ARGUMENTS.items()]
    # an explicit value_type: no YAML type guessing ('' stays an empty string, not null)
    overrides = {name: ParameterValue(LaunchConfiguration(name), value_type=kind)
                 for name, (_, kind) in ARGUMENTS.items()}

    def nodes(context):
        values = context.launch_configurations
        return machine_nodes(config, overrides, int(values["machines"]), values["models"],
                             values["scenarios"])

    return LaunchDescription([*arguments, OpaqueFunction(function=nodes)])
