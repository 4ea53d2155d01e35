"""Sweep throughput on a local Dask cluster of 1 and 2 workers, and the per-run overhead.

A sweep of ``--runs`` runs (the model and scenario given, ``--duration`` s each, one noise seed
per run so that every run is distinct) is run with ``rotor-sim sweep``'s machinery
(:func:`rotor_sim_ros.sweep.execute.run_sweep` with the real run task) on a local cluster of 1
worker, then of 2, each into a fresh directory.  Printed:

* the sweep's wall time, and its busy time (first submission to last result: without the
  cluster's start and stop) and throughput over that, in runs per minute and sim seconds per
  wall second;
* the scaling efficiency: throughput with 2 workers / (2 × throughput with 1);
* per run, from the index: set-up on the worker (model, static equilibrium, reduction), the
  chunk loop (integration, resampling, writing the bag), the rest of the task on the worker,
  and what remains of the wall time per run and worker (submission, transfer, the client's
  index): the overhead against the run's own simulation time.

Usage: ``python bench/bench_sweep.py [--runs 24] [--duration 0.5] [--model jeffcott]
[--scenario NAME]``
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from rotor_sim_ros.sweep.execute import run_sweep
from rotor_sim_ros.sweep.index import read_index
from rotor_sim_ros.sweep.runs import plan
from rotor_sim_ros.sweep.spec import sweep_from_dict
from rotor_sim_ros.tools.sweep_run import run_task


def spec(args) -> dict:
    d = {"format": "rotor_sim_ros/sweep/1", "name": "bench", "model": args.model,
         "run": {"duration": args.duration}, "set": {"model.sensor_noise": 1.0e-7},
         "factors": [{"name": "seed", "path": "run.seed", "values": list(range(args.runs))}]}
    if args.scenario:
        d["scenario"] = args.scenario
    return d


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=24)
    parser.add_argument("--duration", type=float, default=0.5, help="sim time per run, s")
    parser.add_argument("--model", default="jeffcott")
    parser.add_argument("--scenario", default=None)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        sweep = sweep_from_dict(spec(args), "bench", Path(tmp))
        runs, _ = plan(sweep)
        print(f"{len(runs)} runs of {args.duration:g} s of {args.model}"
              f"{' / ' + args.scenario if args.scenario else ''}, local cluster")
        print(f"{'workers':>7} {'sweep':>7} {'busy':>7} {'runs/min':>9} {'sim s/s':>8} "
              f"{'set-up':>7} {'loop':>6} {'task':>6} {'other':>6} {'overhead':>8}")
        throughput = {}
        for workers in (1, 2):
            out = Path(tmp) / f"w{workers}"
            t0 = time.monotonic()
            result = run_sweep(sweep.name, runs, ["seed"], out, run_task, workers=workers)
            wall = time.monotonic() - t0
            rows = read_index(out)
            assert result.counts.get("completed") == len(runs), result.counts
            busy = result.busy_time
            throughput[workers] = len(runs) / busy
            sim = sum(r["sim_time"] for r in rows)
            setup = statistics.mean(r["setup_time"] for r in rows)
            loop = statistics.mean(r["run_time"] for r in rows)
            task = statistics.mean(r["wall_time"] for r in rows)
            per_run = busy * workers / len(runs)  # worker-seconds per run
            other = per_run - task
            overhead = (per_run - loop) / loop
            print(f"{workers:7d} {wall:6.2f}s {busy:6.2f}s {60 * throughput[workers]:9.1f} "
                  f"{sim / busy:8.3f} {setup:6.3f}s {loop:5.3f}s {task - setup - loop:5.3f}s "
                  f"{other:5.3f}s {100 * overhead:7.1f}%")
        print(f"scaling efficiency (2 workers): {throughput[2] / (2 * throughput[1]):.1%}")
        print("set-up, loop, task (the rest of the task on the worker) and other (per run and "
              "worker, outside the task) are means per run; overhead = (wall time per run and "
              "worker - loop) / loop")


if __name__ == "__main__":
    main()
