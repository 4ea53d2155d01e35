"""Factor paths: dotted paths into a run's model, scenario and run data, and setting values.

A path starts with its root — ``model`` (the model file's data), ``scenario`` (the scenario
file's data) or ``run`` (the run settings: ``duration``, ``method``, ``dt``, ``sample_rate``,
``chunk_duration``, ``seed``) — followed by mapping keys (``.key``) and list indices
(``[i]``, or ``[*]`` for every entry), e.g. ``model.unbalance[0].magnitude``,
``model.supports[*].bearing.viscosity``, ``scenario.events[0].time``, ``run.seed``.

Setting a value only follows the path; what the value means is decided by the model and
scenario readers when the run is built, so every field of those files (and any section a later
file format adds, such as a scenario's fault list) can be a factor without changes here.  A
missing mapping key is created (the reader then accepts or rejects it, naming the field); list
indices must exist.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

ROOTS = ("model", "scenario", "run")
"""The data a path can start from."""
EVERY = "*"
"""The list index that selects every entry."""

_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_STEP = re.compile(r"\.([A-Za-z_][A-Za-z0-9_]*)|\[(\d+|\*)\]")


class PathError(ValueError):
    """A path that cannot be parsed or does not fit the data; the message says why."""


@dataclass(frozen=True)
class FieldPath:
    """A parsed factor path: its root and steps (``str`` keys, ``int`` indices or ``'*'``)."""

    text: str
    root: str
    steps: tuple[str | int, ...]


def parse(text: Any) -> FieldPath:
    """Parse ``text`` (``root.key[i].key``) into a :class:`FieldPath`; raises :class:`PathError`."""
    if not isinstance(text, str):
        raise PathError(f"must be a dotted path such as model.unbalance[0].magnitude, "
                        f"not {type(text).__name__}")
    head = _KEY.match(text)
    if head is None or head.group(0) not in ROOTS:
        raise PathError(f"must start with one of {', '.join(ROOTS)} (e.g. "
                        "model.unbalance[0].magnitude)")
    steps: list[str | int] = []
    pos = head.end()
    while pos < len(text):
        m = _STEP.match(text, pos)
        if m is None:
            raise PathError(f"cannot read {text[pos:]!r} at character {pos + 1}: steps are "
                            ".key or [index] (an integer or *)")
        key, index = m.groups()
        steps.append(key if key is not None else (EVERY if index == EVERY else int(index)))
        pos = m.end()
    if not steps:
        raise PathError(f"names the whole {head.group(0)} data; give a field inside it")
    return FieldPath(text, head.group(0), tuple(steps))


def assign(data: Any, path: FieldPath, value: Any) -> None:
    """Set ``value`` at ``path`` inside ``data`` (the root's data), in place.

    Raises :class:`PathError` naming the step that does not fit (a key into a list, an index
    out of range, a step into a number, ...).
    """
    _assign(data, path, 0, value, path.root)


def _assign(node: Any, path: FieldPath, i: int, value: Any, where: str) -> None:
    step, last = path.steps[i], i == len(path.steps) - 1
    if isinstance(step, str) and step != EVERY:
        if not isinstance(node, dict):
            raise PathError(f"{where} is {_kind(node)}, not a mapping: it has no key {step!r}")
        if last:
            node[step] = value
            return
        if node.get(step) is None:
            if not isinstance(path.steps[i + 1], str) or path.steps[i + 1] == EVERY:
                raise PathError(f"{where}.{step} does not exist, so it has no entry "
                                f"[{path.steps[i + 1]}]")
            node[step] = {}
        _assign(node[step], path, i + 1, value, f"{where}.{step}")
        return
    if not isinstance(node, list):
        raise PathError(f"{where} is {_kind(node)}, not a list: it has no entry [{step}]")
    indices = range(len(node)) if step == EVERY else [step]
    if step != EVERY and step >= len(node):
        raise PathError(f"{where} has {len(node)} entries (indices 0..{len(node) - 1}): "
                        f"there is no [{step}]")
    if step == EVERY and not node:
        raise PathError(f"{where} is an empty list: [*] selects nothing")
    for k in indices:
        if last:
            node[k] = value
        else:
            _assign(node[k], path, i + 1, value, f"{where}[{k}]")


def _kind(node: Any) -> str:
    if isinstance(node, dict):
        return "a mapping"
    if isinstance(node, list):
        return "a list"
    return f"the value {node!r}"
