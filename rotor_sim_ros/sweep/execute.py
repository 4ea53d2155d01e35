"""Running a sweep's plan on Dask distributed: resume, bounded submission, clean stops.

:func:`run_sweep` skips the runs whose bag is already in ``DIR/runs`` (their id is the hash of
their inputs, so a bag of the same id is the same run), submits the others to a Dask cluster
and writes one row of ``DIR/index.parquet`` per finished run (:mod:`.index`).

* **Cluster.**  Without ``scheduler``, a :class:`distributed.LocalCluster` of ``workers``
  single-threaded worker processes (default: one per core of this process's CPU affinity);
  its workers are started with SIGINT ignored, so a Ctrl-C in the terminal reaches only this
  client.  With ``scheduler`` (``tcp://host:8786``), the existing cluster behind it.
* **Bags.**  ``shared``: the workers write into ``DIR/runs`` themselves (``DIR`` must be the
  same path on every worker, e.g. a network file system); ``client``: each worker returns its
  bag's bytes and this client writes them.  Either way under a temporary name, renamed once
  complete.
* **Submission.**  At most twice as many runs as the cluster has worker threads are in flight
  at once, so a stop request leaves few runs to wait for and workers that join later get work.
* **Stopping.**  The first request of ``stop`` (a Ctrl-C or SIGTERM) submits nothing more and
  waits for the runs in flight; a second one abandons them.  Either way the index is written
  with every finished run, the session's temporary files are removed, and a bag that a worker
  completed without a row yet (a run abandoned while it finished) gets its row from the bag.
  A sweep on the local cluster also removes the temporary files that an earlier session killed
  outright (SIGKILL, power loss) left behind; with ``scheduler`` they are left alone, since a
  worker of that cluster may still be writing one.  One sweep at a time writes into a ``DIR``.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import time
import uuid
from collections import Counter, deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .index import (
    LABEL_PREFIX,
    RESULT_COLUMNS,
    RUNS_DIR,
    bag_name,
    failed_result,
    part_name,
    read_index,
    result_from_bag,
    write_index,
)
from .progress import SweepProgress
from .runs import PlannedRun

BAG_MODES = ("shared", "client")
INDEX_INTERVAL = 2.0
"""Seconds between rewrites of the index while the sweep runs (and once at its end)."""
POLL = 0.25
"""Longest wait for a run to finish before the loop checks for a stop request, s."""
IN_FLIGHT_PER_THREAD = 2


class ClusterError(RuntimeError):
    """The Dask cluster could not be started or reached; the message says which and why."""


@dataclass
class SweepResult:
    """What :func:`run_sweep` did: planned runs, runs done before, this session's outcomes.

    ``workers`` is the number of workers when the sweep started, ``busy_time`` the wall time
    from the first submission to the last result (s; the cluster's start and stop excluded).
    """

    total: int
    before: int
    counts: Counter = field(default_factory=Counter)
    interrupted: bool = False
    index: Path | None = None
    workers: int = 0
    busy_time: float = 0.0


def local_workers() -> int:
    """One worker per core this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    """Ignore SIGINT while worker processes start (they inherit it); main thread only."""
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextlib.contextmanager
def open_client(scheduler: str | None, workers: int | None) -> Iterator[Any]:
    """Yield a Dask client of a new local cluster, or of the cluster at ``scheduler``."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=30)
        except (OSError, TimeoutError, ValueError) as exc:
            raise ClusterError(f"--scheduler {scheduler}: cannot connect: {exc}") from None
        with client:
            yield client
        return
    n = workers or local_workers()
    try:
        with _sigint_ignored():
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.ERROR)
    except (OSError, RuntimeError, TimeoutError) as exc:
        raise ClusterError(f"cannot start a local cluster of {n} workers: {exc}") from None
    with cluster, Client(cluster) as client:
        yield client


def _payload(run: PlannedRun, sweep: str, session: str, out: Path | None) -> dict[str, Any]:
    inputs = run.inputs
    return {"run_id": run.run_id, "sweep": sweep, "design_index": run.design_index,
            "factors": run.factors, "session": session,
            "inputs": {"model": inputs.model, "scenario": inputs.scenario, "run": inputs.run},
            "out": str(out) if out is not None else None}


def _row(run: PlannedRun, result: dict[str, Any]) -> dict[str, Any]:
    return {"run_id": run.run_id, "design_index": run.design_index, **run.factors, **result}


def _collect(future: Any, run: PlannedRun, out: Path, session: str) -> dict[str, Any]:
    """Return the result of a finished future; write a bag sent back (atomically)."""
    duration = float(run.inputs.run["duration"])
    try:
        result, data = future.result()
    except Exception as exc:  # noqa: BLE001 - the task raised, or its worker died
        return failed_result(f"the run did not return: {type(exc).__name__}: {exc}", duration)
    if data is not None:
        part = out / RUNS_DIR / part_name(run.run_id, session)
        part.write_bytes(data)
        os.replace(part, out / result["bag"])
    elif result["bag"] and not (out / result["bag"]).exists():
        return failed_result(f"worker {result['worker']} wrote {out / result['bag']}, which "
                             "this client does not see: give the sweep directory as a path "
                             "shared by every worker, or --bags client", duration,
                             result["wall_time"], result["setup_time"], result["worker"])
    return result


def _resume(runs: list[PlannedRun], out: Path, rows: dict[str, dict[str, Any]]
            ) -> list[PlannedRun]:
    """Rows for the runs whose bag exists (from the index, else the bag); returns the rest."""
    pending = []
    for run in runs:
        bag = out / bag_name(run.run_id)
        old = rows.get(run.run_id)
        if not bag.exists():
            pending.append(run)
            continue
        if old is not None and old.get("bag"):
            result = {k: old.get(k) for k in RESULT_COLUMNS}
            result.update({k: v for k, v in old.items() if k.startswith(LABEL_PREFIX)})
        else:
            try:
                result = result_from_bag(bag)
            except ValueError:
                pending.append(run)
                continue
        rows[run.run_id] = _row(run, result)
    return pending


def run_sweep(name: str, runs: list[PlannedRun], factor_names: list[str], out: Path,
              task: Callable[[dict[str, Any]], tuple[dict[str, Any], bytes | None]],
              scheduler: str | None = None, workers: int | None = None,
              bags: str = "shared", progress: bool | None = None,
              stop: Callable[[], int] = lambda: 0) -> SweepResult:
    """Run the planned runs of sweep ``name`` that have no bag in ``out`` yet.

    ``task`` runs one run on a worker (``rotor-sim sweep`` passes
    :func:`rotor_sim_ros.tools.sweep_run.run_task`); ``stop()`` returns how many stop requests
    were made.  Raises :class:`ClusterError` if the cluster cannot be started or reached.
    """
    if bags not in BAG_MODES:
        raise ValueError(f"bags {bags!r}: allowed {', '.join(BAG_MODES)}")
    from distributed import wait

    out = out.resolve()
    (out / RUNS_DIR).mkdir(parents=True, exist_ok=True)
    session = uuid.uuid4().hex[:12]
    if scheduler is None:  # no worker of another cluster can be writing: earlier sessions' parts
        for part in (out / RUNS_DIR).glob(part_name("*", "*")):
            part.unlink(missing_ok=True)
    rows = {r["run_id"]: r for r in read_index(out)}
    pending = _resume(runs, out, rows)
    result = SweepResult(len(runs), len(runs) - len(pending))
    meter = SweepProgress(len(runs), result.before, enabled=progress)
    sim_seconds = 0.0
    try:
        if pending:
            with open_client(scheduler, workers) as client:
                result.workers = len(client.nthreads())
                queue = deque(pending)
                in_flight: dict[Any, PlannedRun] = {}
                written = first = time.monotonic()
                target = out if bags == "shared" else None
                try:
                    while queue or in_flight:
                        requests = stop()
                        if requests >= 2:
                            break
                        if requests == 0:
                            threads = max(sum(client.nthreads().values()), 1)
                            while queue and len(in_flight) < IN_FLIGHT_PER_THREAD * threads:
                                run = queue.popleft()
                                future = client.submit(
                                    task, _payload(run, name, session, target), pure=False,
                                    key=f"sweep-{run.run_id}-{session}")
                                in_flight[future] = run
                        elif not in_flight:
                            break
                        try:
                            done = wait(list(in_flight), timeout=POLL,
                                        return_when="FIRST_COMPLETED").done
                        except TimeoutError:
                            done = set()
                        for future in done:
                            run = in_flight.pop(future)
                            outcome = _collect(future, run, out, session)
                            rows[run.run_id] = _row(run, outcome)
                            result.counts[outcome["outcome"]] += 1
                            sim_seconds += outcome["sim_time"]
                            result.busy_time = time.monotonic() - first
                        if time.monotonic() - written > INDEX_INTERVAL:
                            write_index(out, list(rows.values()), factor_names, session)
                            written = time.monotonic()
                        meter.update(result.counts, sim_seconds)
                finally:
                    client.cancel(list(in_flight))
        result.interrupted = stop() > 0
    finally:
        for part in (out / RUNS_DIR).glob(part_name("*", session)):
            part.unlink(missing_ok=True)
        _resume(runs, out, rows)
        result.index = write_index(out, list(rows.values()), factor_names, session)
        meter.finish(result.counts, sim_seconds)
    return result

