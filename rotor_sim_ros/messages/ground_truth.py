"""The ground truth of faults as ``std_msgs/String`` JSON messages (``docs/topics.md``).

Two topics, relative (they follow the node's namespace and can be remapped):

* ``ground_truth/schedule`` (:data:`SCHEDULE_TOPIC`, latched like ``<topic>/info``): the run's
  fault schedule, published at start and after every reset;
* ``ground_truth`` (:data:`TRUTH_TOPIC`, QoS of the data topics): one message per published
  data chunk, with that chunk's ``sequence``, ``first_index`` and ``n``, so it joins the data
  topics on ``first_index`` (and ``sequence`` across resets).

The JSON text has its keys sorted and every value in SI units.

``ground_truth``, one per chunk (:func:`truth_message`; the values are those of the core's
:func:`~rotor_sim_ros.core.ground_truth.chunk_truth`):

=====================  ==========  ======================================================
key                    unit        content
=====================  ==========  ======================================================
``kind``               –           ``"ground_truth"``
``version``            –           :data:`VERSION`
``sequence``           –           ``sequence`` of the data chunks this truth goes with
``first_index``        –           ``first_sample_index`` of those chunks
``n``                  –           their number of samples
``sample_interval``    s (rad)     their ``sample_interval`` (rad with synchronous sampling)
``t0``                 s           sim time of the chunk's first integrator step; the values
                                   below are over the chunk's integration span, which leads
                                   its output samples by the output filter's delay
``healthy``            –           ``true`` when no fault is active in the chunk
``faults``             –           one object per fault of the schedule, in its order
``films``              –           ``min_pad_film``, ``min_damper_film`` (m; ``null``
                                   without such films): the chunk's thinnest films, and
                                   ``pad_contact_fraction``, ``damper_contact_fraction``
                                   (–): the fraction of its samples in solid contact,
                                   ``contacts``: per film that touched, ``film``
                                   (``left/pad2``), ``fraction``, ``first`` (s, its first
                                   sample in contact) and ``min_film`` (m), and
                                   ``pad_tilt_pk_pk`` (rad, per pad ``<support>_pad<k>``,
                                   peak-to-peak over the chunk: an unloaded pad's flutter)
                                   with its largest ``max_pad_tilt_pk_pk`` (``null`` without
                                   pads)
``stability``          –           ``null``, or on journal bearings the least stable mode
                                   of the linearisation at the chunk's mean speed:
                                   ``log_decrement`` (–, < 0: unstable), ``frequency``
                                   (Hz), ``whirl_ratio`` (–, over the running speed),
                                   ``whirl`` and ``unstable`` (oil whirl and whip)
=====================  ==========  ======================================================

A fault's object: ``name``, ``kind``, ``location`` (as in the schedule), ``severity`` (0–1,
the fraction of the fault's full size at the chunk's end), ``active`` (severity > 0 somewhere
in the chunk); a ``rub`` adds ``contact_fraction`` (0–1, of the samples in contact),
``min_gap`` (m, the smallest radial clearance left to the ring, negative where the orbit
crosses the ring's circle), ``max_normal_force`` (N) and ``whirl`` (``forward``,
``backward``, ``none``: the rubbing node's orbit relative to the rotation); a coupling
misalignment adds ``force`` (N, its static force at the chunk's end); a crack
``stiffness_loss`` (0–1, mean over the chunk); a pad fault (``pad_wear``, ``pivot_damage``,
``missing_pad``) its pad's ``tilt_pk_pk`` (rad), ``pivot_pk_pk`` (m) and ``min_film`` (m); a
damper fault (``damper_lock``, ``oil_starvation``) its housing's ``housing_pk_pk`` (m) and its
damper's ``min_film`` (m); a ``looseness`` (a loose pedestal) its ``contact_fraction`` (0–1,
of the samples with the pedestal on its mount's stop), ``min_gap`` (m, the gap left, negative in
contact), ``max_normal_force`` (N, the stop's) and ``pedestal_pk_pk`` (m, the larger of the
pedestal's x and y peak-to-peak).

``ground_truth/schedule`` (:func:`schedule_message`): ``kind`` ``"fault_schedule"``,
``version``, ``model``, ``scenario`` (``null`` without one) and ``faults``: per fault
``name``, ``kind``, ``location`` (``node``, ``coupling_node``, ``support``, ``element`` or
``span``), ``parameters`` (its full-size parameters, SI) and ``growth`` (``[time s,
severity]`` points of its piecewise-linear severity history).
"""

from __future__ import annotations

import json
import math
from typing import TYPE_CHECKING, Any

from std_msgs.msg import String

from .waveform import H_SEQ

if TYPE_CHECKING:  # the readers of bags (plot, export) need not import the physics core
    from ..core.run import ChunkResult
    from ..core.simulation import Simulation

