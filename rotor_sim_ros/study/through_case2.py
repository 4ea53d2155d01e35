"""CASE 2 figures (the paper's Figs. 17–24) from the variant that runs through.

The ``through2`` part: :data:`~rotor_sim_ros.study.cases.FIG_VARIANT` and
:data:`~rotor_sim_ros.study.cases.TILT_VARIANT` with and without the dampers, their settling
after the 32× step, the numbers of the paper's CASE 2 statements and the figures drawn from the
figure variant with the dampers.
"""

from __future__ import annotations

import numpy as np

from ..core.simulation import Chunk
from .analysis import node_scan, spectrum_summary, whole_revolutions
from .cases import FIG_VARIANT, TILT_VARIANT, case2_model, fig_variant, figure_window, tilt_variant
from .figures import fig_histories, fig_orbits, fig_rotor_orbits, fig_settling, fig_spectra
from .report import Study, report_settling
from .runs import UM, RunResult
from .variants import DISK5


def _through2_numbers(study: Study, r: RunResult, s0: float, t_end: float) -> Chunk:
    """Print the CASE 2 statement numbers of one run; returns its whole-revolution window."""
    study.emit(f"  {r.label}, {s0:g}–{t_end:g} s:")
    w = whole_revolutions(r.span(s0, t_end), r.speed_hz)
    for lab, grp, ch, scale, unit in (
            ("journal right_x", "journal", "right_x", 2 * UM, "µm pk-pk"),
            ("disk #5 x", "nodes", f"node{DISK5}_x", 2 * UM, "µm pk-pk"),
            ("housing right_x", "dampers", "right_housing_x", 2 * UM, "µm pk-pk"),
            ("bearing force right_fx", "bearing", "right_fx", 1.0, "N 0-pk"),
            ("bearing force right_fy", "bearing", "right_fy", 1.0, "N 0-pk"),
            ("SFD force right_fx", "dampers", "right_sfd_fx", 1.0, "N 0-pk"),
            ("SFD force right_fy", "dampers", "right_sfd_fy", 1.0, "N 0-pk"),
            ("right pad 4 force", "pads", "right_pad4_force", 1.0, "N 0-pk"),
            ("right pad 4 pivot", "pads", "right_pad4_pivot", UM, "µm 0-pk"),
            ("right pad 4 tilt", "pads", "right_pad4_tilt", 1e3, "mrad 0-pk")):
        study.emit(f"  {lab}: " + spectrum_summary(r.channel(w, grp, ch), w.dt, scale, unit,
                                                    r.speed_hz))
    study.emit("  shaft " + node_scan(r, w))
    for sup in ("left", "right"):
        hx = r.channel(w, "dampers", f"{sup}_housing_x")
        hy = r.channel(w, "dampers", f"{sup}_housing_y")
        hm = r.channel(w, "dampers", f"{sup}_sfd_h_min")
        cd = next(s for s in r.model.supports if s.name == sup).damper.clearance
        study.emit(f"  housing '{sup}' {s0:g}–{t_end:g} s: mean ({hx.mean() * UM:.0f}, "
                   f"{hy.mean() * UM:.0f}) µm, orbit radius about its mean up to "
                   f"{np.hypot(hx - hx.mean(), hy - hy.mean()).max() * UM:.0f} µm, lowest "
                   f"y {hy.min() * UM:.0f} µm, damper film ≥ {hm.min() * UM:.0f} µm of "
                   f"{cd * UM:.0f}")
    for k in range(1, 5):
        fp = r.channel(w, "pads", f"right_pad{k}_force")
        gm = r.channel(w, "pads", f"right_pad{k}_pivot")
        study.emit(f"  right pad {k}: F_p {fp.min():.0f}–{fp.max():.0f} N, unloaded "
                   f"{100 * np.mean(fp <= 0.0):.1f} % of the time; pivot "
                   f"{gm.min() * UM:.2f}–{gm.max() * UM:.2f} µm")
    study.emit()
    return w


