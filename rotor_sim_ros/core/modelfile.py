"""YAML model and scenario files: parsed, validated and turned into :class:`~.model.Model`.

The schema is documented field by field in ``docs/model_files.md``.  Files are read with a
``yaml.SafeLoader`` that also reads YAML 1.2 floats such as ``1e-4`` and ``2.11e11`` as numbers
(PyYAML's YAML 1.1 resolver would make them strings) and rejects duplicate keys.  Every
problem raises :class:`ModelFileError`, whose message names the file, the field path and the
allowed range, choices or unit, for example::

    compressor.yaml: supports[0].bearing.pad_clearance = -0.0001: must be > 0 (m)

Conventions of the mapping to the data classes (all SI, angles in radians):

* ``*_deg`` fields are degrees and are converted; their radian twins (``arc``, ``phase``, ...)
  are the alternative, never both.  A field set to ``null`` counts as absent.
* ``integration.contact_threshold`` is given in metres and stored in
  :attr:`Model.contact_threshold <.model.Model.contact_threshold>` as a **fraction** of the
  clearance: metres divided by the pad clearance ``Cp`` of the first tilting-pad support.  The
  integrator applies that fraction to every film's own clearance (``h/Cp`` for the pads,
  ``h/Cd`` for the dampers).  A model without fluid films (linear supports only) must leave it
  at 0.
* Without ``probes`` every support gets an API 670 pair on the casing: ``<support>_x`` at 45°
  and ``<support>_y`` at 135°.
* ``Model.extra`` holds ``record_nodes`` (list of int), ``disks`` (name → node), ``source``
  (absolute path of the file, or the ``source`` given to :func:`model_from_dict`) and
  ``contact_threshold_m`` (the threshold as written, m).
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..paths import resolve_model
from .film import CAVITATION_MODELS
from .model import LinearBearing, Model, Probe, Support, Unbalance
from .rotor import Rotor, ShaftDamping
from .shaft import Disk, ShaftElement
from .squeeze_film import SqueezeFilmDamper
from .tilting_pad import (
    PIVOT_FORCE_MODELS,
    STEEL_DENSITY,
    Pad,
    TiltingPadBearing,
    pad_mass_properties,
)
from .turbulence import RE_MAX

MODEL_FORMAT = "rotor_sim_ros/model/1"
SCENARIO_FORMAT = "rotor_sim_ros/scenario/1"
ROS_TOKEN = re.compile(r"[a-z][a-z0-9_]*\Z")
SUPPORT_TYPES = ("tilting_pad", "linear")
PROBE_MOUNTS = ("casing", "housing")
DAMPING_KINDS = ("none", "rayleigh", "modal")
MAX_DT = 1.0e-3
PAD_MASS_TOLERANCE = 1.0e-3
MIN_PAD_ELEMENTS = 4
MIN_DAMPER_ELEMENTS = 8

_REQUIRED = object()
_OVERLAP_EPS = 1e-9


class ModelFileError(ValueError):
    """A model or scenario file (or dict) that cannot be read or violates the schema.

    The message is ``<file>: <field path> = <value>: must be <rule> (<unit>)`` or
    ``<file>: <field path>: <problem>``.
    """


@dataclass(frozen=True)
class Event:
    """A scenario event at ``time`` (s).

    ``set_unbalance`` replaces the whole unbalance table (``None``: unchanged); ``set_speed``
    is ``(target rad/s, rate rad/s²)``: ramp from the current speed to the target at that rate
    (``None``: unchanged).
    """

    time: float
    name: str
    set_unbalance: tuple[Unbalance, ...] | None = None
    set_speed: tuple[float, float] | None = None


@dataclass(frozen=True)
class Scenario:
    """A run: which model, how long, the initial unbalance and the timed events.

    ``model`` is the resolved absolute path of the model file (``None``: any model);
    ``duration`` (s) is the default run length of offline tools; ``unbalance`` replaces the
    model's unbalance at ``t = 0`` (``None``: keep the model's).
    """

    name: str
    description: str
    model: str | None
    duration: float
    unbalance: tuple[Unbalance, ...] | None
    events: tuple[Event, ...]


# -- YAML reading -------------------------------------------------------------------------------

_FLOAT_12 = re.compile(r"""^(?:
      [-+]?[0-9][0-9_]*\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    | [-+]?[0-9][0-9_]*[eE][-+]?[0-9]+
    | [-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    | [-+]?\.(?:inf|Inf|INF)
    | \.(?:nan|NaN|NAN))$""", re.X)


class _Loader(yaml.SafeLoader):
    """``SafeLoader`` reading YAML 1.2 floats (``1e-4``) and rejecting duplicate keys."""


def _construct_mapping(loader: _Loader, node: yaml.MappingNode, deep: bool = False) -> dict:
    seen = set()
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        try:
            duplicate = key in seen
        except TypeError:
            raise yaml.constructor.ConstructorError(
                None, None, f"unhashable key {key!r}", key_node.start_mark) from None
        if duplicate:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark)
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _read_yaml(path: str | Path) -> tuple[Any, str]:
    """Parse a YAML file; returns ``(data, source label)``."""
    src = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ModelFileError(f"{src}: cannot read the file: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ModelFileError(f"{src}: not UTF-8 text: {exc.reason}") from None
    try:
        return yaml.load(text, Loader=_Loader), src
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ModelFileError(f"{src}: YAML error{where}: {problem}") from None


# -- field checking -----------------------------------------------------------------------------

def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


@dataclass(frozen=True)
class _Range:
    """A real interval; ``None`` bounds are unbounded."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False

    def __contains__(self, v: float) -> bool:
        if self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo):
            return False
        return not (self.hi is not None and (v >= self.hi if self.hi_open else v > self.hi))

    def __str__(self) -> str:
        if self.lo is None and self.hi is None:
            return "finite"
        if self.hi is None:
            return f"{'>' if self.lo_open else '>='} {_fmt(self.lo)}"
        if self.lo is None:
            return f"{'<' if self.hi_open else '<='} {_fmt(self.hi)}"
        return (f"in {'(' if self.lo_open else '['}{_fmt(self.lo)}, "
                f"{_fmt(self.hi)}{')' if self.hi_open else ']'}")


