"""One run of a sweep: its full inputs, its id, the plan of a sweep, and its model and scenario.

A run's inputs are plain data: the model file's data and the scenario file's data with the
sweep's ``set`` entries and the run's factor values applied along their paths, and the run
settings.  The **run id** is the first 16 hex digits of the SHA-256 of their canonical JSON
(sorted keys, no spaces; floats as Python's shortest repr), so two runs have the same id
exactly when they have the same inputs, whatever sweep, factor names or design produced them.

The data is copied through JSON before the values are set, which also separates what a YAML
alias shared (``bearing: *bearing``): a path sets the one place it names; ``[*]`` sets every
entry of a list.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

from ..core.model import Model
from ..core.modelfile import model_from_dict
from ..core.scenario import Scenario, check_scenario
from ..core.scenariofile import scenario_from_dict
from ..core.schema import ModelFileError
from ..paths import resolve_model
from . import dotted
from .design import Value, design_points
from .spec import SweepSpec, check_run_settings

RUN_FORMAT = "rotor_sim_ros/sweep-run/1"
"""Tag of the hashed inputs (and of the ``/run_parameters`` JSON)."""
ID_LENGTH = 16


class RunInputError(ValueError):
    """A design point whose model, scenario or run settings the readers refuse."""


@dataclass(frozen=True)
class RunInputs:
    """Everything a run depends on: the model and scenario data, the run settings."""

    model: dict
    scenario: dict | None
    run: dict[str, Any]

    def as_dict(self) -> dict[str, Any]:
        """Return the hashed form (also written to the bag)."""
        return {"format": RUN_FORMAT, "model": self.model, "scenario": self.scenario,
                "run": self.run}

    @property
    def run_id(self) -> str:
        """The hash of the inputs (see the module text)."""
        text = json.dumps(self.as_dict(), sort_keys=True, separators=(",", ":"),
                          allow_nan=False)
        return hashlib.sha256(text.encode()).hexdigest()[:ID_LENGTH]


@dataclass(frozen=True)
class PlannedRun:
    """A run of the plan: its place in the design, id, factor values and inputs."""

    design_index: int
    run_id: str
    factors: dict[str, Value]
    inputs: RunInputs


def _copy(data: Any) -> Any:
    return json.loads(json.dumps(data))


def inputs_of(spec: SweepSpec, point: dict[str, Value]) -> RunInputs:
    """Return a design point's inputs: the base data, then ``set``, then the factor values."""
    data = {"model": _copy(spec.model_data), "scenario": _copy(spec.scenario_data),
            "run": dict(spec.run)}
    assignments = list(spec.fixed) + [(p, point[f.name]) for f in spec.factors for p in f.paths]
    for path, value in assignments:
        dotted.assign(data[path.root], path, _copy(value))
    return RunInputs(data["model"], data["scenario"], data["run"])


def build(inputs: RunInputs, model_label: str = "model",
          scenario_label: str = "scenario") -> tuple[Model, Scenario | None, dict[str, Any]]:
    """Validate a run's inputs: returns its model, scenario and run settings.

    The labels name the base files in messages.  Raises :class:`ModelFileError` from the
    readers (the message names the field and the rule).
    """
    model = model_from_dict(inputs.model, model_label)
    scenario = None
    if inputs.scenario is not None:
        scenario = scenario_from_dict(inputs.scenario, scenario_label,
                                      resolve_model=resolve_model)
        check_scenario(scenario, model, scenario_label)
    settings = check_run_settings(inputs.run, "the run settings")
    return model, scenario, settings


def describe(factors: dict[str, Value]) -> str:
    """``name = value, ...`` of a run's factors, for messages."""
    return ", ".join(f"{k} = {v!r}" for k, v in factors.items()) or "no factors"


def plan(spec: SweepSpec) -> tuple[list[PlannedRun], int]:
    """Return the sweep's runs in design order and how many duplicate points were dropped.

    Every run is validated here, before anything runs (:func:`build`); a design point with
    the same inputs as an earlier one is the same run and is planned once.  Raises
    :class:`RunInputError` naming the sweep file, the run's factor values and the field.
    """
    runs: list[PlannedRun] = []
    seen: set[str] = set()
    points = design_points(spec.kind, spec.factors, spec.samples, spec.seed)
    for k, point in enumerate(points):
        where = f"{spec.source}: run {k} of {len(points)} ({describe(point)})"
        try:
            inputs = inputs_of(spec, point)
        except dotted.PathError as exc:
            raise RunInputError(f"{where}: {exc}") from None
        rid = inputs.run_id
        if rid in seen:
            continue
        seen.add(rid)
        try:
            build(inputs, str(spec.model_file), str(spec.scenario_file))
        except ModelFileError as exc:
            raise RunInputError(f"{where}: {exc}") from None
        runs.append(PlannedRun(k, rid, dict(point), inputs))
    return runs, len(points) - len(runs)
