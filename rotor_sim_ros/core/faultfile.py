"""The ``faults`` of a scenario file: each fault's kind, location, size and growth.

Read by :func:`read_faults` for :mod:`.scenariofile`; :func:`check_faults` checks them against
the model a scenario runs on (nodes, elements, supports, crack depth).  The fields are
documented in ``docs/faults.md`` and ``docs/model_files.md``.
"""

from __future__ import annotations

import math
from typing import Any

from .crack import Crack
from .damper_faults import (
    DAMPER_FAULTS,
    DEFAULT_LOCK_DAMPING,
    DEFAULT_LOCK_STIFFNESS,
    DamperLock,
    OilStarvation,
)
from .fault_schedule import MAX_GROWTH_POINTS, Fault, Growth, ramp, step
from .looseness import DIRECTIONS, PedestalLooseness
from .misalignment import CouplingMisalignment, HousingOffset
from .model import Model
from .pad_damage import PAD_FAULTS, WEAR_PROFILES, MissingPad, PadWear, PivotDamage
from .rub import Rub, Stator
from .schema import (
    ANY,
    NON_NEGATIVE,
    POSITIVE,
    Range,
    Section,
    bad,
    check_number,
    fail,
    unique,
)
from .thermal_bow import ThermalBow

FAULT_KINDS = ("rub", "misalignment", "crack", "thermal_bow", "pad_wear", "pivot_damage",
               "missing_pad", "damper_lock", "oil_starvation", "looseness")
GROWTH_KINDS = ("step", "ramp", "table")
_COMMON = ("name", "kind", "onset", "growth", "duration", "severity", "table")
_KEYS = {
    "rub": ("node", "clearance", "stiffness", "damping", "friction", "shaft_radius", "offset",
            "stator"),
    "misalignment": ("coupling_node", "support", "lateral_stiffness", "angular_stiffness",
                     "offset", "angle", "length", "fraction_1x", "fraction_2x"),
    "crack": ("element", "depth", "angle_deg", "angle"),
    "thermal_bow": ("span", "amplitude", "angle_deg", "angle", "time_constant", "drift"),
    "pad_wear": ("support", "pad", "depth", "profile", "extent"),
    "pivot_damage": ("support", "pad", "stiffness_loss"),
    "missing_pad": ("support", "pad"),
    "damper_lock": ("support", "position", "stiffness", "damping"),
    "oil_starvation": ("support", "gas_fraction"),
    "looseness": ("support", "clearance", "stiffness", "damping", "mass", "inner_stiffness",
                  "direction"),
}
UNIT = Range(0.0, 1.0)
UNIT_LOSS = Range(0.0, 1.0, lo_open=True)
DEFAULT_WIPED_EXTENT = 0.3


def _pair(sec: Section, key: str, unit: str, default: Any = None) -> tuple[float, float]:
    """Read ``[x, y]`` (two numbers)."""
    v = sec.raw(key, default, f"[x, y] in {unit}")
    path = sec.sub(key)
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise bad(sec.src, path, v, f"must be a list [x, y] of two numbers ({unit})")
    return (check_number(sec.src, f"{path}[0]", v[0], unit, ANY),
            check_number(sec.src, f"{path}[1]", v[1], unit, ANY))


def _angle(sec: Section, default: float = 0.0) -> float:
    key = sec.either("angle_deg", "angle", False, "angle in the rotor from its reference mark")
    if key is None:
        return default
    v = sec.number(key, "deg" if key == "angle_deg" else "rad", ANY)
    return math.radians(v) if key == "angle_deg" else v