ANY = _Range()
POSITIVE = _Range(0.0, lo_open=True)
NON_NEGATIVE = _Range(0.0)
UNIT_OPEN = _Range(0.0, 1.0, True, True)
DEG_ANGLE = _Range(0.0, 360.0, hi_open=True)
RAD_ANGLE = _Range(0.0, 2.0 * math.pi, hi_open=True)
DEG_ARC = _Range(0.0, 360.0, True, True)
RAD_ARC = _Range(0.0, 2.0 * math.pi, True, True)


def _fail(src: str, path: str, message: str) -> ModelFileError:
    return ModelFileError(f"{src}: {path}: {message}" if path else f"{src}: {message}")


def _bad(src: str, path: str, value: Any, rule: str) -> ModelFileError:
    return ModelFileError(f"{src}: {path} = {_show(value)}: {rule}")


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _number(src: str, path: str, v: Any, unit: str, rng: _Range) -> float:
    if not _is_number(v):
        raise _bad(src, path, v, f"must be a number {rng} ({unit})")
    x = float(v)
    if not math.isfinite(x) or x not in rng:
        raise _bad(src, path, v, f"must be {rng} ({unit})")
    return x


def _integer(src: str, path: str, v: Any, lo: int, what: str) -> int:
    if not isinstance(v, int) or isinstance(v, bool):
        raise _bad(src, path, v, f"must be an integer >= {lo} ({what})")
    if v < lo:
        raise _bad(src, path, v, f"must be >= {lo} ({what})")
    return v


def _node(src: str, path: str, v: Any, n_nodes: int | None) -> int:
    """Check a 0-based node index (``n_nodes=None``: only that it is an integer >= 0)."""
    if n_nodes is None:
        return _integer(src, path, v, 0, "0-based node index")
    if not isinstance(v, int) or isinstance(v, bool) or not 0 <= v < n_nodes:
        raise _bad(src, path, v, f"must be a node index in 0..{n_nodes - 1} (0-based, "
                                 f"{n_nodes} nodes)")
    return v


def _token(src: str, path: str, v: Any) -> str:
    if not isinstance(v, str) or not ROS_TOKEN.match(v):
        raise _bad(src, path, v, "must be a ROS name token: a lower-case letter, then lower-case "
                                 "letters, digits or '_' ([a-z][a-z0-9_]*)")
    return v


def _choice(src: str, path: str, v: Any, choices: Sequence[str]) -> str:
    if not isinstance(v, str) or v not in choices:
        rule = f"must be {choices[0]!r}" if len(choices) == 1 else \
            f"must be one of {', '.join(choices)}"
        raise _bad(src, path, v, rule)
    return v


