"""How the readings of the model change the paper's cases: unbalance, cavitation, pad bodies.

The paper's CASE 1 (16× API at 3.0 s, tilting pads only) and CASE 2 (32× at 0.2 s, with and
without the dampers), each with its unbalance read as the total over disks #4 and #5 (half at
each, the shipped reading) and as the amount at each disk, run in the paper's form of the
bearing model (:func:`~.variants.paper_form`) and with each modelling item added in turn:
re-forming films, the pads' weight, the housing's acceleration, the shipped options, and a
pivot on the pad back.  Every run uses the fast method, to its case's end or a contact (a
closing film stops the run here, ``on_contact: stop``, as in the paper).
"""

from __future__ import annotations

from dataclasses import replace

from ..core.model import Model
from ..core.simulation import unbalance_scaled
from .report import Study, outcome
from .variants import (
    back_pivot,
    bearing_options,
    load_case,
    paper_form,
    stop_on_contact,
    unbalance_scale,
)

CASES = (("CASE 1", "case1_16x", 6.0), ("CASE 2 without dampers", "case2_32x_tpb", 0.8),
         ("CASE 2 with dampers", "case2_32x_sfd", 0.8))
"""``(label, shipped scenario, seconds run after the step)``."""


def forms(shipped: Model) -> list[tuple[str, Model]]:
    """List the bearing-model forms, from the paper's to the shipped options and a back pivot."""
    shipped = stop_on_contact(shipped)
    paper = paper_form(shipped)
    dampers = any(s.damper is not None for s in shipped.supports)
    weight = bearing_options(paper, pad_weight=True)
    out = [("paper's form: eq (23), no re-formation", paper),
           ("  + re-forming films (reynolds)", bearing_options(paper, cavitation="reynolds")),
           ("  + pad weight", weight)]
    if dampers:
        out.append(("  + pad weight + housing acceleration",
                    bearing_options(weight, housing_acceleration=True)))
    out += [("shipped options (weight, housing acc., reynolds)", shipped),
            ("shipped options, pivot on the pad back", back_pivot(shipped))]
    return out


def part_readings(study: Study) -> None:
    """Run every case × unbalance reading × bearing-model form and print one table per case."""
    study.emit("## The readings: unbalance total or per disk, and the bearing-model items\n")
    for label, name, post in CASES:
        shipped, sc = load_case(name)
        te = sc.events[0].time
        t_end = te + (min(post, 0.05) if study.quick else post)
        rows = []
        for reading, factor in (("total (half per disk)", 1.0), ("at each disk", 2.0)):
            scen = unbalance_scale(sc, factor)
            for form, model in forms(shipped):
                if factor != 1.0:
                    model = replace(model, unbalance=unbalance_scaled(model.unbalance, factor))
                r = study.run(model, scen, "rosw", t_end=t_end, label=f"{label}: {form}")
                rows.append([reading, form] + outcome(r, te))
        study.emit(f"### {label} (step at {te:g} s, to {t_end:g} s)\n")
        study.table(["unbalance", "bearing model", "outcome", "where", "max orbit % Cb",
                     "min film µm", "wall s"], rows)