TRUTH_TOPIC = "ground_truth"
"""The per-chunk ground truth (relative name)."""
SCHEDULE_TOPIC = "ground_truth/schedule"
"""The latched fault schedule (relative name)."""
VERSION = 1
"""Version of both messages' JSON layout."""
TRUTH_KIND, SCHEDULE_KIND = "ground_truth", "fault_schedule"


class GroundTruthError(ValueError):
    """A ground-truth or schedule message that does not follow the documented layout."""


def _dump(d: dict[str, Any]) -> str:
    try:
        return json.dumps(d, sort_keys=True, allow_nan=False)
    except ValueError as exc:
        raise GroundTruthError(f"{d.get('kind')}: a value is not finite: {exc}") from None


def truth_text(truth: dict[str, Any], sequence: int, sample_interval: float) -> str:
    """Return the JSON text of one chunk's truth (the core's dict) with its chunk's keys."""
    return _dump({**truth, "kind": TRUTH_KIND, "version": VERSION, "sequence": int(sequence),
                  "sample_interval": float(sample_interval)})


def truth_message(result: ChunkResult) -> String | None:
    """Return the ``ground_truth`` message of a computed chunk, ``None`` if none is published.

    The ``sequence`` is that of the chunk's data messages (every stream's header carries it).
    """
    if result.truth is None or not result.messages or result.out is None:
        return None
    sequence = int(result.messages[0][1].data[H_SEQ])
    return String(data=truth_text(result.truth, sequence, result.out.dt))


def schedule_text(sim: Simulation) -> str:
    """Return the JSON text of a simulation's fault schedule."""
    from ..core.ground_truth import schedule_description
    return _dump({**schedule_description(sim.faults), "kind": SCHEDULE_KIND,
                  "version": VERSION, "model": sim.model.name,
                  "scenario": sim.scenario.name if sim.scenario is not None else None})


def schedule_message(sim: Simulation) -> String:
    """Return the latched ``ground_truth/schedule`` message of a simulation."""
    return String(data=schedule_text(sim))


# -- unpacking ----------------------------------------------------------------------------------

_NUMBER = (int, float)


def _load(text: object, kind: str) -> dict[str, Any]:
    if isinstance(text, String):
        text = text.data
    if not isinstance(text, str):
        raise GroundTruthError(f"{kind}: expected JSON text, got {type(text).__name__}")
    try:
        d = json.loads(text)
    except ValueError as exc:
        raise GroundTruthError(f"{kind}: not JSON: {exc}") from None
    if not isinstance(d, dict):
        raise GroundTruthError(f"{kind}: expected a JSON object, got {type(d).__name__}")
    if d.get("kind") != kind:
        raise GroundTruthError(f"{kind}: field kind = {d.get('kind')!r}: must be {kind!r}")
    if d.get("version") != VERSION:
        raise GroundTruthError(f"{kind}: field version = {d.get('version')!r}: this reader "
                               f"reads version {VERSION}")
    return d


def _field(d: dict[str, Any], key: str, types: type | tuple[type, ...], where: str,
           nullable: bool = False) -> Any:
    if key not in d:
        raise GroundTruthError(f"{where}: missing field {key}")
    v = d[key]
    if v is None and nullable:
        return v
    allowed = types if isinstance(types, tuple) else (types,)
    # JSON true/false are Python bools, which are ints too: a number field refuses them
    if not isinstance(v, allowed) or (isinstance(v, bool) and bool not in allowed):
        names = "/".join(t.__name__ for t in allowed)
        raise GroundTruthError(f"{where}: field {key} = {v!r}: must be {names}"
                               f"{' or null' if nullable else ''}")
    if isinstance(v, float) and not math.isfinite(v):
        raise GroundTruthError(f"{where}: field {key} = {v!r}: must be finite")
    return v


def _unit(d: dict[str, Any], key: str, where: str) -> float:
    v = _field(d, key, _NUMBER, where)
    if not 0.0 <= v <= 1.0:
        raise GroundTruthError(f"{where}: field {key} = {v!r}: must be in [0, 1]")
    return v


KIND_FIELDS = {
    "misalignment": (("force", False),),
    "crack": (("stiffness_loss", True),),
    **{kind: (("tilt_pk_pk", False), ("pivot_pk_pk", False), ("min_film", False))
       for kind in ("pad_wear", "pivot_damage", "missing_pad")},
    **{kind: (("housing_pk_pk", False), ("min_film", False))
       for kind in ("damper_lock", "oil_starvation")},
}
"""The derived truths of the fault kinds that :func:`unpack_truth` checks by a table (the rub's
and the loose pedestal's have a rule of their own): field → in ``[0, 1]`` (else any finite
number).  A thermal bow has none."""


