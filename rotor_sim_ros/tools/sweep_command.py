"""``rotor-sim sweep``: the command line of scenario sweeps (``docs/sweep.md``).

Reads and plans the sweep (:mod:`rotor_sim_ros.sweep`; every run is validated before any
runs), then runs it on Dask with :func:`~rotor_sim_ros.sweep.execute.run_sweep`, each run
being :func:`~.sweep_run.run_task`.
"""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from ..core.schema import ModelFileError
from ..sweep.execute import ClusterError, run_sweep
from ..sweep.index import bag_name
from ..sweep.runs import RunInputError, describe, plan
from ..sweep.spec import load_sweep
from .bag_output import Interrupt
from .common import EXIT_OK, EXIT_SIGNAL_BASE, UsageError
from .sweep_run import run_task


def _check_out(out: Path) -> Path:
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} is a file; give a directory (created if missing)")
    existing = next((p for p in out.parents if p.exists()), None)
    if existing is not None and not existing.is_dir():
        raise UsageError(f"--out {out}: {existing} is a file, not a directory")
    return out


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run ``rotor-sim sweep``."""
    if args.scheduler is not None and args.workers is not None:
        raise UsageError("--workers sets the size of the local cluster; with --scheduler the "
                         "cluster's own workers run the sweep")
    try:
        spec = load_sweep(args.spec)
        runs, duplicates = plan(spec)
    except (ModelFileError, RunInputError) as exc:
        raise UsageError(str(exc)) from None
    out = _check_out(Path(args.out))
    dropped = f"; {duplicates} duplicate design points run once" if duplicates else ""
    if args.dry_run:
        for run in runs:
            done = "done" if (out / bag_name(run.run_id)).exists() else "to run"
            print(f"{run.run_id}  {done:6}  {describe(run.factors)}")
        print(f"sweep {spec.name}: {len(runs)} runs{dropped}", file=sys.stderr)
        return EXIT_OK
    bags = args.bags or ("client" if args.scheduler else "shared")
    where = args.scheduler or (f"a local cluster of {args.workers} workers" if args.workers
                               else "a local cluster of one worker per core")
    print(f"rotor-sim sweep: {spec.name}: {len(runs)} runs{dropped}, on {where}, bags to "
          f"{out}/runs ({bags})", file=sys.stderr)
    with Interrupt() as interrupt:
        try:
            result = run_sweep(spec.name, runs, [f.name for f in spec.factors], out, run_task,
                               scheduler=args.scheduler, workers=args.workers, bags=bags,
                               progress=args.progress, stop=lambda: interrupt.count)
        except ClusterError as exc:
            raise UsageError(str(exc)) from None
        except OSError as exc:
            raise UsageError(f"--out {out}: {exc}") from None
    counts = result.counts
    summary = (f"{result.index}: {result.total} runs; this time {sum(counts.values())} "
               f"({counts['completed']} completed, {counts['contact']} contact, "
               f"{counts['failed']} failed), {result.before} done before")
    if result.interrupted:
        name = signal.Signals(interrupt.signum).name
        print(f"rotor-sim sweep: interrupted by {name}; wrote {summary}", file=sys.stderr)
        return EXIT_SIGNAL_BASE + interrupt.signum
    print(f"wrote {summary}")
    return EXIT_OK