def part_through2(study: Study) -> None:
    """CASE 2 figures (paper Figs. 17–24) from the variant that runs through."""
    model, sc, te = case2_model(True)
    m_t, s_t, _ = case2_model(False)
    t_end = te + (0.1 if study.quick else 0.8)
    s0 = te + (0.05 if study.quick else 0.3)
    study.emit(f"## CASE 2 figures: '{FIG_VARIANT}' with the dampers (rosw, to {t_end:g} s; "
               f"spectra {s0:g}–{t_end:g} s)\n")
    runs = {}
    for label, fn in ((FIG_VARIANT, fig_variant), (TILT_VARIANT, tilt_variant)):
        for lab, m, s in (("with SFD", fn(model), sc), ("TPB only", fn(m_t), s_t)):
            rr = study.run(m, s, "rosw", t_end=t_end, label=f"{label}, {lab}",
                           **figure_window(te, t_end))
            runs[(label, lab)] = rr
            study.emit(rr.describe())
    settle = {}
    for (label, lab), rr in runs.items():
        if rr.through:
            settle[(label, lab)] = report_settling(study, rr, te, "right", f"  {label}, {lab}")
    for rr in (runs[(TILT_VARIANT, "with SFD")],):
        if rr.through:
            _through2_numbers(study, rr, s0, t_end)
    r = runs[(FIG_VARIANT, "with SFD")]
    if not r.through:
        return
    w = _through2_numbers(study, r, s0, t_end)
    snap = [(rr, te + 0.3 - 2.0 / rr.speed_hz, te + 0.3, f"{v}, with SFD")
            for v in (FIG_VARIANT, TILT_VARIANT)
            if (rr := runs[(v, "with SFD")]).through]
    study.save(fig_rotor_orbits(snap, f"CASE 2: shaft orbits, 2 revolutions before "
                                      f"{te + 0.3:g} s (paper Fig. 17 'at 0.5 s')"),
               "case2_fig17_rotor_orbits.png", dpi=75)
    brg = r.model.supports[0].tilting_pad
    dmp = r.model.supports[0].damper
    full = r.span(te, t_end)
    study.save(fig_orbits([
        {"x": r.channel(full, "journal", f"{sup}_x"),
         "y": r.channel(full, "journal", f"{sup}_y"),
         "circle": brg.bearing_clearance,
         "circle_label": f"Cb = {brg.bearing_clearance * UM:.1f} µm",
         "title": f"journal in bearing '{sup}' (paper node {node}), {te:g}–{t_end:g} s"}
        for sup, node in (("left", 5), ("right", 27))],
        f"CASE 2 with SFD, {FIG_VARIANT}: bearing response (paper Fig. 18)"),
        "case2_fig18_journal_orbits.png")
    panels = [{"x": r.channel(full, "dampers", f"{sup}_housing_x"),
               "y": r.channel(full, "dampers", f"{sup}_housing_y"), "circle": dmp.clearance,
               "circle_label": f"Cd = {dmp.clearance * UM:.0f} µm",
               "title": f"housing in damper '{sup}', {te:g}–{t_end:g} s"}
              for sup in ("left", "right")]
    panels += [{"x": r.channel(w, "dampers", f"{sup}_housing_x"),
                "y": r.channel(w, "dampers", f"{sup}_housing_y"),
                "title": f"detail, '{sup}', {s0:g}–{t_end:g} s"} for sup in ("left", "right")]
    study.save(fig_orbits(panels, f"CASE 2 with SFD, {FIG_VARIANT}: housing orbits in the "
                          "dampers (paper Fig. 19)", width=14.0),
               "case2_fig19_housing_orbits.png")
    study.save(fig_spectra([
        {"x": [r.channel(w, "bearing", "right_fx"), r.channel(w, "bearing", "right_fy")],
         "dt": w.dt, "scale": 1e-3, "ylabel": "kN 0-pk", "label": ["F_x", "F_y"], "log": True,
         "title": "film force on the journal, right bearing (paper node 27) (paper Fig. 20)"},
        {"x": [r.channel(w, "dampers", "right_sfd_fx"),
               r.channel(w, "dampers", "right_sfd_fy")],
         "dt": w.dt, "scale": 1e-3, "ylabel": "kN 0-pk", "label": ["F_x", "F_y"], "log": True,
         "title": "squeeze-film force on the housing, right damper (paper Fig. 21)"}],
        f"CASE 2 with SFD, {FIG_VARIANT}: FFT of the nonlinear forces at paper node 27, "
        f"{s0:g}–{t_end:g} s, Hann window", r.speed_hz), "case2_fig20_21_force_fft.png")
    study.save(fig_spectra([
        {"x": r.channel(w, "pads", "right_pad4_force"), "dt": w.dt, "scale": 1e-3,
         "ylabel": "kN 0-pk", "label": "F_p", "log": True,
         "title": "pivot force of pad 4 (paper Fig. 22)"},
        {"x": r.channel(w, "pads", "right_pad4_pivot"), "dt": w.dt, "scale": UM,
         "ylabel": "µm 0-pk", "label": "γ", "log": True,
         "title": "pivot displacement of pad 4 (paper Fig. 23)"},
        {"x": r.channel(w, "pads", "right_pad4_tilt"), "dt": w.dt, "scale": 1e3,
         "ylabel": "mrad 0-pk", "label": "δ", "log": True,
         "title": "tilt of pad 4 (paper Fig. 24)"}],
        f"CASE 2 with SFD, {FIG_VARIANT}: FFT of bearing pad #4 at paper node 27, "
        f"{s0:g}–{t_end:g} s, Hann window", r.speed_hz), "case2_fig22_24_pad4_fft.png")
    z0 = t_end - 4.0 / r.speed_hz
    zw = r.span(z0, t_end)
    study.save(fig_histories([
        {"t": zw.times, "y": [r.channel(zw, "pads", f"right_pad{k}_force") * 1e-3
                              for k in range(1, 5)],
         "ylabel": "F_p, kN", "label": [f"pad {k}" for k in range(1, 5)],
         "title": "pivot force (compression +), right bearing"},
        {"t": zw.times, "y": [r.channel(zw, "pads", f"right_pad{k}_pivot") * UM
                              for k in range(1, 5)],
         "ylabel": "γ, µm", "label": [f"pad {k}" for k in range(1, 5)],
         "title": "pivot displacement"},
        {"t": zw.times, "y": [r.channel(zw, "pads", f"right_pad{k}_tilt") * 1e3
                              for k in range(1, 5)],
         "ylabel": "δ, mrad", "label": [f"pad {k}" for k in range(1, 5)],
         "title": "tilt"},
        {"t": zw.times, "y": [r.channel(zw, "bearing", "right_fx") * 1e-3,
                              r.channel(zw, "bearing", "right_fy") * 1e-3,
                              r.channel(zw, "dampers", "right_sfd_fx") * 1e-3,
                              r.channel(zw, "dampers", "right_sfd_fy") * 1e-3],
         "ylabel": "kN", "label": ["bearing F_x", "bearing F_y", "SFD F_x", "SFD F_y"],
         "title": "film forces on the journal and on the housing"}],
        f"CASE 2 with SFD, {FIG_VARIANT}: right bearing (paper node 27), last 4 revolutions"),
        "case2_pads_history.png")
    study.save(fig_settling(settle, te), "case2_settling.png")
