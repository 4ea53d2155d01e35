"""The output directory of a sweep and its runs index (Parquet).

Layout of ``DIR``:

* ``DIR/runs/<run id>.mcap`` — one bag per run.  A bag only ever appears under this name
  complete: it is written under a hidden temporary name (``.<run id>.<session>.part``) and
  renamed when it is closed, so a bag that exists is complete;
* ``DIR/index.parquet`` — one row per run (:data:`COLUMNS`, the factor columns after
  ``design_index``), rewritten whole under a temporary name and renamed, so it is always a
  complete file.  A row is added only after its bag is in place; a run that failed before it
  could write a bag has a row with an empty ``bag``.

The outcome of a run (:func:`outcome_of`) is ``completed`` (it reached its duration),
``contact`` (it stopped when a film closed: the bag holds the run up to the contact) or
``failed`` (a numerical failure, whose bag holds the valid part, or an error before or while
running, with the message and no bag).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq
from mcap.exceptions import McapError
from mcap.reader import make_reader

INDEX_FILE = "index.parquet"
RUNS_DIR = "runs"
PART_SUFFIX = ".part"
RESULT_RECORD = "rotor_sim_ros/result"
"""The bag's metadata record written when it is closed (``tools/bag.py``, ``docs/offline.md``)."""

COMPLETED, CONTACT, FAILED = "completed", "contact", "failed"
OUTCOMES = (COMPLETED, CONTACT, FAILED)
HEAD = ("run_id", "design_index")
"""The index's first columns; the factor columns follow them."""
RESULT_COLUMNS = ("outcome", "message", "failure_kind", "failure_time", "failure_location",
                  "duration", "sim_time", "setup_time", "run_time", "wall_time",
                  "real_time_factor", "bag", "worker")
"""The index's columns after the factors (``docs/sweep.md`` says what each holds)."""
LABEL_PREFIX = "truth_"
"""Start of the names of the ground-truth label columns (:func:`truth_labels`), which follow
the factors."""


def truth_labels(truths: Iterable[dict[str, Any]]) -> dict[str, float]:
    """Return per-run labels of a run's truths: each fault's largest severity, rub contact.

    Keys (all starting with :data:`LABEL_PREFIX`): ``truth_<fault>_max_severity``,
    ``truth_<fault>_contact_fraction`` (rubs only: the fraction of all the run's samples in
    contact) and ``truth_healthy_fraction``: the fraction of samples in chunks without an
    active fault.  Empty when there are no truths.
    """
    samples = 0
    healthy = 0
    severity: dict[str, float] = {}
    contact: dict[str, float] = {}
    for t in truths:
        n = t["n"]
        samples += n
        healthy += n if t["healthy"] else 0
        for f in t["faults"]:
            name = f["name"]
            severity[name] = max(severity.get(name, 0.0), float(f["severity"]))
            if "contact_fraction" in f:
                contact[name] = contact.get(name, 0.0) + f["contact_fraction"] * n
    if samples == 0:
        return {}
    labels = {f"{LABEL_PREFIX}healthy_fraction": healthy / samples}
    for name, s in severity.items():
        labels[f"{LABEL_PREFIX}{name}_max_severity"] = s
        if name in contact:
            labels[f"{LABEL_PREFIX}{name}_contact_fraction"] = contact[name] / samples
    return labels


def bag_name(run_id: str) -> str:
    """Return the bag of a run, relative to the sweep directory."""
    return f"{RUNS_DIR}/{run_id}.mcap"


def part_name(run_id: str, session: str) -> str:
    """Return the temporary name of a run's bag while it is written (in ``DIR/runs``)."""
    return f".{run_id}.{session}{PART_SUFFIX}"


def outcome_of(status: str, failure_kind: str) -> str:
    """Return a run's outcome from its bag's status (``complete``, ``failed``), failure kind."""
    if status == "complete":
        return COMPLETED
    return CONTACT if failure_kind == CONTACT else FAILED


def failed_result(message: str, duration: float, wall_time: float = math.nan,
                  setup_time: float = math.nan, worker: str = "") -> dict[str, Any]:
    """Return the result columns of a run that failed before it could write a bag."""
    return {"outcome": FAILED, "message": message, "failure_kind": "error",
            "failure_time": math.nan, "failure_location": "", "duration": duration,
            "sim_time": 0.0, "setup_time": setup_time, "run_time": math.nan,
            "wall_time": wall_time, "real_time_factor": math.nan, "bag": "", "worker": worker}


def result_from_bag(path: Path) -> dict[str, Any]:
    """Return the result columns of a run read back from its complete bag's result record.

    Used for a bag whose row is missing (a sweep stopped between the bag and its row, or a
    worker that finished after its client left).  The set-up and total times are not in the
    bag (``NaN``).  Raises ``ValueError`` if the bag has no result record.
    """
    try:
        with open(path, "rb") as f:
            records = {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}
    except (OSError, McapError, EOFError) as exc:
        raise ValueError(f"{path}: cannot read the bag's result: {exc}") from None
    result = records.get(RESULT_RECORD)
    if result is None:
        raise ValueError(f"{path}: the bag has no {RESULT_RECORD} record")
    sim_time = float(result.get("sim_time", "nan"))
    run_time = float(result.get("wall_time_s", "nan"))
    kind = result.get("failure_kind", "")
    run = records.get("rotor_sim_ros", {})
    return {"outcome": outcome_of(result.get("status", ""), kind),
            "message": result.get("failure", ""), "failure_kind": kind,
            "failure_time": float(result.get("failure_time") or "nan"),
            "failure_location": result.get("failure_location", ""),
            "duration": float(run.get("duration_requested", "nan")), "sim_time": sim_time,
            "setup_time": math.nan, "run_time": run_time, "wall_time": math.nan,
            "real_time_factor": sim_time / run_time if run_time > 0 else math.nan,
            "bag": bag_name(path.stem), "worker": ""}


def read_index(out: Path) -> list[dict[str, Any]]:
    """Return the rows of ``DIR/index.parquet`` (none if it does not exist)."""
    path = out / INDEX_FILE
    if not path.exists():
        return []
    try:
        return pq.read_table(path).to_pylist()
    except (OSError, pa.ArrowException) as exc:
        raise ValueError(f"{path}: not a readable runs index: {exc}") from None


def columns(factor_names: Sequence[str], rows: Iterable[dict[str, Any]]) -> list[str]:
    """Column order: the head, the factors (then any other factor found in ``rows``), results."""
    fixed = set(HEAD) | set(RESULT_COLUMNS)
    names = list(HEAD) + list(factor_names)
    for row in rows:
        names += [k for k in row if k not in fixed and k not in names]
    return names + list(RESULT_COLUMNS)


def write_index(out: Path, rows: Sequence[dict[str, Any]], factor_names: Sequence[str],
                session: str) -> Path:
    """Write the rows (sorted by run id) to ``DIR/index.parquet`` atomically; returns its path.

    Factors of runs from earlier sweeps into the same directory keep their columns (null in
    the rows that do not have them).
    """
    path = out / INDEX_FILE
    ordered = sorted(rows, key=lambda r: r["run_id"])
    names = columns(factor_names, ordered)
    table = pa.table({name: pa.array([row.get(name) for row in ordered]) for name in names})
    tmp = out / f".{INDEX_FILE}.{session}{PART_SUFFIX}"
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path
