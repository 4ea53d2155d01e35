"""``rotor-sim record``: the live simulator's topics from a running graph into an MCAP bag."""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from ..messages.qos import reliable
from .bag import BagWriter
from .bag_output import Interrupt, check_out, record_topics
from .common import EXIT_OK


def cmd_record(args: argparse.Namespace) -> int:
    """Run ``rotor-sim record``."""
    out = check_out(Path(args.out), args.force)
    topics = record_topics(args.namespace)
    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    counts: dict[str, int] = {}
    try:
        node = rclpy.create_node(
            "rotor_sim_recorder", context=context,
            parameter_overrides=[Parameter("use_sim_time", value=not args.system_time)])
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        clock = node.get_clock()
        with BagWriter(out, overwrite=args.force) as bag, Interrupt() as interrupt:
            bag.add_metadata("rotor_sim_ros/record", {
                "time_base": "system time" if args.system_time else "sim time (/clock)",
                "namespace": args.namespace, "command": " ".join(["rotor-sim", *args.argv])})
            for name, msg_type, latched, depth in topics:
                bag.add_topic(name, msg_type, latched=latched, depth=depth)
                qos = reliable(depth, latched)

                def store(data: bytes, name: str = name) -> None:
                    bag.write_serialized(name, data, max(clock.now().nanoseconds, 0))

                node.create_subscription(msg_type, name, store, qos, raw=True)
            print(f"rotor-sim record: recording {len(topics)} topics to {out} "
                  f"({'system' if args.system_time else 'sim'} time); Ctrl-C to stop",
                  file=sys.stderr)
            end = time.monotonic() + args.duration if args.duration else math.inf
            try:
                while not interrupt.requested and time.monotonic() < end:
                    executor.spin_once(timeout_sec=min(0.1, max(end - time.monotonic(), 0)))
            except KeyboardInterrupt:
                pass
            counts = dict(bag.counts)
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    got = ", ".join(f"{t} {n}" for t, n in counts.items() if n) or "no messages"
    print(f"wrote {out}: {sum(counts.values())} messages ({got})")
    return EXIT_OK