class _Section:
    """A mapping being read: its file, its field path and the keys it may contain."""

    def __init__(self, src: str, path: str, data: Any, allowed: Iterable[str]):
        self.src = src
        self.path = path
        self.allowed = tuple(allowed)
        if not isinstance(data, dict):
            rule = f"must be a mapping with keys {', '.join(self.allowed)}"
            if not path:
                raise ModelFileError(f"{src}: the content ({type(data).__name__}) {rule}")
            raise _bad(src, path, data, rule)
        for key in data:
            if key not in self.allowed:
                close = difflib.get_close_matches(str(key), self.allowed, n=1)
                hint = f", did you mean {close[0]!r}?" if close else ""
                raise _fail(src, path, f"unknown key {key!r}{hint} "
                                       f"(allowed: {', '.join(self.allowed)})")
        self.data = data

    def sub(self, key: str) -> str:
        """Field path of ``key`` in this section."""
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        """Whether ``key`` is given (not absent and not null)."""
        return self.data.get(key) is not None

    def raw(self, key: str, default: Any, expect: str) -> Any:
        """Return the value of ``key``, ``default`` if absent; raise if absent and required."""
        if self.has(key):
            return self.data[key]
        if default is _REQUIRED:
            raise _fail(self.src, self.sub(key), f"missing required field ({expect})")
        return default

    def number(self, key: str, unit: str, rng: _Range = ANY, default: Any = _REQUIRED) -> float:
        """Read a finite number in ``rng``."""
        v = self.raw(key, default, f"a number {rng}, {unit}")
        return v if v is default else _number(self.src, self.sub(key), v, unit, rng)

    def integer(self, key: str, lo: int, what: str, default: Any = _REQUIRED) -> int:
        """Read an integer ``>= lo``."""
        v = self.raw(key, default, f"an integer >= {lo}, {what}")
        return v if v is default else _integer(self.src, self.sub(key), v, lo, what)

    def node(self, key: str, n_nodes: int | None) -> int:
        """Read a node index (required)."""
        hint = f"0..{n_nodes - 1}" if n_nodes is not None else ">= 0"
        v = self.raw(key, _REQUIRED, f"a 0-based node index {hint}")
        return _node(self.src, self.sub(key), v, n_nodes)

    def flag(self, key: str, default: bool) -> bool:
        """Read a boolean."""
        v = self.raw(key, default, "true or false")
        if not isinstance(v, bool):
            raise _bad(self.src, self.sub(key), v, "must be true or false")
        return v

    def choice(self, key: str, choices: Sequence[str], default: Any = _REQUIRED) -> str:
        """Read one of ``choices``."""
        v = self.raw(key, default, f"one of {', '.join(choices)}")
        return _choice(self.src, self.sub(key), v, choices)

    def text(self, key: str, default: Any = _REQUIRED) -> str:
        """Read a string (stripped)."""
        v = self.raw(key, default, "text")
        if not isinstance(v, str):
            raise _bad(self.src, self.sub(key), v, "must be text")
        return v.strip()

    def token(self, key: str) -> str:
        """Read a ROS name token (required)."""
        v = self.raw(key, _REQUIRED, "a ROS name token [a-z][a-z0-9_]*")
        return _token(self.src, self.sub(key), v)

    def section(self, key: str, allowed: Iterable[str], default: Any = _REQUIRED) -> _Section:
        """Open a nested mapping (``default`` is the mapping used when absent)."""
        allowed = tuple(allowed)
        v = self.raw(key, default, f"a mapping with keys {', '.join(allowed)}")
        return _Section(self.src, self.sub(key), v, allowed)

    def items(self, key: str, default: Any = _REQUIRED, min_len: int = 0,
              what: str = "entries") -> list[tuple[str, Any]]:
        """Read a list; returns ``(field path, value)`` of each entry."""
        v = self.raw(key, default, f"a list of {what}")
        path = self.sub(key)
        if not isinstance(v, list):
            raise _bad(self.src, path, v, f"must be a list of {what}")
        if len(v) < min_len:
            raise _bad(self.src, path, v, f"must have at least {min_len} {what}")
        return [(f"{path}[{i}]", item) for i, item in enumerate(v)]

    def either(self, first: str, second: str, required: bool, expect: str) -> str | None:
        """Return which of two alternative keys is given (both: error; neither: if required)."""
        given = [k for k in (first, second) if self.has(k)]
        if len(given) == 2:
            raise _fail(self.src, self.path, f"give either {first!r} or {second!r}, not both "
                                             f"({expect})")
        if not given and required:
            raise _fail(self.src, self.sub(first), f"missing required field (give {first!r} or "
                                                   f"{second!r}: {expect})")
        return given[0] if given else None

    def angle(self, key: str, expect: str, default: float | None = None) -> float:
        """Return an angle given as ``<key>_deg`` (degrees) or ``<key>`` (rad), in radians.

        Required unless ``default`` (rad) is given; ``expect`` describes it in errors.
        """
        which = self.either(f"{key}_deg", key, default is None, expect)
        if which is None:
            return default
        if which == key:
            return self.number(key, "rad")
        return math.radians(self.number(which, "deg"))


def _unique(src: str, entries: Sequence[tuple[str, Any]], what: str) -> None:
    """Reject repeated values; ``entries`` are ``(field path, value)``."""
    seen: dict[Any, str] = {}
    for path, value in entries:
        if value in seen:
            raise _bad(src, path, value, f"must be unique: {what} already used by {seen[value]}")
        seen[value] = path


# -- model --------------------------------------------------------------------------------------

_MODEL_KEYS = ("format", "name", "description", "rotor", "supports", "operating", "unbalance",
               "probes", "outputs", "integration", "sensor_noise")
_ROTOR_KEYS = ("material", "shear_coefficient", "nodes_z", "elements", "disks", "damping")
_MATERIAL_KEYS = ("E", "G", "rho")
_ELEMENT_KEYS = ("od", "id", "E", "G", "rho")
_DISK_KEYS = ("name", "node", "m", "Id", "Ip")
_SUPPORT_KEYS = ("name", "node", "type", "bearing", "damper", "coefficients")
_BEARING_KEYS = ("diameter", "length", "pad_clearance", "bearing_clearance", "preload",
                 "viscosity", "density", "n_elements", "axial_exponent", "turbulence",
                 "cavitation", "pivot_force", "pads")
_PAD_KEYS = ("pivot_angles_deg", "pivot_angles", "arc_deg", "arc", "offset", "mass", "inertia",
             "geometry", "pivot_stiffness", "pivot_damping", "rot_stiffness", "rot_damping")
_GEOMETRY_KEYS = ("thickness", "density")
_DAMPER_KEYS = ("diameter", "length", "clearance", "viscosity", "housing_mass", "n_elements",
                "axial_exponent", "cavitation", "centering_stiffness", "centering_damping")
_COEFF_KEYS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")
_OPERATING_KEYS = ("speed", "speed_rpm", "gravity")
_UNBALANCE_KEYS = ("node", "magnitude", "phase_deg", "phase")
_PROBE_KEYS = ("name", "node", "angle_deg", "angle", "mount")
_OUTPUT_KEYS = ("record_nodes",)
_INTEGRATION_KEYS = ("dt", "contact_threshold")
_RPM = 2.0 * math.pi / 60.0


@dataclass(frozen=True)
class _Material:
    E: float
    G: float
    rho: float


