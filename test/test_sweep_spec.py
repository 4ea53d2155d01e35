"""Sweep files, factor paths, designs and run ids (``rotor_sim_ros.sweep``, no cluster)."""

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.schema import ModelFileError
from rotor_sim_ros.paths import resolve_model
from rotor_sim_ros.sweep import dotted
from rotor_sim_ros.sweep.design import Factor, design_points
from rotor_sim_ros.sweep.index import (
    COMPLETED,
    CONTACT,
    FAILED,
    outcome_of,
    read_index,
    write_index,
)
from rotor_sim_ros.sweep.runs import RunInputError, build, plan
from rotor_sim_ros.sweep.spec import load_sweep, sweep_from_dict

REPO = Path(__file__).resolve().parent.parent
EXAMPLE = REPO / "config" / "sweeps" / "example.yaml"


def spec_dict(**changes):
    d = {"format": "rotor_sim_ros/sweep/1", "name": "t", "model": "jeffcott",
         "run": {"duration": 0.01},
         "factors": [{"name": "unbalance", "path": "model.unbalance[0].magnitude",
                      "values": [1.0e-4, 2.0e-4]},
                     {"name": "seed", "path": "run.seed", "values": [0, 1, 2]}]}
    d.update(changes)
    return d


def make(tmp_path, **changes):
    return sweep_from_dict(spec_dict(**changes), "t.yaml", tmp_path)


# -- dotted paths -------------------------------------------------------------------------------

def test_paths_set_one_place_every_entry_or_a_new_key():
    data = {"a": [{"x": 1}, {"x": 2}], "b": {"c": 3}}
    dotted.assign(data, dotted.parse("model.a[1].x"), 5)
    dotted.assign(data, dotted.parse("model.b.d"), 7)
    dotted.assign(data, dotted.parse("model.e.f"), 8)
    assert data == {"a": [{"x": 1}, {"x": 5}], "b": {"c": 3, "d": 7}, "e": {"f": 8}}
    dotted.assign(data, dotted.parse("model.a[*].x"), 0)
    assert [e["x"] for e in data["a"]] == [0, 0]


@pytest.mark.parametrize("text, message", [
    ("unbalance[0]", "must start with one of model, scenario, run"),
    ("model", "give a field inside it"),
    ("model.a..b", "cannot read '..b' at character 8"),
    ("model.a[x]", "cannot read '[x]'"),
])
def test_bad_paths_are_refused_saying_why(text, message):
    with pytest.raises(dotted.PathError, match=message.replace("[", r"\[").replace(".", r"\.")):
        dotted.parse(text)


@pytest.mark.parametrize("text, message", [
    ("model.a[2].x", r"model\.a has 2 entries \(indices 0\.\.1\): there is no \[2\]"),
    ("model.a.x", r"model\.a is a list, not a mapping"),
    ("model.b.c.d", r"model\.b\.c is the value 3, not a mapping"),
    ("model.b[0]", r"model\.b is a mapping, not a list"),
])
def test_paths_that_do_not_fit_the_data_name_the_step(text, message):
    with pytest.raises(dotted.PathError, match=message):
        dotted.assign({"a": [{}, {}], "b": {"c": 3}}, dotted.parse(text), 1)


def test_an_alias_shared_in_yaml_is_set_where_the_path_says(tmp_path):
    """jeffcott.yaml shares one bearing mapping (``*bearing``) between its two supports."""
    spec = make(tmp_path, factors=[{"name": "mu", "path": "model.supports[0].bearing.viscosity",
                                    "values": [0.03]}])
    (run,), _ = plan(spec)
    model, _, _ = build(run.inputs)
    assert [s.tilting_pad.viscosity for s in model.supports] == [0.03, 0.02]
    spec = make(tmp_path, factors=[{"name": "mu", "path": "model.supports[*].bearing.viscosity",
                                    "values": [0.03]}])
    (run,), _ = plan(spec)
    model, _, _ = build(run.inputs)
    assert [s.tilting_pad.viscosity for s in model.supports] == [0.03, 0.03]


# -- designs ------------------------------------------------------------------------------------

def test_grid_is_the_full_factorial_first_factor_slowest(tmp_path):
    spec = make(tmp_path)
    points = design_points(spec.kind, spec.factors)
    assert points == [{"unbalance": u, "seed": s}
                      for u, s in itertools.product([1.0e-4, 2.0e-4], [0, 1, 2])]
    ranged = Factor("f", (), range=(1.0, 100.0), scale="log", levels=3)
    assert ranged.grid_levels() == pytest.approx((1.0, 10.0, 100.0), rel=1e-12)
    assert Factor("g", (), range=(2, 5), integer=True, levels=4).grid_levels() == (2, 3, 4, 5)


