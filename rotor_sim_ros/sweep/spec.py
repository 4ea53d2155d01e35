"""Sweep files (``format: rotor_sim_ros/sweep/1``) read and validated into :class:`SweepSpec`.

The schema is documented in ``docs/sweep.md``.  The file is read and checked with
:mod:`rotor_sim_ros.core.schema` like model files, so every problem raises
:class:`~rotor_sim_ros.core.schema.ModelFileError` naming the file, the field and the rule::

    example.yaml: factors[1].range = [0.0, 0.001]: must be > 0 at both ends with scale log

The base model and scenario are read as YAML data (the factors and ``set`` entries are applied
to that data, run by run, and the model and scenario readers then check each run:
:mod:`.runs`), and checked once as given.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..core import run_config
from ..core.modelfile import model_from_dict
from ..core.scenario import check_scenario
from ..core.scenariofile import scenario_from_dict
from ..core.schema import (
    ANY,
    POSITIVE,
    ModelFileError,
    Section,
    bad,
    check_number,
    fail,
    is_number,
    read_yaml,
    unique,
)
from ..paths import resolve_model, resolve_scenario
from . import dotted
from .design import KINDS, MAX_RUNS, SCALES, Factor, Value, grid_size

SWEEP_FORMAT = "rotor_sim_ros/sweep/1"
_TOP_KEYS = ("format", "name", "description", "model", "scenario", "run", "set", "design",
             "factors")
RUN_KEYS = ("duration", "method", "dt", "tolerance", "sample_rate", "chunk_duration", "seed")
"""The run settings (``rotor-sim simulate``'s options of the same names)."""
_DESIGN_KEYS = ("kind", "samples", "seed")
_FACTOR_KEYS = ("name", "path", "paths", "values", "range", "scale", "levels", "integer")
RESERVED_NAMES = ("run_id", "design_index", "outcome", "message", "failure_kind",
                  "failure_time", "failure_location", "duration", "sim_time", "setup_time",
                  "run_time", "wall_time", "real_time_factor", "bag", "worker")
"""Columns of the runs index that factors cannot be named after."""


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep file.

    ``model_data`` and ``scenario_data`` are the base files' YAML data (the scenario without
    its ``model``: the sweep's model is used), ``run`` the base run settings, ``fixed`` the
    ``set`` entries applied to every run, then the ``factors`` of each design point.
    """

    source: str
    name: str
    description: str
    model_file: Path
    model_data: dict
    scenario_file: Path | None
    scenario_data: dict | None
    run: dict[str, Any]
    fixed: tuple[tuple[dotted.FieldPath, Any], ...]
    kind: str
    samples: int | None
    seed: int
    factors: tuple[Factor, ...]


def check_run_settings(data: Any, src: str, path: str = "run") -> dict[str, Any]:
    """Check run settings (``duration``, ``method``, ``dt``, ``sample_rate``, ...).

    Returns them with the defaults of ``rotor-sim simulate`` filled in; the ranges are the
    simulator's (:mod:`rotor_sim_ros.core.run_config`).  ``duration`` is required.
    """
    sec = Section(src, path, data, RUN_KEYS)
    out: dict[str, Any] = {"duration": sec.number("duration", "s", POSITIVE),
                           "method": sec.choice("method", run_config.METHOD_NAMES,
                                                run_config.DEFAULT_METHOD)}
    for key in ("dt", "tolerance", "sample_rate", "chunk_duration", "seed"):
        setting = run_config.SETTINGS[key]
        value = sec.raw(key, setting.default, setting.rule())
        integer = isinstance(setting.default, int)
        kind_ok = (isinstance(value, int) and not isinstance(value, bool)) if integer \
            else is_number(value)
        if not kind_ok or setting.problem(value):
            what = "an integer" if integer else "a number"
            raise bad(src, sec.sub(key), value, f"must be {what} in {setting.range_text()} "
                                                f"({setting.description})")
        out[key] = int(value) if integer else float(value)
    return out


def _resolve(sec: Section, key: str, base_dir: Path, resolve) -> Path:
    text = sec.text(key)
    local = base_dir / text
    if local.is_file():
        return local.resolve()
    try:
        return Path(resolve(text)).resolve()
    except FileNotFoundError as exc:
        raise bad(sec.src, key, text, f"must be a file relative to {base_dir} or a shipped "
                                      f"name: {exc}") from None


def _mapping(path: Path, what: str) -> dict:
    data, src = read_yaml(path)
    if not isinstance(data, dict):
        raise ModelFileError(f"{src}: the content must be a {what} mapping")
    return data


def _scenario_model(data: dict, scenario_file: Path, src: str) -> Path:
    """Return the model file a scenario names (relative to its folder, else a shipped name)."""
    name = data.get("model")
    if not isinstance(name, str):
        raise fail(src, "model", f"missing: scenario {scenario_file} names no model, so the "
                                 "sweep must give one")
    local = scenario_file.parent / name
    if local.is_file():
        return local.resolve()
    try:
        return Path(resolve_model(name)).resolve()
    except FileNotFoundError as exc:
        raise fail(src, "model", f"missing, and the model {name!r} of scenario "
                                 f"{scenario_file} is not found: {exc}") from None


def _scalar_values(src: str, path: str, raw: Any) -> tuple[Value, ...]:
    if not isinstance(raw, list) or not raw:
        raise bad(src, path, raw, "must be a non-empty list of values (numbers, text or "
                                  "true/false)")
    kinds = set()
    for i, v in enumerate(raw):
        if is_number(v):
            kinds.add("number")
            check_number(src, f"{path}[{i}]", v, "the unit of the field it sets",
                         ANY)
        elif isinstance(v, str | bool):
            kinds.add(type(v).__name__)
        else:
            raise bad(src, f"{path}[{i}]", v, "must be a number, text or true/false (a factor "
                                              "sets one field per path)")
    if len(kinds) > 1:
        raise bad(src, path, raw, "must hold values of one kind: all numbers, all text or all "
                                  "true/false (they form one index column)")
    return tuple(raw)


def _factor(src: str, path: str, raw: Any, kind: str, has_scenario: bool) -> Factor:
    f = Section(src, path, raw, _FACTOR_KEYS)
    name = f.token("name")
    if name in RESERVED_NAMES:
        raise bad(src, f.sub("name"), name, f"must not be a column of the runs index "
                                            f"({', '.join(RESERVED_NAMES)})")
    which = f.either("path", "paths", True, "the dotted path(s) the factor sets")
    texts = [(f.sub("path"), f.data["path"])] if which == "path" else f.items(
        "paths", min_len=1, what="dotted paths")
    paths = tuple(_field_path(src, p, t, has_scenario) for p, t in texts)
    given = f.either("values", "range", True, "a list of values, or [lo, hi]")
    levels = f.integer("levels", 2, "grid points over the range", None)
    scale = f.choice("scale", SCALES, "linear")
    integer = f.flag("integer", False)
    if given == "values":
        for key, is_set in (("levels", levels is not None), ("scale", f.has("scale")),
                            ("integer", f.has("integer"))):
            if is_set:
                raise fail(src, f.sub(key), "only with a range (values are used as given)")
        return Factor(name, paths, values=_scalar_values(src, f.sub("values"), f.data["values"]))
    rng = f.data["range"]
    rpath = f.sub("range")
    if not (isinstance(rng, list) and len(rng) == 2 and all(is_number(v) for v in rng)):
        raise bad(src, rpath, rng, "must be [lo, hi], two numbers")
    lo, hi = (check_number(src, f"{rpath}[{i}]", v, "the unit of the field it sets",
                           ANY) for i, v in enumerate(rng))
    if not lo < hi:
        raise bad(src, rpath, rng, "must have lo < hi")
    if scale == "log" and lo <= 0:
        raise bad(src, rpath, rng, "must be > 0 at both ends with scale log")
    if integer and (scale == "log" or lo != int(lo) or hi != int(hi)):
        raise bad(src, rpath, rng, "must be two integers on a linear scale with integer: true")
    if kind == "grid" and levels is None:
        raise fail(src, f.sub("levels"), "missing: a grid design needs the number of levels "
                                         "over a range (an integer >= 2)")
    if kind != "grid" and levels is not None:
        raise fail(src, f.sub("levels"), f"only in a grid design (a {kind} design draws from "
                                         "the whole range)")
    return Factor(name, paths, range=(lo, hi), scale=scale, levels=levels, integer=integer)


def _field_path(src: str, where: str, text: Any, has_scenario: bool) -> dotted.FieldPath:
    try:
        path = dotted.parse(text)
    except dotted.PathError as exc:
        raise bad(src, where, text, str(exc)) from None
    if path.root == "scenario" and not has_scenario:
        raise bad(src, where, text, "sets a scenario field, but the sweep has no scenario")
    if path.root == "scenario" and path.steps[0] == "model":
        raise bad(src, where, text, "must not set the scenario's model: the sweep's 'model' "
                                    "field gives it")
    if path.root == "run" and (len(path.steps) != 1 or path.steps[0] not in RUN_KEYS):
        raise bad(src, where, text, f"must be run.<setting>, one of {', '.join(RUN_KEYS)}")
    return path


def sweep_from_dict(d: Any, source: str, base_dir: Path) -> SweepSpec:
    """Build and validate a :class:`SweepSpec` from a sweep file's data.

    Model and scenario names are files relative to ``base_dir`` or shipped names.  Raises
    :class:`ModelFileError` on any problem, including a base model or scenario that does not
    load.
    """
    top = Section(source, "", d, _TOP_KEYS)
    top.choice("format", (SWEEP_FORMAT,))
    name = top.token("name")
    description = top.text("description", "")
    scenario_file = _resolve(top, "scenario", base_dir, resolve_scenario) \
        if top.has("scenario") else None
    scenario_data = _mapping(scenario_file, "scenario") if scenario_file else None
    if top.has("model"):
        model_file = _resolve(top, "model", base_dir, resolve_model)
    elif scenario_data is not None:
        model_file = _scenario_model(scenario_data, scenario_file, source)
    else:
        raise fail(source, "model", "missing required field (a model name or file; or a "
                                    "scenario that names its model)")
    model_data = _mapping(model_file, "model")
    model = model_from_dict(model_data, str(model_file))
    if scenario_data is not None:
        scenario_data = {k: v for k, v in scenario_data.items() if k != "model"}
        scenario = scenario_from_dict(scenario_data, str(scenario_file),
                                      resolve_model=resolve_model)
        check_scenario(scenario, model, str(scenario_file))
    run_raw = top.raw("run", {}, "a mapping of run settings")
    if isinstance(run_raw, dict) and "duration" not in run_raw and scenario_data is not None:
        run_raw = {**run_raw, "duration": scenario_data.get("duration")}
    run = check_run_settings(run_raw, source)
    raw_set = top.raw("set", {}, "a mapping of dotted path: value")
    if not isinstance(raw_set, dict):
        raise bad(source, "set", raw_set, "must be a mapping of dotted path: value")
    fixed = [(_field_path(source, f"set[{key!r}]", key, scenario_data is not None), value)
             for key, value in raw_set.items()]
    design = top.section("design", _DESIGN_KEYS, {})
    kind = design.choice("kind", KINDS, "grid")
    if kind == "grid":
        for key in ("samples", "seed"):
            if design.has(key):
                raise fail(source, design.sub(key), "only in a random or latin_hypercube "
                                                    "design (a grid runs every combination)")
        samples, seed = None, 0
    else:
        samples = design.integer("samples", 1, "runs drawn")
        if samples > MAX_RUNS:
            raise bad(source, design.sub("samples"), samples, f"must be <= {MAX_RUNS}")
        seed = design.integer("seed", 0, "seed of the design's random numbers", 0)
    factors = tuple(_factor(source, p, raw, kind, scenario_data is not None)
                    for p, raw in top.items("factors", [], what="factors {name, path, values "
                                                                "| range}"))
    unique(source, [(f"factors[{i}].name", f.name) for i, f in enumerate(factors)],
           "factor name")
    unique(source, [(f"factors[{i}].paths", p.text) for i, f in enumerate(factors)
                    for p in f.paths], "path (set by another factor)")
    if kind == "grid" and grid_size(factors) > MAX_RUNS:
        raise fail(source, "factors", f"the grid has {grid_size(factors)} combinations: at "
                                      f"most {MAX_RUNS} runs")
    return SweepSpec(source, name, description, model_file, model_data, scenario_file,
                     scenario_data, run, tuple(fixed), kind, samples, seed, factors)


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep file (:func:`sweep_from_dict`; names relative to its folder)."""
    data, src = read_yaml(path)
    return sweep_from_dict(data, src, Path(path).resolve().parent)
