"""The residual unbalance of a balanced rotor (API 617 allowance, seeded phases)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from rotor_sim_ros import paths
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.residual_unbalance import ResidualUnbalance, api617_allowance
from rotor_sim_ros.core.scenario import check_scenario
from rotor_sim_ros.core.scenariofile import load_scenario, scenario_from_dict
from rotor_sim_ros.core.schema import ModelFileError
from rotor_sim_ros.core.simulation import Simulation


@pytest.fixture(scope="module")
def compressor():
    return load_model(paths.resolve_model("compressor8_tpb"))


def test_allowance_is_api_617():
    # 6350 W/N g·mm: 100 kg at 6350 rpm allows 100 g·mm = 1e-4 kg·m
    assert api617_allowance(100.0, 6350.0 * 2 * math.pi / 60) == pytest.approx(1e-4, rel=1e-12)


def test_every_disk_within_its_allowance_reproducible_from_the_seed(compressor):
    draw = ResidualUnbalance(seed=617).draw(compressor)
    disks = compressor.rotor.disks
    assert [u.node for u in draw] == [d.node for d in disks]
    total = sum(d.m for d in disks)
    for u, d in zip(draw, disks, strict=True):
        allowance = 6350.0 * (compressor.rotor.mass * d.m / total) / (
            compressor.speed * 60 / (2 * math.pi)) * 1e-6
        assert 0.5 * allowance <= u.magnitude <= allowance
        assert 0.0 <= u.phase < 2 * math.pi
    assert ResidualUnbalance(seed=617).draw(compressor) == draw
    other = ResidualUnbalance(seed=618).draw(compressor)
    assert [u.phase for u in other] != [u.phase for u in draw]
    half = ResidualUnbalance(seed=617, fraction=0.5).draw(compressor)
    assert [u.magnitude for u in half] == pytest.approx([0.5 * u.magnitude for u in draw])
    # the phases are scattered: the resultant is well below the sum of the magnitudes
    z = sum(u.magnitude * np.exp(1j * u.phase) for u in draw)
    assert abs(z) < 0.8 * sum(u.magnitude for u in draw)


def test_default_scenario_replaces_the_models_unbalance(compressor):
    sc = load_scenario(paths.resolve_scenario("residual_unbalance"), paths.resolve_model)
    assert sc.residual_unbalance == ResidualUnbalance(seed=617, fraction=1.0)
    assert sc.initial_unbalance(compressor) == sc.residual_unbalance.draw(compressor)
    given = replace(sc, unbalance=(compressor.unbalance[0],))
    assert given.initial_unbalance(compressor)[0] == compressor.unbalance[0]
    assert len(given.initial_unbalance(compressor)) == 9


def test_the_symmetric_rotor_reads_differently_left_and_right(compressor):
    # the mirror-symmetric compressor under the paper's in-phase unbalance gives the same
    # left and right probe signals; under the residual unbalance it does not
    sc = load_scenario(paths.resolve_scenario("residual_unbalance"), paths.resolve_model)
    probes = [p.name for p in compressor.probes]
    out = {}
    for label, scen in (("api", None), ("residual", sc)):
        sim = Simulation(compressor, scen, method="rosw")
        chunk = sim.advance(int(round(0.02 / sim.dt)))
        x = chunk.data["probes"]
        out[label] = (x[probes.index("left_x")], x[probes.index("right_x")])
    left, right = out["api"]
    assert np.allclose(left, right, rtol=0, atol=1e-3 * np.abs(left).max())
    left, right = out["residual"]
    ac = lambda s: s - s.mean()  # noqa: E731
    assert np.abs(ac(left) - ac(right)).max() > 0.1 * np.abs(ac(left)).max()


@pytest.mark.parametrize(("section", "message"), [
    ({"seed": -1}, r"residual_unbalance\.seed = -1: must be >= 0 \(seed of the draw"),
    ({"seed": 1, "fraction": 1.5}, r"residual_unbalance\.fraction = 1\.5: must be in \(0, 1\]"),
    ({"fraction": 0.5}, r"residual_unbalance\.seed: missing required field"),
    ({"seed": 1, "phase": 0}, r"residual_unbalance: unknown key 'phase'"),
])
def test_bad_residual_unbalance_is_refused_naming_the_field(section, message):
    d = {"format": "rotor_sim_ros/scenario/1", "name": "r", "duration": 1.0,
         "residual_unbalance": section}
    with pytest.raises(ModelFileError, match=message):
        scenario_from_dict(d, resolve_model=paths.resolve_model)


def test_a_rotor_without_disks_has_no_residual_unbalance(compressor):
    bare = replace(compressor, rotor=replace(compressor.rotor, disks=()))
    sc = load_scenario(paths.resolve_scenario("residual_unbalance"), paths.resolve_model)
    with pytest.raises(ModelFileError, match=r"residual_unbalance = 'on every disk': needs a "
                                             r"model with disks"):
        check_scenario(sc, bare, "residual_unbalance.yaml")
