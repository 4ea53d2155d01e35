"""CASE 1 figures (the paper's Figs. 11–16) from the runs that go through.

The ``through1`` part: the paper-exact CASE 1 (:data:`~rotor_sim_ros.study.cases.PAPER_CASE1`,
the paper's form of the bearings), :data:`~rotor_sim_ros.study.cases.FIG_VARIANT` and
:data:`~rotor_sim_ros.study.cases.TILT_VARIANT` over the paper's 9 s, their spectra over the
last 2 s (the paper's 7–9 s) and settling; the figures are drawn from the paper-exact case and
:data:`~rotor_sim_ros.study.cases.FIG_VARIANT` where they run through.
"""

from __future__ import annotations

import numpy as np

from .analysis import node_scan, spectrum_summary, whole_revolutions
from .cases import (
    FIG_VARIANT,
    PAPER_CASE1,
    TILT_VARIANT,
    case1_model,
    fig_variant,
    figure_window,
    tilt_variant,
)
from .figures import fig_histories, fig_orbits, fig_rotor_orbits, fig_spectra
from .report import Study, report_settling
from .runs import UM
from .variants import DISK5


def part_through1(study: Study) -> None:
    """CASE 1 figures (paper Figs. 11–16) from the paper-exact case and the figure variant."""
    model, sc, te = case1_model(study.quick)
    post = 0.12 if study.quick else 6.0
    t_end = te + post
    a0, a1 = (t_end - 2.0, t_end) if not study.quick else (te + 0.04, t_end)
    study.emit(f"## CASE 1 runs that go through (rosw, to {t_end:g} s; spectra "
               f"{a0:g}–{a1:g} s, the paper's 7–9 s)\n")
    runs = {}
    for label, m in ((PAPER_CASE1, model), (FIG_VARIANT, fig_variant(model)),
                     (TILT_VARIANT, tilt_variant(model))):
        r = study.run(m, sc, "rosw", t_end=t_end, label=label, **figure_window(te, t_end))
        runs[label] = r
        study.emit(f"{r.describe()}")
        if not r.through:
            continue
        w = whole_revolutions(r.span(a0, a1), r.speed_hz)
        for sup in ("left", "right"):
            for comp in ("x", "y"):
                study.emit(f"  journal {sup}_{comp} (µm pk-pk): " + spectrum_summary(
                    r.channel(w, "journal", f"{sup}_{comp}"), w.dt, 2 * UM, "µm pk-pk",
                    r.speed_hz))
        study.emit("  shaft " + node_scan(r, w))
        study.emit("  disk #5 x (µm pk-pk): " + spectrum_summary(
            r.channel(w, "nodes", f"node{DISK5}_x"), w.dt, 2 * UM, "µm pk-pk", r.speed_hz))
        study.emit("  left pad 4 force (N 0-pk): " + spectrum_summary(
            r.channel(w, "pads", "left_pad4_force"), w.dt, 1.0, "N 0-pk", r.speed_hz))
        fp = r.channel(w, "pads", "left_pad4_force")
        study.emit(f"  left pad 4 force {fp.min():.0f}–{fp.max():.0f} N, unloaded (F_p = 0) "
                   f"{100 * np.mean(fp <= 0.0):.1f} % of the time")
        report_settling(study, r, te, "left", f"  {label}")
        study.emit()
    order = [v for v in (PAPER_CASE1, FIG_VARIANT) if runs[v].through]
    if not order:
        return
    name = "CASE 1 runs that go through, paper's form of the bearings, fast method"
    study.save(fig_rotor_orbits([(runs[v], t_end - 3.0 / runs[v].speed_hz, t_end, v)
                                 for v in order],
                                f"{name}: shaft orbits, last 3 revolutions before {t_end:g} s "
                                "(paper Fig. 11)"), "case1_fig11_rotor_orbits.png", dpi=75)
    ws = {v: whole_revolutions(runs[v].span(a0, a1), runs[v].speed_hz) for v in order}
    brg = runs[order[0]].model.supports[0].tilting_pad
    speed_hz = runs[order[0]].speed_hz
    panels = []
    for v in order:
        r, w = runs[v], ws[v]
        panels += [
            {"x": r.channel(w, "nodes", f"node{DISK5}_x"),
             "y": r.channel(w, "nodes", f"node{DISK5}_y"),
             "title": f"{v}: disk #5 (paper node {DISK5 + 1}), {a0:g}–{a1:g} s (Fig. 12)"},
            {"x": r.channel(w, "journal", "left_x"), "y": r.channel(w, "journal", "left_y"),
             "circle": brg.bearing_clearance,
             "circle_label": f"Cb = {brg.bearing_clearance * UM:.1f} µm",
             "title": f"{v}: journal in the left bearing (paper node 5) (Fig. 13)"}]
    study.save(fig_orbits(panels, name, width=11.0, cols=2), "case1_fig12_13_orbits.png")
    study.save(fig_spectra([
        {"x": [runs[v].channel(ws[v], "journal", "left_x"),
               runs[v].channel(ws[v], "journal", "left_y")],
         "dt": ws[v].dt, "scale": 2 * UM, "ylabel": "µm pk-pk (log)", "label": ["x", "y"],
         "log": True, "title": f"{v}: journal centre in the left bearing (relative to the "
                               "housing)"} for v in order],
        f"{name}: FFT of the shaft centre in the left bearing, {a0:g}–{a1:g} s, Hann window "
        "(paper Fig. 14)", speed_hz), "case1_fig14_journal_fft.png")
    rows = []
    for v in order:
        r = runs[v]
        full = r.span(te - 0.05, t_end)
        zw = r.span(t_end - 0.05, t_end)
        rows += [
            {"t": full.times, "y": r.channel(full, "pads", "left_pad4_force") * 1e-3,
             "ylabel": "F_p, kN", "label": "left pad 4",
             "title": f"{v}: pivot force of pad 4 (315°), left bearing, step at {te:g} s"},
            {"t": zw.times, "y": [r.channel(zw, "pads", f"left_pad{k}_force") * 1e-3
                                  for k in range(1, 5)],
             "ylabel": "F_p, kN", "label": [f"pad {k}" for k in range(1, 5)],
             "title": f"{v}: all pads of the left bearing, last 0.05 s"}]
    study.save(fig_histories(rows, f"{name}: bearing pad #4 time history (paper Fig. 15)"),
               "case1_fig15_pad4_history.png")
    study.save(fig_spectra([
        {"x": runs[v].channel(ws[v], "pads", "left_pad4_force"), "dt": ws[v].dt,
         "scale": 1e-3,
         "ylabel": "kN 0-pk (log)", "label": "left pad 4 F_p", "log": True,
         "title": f"{v}: pivot force of pad 4, left bearing"} for v in order],
        f"{name}: FFT of bearing pad #4 force, {a0:g}–{a1:g} s, Hann window (paper Fig. 16)",
        speed_hz), "case1_fig16_pad4_force_fft.png")

