"""The data of a machine model: rotor, supports, excitation and sensors (all SI).

A :class:`Model` is plain frozen data; :mod:`.modelfile` builds it from YAML and validates it,
:mod:`.system` assembles it into equations of motion.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .journal_bearing import JournalBearing
from .rotor import Rotor
from .squeeze_film import SqueezeFilmDamper
from .tilting_pad import TiltingPadBearing
from .transducer import KeyphasorTransducer, ProximityTransducer


@dataclass(frozen=True)
class LinearBearing:
    """A constant 8-coefficient support.

    Constant 8-coefficient support at ``node``: force on the journal
    ``f = −K (x, y) − C (ẋ, ẏ)`` with ``K = [[kxx, kxy], [kyx, kyy]]`` (N/m), ``C`` likewise
    (N·s/m).
    """

    node: int
    kxx: float
    kxy: float
    kyx: float
    kyy: float
    cxx: float = 0.0
    cxy: float = 0.0
    cyx: float = 0.0
    cyy: float = 0.0

    @property
    def K(self) -> np.ndarray:
        """Stiffness matrix, N/m."""
        return np.array([[self.kxx, self.kxy], [self.kyx, self.kyy]])

    @property
    def C(self) -> np.ndarray:
        """Damping matrix, N·s/m."""
        return np.array([[self.cxx, self.cxy], [self.cyx, self.cyy]])


@dataclass(frozen=True)
class Support:
    """A named support at a shaft node.

    A named support at a shaft node: a tilting-pad bearing (optionally inside a
    squeeze-film damper), a fixed-geometry journal bearing or a linear bearing.
    """

    name: str
    tilting_pad: TiltingPadBearing | None = None
    damper: SqueezeFilmDamper | None = None
    linear: LinearBearing | None = None
    journal: JournalBearing | None = None

    @property
    def node(self) -> int:
        """Shaft node of the support."""
        for part in (self.tilting_pad, self.journal, self.linear):
            if part is not None:
                return part.node
        raise ValueError(f"support {self.name!r} has no bearing")

    @property
    def film_bearing(self) -> TiltingPadBearing | None:
        """The support's films as a pad bearing: its tilting pads or its fixed lobes."""
        if self.tilting_pad is not None:
            return self.tilting_pad
        return self.journal.film_bearing() if self.journal is not None else None


@dataclass(frozen=True)
class Unbalance:
    """Unbalance ``magnitude`` (kg·m) at shaft ``node`` with angular ``phase`` (rad)."""

    node: int
    magnitude: float
    phase: float = 0.0


@dataclass(frozen=True)
class Probe:
    """A displacement probe.

    A displacement probe reading ``x cos θ + y sin θ`` of the shaft at ``node`` relative to
    the casing (``mount="casing"``) or to the bearing housing in a damper (``"housing"``).
    """

    name: str
    node: int
    angle: float
    mount: str = "casing"
    support: str | None = None
    transducer: ProximityTransducer | None = None
    """Its gap-voltage output as a rack sees it (``None``: displacement only)."""


@dataclass(frozen=True)
class Model:
    """A complete machine model.

    Besides the physics, a model carries what its file says about outputs and names:
    ``record_nodes`` (shaft nodes whose ``x, y`` are recorded besides the supports),
    ``disk_names`` (``(name, node)`` of each disk, in file order; ``dict(disk_names)`` maps
    names to nodes) and ``source`` (where it was read from: the file's absolute
    path, or the label given to :func:`~.modelfile.model_from_dict`).  They are tuples, not
    lists or dicts, so that a model stays hashable.

    Equality and hashing take every field but ``source``: it says where the model came from,
    not what it is, so the same machine read from two files (or from a file and a dict) is one
    model.
    """

    name: str
    description: str
    rotor: Rotor
    supports: tuple[Support, ...]
    speed: float
    unbalance: tuple[Unbalance, ...] = ()
    probes: tuple[Probe, ...] = ()
    gravity: float = 9.80665
    dt: float = 8e-6
    probe_noise: float = 0.0
    record_nodes: tuple[int, ...] = ()
    disk_names: tuple[tuple[str, int], ...] = ()
    keyphasor: KeyphasorTransducer | None = None
    """The keyphasor probe's notch pulse as a rack sees it (``None``: angle and speed only)."""
    source: str = field(default="", compare=False)

    @property
    def tilting_pad_supports(self) -> tuple[Support, ...]:
        """Supports with a tilting-pad bearing, in file order."""
        return tuple(s for s in self.supports if s.tilting_pad is not None)

    @property
    def journal_supports(self) -> tuple[Support, ...]:
        """Supports with a fixed-geometry journal bearing, in file order."""
        return tuple(s for s in self.supports if s.journal is not None)

    @property
    def film_supports(self) -> tuple[Support, ...]:
        """Supports with a film bearing: the tilting-pad ones, then the journal bearings.

        The order of the bearings in the pad film kernel (:class:`.system.RotorSystem`): the
        tilting pads, which have degrees of freedom, come first, then the fixed lobes.
        """
        return self.tilting_pad_supports + self.journal_supports

    @property
    def damper_supports(self) -> tuple[Support, ...]:
        """Supports with a squeeze-film damper, in file order."""
        return tuple(s for s in self.supports if s.damper is not None)

    @property
    def linear_supports(self) -> tuple[Support, ...]:
        """Supports with a linear bearing, in file order."""
        return tuple(s for s in self.supports if s.linear is not None)
