"""YAML scenario files: parsed, validated and turned into :class:`~.scenario.Scenario`.

The schema is documented in ``docs/model_files.md``; fields are checked with :mod:`.schema`,
speeds and unbalance tables are read as in a model file (:mod:`.modelfile`).  A scenario that
names a model is checked against it (:func:`~.scenario.check_scenario`).

The reader does not know where shipped models live: a ``model`` that is not a file relative to
the scenario file goes to the caller's ``resolve_model`` (a :data:`ModelResolver`; the CLI, the
nodes and the tools pass :func:`rotor_sim_ros.paths.resolve_model`, which accepts a shipped
model's name or a path relative to the working directory).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from .faultfile import read_faults
from .modelfile import load_model, read_speed, read_unbalances
from .residual_unbalance import ResidualUnbalance
from .scenario import Event, Scenario, check_scenario
from .schema import NON_NEGATIVE, POSITIVE, Range, Section, bad, fail, fmt, read_yaml, unique

SCENARIO_FORMAT = "rotor_sim_ros/scenario/1"
_SCENARIO_KEYS = ("format", "name", "description", "model", "duration", "start", "unbalance",
                  "residual_unbalance", "events", "faults")
_RESIDUAL_KEYS = ("seed", "fraction")
_EVENT_KEYS = ("time", "name", "set_unbalance", "set_speed", "coast_down")
_SET_SPEED_KEYS = ("speed", "speed_rpm", "rate")
_START_KEYS = ("speed", "speed_rpm")
_COAST_DOWN_KEYS = ("speed", "speed_rpm", "windage")

ModelResolver = Callable[[str], str | Path]
"""Maps a scenario's ``model`` name to a model file; raises ``FileNotFoundError`` if none."""


def _resolve_model_field(top: Section, base_dir: Path | None,
                         resolve_model: ModelResolver) -> str | None:
    if not top.has("model"):
        return None
    value = top.text("model")
    if base_dir is not None and (base_dir / value).is_file():
        return str((base_dir / value).resolve())
    try:
        return str(Path(resolve_model(value)).resolve())
    except FileNotFoundError as exc:
        raise bad(top.src, "model", value,
                  f"must be a model file relative to {base_dir or 'the working directory'} or a "
                  f"shipped model name: {exc}") from None


def _event(path: str, raw: Any, src: str) -> Event:
    e = Section(src, path, raw, _EVENT_KEYS)
    time = e.number("time", "s", NON_NEGATIVE)
    name = e.token("name")
    if not any(e.has(k) for k in ("set_unbalance", "set_speed", "coast_down")):
        raise fail(src, path, "an event needs set_unbalance (list of {node, magnitude, "
                              "phase_deg}), set_speed ({speed, rate}) or coast_down ({speed, "
                              "windage})")
    if e.has("set_speed") and e.has("coast_down"):
        raise fail(src, path, "an event has set_speed or coast_down, not both")
    unbalance = read_unbalances(e, "set_unbalance", None)
    set_speed = coast_down = None
    if e.has("set_speed"):
        s = e.section("set_speed", _SET_SPEED_KEYS)
        target = read_speed(s)
        set_speed = (target, s.number("rate", "rad/s²", POSITIVE))
    if e.has("coast_down"):
        s = e.section("coast_down", _COAST_DOWN_KEYS)
        coast_down = (read_speed(s), s.number("windage", "k of Ω̇ = −k·Ω², 1/rad", POSITIVE))
    return Event(time, name, unbalance, set_speed, coast_down)


def scenario_from_dict(d: Any, source: str = "<dict>", base_dir: str | Path | None = None, *,
                       resolve_model: ModelResolver) -> Scenario:
    """Build and validate a :class:`Scenario` from parsed YAML data.

    Parameters
    ----------
    d : dict
        The file's content (see ``docs/model_files.md``).
    source : str
        Name of the origin used in error messages.
    base_dir : str or Path, optional
        Directory a relative ``model`` path is resolved against (the scenario file's
        directory).
    resolve_model : ModelResolver
        Resolves a ``model`` that is not a file in ``base_dir`` (for shipped model names:
        :func:`rotor_sim_ros.paths.resolve_model`); its ``FileNotFoundError`` message is
        quoted in the error.

    Returns
    -------
    Scenario
        The scenario; when it names a model, that model is loaded and
        :func:`check_scenario` is applied.

    Raises
    ------
    ModelFileError
        On any schema violation, an unresolvable model, or a misfit with the model.

    """
    top = Section(source, "", d, _SCENARIO_KEYS)
    top.choice("format", (SCENARIO_FORMAT,))
    name = top.token("name")
    description = top.text("description", "")
    model_path = _resolve_model_field(top, Path(base_dir) if base_dir is not None else None,
                                      resolve_model)
    duration = top.number("duration", "s", POSITIVE)
    start_speed = read_speed(top.section("start", _START_KEYS)) if top.has("start") else None
    unbalance = read_unbalances(top, "unbalance", None)
    residual = None
    if top.has("residual_unbalance"):
        r = top.section("residual_unbalance", _RESIDUAL_KEYS)
        residual = ResidualUnbalance(
            seed=r.integer("seed", 0, "seed of the draw of magnitudes and phases"),
            fraction=r.number("fraction", "of the API 617 allowance",
                              Range(0.0, 1.0, lo_open=True), 1.0))
    events, names = [], []
    for path, raw in top.items("events", [], what="events {time, name, set_unbalance, "
                                                  "set_speed}"):
        ev = _event(path, raw, source)
        if events and ev.time < events[-1].time:
            raise bad(source, f"{path}.time", ev.time,
                      f"must be >= the previous event's time {fmt(events[-1].time)} (s): "
                      "events are listed in time order")
        names.append((f"{path}.name", ev.name))
        events.append(ev)
    unique(source, names, "event name")
    scenario = Scenario(name, description, model_path, duration, unbalance, tuple(events),
                        start_speed, residual, read_faults(top))
    if model_path is not None:
        check_scenario(scenario, load_model(model_path), source)
    return scenario


def load_scenario(path: str | Path, resolve_model: ModelResolver) -> Scenario:
    """Read and validate a scenario file (and the model it names).

    Parameters
    ----------
    path : str or Path
        The YAML file (use :func:`rotor_sim_ros.paths.resolve_scenario` for shipped names).
    resolve_model : ModelResolver
        Resolves a ``model`` that is not a file relative to the scenario file, as in
        :func:`scenario_from_dict` (usually :func:`rotor_sim_ros.paths.resolve_model`).

    Returns
    -------
    Scenario
        The scenario with ``model`` resolved to an absolute path.

    Raises
    ------
    ModelFileError
        If the file cannot be read, is not valid YAML, violates the schema or does not fit
        its model.

    """
    data, src = read_yaml(path)
    return scenario_from_dict(data, src, Path(path).resolve().parent,
                              resolve_model=resolve_model)
