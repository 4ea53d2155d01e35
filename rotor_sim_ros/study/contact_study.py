"""The parts that decide whether a pad touches: the paper's cases, time steps and variants.

``case1``/``case2`` run the paper-exact cases with the fast method, ``steps1``/``steps2`` the
contact time against the RK4 step, ``variants1``/``variants2`` the variants of pads, bearing
options and unbalance, ``checks1``/``checks2`` RK4 against the fast method for the deciding
variants.  Each part prints its section of the report and writes its figures.
"""

from __future__ import annotations

from ..core.scenario import Scenario
from .cases import (
    FIG_VARIANT,
    PAPER_CASE1,
    TILT_VARIANT,
    case1_model,
    case1_variants,
    case2_model,
    case2_variants,
    fig_variant,
    figure_window,
    tilt_variant,
)
from .contact import contact_location, describe_closing
from .contact_figure import fig_contact
from .figures import fig_step_convergence
from .report import Study, outcome
from .runs import UM
from .variants import event_time, load_shipped, paper_form


def _variant_end(sc: Scenario, post: float) -> float:
    """End time of a variant run: ``post`` seconds after its step (or after 0)."""
    return (sc.events[0].time if sc.events else 0.0) + post


def part_case1(study: Study) -> None:
    """CASE 1 as in the paper, fast method over the paper's 9 s (or until contact).

    The run records the figure window (:func:`~.cases.figure_window`): the ``through1`` part
    reuses it for the CASE 1 figures.
    """
    model, sc, te = case1_model(study.quick)
    t_end = te + (0.12 if study.quick else 6.0)
    study.emit(f"## CASE 1 as in the paper (rosw, step at {te:g} s, to {t_end:g} s)\n")
    r = study.run(model, sc, "rosw", t_end=t_end, label="CASE 1 rosw",
                  **figure_window(te, t_end))
    study.table(["run", "outcome", "where", "max orbit % Cb", "min film µm", "wall s"],
                [[r.label] + outcome(r, te)])
    c = contact_location(r)
    if c:
        study.emit(f"last sample before the contact, t = {c['t']:.5f} s: pad {c['pad']} tilt "
                   f"{c['tilt'] * 1e3:.2f} mrad, pivot {c['pivot'] * UM:.2f} µm, film "
                   f"{c['h_lead'] * UM:.1f} µm at the leading edge and "
                   f"{c['h_trail'] * UM:.1f} µm at the trailing edge")
        study.emit(describe_closing(r) + "\n")
        study.save(fig_contact(r, te, f"CASE 1 as in the paper (fast method): pads of bearing "
                               f"'{c['support']}' from the 16× step to the contact"),
                   "case1_contact.png")


def part_steps(study: Study, case: str) -> None:
    """Contact time of a paper-exact case vs the RK4 step (and the fast method)."""
    if case == "case1":
        model, sc, te = case1_model(study.quick)
        dts = [8e-6, 4e-6] if study.quick else [8e-6, 4e-6, 2e-6, 1e-6]
        cases = [("CASE 1", model, sc)]
    else:
        dts = [8e-6, 4e-6] if study.quick else [8e-6, 4e-6, 2e-6, 1e-6, 5e-7]
        m_t, s_t, te = case2_model(False)
        m_s, s_s, _ = case2_model(True)
        cases = [("CASE 2 TPB only", m_t, s_t), ("CASE 2 TPB + SFD", m_s, s_s)]
    study.emit(f"## {case.upper()}: contact vs time step (RK4 from t = 0, full 144/140-DOF "
               f"model; rosw for comparison)\n")
    rows = []
    for name, model, sc in cases:
        runs = [study.run(model, sc, "rosw", t_end=te + 0.1, label=f"{name} rosw")]
        for dt in dts:
            if "TPB only" in name and dt < 1e-6:
                continue
            runs.append(study.run(model, sc, "rk4", dt, t_end=te + 0.1, tail=0.02,
                                  label=f"{name} rk4 {dt * 1e6:g} µs", progress=True))
        for r in runs:
            rows.append([name, f"{r.method} {r.dt * 1e6:.3g} µs"] + outcome(r, te))
            study.emit(f"  {r.describe()}")
            if r.failure is not None:
                study.emit(f"    {describe_closing(r)}")
        tag = {"CASE 1": "case1", "CASE 2 TPB only": "case2_tpb",
               "CASE 2 TPB + SFD": "case2_sfd"}[name]
        study.save(fig_step_convergence(runs, te, f"{name}: smallest pad film after the "
                                        "step, RK4 steps and the fast method"),
                   f"{tag}_steps.png")
    study.table(["case", "method", "outcome", "where", "max orbit % Cb", "min film µm",
                 "wall s"], rows)