def _material(sec: _Section, default: _Material | None) -> _Material:
    """E, G, rho of a section (``default`` fills absent keys of element overrides)."""
    values = {}
    for key, unit in (("E", "Pa"), ("G", "Pa"), ("rho", "kg/m³")):
        fallback = _REQUIRED if default is None else getattr(default, key)
        values[key] = sec.number(key, unit, POSITIVE, fallback)
    mat = _Material(**values)
    if mat.G < mat.E / 3.0:
        where = sec.sub("G") if sec.has("G") else sec.sub("E")
        value = mat.G if sec.has("G") else mat.E
        raise _bad(sec.src, where, value,
                   f"must give a Poisson ratio E/(2G) − 1 <= 0.5, i.e. G >= E/3 "
                   f"(E = {_fmt(mat.E)} Pa, G = {_fmt(mat.G)} Pa)")
    return mat


def _shear_coefficient(sec: _Section) -> float | None:
    v = sec.raw("shear_coefficient", "cowper", "'cowper' or a number in (0, 1]")
    if v == "cowper":
        return None
    if not _is_number(v):
        raise _bad(sec.src, sec.sub("shear_coefficient"), v,
                   "must be 'cowper' or a number in (0, 1]")
    return _number(sec.src, sec.sub("shear_coefficient"), v, "dimensionless",
                   _Range(0.0, 1.0, lo_open=True))


def _damping(rot: _Section) -> ShaftDamping:
    path = rot.sub("damping")
    raw = rot.raw("damping", None, "a mapping with key kind")
    if raw is None:
        return ShaftDamping()
    if isinstance(raw, dict) and raw.get("kind") is None:
        raise _fail(rot.src, f"{path}.kind",
                    f"missing required field (one of {', '.join(DAMPING_KINDS)})")
    kind = _choice(rot.src, f"{path}.kind", raw.get("kind"), DAMPING_KINDS) \
        if isinstance(raw, dict) else "none"
    allowed = {"none": ("kind",), "rayleigh": ("kind", "alpha", "beta"),
               "modal": ("kind", "zeta")}[kind]
    sec = _Section(rot.src, path, raw, allowed)
    if kind == "rayleigh":
        return ShaftDamping("rayleigh", alpha=sec.number("alpha", "1/s", NON_NEGATIVE, 0.0),
                            beta=sec.number("beta", "s", NON_NEGATIVE, 0.0))
    if kind == "modal":
        return ShaftDamping("modal", zeta=sec.number("zeta", "damping ratio",
                                                     _Range(0.0, 1.0, hi_open=True)))
    return ShaftDamping()


def _rotor(top: _Section) -> tuple[Rotor, dict[str, int]]:
    rot = top.section("rotor", _ROTOR_KEYS)
    src = rot.src
    material = _material(rot.section("material", _MATERIAL_KEYS), None)
    kappa = _shear_coefficient(rot)
    z_items = rot.items("nodes_z", min_len=2, what="node positions (m)")
    nodes_z = [_number(src, p, v, "m", ANY) for p, v in z_items]
    for i in range(1, len(nodes_z)):
        if nodes_z[i] <= nodes_z[i - 1]:
            raise _bad(src, z_items[i][0], z_items[i][1],
                       f"must be > nodes_z[{i - 1}] = {_fmt(nodes_z[i - 1])} (m): nodes_z is "
                       "strictly increasing")
    n_nodes = len(nodes_z)
    el_items = rot.items("elements", what="elements {od, id}")
    if len(el_items) != n_nodes - 1:
        raise _fail(src, rot.sub("elements"),
                    f"has {len(el_items)} entries: must have len(nodes_z) - 1 = {n_nodes - 1} "
                    "(element i joins node i and node i + 1)")
    elements = []
    for i, (path, raw) in enumerate(el_items):
        sec = _Section(src, path, raw, _ELEMENT_KEYS)
        od = sec.number("od", "m", POSITIVE)
        id_ = sec.number("id", "m", _Range(0.0, od, hi_open=True), 0.0)
        mat = _material(sec, material)
        elements.append(ShaftElement(nodes_z[i + 1] - nodes_z[i], od, id_, mat.E, mat.G,
                                     mat.rho, kappa))
    disks, names = [], {}
    disk_items = rot.items("disks", [], what="disks {name, node, m, Id, Ip}")
    entries_name, entries_node = [], []
    for path, raw in disk_items:
        sec = _Section(src, path, raw, _DISK_KEYS)
        name = sec.token("name")
        node = sec.node("node", n_nodes)
        m = sec.number("m", "kg", POSITIVE)
        id_d = sec.number("Id", "kg·m²", NON_NEGATIVE)
        ip = sec.number("Ip", "kg·m²", NON_NEGATIVE)
        if ip > 2.0 * id_d * (1.0 + 1e-9):
            raise _bad(src, sec.sub("Ip"), ip,
                       f"must be <= 2·Id = {_fmt(2.0 * id_d)} (kg·m²: principal moments of a "
                       "rigid body satisfy Ip <= Id + Id)")
        entries_name.append((sec.sub("name"), name))
        entries_node.append((sec.sub("node"), node))
        disks.append(Disk(node, m, id_d, ip))
        names[name] = node
    _unique(src, entries_name, "disk name")
    _unique(src, entries_node, "disk node (combine the disks at a node into one)")
    rotor = Rotor(tuple(nodes_z), tuple(elements), tuple(disks), _damping(rot))
    return rotor, names