def unpack_truth(msg: String | str) -> dict[str, Any]:
    """Parse a ``ground_truth`` message (or its text) into a dict, checked.

    Raises :class:`GroundTruthError` naming the field that is missing, of the wrong type or
    out of range.
    """
    where = TRUTH_KIND
    d = _load(msg, where)
    for key in ("sequence", "first_index", "n"):
        if _field(d, key, int, where) < 0:
            raise GroundTruthError(f"{where}: field {key} = {d[key]}: must be >= 0")
    if _field(d, "sample_interval", _NUMBER, where) <= 0:
        raise GroundTruthError(f"{where}: field sample_interval = {d['sample_interval']}: "
                               "must be > 0")
    _field(d, "t0", _NUMBER, where)
    _field(d, "healthy", bool, where)
    films = _field(d, "films", dict, where)
    for key in ("min_pad_film", "min_damper_film", "pad_contact_fraction",
                "damper_contact_fraction"):
        _field(films, key, _NUMBER, f"{where}: films", nullable=True)
    if "max_pad_tilt_pk_pk" in films:   # since the pad faults; earlier recordings lack it
        _field(films, "max_pad_tilt_pk_pk", _NUMBER, f"{where}: films", nullable=True)
        for name in _field(films, "pad_tilt_pk_pk", dict, f"{where}: films"):
            _field(films["pad_tilt_pk_pk"], name, _NUMBER, f"{where}: films.pad_tilt_pk_pk")
    for i, c in enumerate(films.get("contacts", [])):
        at = f"{where}: films.contacts[{i}]"
        if not isinstance(c, dict):
            raise GroundTruthError(f"{at}: must be an object")
        _field(c, "film", str, at)
        _unit(c, "fraction", at)
        _field(c, "first", _NUMBER, at)
        _field(c, "min_film", _NUMBER, at)
    # absent in the truths of models without journal bearings recorded before it existed
    stability = _field(d, "stability", dict, where, nullable=True) if "stability" in d else None
    if stability is not None:
        at = f"{where}: stability"
        for key in ("log_decrement", "frequency", "whirl_ratio"):
            _field(stability, key, _NUMBER, at)
        _field(stability, "unstable", bool, at)
        if _field(stability, "whirl", str, at) not in ("forward", "backward", "none"):
            raise GroundTruthError(f"{at}: field whirl = {stability['whirl']!r}: must be "
                                   "forward, backward or none")
    for i, f in enumerate(_field(d, "faults", list, where)):
        at = f"{where}: faults[{i}]"
        if not isinstance(f, dict):
            raise GroundTruthError(f"{at}: must be an object")
        for key in ("name", "kind"):
            _field(f, key, str, at)
        _field(f, "location", dict, at)
        _unit(f, "severity", at)
        _field(f, "active", bool, at)
        if f["kind"] == "rub":
            _unit(f, "contact_fraction", at)
            _field(f, "min_gap", _NUMBER, at)
            _field(f, "max_normal_force", _NUMBER, at)
            if _field(f, "whirl", str, at) not in ("forward", "backward", "none"):
                raise GroundTruthError(f"{at}: field whirl = {f['whirl']!r}: must be forward, "
                                       "backward or none")
        elif f["kind"] == "looseness":
            _unit(f, "contact_fraction", at)
            for key in ("min_gap", "max_normal_force", "pedestal_pk_pk"):
                _field(f, key, _NUMBER, at)
        for key, unit in KIND_FIELDS.get(f["kind"], ()):
            if unit:
                _unit(f, key, at)
            else:
                _field(f, key, _NUMBER, at)
    return d


def unpack_schedule(msg: String | str) -> dict[str, Any]:
    """Parse a ``ground_truth/schedule`` message (or its text) into a dict, checked.

    Raises :class:`GroundTruthError` naming the field that is missing or of the wrong type.
    """
    where = SCHEDULE_KIND
    d = _load(msg, where)
    _field(d, "model", str, where)
    _field(d, "scenario", str, where, nullable=True)
    for i, f in enumerate(_field(d, "faults", list, where)):
        at = f"{where}: faults[{i}]"
        if not isinstance(f, dict):
            raise GroundTruthError(f"{at}: must be an object")
        for key in ("name", "kind"):
            _field(f, key, str, at)
        _field(f, "location", dict, at)
        _field(f, "parameters", dict, at)
        for k, point in enumerate(_field(f, "growth", list, at)):
            if not (isinstance(point, list) and len(point) == 2
                    and all(isinstance(v, _NUMBER) and not isinstance(v, bool)
                            for v in point)):
                raise GroundTruthError(f"{at}: field growth[{k}] = {point!r}: must be "
                                       "[time s, severity]")
    return d


# -- summaries ----------------------------------------------------------------------------------

def truth_span(truth: dict[str, Any]) -> tuple[float, float]:
    """Return the times (s) of the first and last output sample a truth goes with."""
    dt = truth["sample_interval"]
    return truth["first_index"] * dt, (truth["first_index"] + max(truth["n"], 1) - 1) * dt


__all__ = ["TRUTH_TOPIC", "SCHEDULE_TOPIC", "VERSION", "GroundTruthError", "truth_text",
           "truth_message", "schedule_text", "schedule_message", "unpack_truth",
           "unpack_schedule", "truth_span"]