def _growth(sec: Section) -> Growth:
    kind = sec.choice("growth", GROWTH_KINDS, "step")
    if kind == "table":
        for key in ("onset", "duration", "severity"):
            if sec.has(key):
                raise fail(sec.src, sec.sub(key), "not used with growth: table (the table "
                                                  "gives times and severities)")
        items = sec.items("table", min_len=1, what="[time s, severity 0-1] points")
        if len(items) > MAX_GROWTH_POINTS:
            raise bad(sec.src, sec.sub("table"), f"{len(items)} points",
                      f"must have at most {MAX_GROWTH_POINTS} points")
        pts = []
        for path, v in items:
            if not isinstance(v, (list, tuple)) or len(v) != 2:
                raise bad(sec.src, path, v, "must be [time s, severity 0-1]")
            t = check_number(sec.src, f"{path}[0]", v[0], "s", NON_NEGATIVE)
            s = check_number(sec.src, f"{path}[1]", v[1], "severity", UNIT)
            if pts and t < pts[-1][0]:
                raise bad(sec.src, f"{path}[0]", t, f"must be >= the previous point's time "
                                                    f"{pts[-1][0]:g} s (time order)")
            pts.append((t, s))
        return Growth(tuple(pts))
    if sec.has("table"):
        raise fail(sec.src, sec.sub("table"), f"only used with growth: table (this is {kind})")
    onset = sec.number("onset", "s", NON_NEGATIVE, 0.0)
    severity = sec.number("severity", "fraction of the fault's full size", UNIT, 1.0)
    if kind == "ramp":
        return ramp(onset, sec.number("duration", "s", POSITIVE), severity)
    if sec.has("duration"):
        raise fail(sec.src, sec.sub("duration"), "only used with growth: ramp")
    return step(onset, severity)


def _stator(sec: Section) -> Stator | None:
    """Read a rub's flexible ``stator`` ring (``None`` when absent: a rigid ring)."""
    if not sec.has("stator"):
        return None
    st = sec.section("stator", ("mass", "stiffness", "damping"))
    return Stator(mass=st.number("mass", "kg", POSITIVE),
                  stiffness=st.number("stiffness", "N/m, the ring's mount", POSITIVE),
                  damping=st.number("damping", "N·s/m, the ring's mount", NON_NEGATIVE, 0.0))


def _model(sec: Section, kind: str) -> Any:
    if kind == "rub":
        return Rub(node=sec.node("node", None),
                   clearance=sec.number("clearance", "m, radial", POSITIVE),
                   stiffness=sec.number("stiffness", "N/m", POSITIVE),
                   damping=sec.number("damping", "N·s/m", NON_NEGATIVE, 0.0),
                   friction=sec.number("friction", "Coulomb coefficient", NON_NEGATIVE, 0.1),
                   shaft_radius=sec.number("shaft_radius", "m; default: the shaft's at the "
                                                           "node", POSITIVE, 0.0),
                   offset=_pair(sec, "offset", "m", [0.0, 0.0]),
                   stator=_stator(sec))
    if kind == "misalignment":
        where = sec.either("coupling_node", "support", True, "a coupling at a node, or a "
                                                              "bearing housing offset")
        if where == "support":
            for key in _KEYS["misalignment"]:
                if key not in ("support", "offset") and sec.has(key):
                    raise fail(sec.src, sec.sub(key), "only used with coupling_node (a housing "
                                                      "offset has support and offset)")
            return HousingOffset(support=sec.token("support"),
                                 offset=_pair(sec, "offset", "m"))
        return CouplingMisalignment(
            node=sec.node("coupling_node", None),
            lateral_stiffness=sec.number("lateral_stiffness", "N/m", POSITIVE),
            angular_stiffness=sec.number("angular_stiffness", "N·m/rad", NON_NEGATIVE, 0.0),
            offset=_pair(sec, "offset", "m", [0.0, 0.0]),
            angle=_pair(sec, "angle", "rad", [0.0, 0.0]),
            length=sec.number("length", "m", POSITIVE, 0.1),
            fraction_1x=sec.number("fraction_1x", "of k_l δ", NON_NEGATIVE, 0.1),
            fraction_2x=sec.number("fraction_2x", "of k_l δ", NON_NEGATIVE, 0.5))
    if kind in ("pad_wear", "pivot_damage", "missing_pad"):
        return _pad_fault(sec, kind)
    if kind == "damper_lock":
        return DamperLock(sec.token("support"), _pair(sec, "position", "m", [0.0, 0.0]),
                          sec.number("stiffness", "N/m", POSITIVE, DEFAULT_LOCK_STIFFNESS),
                          sec.number("damping", "N·s/m", NON_NEGATIVE, DEFAULT_LOCK_DAMPING))
    if kind == "oil_starvation":
        return OilStarvation(sec.token("support"),
                             sec.number("gas_fraction", "gas volume fraction of the film",
                                        Range(0.0, 1.0, True, True)))
    if kind == "looseness":
        return _looseness(sec)
    if kind == "crack":
        return Crack(element=sec.integer("element", 0, "shaft element index"),
                     depth=sec.number("depth", "m, full depth", POSITIVE), angle=_angle(sec))
    span = sec.items("span", what="two node indices [first, last]")
    if len(span) != 2:
        raise bad(sec.src, sec.sub("span"), [v for _, v in span], "must be [first, last]: two "
                                                                  "node indices")
    nodes = tuple(Section(sec.src, sec.path, {"n": v}, ("n",)).node("n", None)
                  for _, v in span)
    if nodes[1] <= nodes[0]:
        raise bad(sec.src, sec.sub("span"), list(nodes), "the last node must be after the "
                                                         "first")
    return ThermalBow(span=nodes, amplitude=sec.number("amplitude", "m, at mid-span", POSITIVE),
                      angle=_angle(sec),
                      time_constant=sec.number("time_constant", "s", POSITIVE, 1.0),
                      drift=sec.number("drift", "rad/s", ANY, 0.0))


