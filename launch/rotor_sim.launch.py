"""Launch the simulator and the FFT node with the package's ``config/simulator.yaml``.

``ros2 launch rotor_sim_ros rotor_sim.launch.py [model:=M] [scenario:=S] [method:=rosw|rk4]
[start_paused:=true] [wait_for_subscribers:=N]``.  The arguments override the parameter file;
their defaults are read from it (``model`` '' runs the scenario's model, else compressor8_tpb;
see docs/topics.md).  ``wait_for_subscribers:=1`` (the FFT node) or more holds the first chunk
until that many subscriptions on ``probes`` have matched, so no subscriber misses the start.
"""

import yaml
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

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


def generate_launch_description() -> LaunchDescription:
    """Return the simulator and FFT nodes with their launch arguments."""
    config = PathJoinSubstitution([FindPackageShare(PACKAGE), "config", "simulator.yaml"])
    with open(config_dir() / "simulator.yaml") as f:
        defaults = yaml.safe_load(f)["simulator"]["ros__parameters"]
    arguments = [DeclareLaunchArgument(name, default_value=str(defaults[name]),
                                       description=description)
                 for name, (description, _) in ARGUMENTS.items()]
    # an explicit value_type: no YAML type guessing ('' stays an empty string, not null)
    overrides = {name: ParameterValue(LaunchConfiguration(name), value_type=kind)
                 for name, (_, kind) in ARGUMENTS.items()}
    simulator = Node(package=PACKAGE, executable="simulator", name="simulator",
                     parameters=[config, overrides], output="screen", emulate_tty=True)
    fft = Node(package=PACKAGE, executable="fft", name="fft", parameters=[config],
               output="screen", emulate_tty=True)
    return LaunchDescription([*arguments, simulator, fft])