def test_latin_hypercube_uses_every_stratum_of_every_factor_once():
    n = 20
    factors = (Factor("a", (), range=(0.0, 10.0)), Factor("b", (), range=(1e-3, 1e-1),
                                                          scale="log"))
    points = design_points("latin_hypercube", factors, samples=n, seed=7)
    a = np.array([p["a"] for p in points]) / 10.0
    b = np.log(np.array([p["b"] for p in points]) / 1e-3) / np.log(100.0)
    for u in (a, b):  # back on the unit scale: one point in each [k/n, (k+1)/n)
        assert sorted(np.floor(u * n).astype(int)) == list(range(n))
    assert design_points("latin_hypercube", factors, samples=n, seed=7) == points
    assert design_points("latin_hypercube", factors, samples=n, seed=8) != points


def test_random_design_is_uniform_on_the_factor_scale_and_seeded():
    factors = (Factor("v", (), values=("x", "y", "z")), Factor("i", (), range=(0, 3),
                                                               integer=True))
    points = design_points("random", factors, samples=6000, seed=3)
    assert points == design_points("random", factors, samples=6000, seed=3)
    for name, levels in (("v", ("x", "y", "z")), ("i", (0, 1, 2, 3))):
        counts = np.array([sum(p[name] == v for p in points) for v in levels])
        expected = len(points) / len(levels)
        # chi-square with len(levels) - 1 degrees of freedom: far below its 99.9 % point
        assert ((counts - expected) ** 2 / expected).sum() < 17.0


# -- run ids and inputs -------------------------------------------------------------------------

def test_run_id_is_the_hash_of_the_inputs_only(tmp_path):
    runs, dropped = plan(make(tmp_path))
    assert dropped == 0 and len({r.run_id for r in runs}) == 6
    again, _ = plan(make(tmp_path, name="other", factors=[
        {"name": "seed_renamed", "path": "run.seed", "values": [2, 1, 0]},
        {"name": "u", "path": "model.unbalance[0].magnitude", "values": [2.0e-4, 1.0e-4]}]))
    assert {r.run_id for r in again} == {r.run_id for r in runs}
    # a point equal to the base model gives the same inputs as no factor at all
    (base,), _ = plan(make(tmp_path, factors=[]))
    (same,), _ = plan(make(tmp_path, factors=[{"name": "u", "path": "model.unbalance[0]."
                                               "magnitude", "values": [2.0e-4]}]))
    assert base.run_id == same.run_id


def test_duplicate_points_are_run_once(tmp_path):
    runs, dropped = plan(make(tmp_path, design={"kind": "random", "samples": 50, "seed": 1},
                              factors=[{"name": "seed", "path": "run.seed",
                                        "values": [0, 1]}]))
    assert len(runs) == 2 and dropped == 48


def test_factor_values_reach_the_model_scenario_and_run(tmp_path):
    spec = make(tmp_path, scenario="jeffcott_step", set={"model.sensor_noise": 1.0e-7},
                factors=[{"name": "step", "path": "scenario.events[0].set_unbalance[0]."
                          "magnitude", "values": [1.0e-3]},
                         {"name": "rpm", "path": "model.operating.speed_rpm",
                          "values": [2400.0]},
                         {"name": "dt", "path": "run.dt", "values": [1.0e-4]}])
    (run,), _ = plan(spec)
    model, scenario, settings = build(run.inputs)
    base = load_model(resolve_model("jeffcott"))
    assert model.speed == pytest.approx(2400.0 * math.pi / 30.0, rel=1e-15)
    assert model.probe_noise == 1.0e-7 and base.probe_noise == 0.0
    assert scenario.events[0].set_unbalance[0].magnitude == 1.0e-3
    assert settings["dt"] == 1.0e-4 and settings["duration"] == 0.01
    assert model.rotor == base.rotor and model.supports == base.supports


# -- validation ---------------------------------------------------------------------------------