def _per_pad(sec: _Section, key: str, n_pads: int, unit: str, rng: _Range,
             default: Any = _REQUIRED) -> list[float]:
    """Read a number, or a list with one number per pad."""
    v = sec.raw(key, default, f"a number {rng} or a list of one per pad, {unit}")
    path = sec.sub(key)
    if isinstance(v, list):
        if len(v) != n_pads:
            raise _bad(sec.src, path, v, f"must have one entry per pad ({n_pads}, as "
                                         "pivot_angles) or be a single number")
        return [_number(sec.src, f"{path}[{i}]", x, unit, rng) for i, x in enumerate(v)]
    return [_number(sec.src, path, v, unit, rng)] * n_pads


def _pads(bsec: _Section, radius: float, cp: float, length: float,
          preload: float) -> tuple[Pad, ...]:
    sec = bsec.section("pads", _PAD_KEYS)
    src = sec.src
    key = sec.either("pivot_angles_deg", "pivot_angles", True, "pivot angles from +x towards +y")
    deg = key.endswith("_deg")
    rng, unit = (DEG_ANGLE, "deg") if deg else (RAD_ANGLE, "rad")
    items = sec.items(key, min_len=1, what="pivot angles")
    angles = [_number(src, p, v, unit, rng) for p, v in items]
    for i in range(1, len(angles)):
        if angles[i] <= angles[i - 1]:
            raise _bad(src, items[i][0], items[i][1],
                       f"must be > {key}[{i - 1}] = {_fmt(angles[i - 1])} ({unit}): pads are "
                       f"numbered by pivot angle, so the list is strictly increasing, each {rng}")
    if deg:
        angles = [math.radians(a) for a in angles]
    n = len(angles)
    arc_key = sec.either("arc_deg", "arc", True, "pad arc, one value or one per pad")
    arc_deg = arc_key == "arc_deg"
    arcs = _per_pad(sec, arc_key, n, "deg" if arc_deg else "rad", DEG_ARC if arc_deg else RAD_ARC)
    if arc_deg:
        arcs = [math.radians(a) for a in arcs]
    offsets = _per_pad(sec, "offset", n, "fraction of the arc from the leading edge", UNIT_OPEN,
                       0.5)
    _check_overlap(sec, angles, arcs, offsets)

    given = [k for k in ("mass", "inertia") if sec.has(k)]
    if len(given) == 1:
        missing = "inertia" if given == ["mass"] else "mass"
        raise _fail(src, sec.sub(missing), "missing required field (mass (kg, > 0) and inertia "
                                           "(kg·m² about the pivot, > 0) are given together)")
    if not given and not sec.has("geometry"):
        raise _fail(src, sec.sub("mass"), "missing required field (give mass (kg, > 0) and "
                                          "inertia (kg·m², > 0), or geometry {thickness, density} "
                                          "to derive them)")
    mass = sec.number("mass", "kg", POSITIVE) if given else None
    inertia = sec.number("inertia", "kg·m² about the pivot", POSITIVE) if given else None
    props = [(mass, inertia)] * n
    if sec.has("geometry"):
        geo = sec.section("geometry", _GEOMETRY_KEYS)
        thickness = geo.number("thickness", "m", POSITIVE)
        density = geo.number("density", "kg/m³", POSITIVE, STEEL_DENSITY)
        derived = [pad_mass_properties(radius, cp, length, arcs[k], offsets[k], thickness,
                                       density) for k in range(n)]
        if given:
            _check_pad_mass(sec, derived, mass, inertia, thickness, density)
        else:
            props = derived
    piv_k = sec.number("pivot_stiffness", "N/m", POSITIVE)
    piv_c = sec.number("pivot_damping", "N·s/m", NON_NEGATIVE, 0.0)
    rot_k = sec.number("rot_stiffness", "N·m/rad", NON_NEGATIVE, 0.0)
    rot_c = sec.number("rot_damping", "N·m·s/rad", NON_NEGATIVE, 0.0)
    return tuple(Pad(angles[k], arcs[k], offsets[k], preload, props[k][0], props[k][1], piv_k,
                     piv_c, rot_k, rot_c) for k in range(n))


def _check_pad_mass(sec: _Section, derived: list[tuple[float, float]], mass: float,
                    inertia: float, thickness: float, density: float) -> None:
    for k, (m_geo, i_geo) in enumerate(derived):
        for key, given, geo, unit in (("mass", mass, m_geo, "kg"),
                                      ("inertia", inertia, i_geo, "kg·m²")):
            if abs(given - geo) > PAD_MASS_TOLERANCE * geo:
                raise _bad(sec.src, sec.sub(key), given,
                           f"must agree within {PAD_MASS_TOLERANCE:.1%} with the value "
                           f"{geo:.6g} {unit} that pad_mass_properties gives for pad {k + 1} "
                           f"of geometry thickness = {_fmt(thickness)} m, density = "
                           f"{_fmt(density)} kg/m³")


def _check_overlap(sec: _Section, angles: list[float], arcs: list[float],
                   offsets: list[float]) -> None:
    """Reject intersecting pad arcs ``[θp − offset·arc, θp + (1 − offset)·arc]``."""
    two_pi = 2.0 * math.pi
    lead = [a - o * c for a, o, c in zip(angles, offsets, arcs, strict=True)]
    for i in range(len(angles)):
        for j in range(i + 1, len(angles)):
            d_ij = (lead[j] - lead[i]) % two_pi
            d_ji = (lead[i] - lead[j]) % two_pi
            if d_ij < arcs[i] - _OVERLAP_EPS or d_ji < arcs[j] - _OVERLAP_EPS:
                def span(k: int) -> str:
                    return (f"{math.degrees(lead[k]) % 360.0:.6g}° to "
                            f"{math.degrees(lead[k] + arcs[k]) % 360.0:.6g}°")
                raise _fail(sec.src, sec.path,
                            f"pads {i + 1} and {j + 1} overlap (pad {i + 1} spans {span(i)}, "
                            f"pad {j + 1} spans {span(j)}): pad arcs must not intersect, so "
                            "pivot spacing, arc and offset must leave the sum of arcs <= 360°")


