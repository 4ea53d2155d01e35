"""YAML model files: parsed, validated and turned into :class:`~.model.Model`.

The schema is documented field by field in ``docs/model_files.md``; the file is read and its
fields are checked with :mod:`.schema`, the ``supports`` by :mod:`.supportfile`.  Every problem
raises :class:`~.schema.ModelFileError`.

Conventions of the mapping to the data classes (all SI, angles in radians):

* ``*_deg`` fields are degrees and are converted; their radian twins (``arc``, ``phase``, ...)
  are the alternative, never both.  A field set to ``null`` counts as absent.
* ``integration.contact_threshold`` is a film thickness in metres, one number for both film
  kinds or ``{pads, dampers}``; it is stored on every bearing and damper
  (``contact_threshold``, m) and each film is compared with its own threshold.  A film kind
  the model does not have must leave its threshold at 0.
* Without ``probes`` every support gets an API 670 pair on the casing: ``<support>_x`` at 45°
  and ``<support>_y`` at 135°.
* ``outputs.record_nodes`` becomes :attr:`Model.record_nodes <.model.Model.record_nodes>`, the
  disks' names :attr:`Model.disk_names <.model.Model.disk_names>` and the file's absolute
  path (or the ``source`` given to :func:`model_from_dict`) :attr:`Model.source
  <.model.Model.source>`.

:func:`read_speed` and :func:`read_unbalances` also read the speeds and unbalance tables of
scenario files (:mod:`.scenariofile`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .model import Model, Probe, Support, Unbalance
from .rotor import Rotor, ShaftDamping
from .schema import (
    ANY,
    NON_NEGATIVE,
    POSITIVE,
    REQUIRED,
    Range,
    Section,
    bad,
    check_choice,
    check_node,
    check_number,
    fail,
    fmt,
    is_number,
    read_yaml,
    unique,
)
from .shaft import Disk, ShaftElement
from .supportfile import read_supports
from .tilting_pad import SolidContact
from .transducer import read_keyphasor, read_transducer

MODEL_FORMAT = "rotor_sim_ros/model/1"
PROBE_MOUNTS = ("casing", "housing")
DAMPING_KINDS = ("none", "rayleigh", "modal")
MAX_DT = 1.0e-3

_MODEL_KEYS = ("format", "name", "description", "rotor", "supports", "operating", "unbalance",
               "probes", "outputs", "integration", "sensor_noise", "keyphasor")
_ROTOR_KEYS = ("material", "shear_coefficient", "nodes_z", "elements", "disks", "damping")
_MATERIAL_KEYS = ("E", "G", "rho")
_ELEMENT_KEYS = ("od", "id", "E", "G", "rho")
_DISK_KEYS = ("name", "node", "m", "Id", "Ip")
_OPERATING_KEYS = ("speed", "speed_rpm", "gravity")
_UNBALANCE_KEYS = ("node", "magnitude", "phase_deg", "phase")
_PROBE_KEYS = ("name", "node", "angle_deg", "angle", "mount", "transducer")
_OUTPUT_KEYS = ("record_nodes",)
_INTEGRATION_KEYS = ("dt", "contact_threshold", "on_contact", "contact")
_CONTACT_KEYS = ("stiffness", "damping", "friction")
ON_CONTACT = ("continue", "stop")
_RPM = 2.0 * math.pi / 60.0


@dataclass(frozen=True)
class _Material:
    E: float
    G: float
    rho: float


def _material(sec: Section, default: _Material | None) -> _Material:
    """E, G, rho of a section (``default`` fills absent keys of element overrides)."""
    values = {}
    for key, unit in (("E", "Pa"), ("G", "Pa"), ("rho", "kg/m³")):
        fallback = REQUIRED if default is None else getattr(default, key)
        values[key] = sec.number(key, unit, POSITIVE, fallback)
    mat = _Material(**values)
    if mat.G < mat.E / 3.0:
        where = sec.sub("G") if sec.has("G") else sec.sub("E")
        value = mat.G if sec.has("G") else mat.E
        raise bad(sec.src, where, value,
                  f"must give a Poisson ratio E/(2G) − 1 <= 0.5, i.e. G >= E/3 "
                  f"(E = {fmt(mat.E)} Pa, G = {fmt(mat.G)} Pa)")
    return mat


def _shear_coefficient(sec: Section) -> float | None:
    v = sec.raw("shear_coefficient", "cowper", "'cowper' or a number in (0, 1]")
    if v == "cowper":
        return None
    if not is_number(v):
        raise bad(sec.src, sec.sub("shear_coefficient"), v,
                  "must be 'cowper' or a number in (0, 1]")
    return check_number(sec.src, sec.sub("shear_coefficient"), v, "dimensionless",
                        Range(0.0, 1.0, lo_open=True))


def _damping(rot: Section) -> ShaftDamping:
    path = rot.sub("damping")
    raw = rot.raw("damping", None, "a mapping with key kind")
    if raw is None:
        return ShaftDamping()
    if isinstance(raw, dict) and raw.get("kind") is None:
        raise fail(rot.src, f"{path}.kind",
                   f"missing required field (one of {', '.join(DAMPING_KINDS)})")
    kind = check_choice(rot.src, f"{path}.kind", raw.get("kind"), DAMPING_KINDS) \
        if isinstance(raw, dict) else "none"
    allowed = {"none": ("kind",), "rayleigh": ("kind", "alpha", "beta"),
               "modal": ("kind", "zeta")}[kind]
    sec = Section(rot.src, path, raw, allowed)
    if kind == "rayleigh":
        return ShaftDamping("rayleigh", alpha=sec.number("alpha", "1/s", NON_NEGATIVE, 0.0),
                            beta=sec.number("beta", "s", NON_NEGATIVE, 0.0))
    if kind == "modal":
        return ShaftDamping("modal", zeta=sec.number("zeta", "damping ratio",
                                                     Range(0.0, 1.0, hi_open=True)))
    return ShaftDamping()


def _rotor(top: Section) -> tuple[Rotor, tuple[tuple[str, int], ...]]:
    rot = top.section("rotor", _ROTOR_KEYS)
    src = rot.src
    material = _material(rot.section("material", _MATERIAL_KEYS), None)
    kappa = _shear_coefficient(rot)
    z_items = rot.items("nodes_z", min_len=2, what="node positions (m)")
    nodes_z = [check_number(src, p, v, "m", ANY) for p, v in z_items]
    for i in range(1, len(nodes_z)):
        if nodes_z[i] <= nodes_z[i - 1]:
            raise bad(src, z_items[i][0], z_items[i][1],
                      f"must be > nodes_z[{i - 1}] = {fmt(nodes_z[i - 1])} (m): nodes_z is "
                      "strictly increasing")
    n_nodes = len(nodes_z)
    el_items = rot.items("elements", what="elements {od, id}")
    if len(el_items) != n_nodes - 1:
        raise fail(src, rot.sub("elements"),
                   f"has {len(el_items)} entries: must have len(nodes_z) - 1 = {n_nodes - 1} "
                   "(element i joins node i and node i + 1)")
    elements = []
    for i, (path, raw) in enumerate(el_items):
        sec = Section(src, path, raw, _ELEMENT_KEYS)
        od = sec.number("od", "m", POSITIVE)
        id_ = sec.number("id", "m", Range(0.0, od, hi_open=True), 0.0)
        mat = _material(sec, material)
        elements.append(ShaftElement(nodes_z[i + 1] - nodes_z[i], od, id_, mat.E, mat.G,
                                     mat.rho, kappa))
    disks, names = [], []
    disk_items = rot.items("disks", [], what="disks {name, node, m, Id, Ip}")
    entries_name, entries_node = [], []
    for path, raw in disk_items:
        sec = Section(src, path, raw, _DISK_KEYS)
        name = sec.token("name")
        node = sec.node("node", n_nodes)
        m = sec.number("m", "kg", POSITIVE)
        id_d = sec.number("Id", "kg·m²", NON_NEGATIVE)
        ip = sec.number("Ip", "kg·m²", NON_NEGATIVE)
        if ip > 2.0 * id_d * (1.0 + 1e-9):
            raise bad(src, sec.sub("Ip"), ip,
                      f"must be <= 2·Id = {fmt(2.0 * id_d)} (kg·m²: principal moments of a "
                      "rigid body satisfy Ip <= Id + Id)")
        entries_name.append((sec.sub("name"), name))
        entries_node.append((sec.sub("node"), node))
        disks.append(Disk(node, m, id_d, ip))
        names.append((name, node))
    unique(src, entries_name, "disk name")
    unique(src, entries_node, "disk node (combine the disks at a node into one)")
    rotor = Rotor(tuple(nodes_z), tuple(elements), tuple(disks), _damping(rot))
    return rotor, tuple(names)


def read_speed(sec: Section) -> float:
    """Read the required ``speed`` (rad/s) or ``speed_rpm`` of ``sec``, in rad/s."""
    key = sec.either("speed", "speed_rpm", True, "rad/s or rpm, > 0")
    if key == "speed":
        return sec.number("speed", "rad/s", POSITIVE)
    return sec.number("speed_rpm", "rpm", POSITIVE) * _RPM


def read_unbalances(sec: Section, key: str, n_nodes: int | None) -> tuple[Unbalance, ...] | None:
    """Read the unbalance list ``key`` of ``sec`` (``None`` if absent)."""
    if not sec.has(key):
        return None
    items = sec.items(key, what="unbalances {node, magnitude, phase_deg}")
    result, nodes = [], []
    for path, raw in items:
        u = Section(sec.src, path, raw, _UNBALANCE_KEYS)
        node = u.node("node", n_nodes)
        magnitude = u.number("magnitude", "kg·m", NON_NEGATIVE)
        phase = u.angle("phase", "deg or rad, default 0", default=0.0)
        nodes.append((u.sub("node"), node))
        result.append(Unbalance(node, magnitude, phase))
    unique(sec.src, nodes, "unbalance node (one entry per node)")
    return tuple(result)


def _probes(top: Section, n_nodes: int, supports: tuple[Support, ...]) -> tuple[Probe, ...]:
    if not top.has("probes"):
        probes = []
        for s in supports:
            probes.append(Probe(f"{s.name}_x", s.node, math.radians(45.0)))
            probes.append(Probe(f"{s.name}_y", s.node, math.radians(135.0)))
        return tuple(probes)
    src = top.src
    by_node = {s.node: s for s in supports}
    probes, names = [], []
    for path, raw in top.items("probes", what="probes {name, node, angle_deg, mount}"):
        p = Section(src, path, raw, _PROBE_KEYS)
        name = p.token("name")
        node = p.node("node", n_nodes)
        angle = p.angle("angle", "from +x towards +y, deg or rad")
        mount = p.choice("mount", PROBE_MOUNTS, "casing")
        support = None
        if mount == "housing":
            s = by_node.get(node)
            if s is None or s.damper is None:
                with_damper = [f"{d.node} ({d.name})" for d in supports if d.damper is not None]
                raise bad(src, p.sub("mount"), mount,
                          f"needs a support with a squeeze-film damper at node {node}; use "
                          f"mount casing, or a node with a damper: "
                          f"{', '.join(with_damper) or 'none in this model'}")
            support = s.name
        names.append((p.sub("name"), name))
        probes.append(Probe(name, node, angle, mount, support, read_transducer(p)))
    unique(src, names, "probe name")
    return tuple(probes)


def _record_nodes(top: Section, n_nodes: int) -> tuple[int, ...]:
    out = top.section("outputs", _OUTPUT_KEYS, {})
    items = out.items("record_nodes", [], what="node indices")
    nodes = [check_node(top.src, p, v, n_nodes) for p, v in items]
    unique(top.src, list(zip([p for p, _ in items], nodes, strict=True)), "record node")
    return tuple(nodes)


def _contact_thresholds(integ: Section, supports: tuple[Support, ...]) -> tuple[Support, ...]:
    """Apply ``integration.contact_threshold`` (m) and ``on_contact`` to every film.

    With ``on_contact: continue`` (default) a film that closes to its threshold goes into
    solid contact (``integration.contact``, :class:`~.tilting_pad.SolidContact`) and the run
    goes on; with ``stop`` it stops the run (the paper's).

    A number sets the same thickness for both film kinds; a mapping ``{pads, dampers}`` sets
    each (absent: 0; ``pads`` also sets the lobes of the journal bearings).  Each must stay
    below the smallest clearance of its film kind.
    """
    tpb = [s for s in supports if s.film_bearing is not None]
    dmp = [s for s in supports if s.damper is not None]
    mapping = isinstance(integ.raw("contact_threshold", 0.0, "a thickness, m"), dict)
    sec = integ.section("contact_threshold", ("pads", "dampers")) if mapping else integ

    def read(kind: str, films: list[tuple[str, float]], what: str) -> float:
        key = kind if mapping else "contact_threshold"
        if films:
            name, c = min(films, key=lambda f: f[1])
            return sec.number(key, f"m, below the {what} clearance {fmt(c)} of support "
                                   f"{name!r}", Range(0.0, c, hi_open=True), 0.0)
        if mapping or not (tpb or dmp):
            return sec.number(key, f"m; 0 for a model without {what}s", Range(0.0, 0.0), 0.0)
        return 0.0

    h_pad = read("pads", [(s.name, s.film_bearing.pad_clearance) for s in tpb], "pad")
    h_dmp = read("dampers", [(s.name, s.damper.clearance) for s in dmp], "damper")
    solid = None
    if integ.choice("on_contact", ON_CONTACT, "continue") == "continue":
        c = integ.section("contact", _CONTACT_KEYS, {})
        d = SolidContact()
        solid = SolidContact(
            stiffness=c.number("stiffness", "Pa/m, contact pressure per unit overlap",
                               POSITIVE, d.stiffness),
            damping=c.number("damping", "Pa·s/m", NON_NEGATIVE, d.damping),
            friction=c.number("friction", "Coulomb coefficient on the pads", NON_NEGATIVE,
                              d.friction))
    elif integ.has("contact"):
        raise fail(integ.src, integ.sub("contact"), "only used with on_contact: continue")
    return tuple(replace(s, tilting_pad=replace(s.tilting_pad, contact_threshold=h_pad,
                                                contact=solid)
                         if s.tilting_pad is not None else None,
                         damper=replace(s.damper, contact_threshold=h_dmp, contact=solid)
                         if s.damper is not None else None,
                         journal=replace(s.journal, contact_threshold=h_pad, contact=solid)
                         if s.journal is not None else None) for s in supports)


def _build_model(d: Any, source: str, origin: str) -> Model:
    """Build the model of ``d``; errors name ``source``, ``Model.source`` is ``origin``."""
    top = Section(source, "", d, _MODEL_KEYS)
    top.choice("format", (MODEL_FORMAT,))
    name = top.token("name")
    description = top.text("description", "")
    operating = top.section("operating", _OPERATING_KEYS)
    speed = read_speed(operating)
    gravity = operating.number("gravity", "m/s², along −y", NON_NEGATIVE, 9.80665)
    rotor, disk_names = _rotor(top)
    supports = read_supports(top, rotor.n_nodes, speed)
    unbalance = read_unbalances(top, "unbalance", rotor.n_nodes)
    probes = _probes(top, rotor.n_nodes, supports)
    record_nodes = _record_nodes(top, rotor.n_nodes)
    integ = top.section("integration", _INTEGRATION_KEYS, {})
    dt = integ.number("dt", "s", Range(0.0, MAX_DT, lo_open=True), 8.0e-6)
    supports = _contact_thresholds(integ, supports)
    noise = top.number("sensor_noise", "m RMS", NON_NEGATIVE, 0.0)
    return Model(name=name, description=description, rotor=rotor, supports=supports,
                 speed=speed, unbalance=unbalance or (), probes=probes, gravity=gravity, dt=dt,
                 probe_noise=noise, record_nodes=record_nodes, disk_names=disk_names,
                 keyphasor=read_keyphasor(top), source=origin)


def model_from_dict(d: Any, source: str = "<dict>") -> Model:
    """Build and validate a :class:`~.model.Model` from parsed YAML data.

    Parameters
    ----------
    d : dict
        The file's content (see ``docs/model_files.md``).
    source : str
        Name of the origin used in error messages and stored as ``Model.source``.

    Returns
    -------
    Model
        The model, SI units, angles in radians.

    Raises
    ------
    ModelFileError
        On any schema violation; the message names ``source``, the field path and the rule.

    """
    return _build_model(d, source, source)


def load_model(path: str | Path) -> Model:
    """Read and validate a model file.

    Parameters
    ----------
    path : str or Path
        The YAML file (use :func:`rotor_sim_ros.paths.resolve_model` for shipped names).

    Returns
    -------
    Model
        The model; ``Model.source`` is the file's absolute path.

    Raises
    ------
    ModelFileError
        If the file cannot be read, is not valid YAML or violates the schema.

    """
    data, src = read_yaml(path)
    return _build_model(data, src, str(Path(path).resolve()))