@pytest.mark.parametrize("changes, message", [
    ({"format": "x"}, "format = 'x': must be 'rotor_sim_ros/sweep/1'"),
    ({"model": "nope"}, "model = 'nope': must be a file relative to"),
    ({"run": {"duration": -1}}, "run.duration = -1: must be > 0"),
    ({"run": {"duration": 1, "sample_rate": 1e9}},
     "run.sample_rate = 1000000000.0: must be a number in [1, 1e+06] Hz"),
    ({"run": {"duration": 1, "seed": 1.5}}, "run.seed = 1.5: must be an integer in"),
    ({"design": {"kind": "grid", "samples": 3}}, "design.samples: only in a random"),
    ({"design": {"kind": "random"}}, "design.samples: missing required field"),
    ({"factors": [{"name": "u", "path": "scenario.duration", "values": [1.0]}]},
     "sets a scenario field, but the sweep has no scenario"),
    ({"factors": [{"name": "u", "path": "run.speed", "values": [1.0]}]},
     "must be run.<setting>, one of duration"),
    ({"factors": [{"name": "outcome", "path": "run.seed", "values": [1]}]},
     "factors[0].name = 'outcome': must not be a column of the runs index"),
    ({"factors": [{"name": "u", "path": "run.seed", "values": [1, "a"]}]},
     "must hold values of one kind"),
    ({"factors": [{"name": "u", "path": "run.dt", "range": [0.0, 1e-4]}]},
     "factors[0].levels: missing: a grid design needs the number of levels"),
    ({"factors": [{"name": "u", "path": "run.dt", "range": [0.0, 1e-4], "scale": "log",
                   "levels": 2}]}, "must be > 0 at both ends with scale log"),
    ({"factors": [{"name": "u", "path": "run.seed", "values": [1]},
                  {"name": "v", "path": "run.seed", "values": [2]}]},
     "factors[1].paths = 'run.seed': must be unique"),
    ({"factors": [{"name": "u", "path": "model.unbalance[0].magnitud", "values": [1.0]}]},
     None),
])
def test_bad_sweep_files_are_refused_naming_the_field(tmp_path, changes, message):
    if message is None:  # the model reader refuses the unknown key, run by run
        with pytest.raises(RunInputError, match=r"t\.yaml: run 0 of 1 \(u = 1\.0\): .*"
                           r"unbalance\[0\]: unknown key 'magnitud', did you mean 'magnitude'"):
            plan(make(tmp_path, **changes))
        return
    with pytest.raises(ModelFileError) as err:
        make(tmp_path, **changes)
    assert str(err.value).startswith("t.yaml: ") and message in str(err.value)


def test_a_value_out_of_range_is_refused_before_anything_runs(tmp_path):
    spec = make(tmp_path, factors=[{"name": "u", "path": "model.unbalance[0].magnitude",
                                    "values": [1.0e-4, -1.0]}])
    with pytest.raises(RunInputError, match=r"run 1 of 2 \(u = -1\.0\): .*jeffcott\.yaml: "
                       r"unbalance\[0\]\.magnitude = -1\.0: must be >= 0 \(kg·m\)"):
        plan(spec)


def test_the_shipped_example_plans_48_runs_of_what_exists_today():
    spec = load_sweep(EXAMPLE)
    runs, dropped = plan(spec)
    assert len(runs) == 48 and dropped == 0
    assert [f.name for f in spec.factors] == ["step_unbalance", "step_node", "speed_rpm",
                                              "viscosity", "seed"]


# -- index --------------------------------------------------------------------------------------

def test_outcomes_follow_the_bags_status_and_failure_kind():
    assert outcome_of("complete", "") == COMPLETED
    assert outcome_of("failed", "contact") == CONTACT
    for kind in ("unstable_step", "non_finite", "diverged"):
        assert outcome_of("failed", kind) == FAILED


def test_index_round_trips_and_keeps_factor_columns_of_earlier_sweeps(tmp_path):
    rows = [{"run_id": "b", "design_index": 0, "u": 1.5, "outcome": COMPLETED, "bag": "x"},
            {"run_id": "a", "design_index": 1, "v": "text", "outcome": FAILED, "bag": ""}]
    write_index(tmp_path, rows, ["u"], "s")
    back = read_index(tmp_path)
    assert [r["run_id"] for r in back] == ["a", "b"]
    assert back[0]["v"] == "text" and back[0]["u"] is None and back[1]["u"] == 1.5
    assert list(back[0])[:4] == ["run_id", "design_index", "u", "v"]
    assert not list(tmp_path.glob(".*"))  # the temporary file was renamed


def test_progress_line_counts_runs_throughput_and_eta():
    import io

    from rotor_sim_ros.sweep.progress import SweepProgress

    meter = SweepProgress(48, 8, enabled=True, stream=io.StringIO())
    text = meter.line({"completed": 8, "contact": 1, "failed": 1}, 25.0, now=meter.start + 10.0)
    # 10 runs in 10 s: the 30 left take 30 s; 25 sim s in 10 s
    assert text == ("runs 18/48 (1 contact, 1 failed, 8 done before)  2.5 sim s per wall s  "
                    "elapsed 10.0 s  ETA 30.0 s")
