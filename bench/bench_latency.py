"""Publish → receive latency of every topic of the live simulator, with and without the
package's Fast DDS transport profile.

Each configuration is one run in its own ROS domain (``ROS_AUTOMATIC_DISCOVERY_RANGE=
LOCALHOST``): an independent consumer process subscribed to every topic (reliable, the depths
of ``docs/topics.md``; plain rclpy defaults, no profile) and the venv's ``simulator`` at the
given model and real-time factor. Prints per topic: messages, gap events, lost chunks and
reorders (by the header's ``sequence`` / ``first_sample_index``), the first sequence number
received (0: nothing missed at the start), and the latency from the writer's source timestamp
to the DDS reception (``dds``) and to the Python callback (``app``): p50 / p99 / max in ms;
then how often ``/clock`` arrived before the chunk of each data topic that it describes; then
the processes' RSS and CPU. Goal: app p99 < 20 ms, max < 50 ms on every topic over 60 s.

* ``profile``: the simulator as ``ros2 run`` starts it: it applies the package's profile
  (``rotor_sim_ros/nodes/transport.py``);
* ``default``: the simulator with a user profile that is empty, i.e. Fast DDS's defaults
  (512 KB shared-memory segment).

Usage: ``.venv/bin/python bench/bench_latency.py [--duration 60] [--model compressor8_tpb]
[--real-time-factor 1] [--config profile default]``. Prints figures; asserts nothing.
"""

import argparse
import tempfile
from pathlib import Path

from ddsbench import node_argv, print_processes, print_topics, run_session

EMPTY_PROFILE = '<?xml version="1.0"?>\n<profiles/>\n'


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=60.0, help="s of data per run")
    parser.add_argument("--model", default="compressor8_tpb")
    parser.add_argument("--real-time-factor", type=float, default=1.0)
    parser.add_argument("--config", nargs="+", choices=("profile", "default"),
                        default=["profile", "default"])
    args = parser.parse_args()
    simulator = node_argv("simulator", "-p", f"model:={args.model}",
                          "-p", f"real_time_factor:={float(args.real_time_factor)}")
    with tempfile.TemporaryDirectory() as tmp:
        empty = Path(tmp) / "empty_profile.xml"
        empty.write_text(EMPTY_PROFILE)
        envs = {"profile": {}, "default": {"FASTRTPS_DEFAULT_PROFILES_FILE": str(empty)}}
        for config in args.config:
            result = run_session(f"{config}: {args.model}, real_time_factor "
                                 f"{args.real_time_factor:g}",
                                 {"simulator": simulator}, args.duration, with_fft=False,
                                 node_env=envs[config])
            print_topics(result)
            print_processes(result)


if __name__ == "__main__":
    main()
