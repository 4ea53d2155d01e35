"""What the model and scenario readers share: the YAML reader and the checks of single fields.

Files are read with a ``yaml.SafeLoader`` that also reads YAML 1.2 floats such as ``1e-4`` and
``2.11e11`` as numbers (PyYAML's YAML 1.1 resolver would make them strings) and rejects
duplicate keys.  A :class:`Section` is one mapping of a file being read: it knows its file and
field path, rejects unknown keys and reads its fields against a rule.  Every problem raises
:class:`ModelFileError`, whose message names the file, the field path and the allowed range,
choices or unit, for example::

    compressor.yaml: supports[0].bearing.pad_clearance = -0.0001: must be > 0 (m)

The readers built on it are :mod:`.modelfile` and :mod:`.scenariofile`.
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

ROS_TOKEN = re.compile(r"[a-z][a-z0-9_]*\Z")

REQUIRED = object()
"""The ``default`` of a field that must be given."""


class ModelFileError(ValueError):
    """A model or scenario file (or dict) that cannot be read or violates the schema.

    The message is ``<file>: <field path> = <value>: must be <rule> (<unit>)`` or
    ``<file>: <field path>: <problem>``.
    """


# -- YAML reading -------------------------------------------------------------------------------

_FLOAT_12 = re.compile(r"""^(?:
      [-+]?[0-9][0-9_]*\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    | [-+]?[0-9][0-9_]*[eE][-+]?[0-9]+
    | [-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    | [-+]?\.(?:inf|Inf|INF)
    | \.(?:nan|NaN|NAN))$""", re.X)


class YamlLoader(yaml.SafeLoader):
    """``SafeLoader`` reading YAML 1.2 floats (``1e-4``) and rejecting duplicate keys."""


def _construct_mapping(loader: YamlLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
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


YamlLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))
YamlLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def read_yaml(path: str | Path) -> tuple[Any, str]:
    """Parse a YAML file; returns ``(data, source label)``."""
    src = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ModelFileError(f"{src}: cannot read the file: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ModelFileError(f"{src}: not UTF-8 text: {exc.reason}") from None
    try:
        return yaml.load(text, Loader=YamlLoader), src
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ModelFileError(f"{src}: YAML error{where}: {problem}") from None


# -- field checking -----------------------------------------------------------------------------

def fmt(x: float) -> str:
    """Format a number for a message (6 significant digits)."""
    return f"{x:.6g}"


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


@dataclass(frozen=True)
class Range:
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
            return f"{'>' if self.lo_open else '>='} {fmt(self.lo)}"
        if self.lo is None:
            return f"{'<' if self.hi_open else '<='} {fmt(self.hi)}"
        return (f"in {'(' if self.lo_open else '['}{fmt(self.lo)}, "
                f"{fmt(self.hi)}{')' if self.hi_open else ']'}")


ANY = Range()
POSITIVE = Range(0.0, lo_open=True)
NON_NEGATIVE = Range(0.0)


def fail(src: str, path: str, message: str) -> ModelFileError:
    """Return the error ``<src>: <path>: <message>`` (``<src>: <message>``: the content)."""
    return ModelFileError(f"{src}: {path}: {message}" if path else f"{src}: {message}")


def bad(src: str, path: str, value: Any, rule: str) -> ModelFileError:
    """Return the error ``<src>: <path> = <value>: <rule>`` of a value breaking a rule."""
    return ModelFileError(f"{src}: {path} = {_show(value)}: {rule}")


def is_number(v: Any) -> bool:
    """Whether ``v`` is an int or float (``bool`` is not a number here)."""
    return isinstance(v, int | float) and not isinstance(v, bool)


def check_number(src: str, path: str, v: Any, unit: str, rng: Range) -> float:
    """Check that ``v`` (field ``path`` of ``src``) is a finite number in ``rng``."""
    if not is_number(v):
        raise bad(src, path, v, f"must be a number {rng} ({unit})")
    x = float(v)
    if not math.isfinite(x) or x not in rng:
        raise bad(src, path, v, f"must be {rng} ({unit})")
    return x


def _integer(src: str, path: str, v: Any, lo: int, what: str) -> int:
    if not isinstance(v, int) or isinstance(v, bool):
        raise bad(src, path, v, f"must be an integer >= {lo} ({what})")
    if v < lo:
        raise bad(src, path, v, f"must be >= {lo} ({what})")
    return v


def check_node(src: str, path: str, v: Any, n_nodes: int | None) -> int:
    """Check a 0-based node index (``n_nodes=None``: only that it is an integer >= 0)."""
    if n_nodes is None:
        return _integer(src, path, v, 0, "0-based node index")
    if not isinstance(v, int) or isinstance(v, bool) or not 0 <= v < n_nodes:
        raise bad(src, path, v, f"must be a node index in 0..{n_nodes - 1} (0-based, "
                                f"{n_nodes} nodes)")
    return v


def _token(src: str, path: str, v: Any) -> str:
    if not isinstance(v, str) or not ROS_TOKEN.match(v):
        raise bad(src, path, v, "must be a ROS name token: a lower-case letter, then lower-case "
                                "letters, digits or '_' ([a-z][a-z0-9_]*)")
    return v


def check_choice(src: str, path: str, v: Any, choices: Sequence[str]) -> str:
    """Check that ``v`` is one of ``choices``."""
    if not isinstance(v, str) or v not in choices:
        rule = f"must be {choices[0]!r}" if len(choices) == 1 else \
            f"must be one of {', '.join(choices)}"
        raise bad(src, path, v, rule)
    return v


class Section:
    """A mapping being read: its file, its field path and the keys it may contain."""

    def __init__(self, src: str, path: str, data: Any, allowed: Iterable[str]):
        self.src = src
        self.path = path
        self.allowed = tuple(allowed)
        if not isinstance(data, dict):
            rule = f"must be a mapping with keys {', '.join(self.allowed)}"
            if not path and data is None:
                raise ModelFileError(f"{src}: the file is empty (no YAML content); it must be "
                                     f"a mapping with keys {', '.join(self.allowed)}")
            if not path:
                raise ModelFileError(f"{src}: the content ({type(data).__name__}) {rule}")
            raise bad(src, path, data, rule)
        for key in data:
            if key not in self.allowed:
                close = difflib.get_close_matches(str(key), self.allowed, n=1)
                hint = f", did you mean {close[0]!r}?" if close else ""
                raise fail(src, path, f"unknown key {key!r}{hint} "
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
        if default is REQUIRED:
            raise fail(self.src, self.sub(key), f"missing required field ({expect})")
        return default

    def number(self, key: str, unit: str, rng: Range = ANY, default: Any = REQUIRED) -> float:
        """Read a finite number in ``rng``."""
        v = self.raw(key, default, f"a number {rng}, {unit}")
        return v if v is default else check_number(self.src, self.sub(key), v, unit, rng)

    def integer(self, key: str, lo: int, what: str, default: Any = REQUIRED) -> int:
        """Read an integer ``>= lo``."""
        v = self.raw(key, default, f"an integer >= {lo}, {what}")
        return v if v is default else _integer(self.src, self.sub(key), v, lo, what)

    def node(self, key: str, n_nodes: int | None) -> int:
        """Read a node index (required)."""
        hint = f"0..{n_nodes - 1}" if n_nodes is not None else ">= 0"
        v = self.raw(key, REQUIRED, f"a 0-based node index {hint}")
        return check_node(self.src, self.sub(key), v, n_nodes)

    def flag(self, key: str, default: bool) -> bool:
        """Read a boolean."""
        v = self.raw(key, default, "true or false")
        if not isinstance(v, bool):
            raise bad(self.src, self.sub(key), v, "must be true or false")
        return v

    def choice(self, key: str, choices: Sequence[str], default: Any = REQUIRED) -> str:
        """Read one of ``choices``."""
        v = self.raw(key, default, f"one of {', '.join(choices)}")
        return check_choice(self.src, self.sub(key), v, choices)

    def text(self, key: str, default: Any = REQUIRED) -> str:
        """Read a string (stripped)."""
        v = self.raw(key, default, "text")
        if not isinstance(v, str):
            raise bad(self.src, self.sub(key), v, "must be text")
        return v.strip()

    def token(self, key: str) -> str:
        """Read a ROS name token (required)."""
        v = self.raw(key, REQUIRED, "a ROS name token [a-z][a-z0-9_]*")
        return _token(self.src, self.sub(key), v)

    def section(self, key: str, allowed: Iterable[str], default: Any = REQUIRED) -> Section:
        """Open a nested mapping (``default`` is the mapping used when absent)."""
        allowed = tuple(allowed)
        v = self.raw(key, default, f"a mapping with keys {', '.join(allowed)}")
        return Section(self.src, self.sub(key), v, allowed)

    def items(self, key: str, default: Any = REQUIRED, min_len: int = 0,
              what: str = "entries") -> list[tuple[str, Any]]:
        """Read a list; returns ``(field path, value)`` of each entry."""
        v = self.raw(key, default, f"a list of {what}")
        path = self.sub(key)
        if not isinstance(v, list):
            raise bad(self.src, path, v, f"must be a list of {what}")
        if len(v) < min_len:
            raise bad(self.src, path, v, f"must have at least {min_len} {what}")
        return [(f"{path}[{i}]", item) for i, item in enumerate(v)]

    def either(self, first: str, second: str, required: bool, expect: str) -> str | None:
        """Return which of two alternative keys is given (both: error; neither: if required)."""
        given = [k for k in (first, second) if self.has(k)]
        if len(given) == 2:
            raise fail(self.src, self.path, f"give either {first!r} or {second!r}, not both "
                                            f"({expect})")
        if not given and required:
            raise fail(self.src, self.sub(first), f"missing required field (give {first!r} or "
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


def unique(src: str, entries: Sequence[tuple[str, Any]], what: str) -> None:
    """Reject repeated values; ``entries`` are ``(field path, value)``."""
    seen: dict[Any, str] = {}
    for path, value in entries:
        if value in seen:
            raise bad(src, path, value, f"must be unique: {what} already used by {seen[value]}")
        seen[value] = path