def _check_reynolds(src: str, path: str, brg: TiltingPadBearing, speed: float,
                    what: str) -> None:
    """With turbulence on, ``ρ R Ω h / μ`` at ``h = 2 Cp`` must stay below ``RE_MAX``."""
    if not brg.turbulence:
        return
    re_max = brg.density * brg.radius * speed * 2.0 * brg.pad_clearance / brg.viscosity
    if re_max >= RE_MAX:
        raise _fail(src, path,
                    f"film Reynolds number ρ R Ω h / μ at h = 2·Cp and {what} Ω = {_fmt(speed)} "
                    f"rad/s is {re_max:.4g}: must be < {RE_MAX:g} (turbulence.RE_MAX, the range "
                    "of the Ng–Pan–Elrod fit); lower the speed, density or clearance, raise "
                    "the viscosity, or set turbulence: false")


def _tilting_pad(sec: _Section, node: int, speed: float) -> TiltingPadBearing:
    b = sec.section("bearing", _BEARING_KEYS)
    diameter = b.number("diameter", "m", POSITIVE)
    length = b.number("length", "m", POSITIVE)
    cp = b.number("pad_clearance", "Cp, m", POSITIVE)
    which = b.either("bearing_clearance", "preload", False,
                     "preload m = 1 − Cb/Cp; default preload 0")
    if which == "bearing_clearance":
        cb = b.number("bearing_clearance", f"Cb, m; pad_clearance = {_fmt(cp)}",
                      _Range(0.0, cp, lo_open=True))
        preload = 1.0 - cb / cp
    else:
        preload = b.number("preload", "m = 1 − Cb/Cp", _Range(0.0, 1.0, hi_open=True), 0.0)
    radius = 0.5 * diameter
    brg = TiltingPadBearing(
        node=node, diameter=diameter, length=length, pad_clearance=cp,
        viscosity=b.number("viscosity", "Pa·s", POSITIVE),
        density=b.number("density", "kg/m³", POSITIVE),
        pads=_pads(b, radius, cp, length, preload),
        n_elements=b.integer("n_elements", MIN_PAD_ELEMENTS, "finite elements per pad", 30),
        axial_exponent=b.number("axial_exponent", "n of eq (4)", POSITIVE, 2.25),
        turbulence=b.flag("turbulence", True),
        cavitation=b.choice("cavitation", tuple(CAVITATION_MODELS), "reynolds"),
        pivot_force=b.choice("pivot_force", PIVOT_FORCE_MODELS, "printed"))
    _check_reynolds(b.src, b.path, brg, speed, "the operating speed")
    return brg


def _damper(sec: _Section, node: int, bearing: TiltingPadBearing) -> SqueezeFilmDamper:
    d = sec.section("damper", _DAMPER_KEYS)
    return SqueezeFilmDamper(
        node=node,
        diameter=d.number("diameter", f"m; the bearing diameter is {_fmt(bearing.diameter)}",
                          _Range(bearing.diameter, lo_open=True)),
        length=d.number("length", "m", POSITIVE),
        clearance=d.number("clearance", "Cd, m", POSITIVE),
        viscosity=d.number("viscosity", "Pa·s", POSITIVE),
        housing_mass=d.number("housing_mass", "kg", POSITIVE),
        n_elements=d.integer("n_elements", MIN_DAMPER_ELEMENTS, "finite elements around the "
                                                                 "360° film", 60),
        axial_exponent=d.number("axial_exponent", "n of eq (4)", POSITIVE, 2.0),
        cavitation=d.choice("cavitation", tuple(CAVITATION_MODELS), "reynolds"),
        centering_stiffness=d.number("centering_stiffness", "N/m", NON_NEGATIVE, 0.0),
        centering_damping=d.number("centering_damping", "N·s/m", NON_NEGATIVE, 0.0))


def _linear(sec: _Section, node: int) -> LinearBearing:
    c = sec.section("coefficients", _COEFF_KEYS)
    values = {}
    for key in _COEFF_KEYS:
        unit = "N/m" if key[0] == "k" else "N·s/m"
        direct = key[1] == key[2]
        if key in ("kxx", "kyy"):
            values[key] = c.number(key, unit, POSITIVE)
        else:
            values[key] = c.number(key, unit, NON_NEGATIVE if direct else ANY, 0.0)
    return LinearBearing(node=node, **values)


def _supports(top: _Section, n_nodes: int, speed: float) -> tuple[Support, ...]:
    src = top.src
    supports, names, nodes = [], [], []
    for path, raw in top.items("supports", min_len=1, what="supports"):
        sec = _Section(src, path, raw, _SUPPORT_KEYS)
        name = sec.token("name")
        node = sec.node("node", n_nodes)
        kind = sec.choice("type", SUPPORT_TYPES)
        names.append((sec.sub("name"), name))
        nodes.append((sec.sub("node"), node))
        if kind == "tilting_pad":
            if sec.has("coefficients"):
                raise _fail(src, sec.sub("coefficients"), "only allowed on a support of type "
                                                          "linear (this support is tilting_pad)")
            brg = _tilting_pad(sec, node, speed)
            damper = _damper(sec, node, brg) if sec.has("damper") else None
            supports.append(Support(name, tilting_pad=brg, damper=damper))
        else:
            for key, what in (("bearing", "a tilting-pad bearing"),
                              ("damper", "a squeeze-film damper (it carries the housing of a "
                                         "tilting-pad bearing)")):
                if sec.has(key):
                    raise _fail(src, sec.sub(key), f"{what} is only allowed on a support of "
                                                   "type tilting_pad (this support is linear)")
            supports.append(Support(name, linear=_linear(sec, node)))
    _unique(src, names, "support name")
    _unique(src, nodes, "support node")
    return tuple(supports)