def _looseness(sec: Section) -> PedestalLooseness:
    """Read a loose pedestal (:mod:`.looseness`)."""
    stiffness = sec.number("stiffness", "N/m, the mount once the gap has closed", POSITIVE)
    return PedestalLooseness(
        support=sec.token("support"),
        clearance=sec.number("clearance", "m, the pedestal's radial gap", POSITIVE),
        stiffness=stiffness,
        damping=sec.number("damping", "N·s/m, impact damping", NON_NEGATIVE, 0.0),
        mass=sec.number("mass", "kg, the pedestal", POSITIVE),
        inner_stiffness=sec.number("inner_stiffness", "N/m inside the gap",
                                   Range(0.0, stiffness, hi_open=True), 0.0),
        direction=sec.choice("direction", DIRECTIONS, "radial"))


def _pad_fault(sec: Section, kind: str) -> Any:
    support = sec.token("support")
    pad = sec.integer("pad", 1, "pad number, 1 = the first pad by pivot angle")
    if kind == "pivot_damage":
        return PivotDamage(support, pad, sec.number("stiffness_loss", "fraction of the pivot "
                                                                      "stiffness", UNIT_LOSS))
    if kind == "missing_pad":
        return MissingPad(support, pad)
    profile = sec.choice("profile", WEAR_PROFILES, "uniform")
    if profile == "uniform" and sec.has("extent"):
        raise fail(sec.src, sec.sub("extent"), "only used with profile: leading_edge")
    extent = sec.number("extent", "fraction of the pad arc from the leading edge", UNIT_LOSS,
                        DEFAULT_WIPED_EXTENT) if profile == "leading_edge" else 1.0
    return PadWear(support, pad, sec.number("depth", "m, at the leading edge", POSITIVE),
                   profile, extent)


def read_faults(top: Section) -> tuple[Fault, ...]:
    """Read the ``faults`` list of a scenario file (``[]`` when absent)."""
    out, names = [], []
    for path, raw in top.items("faults", [], what="faults {name, kind, …}"):
        if not isinstance(raw, dict):
            raise bad(top.src, path, raw, "must be a mapping {name, kind, …}")
        kind = Section(top.src, path, raw, tuple(raw)).choice("kind", FAULT_KINDS)
        sec = Section(top.src, path, raw, _COMMON + _KEYS[kind])
        name = sec.token("name")
        names.append((sec.sub("name"), name))
        out.append(Fault(name, _model(sec, kind), _growth(sec)))
    unique(top.src, names, "fault name")
    return tuple(out)


