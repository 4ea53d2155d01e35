"""The ``supports`` of a model file: tilting-pad bearings, dampers, journal and linear bearings.

Tilting-pad bearings with their pads, squeeze-film dampers, fixed-geometry journal bearings
(plain, two-lobe) and linear bearings.

Read by :func:`read_supports` for :mod:`.modelfile`; :func:`check_reynolds` is also the check of
a scenario's or the live node's target speed (:func:`.scenario.check_speed`).  The fields are
documented in ``docs/model_files.md``.
"""

from __future__ import annotations

import math
from typing import Any

from .film import CAVITATION_MODELS
from .journal_bearing import JOURNAL_TYPES, JournalBearing
from .model import LinearBearing, Support
from .schema import (
    ANY,
    NON_NEGATIVE,
    POSITIVE,
    REQUIRED,
    Range,
    Section,
    bad,
    check_number,
    fail,
    fmt,
    unique,
)
from .squeeze_film import SqueezeFilmDamper
from .tilting_pad import (
    PIVOT_FORCE_MODELS,
    PIVOT_LOCATIONS,
    STEEL_DENSITY,
    Pad,
    TiltingPadBearing,
    pad_mass_properties,
)
from .turbulence import RE_MAX

SUPPORT_TYPES = ("tilting_pad", "linear") + JOURNAL_TYPES
PAD_MASS_TOLERANCE = 1.0e-3
MIN_PAD_ELEMENTS = 4
MIN_DAMPER_ELEMENTS = 8
MIN_LOBE_ELEMENTS = 8

UNIT_OPEN = Range(0.0, 1.0, True, True)
DEG_ANGLE = Range(0.0, 360.0, hi_open=True)
RAD_ANGLE = Range(0.0, 2.0 * math.pi, hi_open=True)
DEG_ARC = Range(0.0, 360.0, True, True)
RAD_ARC = Range(0.0, 2.0 * math.pi, True, True)
_OVERLAP_EPS = 1e-9

_SUPPORT_KEYS = ("name", "node", "type", "bearing", "damper", "coefficients")
_BEARING_KEYS = ("diameter", "length", "pad_clearance", "bearing_clearance", "preload",
                 "viscosity", "density", "n_elements", "axial_exponent", "turbulence",
                 "cavitation", "pivot_force", "pivot_location", "pad_weight",
                 "housing_acceleration", "pads")
_PAD_KEYS = ("pivot_angles_deg", "pivot_angles", "arc_deg", "arc", "offset", "mass", "inertia",
             "geometry", "pivot_stiffness", "pivot_damping", "rot_stiffness", "rot_damping")
_GEOMETRY_KEYS = ("thickness", "density")
_DAMPER_KEYS = ("diameter", "length", "clearance", "viscosity", "housing_mass", "n_elements",
                "axial_exponent", "cavitation", "centering_stiffness", "centering_damping")
_JOURNAL_KEYS = ("diameter", "length", "clearance", "preload", "grooves_deg", "groove_width_deg",
                 "viscosity", "density", "n_elements", "axial_exponent", "turbulence",
                 "cavitation")
_COEFF_KEYS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


def _per_pad(sec: Section, key: str, n_pads: int, unit: str, rng: Range,
             default: Any = REQUIRED) -> list[float]:
    """Read a number, or a list with one number per pad."""
    v = sec.raw(key, default, f"a number {rng} or a list of one per pad, {unit}")
    path = sec.sub(key)
    if isinstance(v, list):
        if len(v) != n_pads:
            raise bad(sec.src, path, v, f"must have one entry per pad ({n_pads}, as "
                                        "pivot_angles) or be a single number")
        return [check_number(sec.src, f"{path}[{i}]", x, unit, rng) for i, x in enumerate(v)]
    return [check_number(sec.src, path, v, unit, rng)] * n_pads