def _speed(sec: _Section) -> float:
    """Read the required ``speed`` (rad/s) or ``speed_rpm`` of ``sec``, in rad/s."""
    key = sec.either("speed", "speed_rpm", True, "rad/s or rpm, > 0")
    if key == "speed":
        return sec.number("speed", "rad/s", POSITIVE)
    return sec.number("speed_rpm", "rpm", POSITIVE) * _RPM


def _unbalances(sec: _Section, key: str, n_nodes: int | None) -> tuple[Unbalance, ...] | None:
    """Read the unbalance list ``key`` of ``sec`` (``None`` if absent)."""
    if not sec.has(key):
        return None
    items = sec.items(key, what="unbalances {node, magnitude, phase_deg}")
    result, nodes = [], []
    for path, raw in items:
        u = _Section(sec.src, path, raw, _UNBALANCE_KEYS)
        node = u.node("node", n_nodes)
        magnitude = u.number("magnitude", "kg·m", NON_NEGATIVE)
        phase = u.angle("phase", "deg or rad, default 0", default=0.0)
        nodes.append((u.sub("node"), node))
        result.append(Unbalance(node, magnitude, phase))
    _unique(sec.src, nodes, "unbalance node (one entry per node)")
    return tuple(result)


def _probes(top: _Section, n_nodes: int, supports: tuple[Support, ...]) -> tuple[Probe, ...]:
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
        p = _Section(src, path, raw, _PROBE_KEYS)
        name = p.token("name")
        node = p.node("node", n_nodes)
        angle = p.angle("angle", "from +x towards +y, deg or rad")
        mount = p.choice("mount", PROBE_MOUNTS, "casing")
        support = None
        if mount == "housing":
            s = by_node.get(node)
            if s is None or s.damper is None:
                with_damper = [f"{d.node} ({d.name})" for d in supports if d.damper is not None]
                raise _bad(src, p.sub("mount"), mount,
                           f"needs a support with a squeeze-film damper at node {node}; use "
                           f"mount casing, or a node with a damper: "
                           f"{', '.join(with_damper) or 'none in this model'}")
            support = s.name
        names.append((p.sub("name"), name))
        probes.append(Probe(name, node, angle, mount, support))
    _unique(src, names, "probe name")
    return tuple(probes)


def _record_nodes(top: _Section, n_nodes: int) -> list[int]:
    out = top.section("outputs", _OUTPUT_KEYS, {})
    items = out.items("record_nodes", [], what="node indices")
    nodes = [_node(top.src, p, v, n_nodes) for p, v in items]
    _unique(top.src, list(zip([p for p, _ in items], nodes, strict=True)), "record node")
    return nodes


def _contact_fraction(integ: _Section, supports: tuple[Support, ...]) -> tuple[float, float]:
    """``(threshold in m, threshold as a fraction of the first pad clearance)``."""
    tpb = [s for s in supports if s.tilting_pad is not None]
    if not tpb:
        metres = integ.number("contact_threshold", "m; 0 for a model without fluid films",
                              _Range(0.0, 0.0), 0.0)
        return metres, 0.0
    first = tpb[0]
    cp = first.tilting_pad.pad_clearance
    metres = integ.number("contact_threshold",
                          f"m, below the pad clearance Cp = {_fmt(cp)} of support "
                          f"{first.name!r}; stored as a fraction of each film's clearance",
                          _Range(0.0, cp, hi_open=True), 0.0)
    return metres, metres / cp


def _build_model(d: Any, source: str, origin: str) -> Model:
    """Build the model of ``d``; errors name ``source``, ``extra['source']`` is ``origin``."""
    top = _Section(source, "", d, _MODEL_KEYS)
    top.choice("format", (MODEL_FORMAT,))
    name = top.token("name")
    description = top.text("description", "")
    operating = top.section("operating", _OPERATING_KEYS)
    speed = _speed(operating)
    gravity = operating.number("gravity", "m/s², along −y", NON_NEGATIVE, 9.80665)
    rotor, disk_names = _rotor(top)
    supports = _supports(top, rotor.n_nodes, speed)
    unbalance = _unbalances(top, "unbalance", rotor.n_nodes)
    probes = _probes(top, rotor.n_nodes, supports)
    record_nodes = _record_nodes(top, rotor.n_nodes)
    integ = top.section("integration", _INTEGRATION_KEYS, {})
    dt = integ.number("dt", "s", _Range(0.0, MAX_DT, lo_open=True), 8.0e-6)
    threshold_m, threshold = _contact_fraction(integ, supports)
    noise = top.number("sensor_noise", "m RMS", NON_NEGATIVE, 0.0)
    return Model(name=name, description=description, rotor=rotor, supports=supports,
                 speed=speed, unbalance=unbalance or (), probes=probes, gravity=gravity, dt=dt,
                 probe_noise=noise, contact_threshold=threshold,
                 extra={"record_nodes": record_nodes, "disks": disk_names, "source": origin,
                        "contact_threshold_m": threshold_m})


