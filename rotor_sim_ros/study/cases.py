"""The study's cases: the paper's CASE 1 and CASE 2 and the variants run against them.

CASE 1 is the 16× API unbalance step at 3.0 s on the tilting-pad bearings only; CASE 2 the 32×
step at 0.2 s with and without the Table 2 squeeze-film dampers.  Both are loaded in the paper's
form of the bearing model (:func:`~.variants.paper_form`: no pad weight, no housing
acceleration, films without re-formation) with the shipped reading of the unbalance (the
paper's magnitudes are totals over disks #4 and #5, half at each); every variant is relative to
that form.  The paper-exact CASE 1 and :data:`FIG_VARIANT` feed the CASE 1 figures,
:data:`FIG_VARIANT` with the dampers the CASE 2 figures (the paper-exact CASE 2 touches).
"""

from __future__ import annotations

import math

from ..core.model import Model
from ..core.scenario import Scenario
from .variants import (
    DISK5,
    bearing_options,
    event_time,
    load_case,
    load_shipped,
    pad_support,
    pad_thickness,
    paper_form,
    per_disk_reading,
    preload,
    unbalance_phase,
    unbalance_scale,
)

PAPER_CASE1 = "as in the paper (25.4 mm pads)"
"""Label of the paper-exact CASE 1: it runs through the paper's 9 s and feeds the CASE 1
figures with :data:`FIG_VARIANT`."""

FIG_VARIANT = "preload 0.25 (same Cb)"
"""The variant that feeds the CASE 2 figures (with the dampers) and the second column of the
CASE 1 figures: it runs through CASE 1 and CASE 2 with and without the dampers, where the
paper-exact CASE 2 touches."""
TILT_VARIANT = "pad tilt stiffness ×10"
"""The other variant whose CASE 1 and CASE 2 runs are analysed (numbers only)."""


STEP12 = "step 12× API total (6× per disk, 1.23e-2 kg·m)"
"""The CASE 1 variant with three quarters of the paper's step."""


def fig_variant(model: Model) -> Model:
    """Apply the figure variant (:data:`FIG_VARIANT`): preload 0.25 at the same ``Cb``."""
    return preload(model, 0.25)


def tilt_variant(model: Model) -> Model:
    """Apply :data:`TILT_VARIANT`: pad tilt stiffness 2260 N·m/rad (10 × Table 1)."""
    return pad_support(model, rot_stiffness=2260.0)


def figure_window(t_event: float, t_end: float) -> dict:
    """Window of the runs that feed the figures: from 0.05 s before the step, at 6400 Hz.

    :func:`~rotor_sim_ros.study.contact_study.part_case1` records it for the paper-exact
    CASE 1 and :func:`~rotor_sim_ros.study.contact_study.part_variants` for
    :data:`FIG_VARIANT` and :data:`TILT_VARIANT`, so the figure parts reuse those runs.
    """
    return {"window": (t_event - 0.05, t_end), "fs": 6400.0}


def case1_model(quick: bool) -> tuple[Model, Scenario, float]:
    """CASE 1 in the paper's form (``quick``: the step at 0.3 s), scenario and step time."""
    model, sc = load_case("case1_16x")
    if quick:
        sc = event_time(sc, 0.3)
    return paper_form(model), sc, sc.events[0].time


def case2_model(dampers: bool) -> tuple[Model, Scenario, float]:
    """CASE 2 in the paper's form with or without the dampers, scenario and step time."""
    model, sc = load_case("case2_32x_sfd" if dampers else "case2_32x_tpb")
    return paper_form(model), sc, sc.events[0].time


def case1_variants(model: Model, sc: Scenario) -> list[tuple[str, Model, Scenario]]:
    """List the CASE 1 variants of the contact study: ``(label, model, scenario)``.

    Parameters
    ----------
    model, sc : Model, Scenario
        The paper-exact CASE 1 (:func:`case1_model`, the paper's form of the bearings).

    Returns
    -------
    list of tuple
        Label, model and scenario of each variant (the first is the paper-exact case).

    """
    return [
        (PAPER_CASE1, model, sc),
        ("pads 12.7 mm thick", pad_thickness(model, 0.0127), sc),
        ("pads 50.8 mm thick", pad_thickness(model, 0.0508), sc),
        ("Gümbel cavitation", bearing_options(model, cavitation="gumbel"), sc),
        ("re-forming films (reynolds)", bearing_options(model, cavitation="reynolds"), sc),
        ("with pad weight", bearing_options(model, pad_weight=True), sc),
        ("disks #4, #5 180° apart", model, unbalance_phase(sc, DISK5, math.pi)),
        ("16× API at each disk (the per-disk reading)", *per_disk_reading(model, sc)),
        (STEP12, model, unbalance_scale(sc, 0.75)),
        ("projected pivot force", bearing_options(model, pivot_force="projected"), sc),
        ("laminar (no turbulence)", bearing_options(model, turbulence=False), sc),
        ("preload 0.1 (same Cb)", preload(model, 0.1), sc),
        (FIG_VARIANT, fig_variant(model), sc),
        ("pad tilt damping ×100", pad_support(model, rot_damping=22.6), sc),
        ("pad tilt stiffness ×3", pad_support(model, rot_stiffness=678.0), sc),
        ("pad tilt stiffness ×5", pad_support(model, rot_stiffness=1130.0), sc),
        (TILT_VARIANT, tilt_variant(model), sc),
        ("with the Table 2 dampers", paper_form(load_shipped("compressor8_tpb_sfd")), sc),
    ]


def case2_variants(model: Model, sc: Scenario) -> list[tuple[str, Model, Scenario]]:
    """List the CASE 2 variants as :func:`case1_variants` does, from CASE 2 with dampers.

    The bearing-option variants are relative to the paper's form (:func:`case2_model`).
    """
    return [
        ("as in the paper (step at 0.2 s)", model, sc),
        ("32× from t = 0 (housings centred)", model, event_time(sc, 0.0)),
        ("step at 1.0 s (housings settled)", model, event_time(sc, 1.0)),
        ("pads 12.7 mm thick", pad_thickness(model, 0.0127), sc),
        ("pads 50.8 mm thick", pad_thickness(model, 0.0508), sc),
        ("Gümbel cavitation", bearing_options(model, cavitation="gumbel"), sc),
        ("re-forming films (reynolds)", bearing_options(model, cavitation="reynolds"), sc),
        ("with pad weight", bearing_options(model, pad_weight=True), sc),
        ("with housing acceleration", bearing_options(model, housing_acceleration=True), sc),
        ("with pad weight and housing acceleration",
         bearing_options(model, pad_weight=True, housing_acceleration=True), sc),
        ("disks #4, #5 180° apart", model, unbalance_phase(sc, DISK5, math.pi)),
        ("32× API at each disk (the per-disk reading)", *per_disk_reading(model, sc)),
        ("projected pivot force", bearing_options(model, pivot_force="projected"), sc),
        (FIG_VARIANT, fig_variant(model), sc),
        ("pad tilt stiffness ×5", pad_support(model, rot_stiffness=1130.0), sc),
        (TILT_VARIANT, tilt_variant(model), sc),
    ]