def check_faults(faults: tuple[Fault, ...], model: Model, source: str) -> None:
    """Check that every fault fits ``model``; raise ``ModelFileError`` naming the field."""
    rotor = model.rotor
    n_nodes = rotor.n_nodes
    names = [s.name for s in model.supports]
    for i, f in enumerate(faults):
        m = f.model
        path = f"faults[{i}]"
        if isinstance(m, (Rub, CouplingMisalignment)):
            key = "node" if isinstance(m, Rub) else "coupling_node"
            if not 0 <= m.node < n_nodes:
                raise bad(source, f"{path}.{key}", m.node,
                          f"must be a node index in 0..{n_nodes - 1} of model {model.name!r}")
        if isinstance(m, PedestalLooseness):
            _check_looseness(faults, i, model, source)
        if isinstance(m, HousingOffset) and m.support not in names:
            raise bad(source, f"{path}.support", m.support,
                      f"must be a support of model {model.name!r}: {', '.join(names)}")
        if isinstance(m, Crack):
            if not 0 <= m.element < len(rotor.elements):
                raise bad(source, f"{path}.element", m.element,
                          f"must be an element index in 0..{len(rotor.elements) - 1} of model "
                          f"{model.name!r}")
            od = rotor.elements[m.element].od
            if m.depth >= od:
                raise bad(source, f"{path}.depth", m.depth,
                          f"must be below the element's diameter {od:g} m")
        if isinstance(m, PAD_FAULTS):
            _check_pad_fault(faults, i, model, source)
        if isinstance(m, DAMPER_FAULTS):
            dampers = [s.name for s in model.supports if s.damper is not None]
            if m.support not in dampers:
                raise bad(source, f"{path}.support", m.support,
                          f"must be a support with a squeeze-film damper of model "
                          f"{model.name!r}: {', '.join(dampers) or '(none)'}")
            cd = next(s.damper.clearance for s in model.supports if s.name == m.support)
            if isinstance(m, DamperLock) and math.hypot(*m.position) >= cd:
                raise bad(source, f"{path}.position", list(m.position),
                          f"must lie inside the damper clearance {cd:g} m of support "
                          f"{m.support!r} (|position| < Cd)")
        if isinstance(m, ThermalBow) and m.span[1] >= n_nodes:
            raise bad(source, f"{path}.span", list(m.span),
                      f"nodes must be in 0..{n_nodes - 1} of model {model.name!r}")


def _check_looseness(faults: tuple[Fault, ...], i: int, model: Model, source: str) -> None:
    """Check that a loose pedestal names a support with a bearing and a fixed housing."""
    m = faults[i].model
    path = f"faults[{i}]"
    held = [s.name for s in model.supports if s.damper is None
            and (s.film_bearing is not None or s.linear is not None)]
    if m.support not in held:
        raise bad(source, f"{path}.support", m.support,
                  f"must be a support of model {model.name!r} with a bearing in a fixed housing "
                  f"(no squeeze-film damper): {', '.join(held) or '(none)'}")
    for j, other in enumerate(faults[:i]):
        if isinstance(other.model, PedestalLooseness) and other.model.support == m.support:
            raise fail(source, path, f"support {m.support!r} already has a loose pedestal "
                                     f"(faults[{j}]): one per support")


def _check_pad_fault(faults: tuple[Fault, ...], i: int, model: Model, source: str) -> None:
    """Check that a pad fault names a tilting-pad support, one of its pads, a wear < Cp."""
    m = faults[i].model
    path = f"faults[{i}]"
    bearings = {s.name: s.tilting_pad for s in model.supports if s.tilting_pad is not None}
    if m.support not in bearings:
        raise bad(source, f"{path}.support", m.support,
                  f"must be a tilting-pad support of model {model.name!r}: "
                  f"{', '.join(bearings) or '(none)'}")
    brg = bearings[m.support]
    if not 1 <= m.pad <= len(brg.pads):
        raise bad(source, f"{path}.pad", m.pad,
                  f"must be a pad number in 1..{len(brg.pads)} of support {m.support!r}")
    if isinstance(m, PadWear):
        if m.depth > brg.pad_clearance:
            raise bad(source, f"{path}.depth", m.depth,
                      f"must be <= the pad clearance {brg.pad_clearance:g} m of support "
                      f"{m.support!r} (the film stays within the turbulence check's 2 Cp)")
        for j, other in enumerate(faults[:i]):
            o = other.model
            if isinstance(o, PadWear) and (o.support, o.pad) == (m.support, m.pad):
                raise fail(source, path, f"pad {m.pad} of support {m.support!r} already has "
                                         f"a wear fault (faults[{j}]): one per pad")
