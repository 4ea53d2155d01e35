"""Smoke tests of the building blocks of the paper study (variants, runs, analysis, report)."""

import math
import subprocess
import sys

import numpy as np
import pytest

from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.scenario import Event, Scenario
from rotor_sim_ros.core.simulation import unbalance_scaled
from rotor_sim_ros.core.tilting_pad import pad_mass_properties
from rotor_sim_ros.paths import resolve_model
from rotor_sim_ros.study import analysis, cases, contact, readings, report, runs, variants

SPEED_HZ = 837.76 / (2 * math.pi)      # the compressor's 8000 rpm


@pytest.fixture(scope="module")
def case1():
    return variants.load_case("case1_16x")


def test_pad_thickness_changes_mass_and_inertia_only(case1):
    model, _ = case1
    thick = variants.pad_thickness(model, 0.0508)
    b0, b1 = model.supports[0].tilting_pad, thick.supports[0].tilting_pad
    m, i = pad_mass_properties(b0.radius, b0.pad_clearance, b0.length, b0.pads[0].arc,
                               b0.pads[0].offset, 0.0508)
    for p0, p1 in zip(b0.pads, b1.pads, strict=True):
        assert p1.mass == pytest.approx(m) and p1.inertia == pytest.approx(i)
        assert p1.mass > 2.0 * p0.mass and p1.inertia > 4.0 * p0.inertia
        assert (p1.pivot_angle, p1.rot_stiffness) == (p0.pivot_angle, p0.rot_stiffness)
    # the shipped 25.4 mm pads are reproduced
    same = variants.pad_thickness(model, 0.0254).supports[1].tilting_pad.pads[2]
    assert same.mass == pytest.approx(b0.pads[2].mass, rel=1e-4)
    assert same.inertia == pytest.approx(b0.pads[2].inertia, rel=1e-4)


def test_preload_keeps_the_bearing_clearance(case1):
    model, _ = case1
    pre = variants.preload(model, 0.25)
    for s0, s1 in zip(model.supports, pre.supports, strict=True):
        b0, b1 = s0.tilting_pad, s1.tilting_pad
        assert b1.bearing_clearance == pytest.approx(b0.bearing_clearance)
        assert b1.pad_clearance == pytest.approx(b0.bearing_clearance / 0.75)
        assert all(p.preload == 0.25 for p in b1.pads)


def test_bearing_and_pad_support_options(case1):
    model, _ = case1
    m = variants.bearing_options(model, cavitation="gumbel", turbulence=False)
    assert all(s.tilting_pad.cavitation == "gumbel" and not s.tilting_pad.turbulence
               for s in m.supports)
    m = variants.pad_support(model, rot_stiffness=2260.0)
    pads = [p for s in m.supports for p in s.tilting_pad.pads]
    assert all(p.rot_stiffness == 2260.0 and p.rot_damping == 0.226 for p in pads)
    assert model.supports[0].tilting_pad.pads[0].rot_stiffness == 226.0   # not mutated
    assert variants.record_all_nodes(model).record_nodes == tuple(range(31))


def test_paper_form_and_back_pivot(case1):
    model, _ = case1
    paper = variants.paper_form(model)
    for s in paper.supports:
        b = s.tilting_pad
        assert (b.pad_weight, b.housing_acceleration, b.cavitation, b.contact) == (
            False, False, "reynolds_no_reformation", None)
    back = variants.back_pivot(model).supports[0].tilting_pad
    face = model.supports[0].tilting_pad
    assert back.pivot_location == "back" and face.pivot_location == "face"
    assert back.tilt_arm(back.pads[0]) == pytest.approx(face.radius + 0.0254)
    assert back.pads[0].inertia > 1.2 * face.pads[0].inertia
    sfd, _ = variants.load_case("case2_32x_sfd")
    labels = [label for label, _ in readings.forms(sfd)]
    assert len(labels) == 6 and len(readings.forms(model)) == 5