def part_variants(study: Study, case: str) -> None:
    """Run the variants that decide the contact, with the fast method."""
    if case == "case1":
        model, sc, te = case1_model(study.quick)
        variants = case1_variants(model, sc)
        post = 0.06 if study.quick else 6.0
        if study.quick:
            variants = variants[:3]
    else:
        model, sc, te = case2_model(True)
        variants = case2_variants(model, sc)
        post = 0.06 if study.quick else 0.8
        if study.quick:
            variants = variants[:3]
        m_t, s_t, _ = case2_model(False)
        variants += [("TPB only, as in the paper", m_t, s_t),
                     (f"TPB only, {FIG_VARIANT}", fig_variant(m_t), s_t),
                     (f"TPB only, {TILT_VARIANT}", tilt_variant(m_t), s_t)]
    study.emit(f"## {case.upper()} variants (rosw, {post:g} s after the step)\n")
    rows = []
    for label, m, s in variants:
        t_ev = s.events[0].time if s.events else 0.0
        t_end = _variant_end(s, post)
        figure = figure_window(t_ev, t_end) if label.endswith(
            (FIG_VARIANT, TILT_VARIANT, PAPER_CASE1)) else {}
        r = study.run(m, s, "rosw", t_end=t_end, label=label, **figure)
        rows.append([label] + outcome(r, t_ev) + (
            [f"{r.stats['sfd_hmin'] * UM:.0f}"] if "sfd_hmin" in r.stats else ["—"]))
        study.emit(f"  {r.describe()}")
    study.emit()
    study.table(["variant", "outcome", "where", "max orbit % Cb", "min pad film µm", "wall s",
                 "min SFD film µm"], rows)


def part_checks(study: Study, case: str) -> None:
    """RK4 (2 µs) against the fast method for the deciding variants, short API pre-phase."""
    te = 0.3 if study.quick else 0.6
    post = 0.03 if study.quick else 0.3
    dt = 4e-6 if study.quick else (2e-6 if case == "case1" else 1e-6)
    if case == "case1":
        model, sc, _ = case1_model(study.quick)
        sc = event_time(sc, te)
        variants = case1_variants(model, sc)
        keep = (PAPER_CASE1, "with pad weight", "re-forming films (reynolds)",
                "Gümbel cavitation", "pads 50.8 mm thick", FIG_VARIANT)
    else:
        model, sc, _ = case2_model(True)
        m_t, s_t, _ = case2_model(False)
        te = sc.events[0].time
        variants = case2_variants(model, sc) + [
            (f"TPB only, {FIG_VARIANT}", fig_variant(m_t), s_t)]
        keep = (FIG_VARIANT, TILT_VARIANT, f"TPB only, {FIG_VARIANT}")
    variants = [v for v in variants if v[0] in keep][: 2 if study.quick else None]
    study.emit(f"## {case.upper()}: RK4 {dt * 1e6:g} µs vs rosw for the deciding variants "
               f"(step at {te:g} s, {post:g} s after it)\n")
    rows = []
    for label, m, s in variants:
        for method, step in (("rosw", None), ("rk4", dt)):
            r = study.run(m, s, method, step, t_end=te + post, label=label, progress=True)
            rows.append([label, f"{r.method} {r.dt * 1e6:.3g} µs"] + outcome(r, te))
    if case == "case1" and not study.quick:
        # the CASE 1 variant with the dampers: the reference from t = 0 (the housings sink
        # onto the damper bottom during the 3 s pre-phase)
        model, sc, te0 = case1_model(study.quick)
        m = paper_form(load_shipped("compressor8_tpb_sfd"))
        for method, step in (("rosw", None), ("rk4", dt)):
            r = study.run(m, sc, method, step, t_end=te0 + 0.1,
                          label="with the Table 2 dampers", progress=True)
            rows.append([f"with the Table 2 dampers (step at {te0:g} s)",
                         f"{r.method} {r.dt * 1e6:.3g} µs"] + outcome(r, te0))
            study.emit(f"  {r.describe()}; smallest damper film "
                       f"{r.stats.get('sfd_hmin', 0) * UM:.2f} µm, largest one-step move "
                       f"{100 * r.stats.get('jump_max', 0):.0f} % of a clearance")
    study.table(["variant", "method", "outcome", "where", "max orbit % Cb", "min film µm",
                 "wall s"], rows)


def part_case2(study: Study) -> None:
    """CASE 2 as in the paper, with and without dampers (fast method)."""
    rows = []
    for dampers in (False, True):
        model, sc, te = case2_model(dampers)
        name = "TPB + SFD" if dampers else "TPB only"
        r = study.run(model, sc, "rosw", t_end=te + (0.1 if study.quick else 0.8),
                      label=f"CASE 2 {name}")
        rows.append([f"CASE 2 {name}"] + outcome(r, te))
        c = contact_location(r)
        if c:
            study.emit(f"CASE 2 {name}: " + describe_closing(r))
            study.save(fig_contact(r, te, f"CASE 2 {name} as in the paper (fast method): pads "
                                   f"of bearing '{c['support']}' from the 32× step to the "
                                   "contact"), f"case2_{'sfd' if dampers else 'tpb'}_contact.png")
    study.emit("## CASE 2 as in the paper (rosw)\n")
    study.table(["run", "outcome", "where", "max orbit % Cb", "min film µm", "wall s"], rows)
    # r: the run with the dampers (the last of the loop)
    if r.tail is not None and r.tail.data["dampers"].size:
        y = {sup: r.channel(r.tail, "dampers", f"{sup}_housing_y")[0]
             for sup in ("left", "right")}
        h = r.channel(r.tail, "dampers", "left_sfd_h_min")[0]
        cd = r.model.supports[0].damper.clearance
        study.emit(f"housings at the step: y = {y['left'] * UM:.0f} µm (left), "
                   f"{y['right'] * UM:.0f} µm (right); damper film {h * UM:.1f} µm of "
                   f"{cd * UM:.0f} µm\n")

