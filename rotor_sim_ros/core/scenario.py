"""A run on a model (:class:`Scenario`), its timed events (:class:`Event`) and their checks.

Plain data used by :mod:`.simulation` and the simulator node; :mod:`.scenariofile` reads them
from YAML.  :func:`check_scenario` and :func:`check_speed` check a scenario or a live speed
command against the model it runs on and raise :class:`~.schema.ModelFileError`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .fault_schedule import Fault
from .faultfile import check_faults
from .model import Model, Unbalance
from .residual_unbalance import ResidualUnbalance
from .schema import bad
from .supportfile import check_reynolds


@dataclass(frozen=True)
class Event:
    """A scenario event at ``time`` (s).

    ``set_unbalance`` replaces the whole unbalance table (``None``: unchanged); ``set_speed``
    is ``(target rad/s, rate rad/s²)``: ramp from the current speed to the target at that rate
    (``None``: unchanged); ``coast_down`` is ``(target rad/s, windage k 1/rad)``: a trip,
    the speed falling with ``Ω̇ = −k Ω²`` to the target (``None``: no trip).
    """

    time: float
    name: str
    set_unbalance: tuple[Unbalance, ...] | None = None
    set_speed: tuple[float, float] | None = None
    coast_down: tuple[float, float] | None = None


@dataclass(frozen=True)
class Scenario:
    """A run: which model, how long, the initial unbalance and the timed events.

    ``model`` is the resolved absolute path of the model file (``None``: any model);
    ``duration`` (s) is the default run length of offline tools; ``unbalance`` replaces the
    model's unbalance at ``t = 0`` (``None``: keep the model's); ``start_speed`` (rad/s)
    replaces the model's speed at ``t = 0``, e.g. slow roll before a run-up (``None``: the
    model's); ``residual_unbalance`` adds a seeded API 617 residual unbalance on every disk of
    the model it runs on and, with it, the model's own unbalance is not used
    (:meth:`initial_unbalance`); ``faults`` are the machine's faults with their growth
    (:mod:`.fault_schedule`).
    """

    name: str
    description: str
    model: str | None
    duration: float
    unbalance: tuple[Unbalance, ...] | None
    events: tuple[Event, ...]
    start_speed: float | None = None
    residual_unbalance: ResidualUnbalance | None = None
    faults: tuple[Fault, ...] = ()

    def initial_unbalance(self, model: Model) -> tuple[Unbalance, ...]:
        """Return the unbalance at ``t = 0`` on ``model``.

        ``unbalance`` if given, else the model's own; with ``residual_unbalance``, the given
        ``unbalance`` (or none) and the drawn residual unbalance of every disk.
        """
        if self.residual_unbalance is not None:
            return tuple(self.unbalance or ()) + self.residual_unbalance.draw(model)
        return tuple(self.unbalance) if self.unbalance is not None else tuple(model.unbalance)


def check_scenario(scenario: Scenario, model: Model, source: str = "<scenario>") -> None:
    """Check that a scenario fits a model: unbalance nodes exist, speeds keep films in range.

    Parameters
    ----------
    scenario : Scenario
        The scenario.
    model : Model
        The model it is run on.
    source : str
        Name of the scenario's origin used in error messages.

    Raises
    ------
    ModelFileError
        If an unbalance node is outside the model, a ``start`` or ``set_speed`` target takes a
        turbulent film beyond ``turbulence.RE_MAX``, or a ``coast_down`` does not slow down
        (its target at or above the speed the events before it leave).

    """
    n_nodes = model.rotor.n_nodes
    if scenario.residual_unbalance is not None and not model.rotor.disks:
        raise bad(source, "residual_unbalance", "on every disk",
                  f"needs a model with disks; model {model.name!r} has none")
    tables = [("unbalance", scenario.unbalance)]
    tables += [(f"events[{k}].set_unbalance", ev.set_unbalance)
               for k, ev in enumerate(scenario.events)]
    for path, table in tables:
        for i, u in enumerate(table or ()):
            if not 0 <= u.node < n_nodes:
                raise bad(source, f"{path}[{i}].node", u.node,
                          f"must be a node index in 0..{n_nodes - 1} of model {model.name!r} "
                          f"(0-based, {n_nodes} nodes)")
    speed = model.speed
    if scenario.start_speed is not None:
        check_speed(model, scenario.start_speed, source, "start")
        speed = scenario.start_speed
    check_faults(scenario.faults, model, source)
    for k, ev in enumerate(scenario.events):
        if ev.set_speed is not None:
            check_speed(model, ev.set_speed[0], source, f"events[{k}].set_speed")
            speed = ev.set_speed[0]
        if ev.coast_down is not None:
            target = ev.coast_down[0]
            if not target < speed:
                raise bad(source, f"events[{k}].coast_down.speed", target,
                          f"must be below the speed before the trip, {speed:g} rad/s (the "
                          "last target before it, or the start speed): a coast-down slows "
                          "the rotor")
            speed = target


def check_speed(model: Model, speed: float, source: str, path: str) -> None:
    """Check that a target speed (rad/s) keeps every turbulent film of ``model`` in range.

    Raises :class:`ModelFileError` naming ``source`` and ``path`` when the film Reynolds number
    ``ρ R Ω h / μ`` at ``h = 2 Cp`` exceeds the turbulence model's range at ``speed``.
    """
    for s in model.film_supports:
        check_reynolds(source, path, s.film_bearing, speed,
                       f"support {s.name!r} at the target speed")