def model_from_dict(d: Any, source: str = "<dict>") -> Model:
    """Build and validate a :class:`~.model.Model` from parsed YAML data.

    Parameters
    ----------
    d : dict
        The file's content (see ``docs/model_files.md``).
    source : str
        Name of the origin used in error messages and stored as ``extra['source']``.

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
        The model; ``extra['source']`` is the file's absolute path.

    Raises
    ------
    ModelFileError
        If the file cannot be read, is not valid YAML or violates the schema.

    """
    data, src = _read_yaml(path)
    return _build_model(data, src, str(Path(path).resolve()))


# -- scenario -----------------------------------------------------------------------------------

_SCENARIO_KEYS = ("format", "name", "description", "model", "duration", "unbalance", "events")
_EVENT_KEYS = ("time", "name", "set_unbalance", "set_speed")
_SET_SPEED_KEYS = ("speed", "speed_rpm", "rate")


def _resolve_model_field(top: _Section, base_dir: Path | None) -> str | None:
    if not top.has("model"):
        return None
    value = top.text("model")
    if base_dir is not None and (base_dir / value).is_file():
        return str((base_dir / value).resolve())
    try:
        return str(resolve_model(value))
    except FileNotFoundError as exc:
        raise _bad(top.src, "model", value,
                   f"must be a model file relative to {base_dir or 'the working directory'} or a "
                   f"shipped model name: {exc}") from None


def _event(path: str, raw: Any, src: str) -> Event:
    e = _Section(src, path, raw, _EVENT_KEYS)
    time = e.number("time", "s", NON_NEGATIVE)
    name = e.token("name")
    if not e.has("set_unbalance") and not e.has("set_speed"):
        raise _fail(src, path, "an event needs set_unbalance (list of {node, magnitude, "
                               "phase_deg}) and/or set_speed ({speed, rate})")
    unbalance = _unbalances(e, "set_unbalance", None)
    set_speed = None
    if e.has("set_speed"):
        s = e.section("set_speed", _SET_SPEED_KEYS)
        target = _speed(s)
        set_speed = (target, s.number("rate", "rad/s²", POSITIVE))
    return Event(time, name, unbalance, set_speed)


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
        If an unbalance node is outside the model or a ``set_speed`` target takes a turbulent
        film beyond ``turbulence.RE_MAX``.

    """
    n_nodes = model.rotor.n_nodes
    tables = [("unbalance", scenario.unbalance)]
    tables += [(f"events[{k}].set_unbalance", ev.set_unbalance)
               for k, ev in enumerate(scenario.events)]
    for path, table in tables:
        for i, u in enumerate(table or ()):
            if not 0 <= u.node < n_nodes:
                raise _bad(source, f"{path}[{i}].node", u.node,
                           f"must be a node index in 0..{n_nodes - 1} of model {model.name!r} "
                           f"(0-based, {n_nodes} nodes)")
    for k, ev in enumerate(scenario.events):
        if ev.set_speed is not None:
            check_speed(model, ev.set_speed[0], source, f"events[{k}].set_speed")


def check_speed(model: Model, speed: float, source: str, path: str) -> None:
    """Check that a target speed (rad/s) keeps every turbulent film of ``model`` in range.

    Raises :class:`ModelFileError` naming ``source`` and ``path`` when the film Reynolds number
    ``ρ R Ω h / μ`` at ``h = 2 Cp`` exceeds the turbulence model's range at ``speed``.
    """
    for s in model.tilting_pad_supports:
        _check_reynolds(source, path, s.tilting_pad, speed,
                        f"support {s.name!r} at the target speed")


def scenario_from_dict(d: Any, source: str = "<dict>", base_dir: str | Path | None = None,
                       ) -> Scenario:
    """Build and validate a :class:`Scenario` from parsed YAML data.

    Parameters
    ----------
    d : dict
        The file's content (see ``docs/model_files.md``).
    source : str
        Name of the origin used in error messages.
    base_dir : str or Path, optional
        Directory a relative ``model`` path is resolved against (the scenario file's
        directory); names that are not files there go through
        :func:`rotor_sim_ros.paths.resolve_model`.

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
    top = _Section(source, "", d, _SCENARIO_KEYS)
    top.choice("format", (SCENARIO_FORMAT,))
    name = top.token("name")
    description = top.text("description", "")
    model_path = _resolve_model_field(top, Path(base_dir) if base_dir is not None else None)
    duration = top.number("duration", "s", POSITIVE)
    unbalance = _unbalances(top, "unbalance", None)
    events, names = [], []
    for path, raw in top.items("events", [], what="events {time, name, set_unbalance, "
                                                  "set_speed}"):
        ev = _event(path, raw, source)
        if events and ev.time < events[-1].time:
            raise _bad(source, f"{path}.time", ev.time,
                       f"must be >= the previous event's time {_fmt(events[-1].time)} (s): "
                       "events are listed in time order")
        names.append((f"{path}.name", ev.name))
        events.append(ev)
    _unique(source, names, "event name")
    scenario = Scenario(name, description, model_path, duration, unbalance, tuple(events))
    if model_path is not None:
        check_scenario(scenario, load_model(model_path), source)
    return scenario


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file (and the model it names).

    Parameters
    ----------
    path : str or Path
        The YAML file (use :func:`rotor_sim_ros.paths.resolve_scenario` for shipped names).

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
    data, src = _read_yaml(path)
    return scenario_from_dict(data, src, Path(path).resolve().parent)
