"""Variants of the paper's machine and runs: pads, bearing options, preload, unbalance, event.

Every function returns a modified copy (models and scenarios are frozen dataclasses); the
shipped cases are loaded by :func:`load_case` with every shaft node recorded.  Nodes are
0-based (paper node - 1).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from ..core.model import Model, Unbalance
from ..core.modelfile import load_model
from ..core.scenario import Scenario
from ..core.scenariofile import load_scenario
from ..core.simulation import unbalance_scaled
from ..core.tilting_pad import STEEL_DENSITY, Pad, TiltingPadBearing, pad_mass_properties
from ..paths import resolve_model, resolve_scenario

DISK4, DISK5 = 13, 17          # paper disks #4 and #5 (0-based nodes)


def _map_bearings(model: Model, fn: Callable[[TiltingPadBearing], TiltingPadBearing]) -> Model:
    """Model with ``fn(bearing)`` applied to every tilting-pad bearing."""
    supports = tuple(replace(s, tilting_pad=fn(s.tilting_pad)) if s.tilting_pad is not None
                     else s for s in model.supports)
    return replace(model, supports=supports)


def _pads_from_geometry(brg: TiltingPadBearing, thickness: float,
                        density: float = STEEL_DENSITY) -> tuple[Pad, ...]:
    """Return the pads of ``brg`` with the mass and inertia of ``thickness`` thick pads."""
    pads = []
    for p in brg.pads:
        mass, inertia = pad_mass_properties(brg.radius, brg.pad_clearance, brg.length, p.arc,
                                            p.offset, thickness, density, brg.pivot_location)
        pads.append(replace(p, mass=mass, inertia=inertia, thickness=thickness))
    return tuple(pads)


def pad_thickness(model: Model, thickness: float, density: float = STEEL_DENSITY) -> Model:
    """Model whose pads are ``thickness`` (m) thick steel pads (``pad_mass_properties``).

    Parameters
    ----------
    model : Model
        The machine.
    thickness : float
        Radial pad thickness, m (the shipped models use 25.4 mm).
    density : float
        Pad material density, kg/m³.

    Returns
    -------
    Model
        The model with every pad's mass and inertia about the pivot replaced.

    """
    return _map_bearings(model, lambda b: replace(b, pads=_pads_from_geometry(b, thickness,
                                                                              density)))


def bearing_options(model: Model, **changes) -> Model:
    """Model with ``TiltingPadBearing`` fields replaced in every bearing.

    Parameters
    ----------
    model : Model
        The machine.
    **changes
        Fields of :class:`TiltingPadBearing`, e.g. ``cavitation="gumbel"``,
        ``turbulence=False``, ``pivot_force="projected"``.

    Returns
    -------
    Model
        The modified model.

    """
    return _map_bearings(model, lambda b: replace(b, **changes))


def preload(model: Model, m: float, thickness: float = 0.0254) -> Model:
    """Model with pad preload ``m`` at the same bearing clearance ``Cb``.

    The assembled clearance ``Cb`` (what the journal can travel) is kept and the pad
    clearance becomes ``Cp = Cb / (1 − m)``; pad mass and inertia are recomputed for the new
    pad bore.

    Parameters
    ----------
    model : Model
        The machine (its bearings' ``Cb`` is kept).
    m : float
        Preload ``1 − Cb/Cp`` in [0, 1).
    thickness : float
        Pad thickness for the mass properties, m.

    Returns
    -------
    Model
        The modified model.

    """
    def one(b: TiltingPadBearing) -> TiltingPadBearing:
        cp = b.bearing_clearance / (1.0 - m)
        b = replace(b, pad_clearance=cp, pads=tuple(replace(p, preload=m) for p in b.pads))
        return replace(b, pads=_pads_from_geometry(b, thickness))

    return _map_bearings(model, one)


def pad_support(model: Model, rot_stiffness: float | None = None,
                rot_damping: float | None = None) -> Model:
    """Model with the pads' rotational (tilt) stiffness and/or damping replaced.

    Parameters
    ----------
    model : Model
        The machine (Table 1: 226 N·m/rad and 0.226 N·m·s/rad).
    rot_stiffness : float, optional
        Pad rotational stiffness, N·m/rad (``None``: unchanged).
    rot_damping : float, optional
        Pad rotational damping, N·m·s/rad (``None``: unchanged).

    Returns
    -------
    Model
        The modified model.

    """
    changes = {}
    if rot_stiffness is not None:
        changes["rot_stiffness"] = float(rot_stiffness)
    if rot_damping is not None:
        changes["rot_damping"] = float(rot_damping)
    return _map_bearings(model, lambda b: replace(
        b, pads=tuple(replace(p, **changes) for p in b.pads)))


def record_all_nodes(model: Model) -> Model:
    """Model that records the ``x, y`` of every shaft node (orbits along the rotor).

    Parameters
    ----------
    model : Model
        The machine.

    Returns
    -------
    Model
        The model with ``record_nodes`` set to every node.

    """
    return replace(model, record_nodes=tuple(range(len(model.rotor.nodes_z))))


def _turn(table: tuple[Unbalance, ...] | None, node: int,
          phase: float) -> tuple[Unbalance, ...] | None:
    """Unbalance table with the entry at ``node`` turned by ``phase`` (``None`` stays)."""
    if table is None:
        return None
    return tuple(Unbalance(u.node, u.magnitude, u.phase + phase) if u.node == node else u
                 for u in table)


def unbalance_phase(scenario: Scenario, node: int, phase: float) -> Scenario:
    """Scenario with the unbalance at ``node`` turned by ``phase`` (rad) in every table.

    Parameters
    ----------
    scenario : Scenario
        The run.
    node : int
        Node (0-based) whose unbalance is turned, e.g. ``DISK5``.
    phase : float
        Added phase, rad (``math.pi``: disks #4 and #5 180° apart).

    Returns
    -------
    Scenario
        The modified scenario (initial unbalance and every event).

    """
    events = tuple(replace(e, set_unbalance=_turn(e.set_unbalance, node, phase))
                   for e in scenario.events)
    return replace(scenario, unbalance=_turn(scenario.unbalance, node, phase), events=events)


def unbalance_scale(scenario: Scenario, factor: float) -> Scenario:
    """Scenario whose unbalance steps (events) are multiplied by ``factor``.

    Parameters
    ----------
    scenario : Scenario
        The run.
    factor : float
        Multiplier of every event's unbalance magnitudes (the initial unbalance is kept).

    Returns
    -------
    Scenario
        The modified scenario.

    """
    events = tuple(replace(e, set_unbalance=unbalance_scaled(e.set_unbalance, factor))
                   if e.set_unbalance is not None else e for e in scenario.events)
    return replace(scenario, events=events)


def per_disk_reading(model: Model, scenario: Scenario) -> tuple[Model, Scenario]:
    """Model and scenario with the paper's magnitudes read as the amount at each disk.

    The shipped files put half of each of the paper's magnitudes on each of disks #4 and #5
    (totals); this doubles the model's initial unbalance and every event's step.

    Parameters
    ----------
    model, scenario : Model, Scenario
        A shipped case (totals reading).

    Returns
    -------
    tuple of (Model, Scenario)
        The case with twice the unbalance at every disk, before and after the step.

    """
    return (replace(model, unbalance=unbalance_scaled(model.unbalance, 2.0)),
            unbalance_scale(scenario, 2.0))


def event_time(scenario: Scenario, t: float) -> Scenario:
    """Scenario with its single event moved to time ``t`` (s); ``t = 0`` starts with it.

    Parameters
    ----------
    scenario : Scenario
        A run with exactly one event.
    t : float
        New event time, s.

    Returns
    -------
    Scenario
        The modified scenario.

    """
    if len(scenario.events) != 1:
        raise ValueError(f"scenario {scenario.name!r} has {len(scenario.events)} events, not 1")
    ev = scenario.events[0]
    if t <= 0.0:
        return replace(scenario, unbalance=ev.set_unbalance, events=())
    return replace(scenario, events=(replace(ev, time=t),))


def stop_on_contact(model: Model) -> Model:
    """Return the model with a closing film stopping the run (``on_contact: stop``)."""
    return replace(model, supports=tuple(
        replace(s, tilting_pad=replace(s.tilting_pad, contact=None) if s.tilting_pad else None,
                damper=replace(s.damper, contact=None) if s.damper else None)
        for s in model.supports))


def paper_form(model: Model) -> Model:
    """Model with the paper's bearing equations: no pad body forces, films without re-formation.

    Eq (23) as printed (the pads' weight and the housing's acceleration left out) with the
    reading of the Reynolds condition that the paper's pad forces support
    (``cavitation="reynolds_no_reformation"``, docs/model.md), and a closing film stopping the
    run, as the paper's runs did (:func:`stop_on_contact`).
    """
    return stop_on_contact(bearing_options(model, pad_weight=False, housing_acceleration=False,
                                           cavitation="reynolds_no_reformation"))


def back_pivot(model: Model) -> Model:
    """Model whose pads rock on a pivot on their back: lever arm and inertia about it."""
    def one(b: TiltingPadBearing) -> TiltingPadBearing:
        b = replace(b, pivot_location="back")
        return replace(b, pads=_pads_from_geometry(b, b.pads[0].thickness))

    return _map_bearings(model, one)


def load_shipped(name: str) -> Model:
    """Shipped model ``name`` (e.g. ``compressor8_tpb_sfd``) recording every shaft node."""
    return record_all_nodes(load_model(resolve_model(name)))


def load_case(name: str) -> tuple[Model, Scenario]:
    """Model and scenario of a shipped scenario (e.g. ``case1_16x``), all nodes recorded.

    Parameters
    ----------
    name : str
        Shipped scenario name.

    Returns
    -------
    tuple of (Model, Scenario)
        The scenario's model (recording every node) and the scenario.

    """
    scenario = load_scenario(resolve_scenario(name), resolve_model)
    return record_all_nodes(load_model(scenario.model)), scenario