def test_scenario_variants(case1):
    _, sc = case1
    turned = variants.unbalance_phase(sc, variants.DISK5, math.pi)
    ev = {u.node: u for u in turned.events[0].set_unbalance}
    assert ev[variants.DISK5].phase == pytest.approx(math.pi) and ev[variants.DISK4].phase == 0.0
    half = variants.unbalance_scale(sc, 0.5)
    assert [u.magnitude for u in half.events[0].set_unbalance] == [8.2e-3, 8.2e-3]
    moved = variants.event_time(sc, 0.6)
    assert moved.events[0].time == 0.6 and moved.events[0].set_unbalance == \
        sc.events[0].set_unbalance
    at_zero = variants.event_time(sc, 0.0)
    assert at_zero.events == () and at_zero.unbalance == sc.events[0].set_unbalance


def test_cases_in_the_papers_form_and_the_per_disk_reading(case1):
    shipped, sc = case1
    model, sc1, te = cases.case1_model(quick=False)
    assert te == 3.0 and sc1 == sc
    for m in (model, cases.case2_model(True)[0], cases.case2_model(False)[0]):
        assert all((s.tilting_pad.pad_weight, s.tilting_pad.housing_acceleration,
                    s.tilting_pad.cavitation) == (False, False, "reynolds_no_reformation")
                   for s in m.supports)
    # the shipped files read the paper's magnitudes as totals: half at each disk
    assert [u.magnitude for u in sc.events[0].set_unbalance] == [1.64e-2, 1.64e-2]
    m2, s2 = variants.per_disk_reading(model, sc)
    assert [u.magnitude for u in s2.events[0].set_unbalance] == [3.28e-2, 3.28e-2]
    assert [u.magnitude for u in m2.unbalance] == pytest.approx(
        [2.0 * u.magnitude for u in model.unbalance])
    v1 = {label: (m, s) for label, m, s in cases.case1_variants(model, sc)}
    assert v1[cases.PAPER_CASE1][0] is model
    assert {cases.FIG_VARIANT, cases.TILT_VARIANT, cases.STEP12} <= set(v1)
    reform = v1["re-forming films (reynolds)"][0].supports[0].tilting_pad
    weight = v1["with pad weight"][0].supports[0].tilting_pad
    assert (reform.cavitation, reform.pad_weight) == ("reynolds", False)
    assert (weight.cavitation, weight.pad_weight) == ("reynolds_no_reformation", True)
    dampers = v1["with the Table 2 dampers"][0].supports[0]
    assert dampers.damper is not None and dampers.tilting_pad.cavitation == \
        "reynolds_no_reformation"
    m5, s5 = cases.case2_model(True)[:2]
    v2 = {label: m for label, m, _ in cases.case2_variants(m5, s5)}
    assert v2["with housing acceleration"].supports[0].tilting_pad.housing_acceleration


def test_pad_film_eq7(case1):
    model, _ = case1
    brg = model.supports[0].tilting_pad
    th, h = contact.pad_film(brg, 1, 0.0, 0.0, 0.0, 0.0)
    assert np.allclose(h, brg.pad_clearance)
    assert math.degrees(th[0]) == pytest.approx(45.0 - 37.5)
    # negative tilt thins the leading edge, a pivot moving out thickens the film
    _, h = contact.pad_film(brg, 1, 0.0, 0.0, -1e-3, 0.0)
    assert h[0] < brg.pad_clearance < h[-1]
    _, h = contact.pad_film(brg, 1, 0.0, 0.0, 0.0, 5e-6)
    assert h[15] == pytest.approx(brg.pad_clearance + 5e-6)


def test_short_runs_contact_and_window(case1):
    jeffcott = variants.stop_on_contact(load_model(resolve_model("jeffcott")))
    severe = Scenario("loss", "", None, 1.0, None,
                      (Event(0.01, "blade_loss", unbalance_scaled(jeffcott.unbalance, 1000.0)),))
    r = runs.run(jeffcott, severe, "rosw", t_end=0.5, tail=0.01)
    assert not r.through and r.failure.element == "pad"
    c = contact.contact_location(r)
    assert c["edge"] in ("leading", "trailing", "interior")
    assert c["support"] == r.failure.support and c["pad"] == r.failure.pad
    # the last raw sample is up to one output interval before the contact step, and where the
    # film closes first is decided by rounding (the orbit reaches several pads of both bearings
    # within microseconds): the film there is only known to be well below the pad clearance
    brg = next(s for s in jeffcott.supports if s.name == c["support"]).tilting_pad
    assert min(c["h_lead"], c["h_trail"]) < 0.8 * brg.pad_clearance
    model, sc = case1
    r = runs.run(model, sc, "rosw", t_end=0.02, window=(0.005, 0.02), fs=6400.0, stats_from=0.0)
    assert r.through and r.t_last == pytest.approx(0.02)
    assert r.window.times[0] >= 0.005 - 1e-12 and r.window.times[-1] <= 0.02
    assert r.window.data["nodes"].shape[0] == 62
    assert 0.0 < r.stats["orbit_max"] < 1.0 and r.stats["pad_hmin"] > 50e-6
    assert "ran through" in r.describe()
    assert r.speed_hz == pytest.approx(SPEED_HZ)