def _pads(bsec: Section, radius: float, cp: float, length: float, preload: float,
          pivot_location: str, needs_geometry: str | None) -> tuple[Pad, ...]:
    sec = bsec.section("pads", _PAD_KEYS)
    src = sec.src
    key = sec.either("pivot_angles_deg", "pivot_angles", True, "pivot angles from +x towards +y")
    deg = key.endswith("_deg")
    rng, unit = (DEG_ANGLE, "deg") if deg else (RAD_ANGLE, "rad")
    items = sec.items(key, min_len=1, what="pivot angles")
    angles = [check_number(src, p, v, unit, rng) for p, v in items]
    for i in range(1, len(angles)):
        if angles[i] <= angles[i - 1]:
            raise bad(src, items[i][0], items[i][1],
                      f"must be > {key}[{i - 1}] = {fmt(angles[i - 1])} ({unit}): pads are "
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
        raise fail(src, sec.sub(missing), "missing required field (mass (kg, > 0) and inertia "
                                          "(kg·m² about the pivot, > 0) are given together)")
    if not given and not sec.has("geometry"):
        raise fail(src, sec.sub("mass"), "missing required field (give mass (kg, > 0) and "
                                         "inertia (kg·m², > 0), or geometry {thickness, density} "
                                         "to derive them)")
    if needs_geometry and not sec.has("geometry"):
        raise fail(src, sec.sub("geometry"), f"missing required field: {needs_geometry} needs "
                                             "the pad geometry {thickness, density} (the pad's "
                                             "centre of mass and pivot); give it, or set "
                                             f"{needs_geometry} off")
    mass = sec.number("mass", "kg", POSITIVE) if given else None
    inertia = sec.number("inertia", f"kg·m² about the pivot ({pivot_location})",
                         POSITIVE) if given else None
    props = [(mass, inertia)] * n
    thickness = 0.0
    if sec.has("geometry"):
        geo = sec.section("geometry", _GEOMETRY_KEYS)
        thickness = geo.number("thickness", "m", POSITIVE)
        density = geo.number("density", "kg/m³", POSITIVE, STEEL_DENSITY)
        derived = [pad_mass_properties(radius, cp, length, arcs[k], offsets[k], thickness,
                                       density, pivot_location) for k in range(n)]
        if given:
            _check_pad_mass(sec, derived, mass, inertia, thickness, density, pivot_location)
        else:
            props = derived
    piv_k = sec.number("pivot_stiffness", "N/m", POSITIVE)
    piv_c = sec.number("pivot_damping", "N·s/m", NON_NEGATIVE, 0.0)
    rot_k = sec.number("rot_stiffness", "N·m/rad", NON_NEGATIVE, 0.0)
    rot_c = sec.number("rot_damping", "N·m·s/rad", NON_NEGATIVE, 0.0)
    return tuple(Pad(angles[k], arcs[k], offsets[k], preload, props[k][0], props[k][1], piv_k,
                     piv_c, rot_k, rot_c, thickness) for k in range(n))


def _check_pad_mass(sec: Section, derived: list[tuple[float, float]], mass: float,
                    inertia: float, thickness: float, density: float,
                    pivot_location: str) -> None:
    for k, (m_geo, i_geo) in enumerate(derived):
        for key, given, geo, unit in (("mass", mass, m_geo, "kg"),
                                      ("inertia", inertia, i_geo, "kg·m²")):
            if abs(given - geo) > PAD_MASS_TOLERANCE * geo:
                raise bad(sec.src, sec.sub(key), given,
                          f"must agree within {PAD_MASS_TOLERANCE:.1%} with the value "
                          f"{geo:.6g} {unit} that pad_mass_properties gives for pad {k + 1} "
                          f"of geometry thickness = {fmt(thickness)} m, density = "
                          f"{fmt(density)} kg/m³, about its pivot on the {pivot_location}")


def _check_overlap(sec: Section, angles: list[float], arcs: list[float],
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
                raise fail(sec.src, sec.path,
                           f"pads {i + 1} and {j + 1} overlap (pad {i + 1} spans {span(i)}, "
                           f"pad {j + 1} spans {span(j)}): pad arcs must not intersect, so "
                           "pivot spacing, arc and offset must leave the sum of arcs <= 360°")


def check_reynolds(src: str, path: str, brg: TiltingPadBearing, speed: float,
                   what: str) -> None:
    """With turbulence on, ``ρ R Ω h / μ`` at ``h = 2 Cp`` must stay below ``RE_MAX``.

    ``speed`` (rad/s) is described by ``what`` in the message, which names ``src`` and ``path``.
    """
    if not brg.turbulence:
        return
    re_max = brg.density * brg.radius * speed * 2.0 * brg.pad_clearance / brg.viscosity
    if re_max >= RE_MAX:
        raise fail(src, path,
                   f"film Reynolds number ρ R Ω h / μ at h = 2·Cp and {what} Ω = {fmt(speed)} "
                   f"rad/s is {re_max:.4g}: must be < {RE_MAX:g} (turbulence.RE_MAX, the range "
                   "of the Ng–Pan–Elrod fit); lower the speed, density or clearance, raise "
                   "the viscosity, or set turbulence: false")


def _tilting_pad(sec: Section, node: int, speed: float) -> TiltingPadBearing:
    b = sec.section("bearing", _BEARING_KEYS)
    diameter = b.number("diameter", "m", POSITIVE)
    length = b.number("length", "m", POSITIVE)
    cp = b.number("pad_clearance", "Cp, m", POSITIVE)
    which = b.either("bearing_clearance", "preload", False,
                     "preload m = 1 − Cb/Cp; default preload 0")
    if which == "bearing_clearance":
        cb = b.number("bearing_clearance", f"Cb, m; pad_clearance = {fmt(cp)}",
                      Range(0.0, cp, lo_open=True))
        preload = 1.0 - cb / cp
    else:
        preload = b.number("preload", "m = 1 − Cb/Cp", Range(0.0, 1.0, hi_open=True), 0.0)
    radius = 0.5 * diameter
    pivot_location = b.choice("pivot_location", PIVOT_LOCATIONS, "face")
    pad_weight = b.flag("pad_weight", True)
    housing_acceleration = b.flag("housing_acceleration", True)
    needs = [k for k, on in (("pad_weight", pad_weight),
                             ("housing_acceleration", housing_acceleration and
                              sec.has("damper")),
                             ("pivot_location: back", pivot_location == "back")) if on]
    brg = TiltingPadBearing(
        node=node, diameter=diameter, length=length, pad_clearance=cp,
        viscosity=b.number("viscosity", "Pa·s", POSITIVE),
        density=b.number("density", "kg/m³", POSITIVE),
        pads=_pads(b, radius, cp, length, preload, pivot_location,
                   needs[0] if needs else None),
        n_elements=b.integer("n_elements", MIN_PAD_ELEMENTS, "finite elements per pad", 30),
        axial_exponent=b.number("axial_exponent", "n of eq (4)", POSITIVE, 2.25),
        turbulence=b.flag("turbulence", True),
        cavitation=b.choice("cavitation", tuple(CAVITATION_MODELS), "reynolds"),
        pivot_force=b.choice("pivot_force", PIVOT_FORCE_MODELS, "printed"),
        pivot_location=pivot_location, pad_weight=pad_weight,
        housing_acceleration=housing_acceleration and sec.has("damper"))
    check_reynolds(b.src, b.path, brg, speed, "the operating speed")
    return brg


def _damper(sec: Section, node: int, bearing: TiltingPadBearing) -> SqueezeFilmDamper:
    d = sec.section("damper", _DAMPER_KEYS)
    return SqueezeFilmDamper(
        node=node,
        diameter=d.number("diameter", f"m; the bearing diameter is {fmt(bearing.diameter)}",
                          Range(bearing.diameter, lo_open=True)),
        length=d.number("length", "m", POSITIVE),
        clearance=d.number("clearance", "Cd, m", POSITIVE),
        viscosity=d.number("viscosity", "Pa·s", POSITIVE),
        housing_mass=d.number("housing_mass", "kg", POSITIVE),
        n_elements=d.integer("n_elements", MIN_DAMPER_ELEMENTS, "finite elements around the "
                                                                 "360° film", 120),
        axial_exponent=d.number("axial_exponent", "n of eq (4)", POSITIVE, 2.0),
        cavitation=d.choice("cavitation", tuple(CAVITATION_MODELS), "reynolds"),
        centering_stiffness=d.number("centering_stiffness", "N/m", NON_NEGATIVE, 0.0),
        centering_damping=d.number("centering_damping", "N·s/m", NON_NEGATIVE, 0.0))


def _grooves(b: Section, kind: str) -> tuple[tuple[float, ...], float]:
    """Read the axial supply grooves: centre angles (rad, increasing) and their width (rad)."""
    src = b.src
    if kind == "two_lobe":
        items = b.items("grooves_deg", [0.0, 180.0], what="groove angles, deg")
        if len(items) != 2:
            raise bad(src, b.sub("grooves_deg"), [v for _, v in items],
                      "a two-lobe bearing has exactly two grooves, one between its lobes at "
                      "each end (default [0, 180]: the horizontal split)")
    else:
        items = b.items("grooves_deg", [], what="groove angles, deg")
    angles = [check_number(src, p, v, "deg", DEG_ANGLE) for p, v in items]
    for i in range(1, len(angles)):
        if angles[i] <= angles[i - 1]:
            raise bad(src, items[i][0], items[i][1],
                      f"must be > grooves_deg[{i - 1}] = {fmt(angles[i - 1])} (deg): the list "
                      f"is strictly increasing, each {DEG_ANGLE}")
    if not angles:
        if b.has("groove_width_deg"):
            raise fail(src, b.sub("groove_width_deg"), "only allowed with grooves_deg (a "
                                                       "bearing without grooves has none)")
        return (), 0.0
    gaps = [(angles[(i + 1) % len(angles)] - a) % 360.0 or 360.0 for i, a in enumerate(angles)]
    width = b.number("groove_width_deg", f"deg, below the smallest spacing of the grooves "
                                         f"{fmt(min(gaps))} deg",
                     Range(0.0, min(gaps), True, True), min(20.0, 0.5 * min(gaps)))
    return tuple(math.radians(a) for a in angles), math.radians(width)


def _journal(sec: Section, node: int, speed: float, kind: str) -> JournalBearing:
    b = sec.section("bearing", _JOURNAL_KEYS)
    if kind == "two_lobe":
        preload = b.number("preload", "m = 1 − Cb/Cp of each lobe", Range(0.0, 1.0, False, True))
    elif b.has("preload"):
        raise fail(b.src, b.sub("preload"), "only allowed on a two_lobe bearing (a plain "
                                            "bearing's bore is cylindrical)")
    else:
        preload = 0.0
    grooves, width = _grooves(b, kind)
    brg = JournalBearing(
        node=node, kind=kind,
        diameter=b.number("diameter", "m", POSITIVE),
        length=b.number("length", "m", POSITIVE),
        clearance=b.number("clearance", "radial clearance of the bore (a two-lobe bearing: "
                                        "of each lobe, Cp), m", POSITIVE),
        viscosity=b.number("viscosity", "Pa·s", POSITIVE),
        density=b.number("density", "kg/m³", POSITIVE),
        grooves=grooves, groove_width=width, preload=preload,
        n_elements=b.integer("n_elements", MIN_LOBE_ELEMENTS, "finite elements per lobe (the "
                                                              "whole ring without grooves)", 60),
        axial_exponent=b.number("axial_exponent", "n of eq (4)", POSITIVE, 2.0),
        turbulence=b.flag("turbulence", False),
        cavitation=b.choice("cavitation", tuple(CAVITATION_MODELS), "reynolds"))
    check_reynolds(b.src, b.path, brg.film_bearing(), speed, "the operating speed")
    return brg


def _linear(sec: Section, node: int) -> LinearBearing:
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


def read_supports(top: Section, n_nodes: int, speed: float) -> tuple[Support, ...]:
    """Read the ``supports`` list of the model file ``top`` (``speed``: operating, rad/s)."""
    src = top.src
    supports, names, nodes = [], [], []
    for path, raw in top.items("supports", min_len=1, what="supports"):
        sec = Section(src, path, raw, _SUPPORT_KEYS)
        name = sec.token("name")
        node = sec.node("node", n_nodes)
        kind = sec.choice("type", SUPPORT_TYPES)
        names.append((sec.sub("name"), name))
        nodes.append((sec.sub("node"), node))
        if kind == "tilting_pad":
            if sec.has("coefficients"):
                raise fail(src, sec.sub("coefficients"), "only allowed on a support of type "
                                                         "linear (this support is tilting_pad)")
            brg = _tilting_pad(sec, node, speed)
            damper = _damper(sec, node, brg) if sec.has("damper") else None
            supports.append(Support(name, tilting_pad=brg, damper=damper))
        elif kind in JOURNAL_TYPES:
            for key, what in (("coefficients", "linear coefficients are only allowed on a "
                                               "support of type linear"),
                              ("damper", "a squeeze-film damper is only allowed on a support "
                                         "of type tilting_pad")):
                if sec.has(key):
                    raise fail(src, sec.sub(key), f"{what} (this support is {kind})")
            supports.append(Support(name, journal=_journal(sec, node, speed, kind)))
        else:
            for key, what in (("bearing", "a film bearing is only allowed on a support of "
                                          f"type {', '.join(SUPPORT_TYPES[:1] + JOURNAL_TYPES)}"),
                              ("damper", "a squeeze-film damper (it carries the housing of a "
                                         "tilting-pad bearing) is only allowed on a support of "
                                         "type tilting_pad")):
                if sec.has(key):
                    raise fail(src, sec.sub(key), f"{what} (this support is linear)")
            supports.append(Support(name, linear=_linear(sec, node)))
    unique(src, names, "support name")
    unique(src, nodes, "support node")
    return tuple(supports)
