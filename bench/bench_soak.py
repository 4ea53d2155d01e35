"""Soak run: the simulator, the FFT node and an independent consumer of every topic (the FFT
node's outputs included) for a given time, in their own ROS domain.

Prints per topic: messages, gap events, lost chunks, reorders, the first sequence received,
and the latency from the writer's source timestamp to the DDS reception and to the Python
callback (p50 / p99 / max, ms; see ``ddsbench.py``); how often ``/clock`` came before the
chunks it describes; and per process the RSS at the start (first chunk received) and at the
end (from ``/proc/<pid>/status``), the peak RSS and the CPU use. Stops by itself and stops
every process it started.

Usage: ``.venv/bin/python bench/bench_soak.py [--minutes 30] [--model compressor8_tpb]``
(``--minutes 1`` for a smoke run). Prints figures; asserts nothing.
"""

import argparse

from ddsbench import node_argv, print_processes, print_topics, run_session


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--minutes", type=float, default=30.0, help="minutes of data")
    parser.add_argument("--model", default="compressor8_tpb")
    parser.add_argument("--real-time-factor", type=float, default=1.0)
    args = parser.parse_args()
    # the FFT node and the consumer subscribe before the first chunk: the run from sample 0
    nodes = {"simulator": node_argv("simulator", "-p", f"model:={args.model}",
                                    "-p", f"real_time_factor:={float(args.real_time_factor)}",
                                    "-p", "wait_for_subscribers:=2"),
             "fft": node_argv("fft")}
    result = run_session(f"soak: simulator + fft, {args.model}, real_time_factor "
                         f"{args.real_time_factor:g}", nodes, 60.0 * args.minutes, with_fft=True)
    print_topics(result)
    print_processes(result)


if __name__ == "__main__":
    main()
