"""One run of a sweep on a Dask worker: one bag through the offline simulator, and its result.

:func:`run_task` is the task ``rotor-sim sweep`` submits for every run
(:func:`rotor_sim_ros.sweep.execute.run_sweep`).  It builds the run's model and scenario from
the inputs it is given (a worker needs the package installed, not the sweep's files), runs
:class:`~.simulate.OfflineSimulator` into a bag under a temporary name and, when the bag is
closed, either renames it into the sweep's ``runs/`` directory (``bags: shared``: the
directory is visible to the worker under the same path) or returns its bytes for the client to
write (``bags: client``).  The result carries the run's ground-truth labels
(:func:`~rotor_sim_ros.sweep.index.truth_labels`: ``truth_…`` columns of the index).
Every problem becomes a ``failed`` result with its message; nothing is raised.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import socket
import tempfile
import time
from pathlib import Path
from typing import Any

from std_msgs.msg import String

from ..core.schema import ModelFileError
from ..sweep.index import (
    RUNS_DIR,
    bag_name,
    failed_result,
    outcome_of,
    part_name,
    truth_labels,
)
from ..sweep.runs import RunInputs, build
from .common import UsageError
from .simulate import OfflineSimulator

PARAMETERS_TOPIC = "/run_parameters"
"""The latched ``std_msgs/msg/String`` topic of a sweep bag: the run's parameters as JSON."""


def parameters_json(task: dict[str, Any]) -> str:
    """Return the ``/run_parameters`` text: run id, sweep, design index, factors, inputs."""
    inputs = RunInputs(**task["inputs"])
    return json.dumps({"run_id": task["run_id"], "sweep": task["sweep"],
                       "design_index": task["design_index"], "factors": task["factors"],
                       "inputs": inputs.as_dict()}, sort_keys=True)


def run_task(task: dict[str, Any]) -> tuple[dict[str, Any], bytes | None]:
    """Run one sweep run; returns its result columns and, with ``bags: client``, the bag.

    ``task`` holds ``run_id``, ``sweep`` (name), ``design_index``, ``factors``, ``inputs``
    (:class:`~rotor_sim_ros.sweep.runs.RunInputs` as a dict), ``session`` (the client's token
    in temporary file names) and ``out`` (the sweep directory for ``bags: shared``, else
    ``None``).
    """
    started = time.monotonic()
    inputs = RunInputs(**task["inputs"])
    duration = float(inputs.run.get("duration", math.nan))
    setup = math.nan
    shared = task["out"] is not None
    folder = Path(task["out"]) / RUNS_DIR if shared else \
        Path(tempfile.mkdtemp(prefix="rotor_sim_sweep_"))
    part = folder / part_name(task["run_id"], task["session"])
    stage = "cannot set up the run"
    try:
        model, scenario, run = build(inputs)
        runner = OfflineSimulator(model, scenario, method=run["method"], dt=run["dt"],
                                  sample_rate=run["sample_rate"],
                                  chunk_duration=run["chunk_duration"], seed=run["seed"],
                                  tolerance=run["tolerance"])
        setup = time.monotonic() - started
        runner.check(duration, part)
        stage = "the run failed"
        result = runner.run(part, duration, command=f"rotor-sim sweep {task['sweep']} "
                            f"(run {task['run_id']})",
                            latched=[(PARAMETERS_TOPIC, String(data=parameters_json(task)))])
        data = None
        if shared:
            os.replace(part, Path(task["out"]) / bag_name(task["run_id"]))
        else:
            data = part.read_bytes()
    except Exception as exc:  # noqa: BLE001 - any error of a run is its result, not the sweep's
        text = str(exc) if isinstance(exc, ModelFileError | UsageError) else \
            f"{type(exc).__name__}: {exc}"
        return failed_result(f"{stage}: {text}", duration, time.monotonic() - started, setup,
                             socket.gethostname()), None
    finally:
        part.unlink(missing_ok=True)
        if not shared:
            shutil.rmtree(folder, ignore_errors=True)
    failure = result.failure
    return {"outcome": outcome_of(result.status, failure.kind if failure else ""),
            "message": failure.describe() if failure else "",
            "failure_kind": failure.kind if failure else "",
            "failure_time": failure.time if failure else math.nan,
            "failure_location": failure.location if failure else "",
            "duration": duration, "sim_time": result.sim_time, "setup_time": setup,
            "run_time": result.wall_time, "wall_time": time.monotonic() - started,
            "real_time_factor": result.sim_time / result.wall_time if result.wall_time > 0
            else math.nan,
            "bag": bag_name(task["run_id"]), "worker": socket.gethostname(),
            **truth_labels(result.truths)}, data