def test_study_computes_each_distinct_run_once(tmp_path):
    jeffcott = load_model(resolve_model("jeffcott"))
    sc = Scenario("api", "", None, 1.0, None, ())
    study = report.Study(tmp_path, quick=True)
    a = study.run(jeffcott, sc, "rosw", t_end=0.005, label="a")
    # the same run (a default passed explicitly, the progress report aside) under a new label
    b = study.run(jeffcott, sc, "rosw", None, t_end=0.005, tail=0.02, label="b", progress=True)
    assert (a.label, b.label) == ("a", "b") and b.stats is a.stats and len(study.runs) == 1
    assert b.wall == a.wall
    c = study.run(jeffcott, sc, "rosw", t_end=0.005, label="c", window=(0.0, 0.005))
    d = study.run(variants.record_all_nodes(jeffcott), sc, "rosw", t_end=0.005, label="d")
    assert len(study.runs) == 3 and c.window is not None and a.window is None
    assert d.channels["nodes"] != a.channels["nodes"]


def test_spectrum_helpers():
    dt = 1.0 / 6400.0
    t = np.arange(48 * 266) * dt       # 266 whole revolutions: 1X on a line
    f1 = SPEED_HZ
    x = 3.0 * np.sin(2 * np.pi * f1 * t) + 0.3 * np.sin(2 * np.pi * 0.5 * f1 * t)
    f, a = analysis.amplitude_spectrum(x, dt)
    assert analysis.order_amplitude(f, a, 1.0, f1) == pytest.approx(3.0, rel=0.02)
    ratio, fn = analysis.nonsync_ratio(f, a, f1)
    assert ratio == pytest.approx(0.1, rel=0.05) and fn == pytest.approx(0.5 * f1, abs=1.0)
    assert analysis.spectral_peaks(f, a, n=2)[0][0] == pytest.approx(f1, abs=1.0)


def test_per_revolution_and_settling():
    dt = 1.0 / 6400.0
    t = np.arange(int(0.5 / dt)) * dt
    r = 1e-4 * (1.0 + 2.0 * np.exp(-t / 0.02))
    ph = 2 * np.pi * SPEED_HZ * t
    starts, rad = analysis.per_revolution(t, r * np.cos(ph), r * np.sin(ph), 0.0, SPEED_HZ)
    assert rad[-1] == pytest.approx(1e-4, rel=0.01)
    ts = analysis.settling_time(starts, rad, 0.0)
    assert 0.02 * math.log(2.0 / 0.05) - 0.01 < ts < 0.02 * math.log(2.0 / 0.05) + 0.01
    wobble = 1e-4 * (1.0 + 0.2 * np.sin(2 * np.pi * 3.0 * starts))
    assert analysis.settling_time(starts, wobble, 0.0) is None


def test_a_step_jump_marks_a_run_not_physical(case1):
    model, sc = case1
    r = runs.run(model, sc, "rosw", t_end=0.005, stats_from=0.0)
    assert not r.suspect and 0.0 <= r.stats["jump_max"] < 0.05
    r.stats["jump_max"] = 0.8               # e.g. a housing crossing the damper in one step
    assert r.suspect and "NOT PHYSICAL" in r.describe()
    assert "NOT PHYSICAL" in report.outcome(r, 0.0)[0]


def test_the_study_is_an_offline_tool():
    # the study and the plot helpers it uses import neither rclpy nor the ROS messages
    code = ("import sys, rotor_sim_ros.study.cli; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('rclpy', 'std_msgs')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"
