"""Loading the model and scenario named on a ``rotor-sim`` command line (:func:`load_inputs`)."""

from __future__ import annotations

from pathlib import Path

from ..core.modelfile import load_model
from ..core.scenario import check_scenario
from ..core.scenariofile import load_scenario
from ..core.schema import ModelFileError
from ..paths import resolve_model, resolve_scenario
from .common import UsageError


def load_inputs(model_arg: str | None, scenario_arg: str | None):
    """Resolve and load the model and scenario of the command line.

    ``model_arg`` may be omitted (``None`` or ``-``) when the scenario names its model.
    Returns ``(model, scenario or None, notes)``; raises :class:`UsageError` with the loader's
    message (which names the file and field) on any problem.
    """
    notes: list[str] = []
    if model_arg == "-":
        model_arg = None
    scenario = None
    try:
        if scenario_arg is not None:
            scenario = load_scenario(resolve_scenario(scenario_arg), resolve_model)
        if model_arg is None:
            if scenario is None:
                raise UsageError("give a MODEL (name or file) or a --scenario that names one")
            if scenario.model is None:
                raise UsageError(f"scenario {scenario.name!r} names no model (its 'model' field "
                                 "is absent): give MODEL as well")
            model_path = Path(scenario.model)
        else:
            model_path = resolve_model(model_arg)
        model = load_model(model_path)
        if scenario is not None:
            if scenario.model is not None and Path(scenario.model) != model_path.resolve():
                notes.append(f"scenario {scenario.name!r} was written for model file "
                             f"{scenario.model}; running it on {model_path}")
            check_scenario(scenario, model, scenario_arg)
    except (FileNotFoundError, ModelFileError) as exc:
        raise UsageError(str(exc)) from None
    return model, scenario, notes
