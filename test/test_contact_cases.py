"""The paper's CASE 2 with dampers runs on through its pad contacts (``on_contact: continue``).

With this reconstructed rotor an upper pad's leading edge touches the journal a few
revolutions after the unbalance step (docs/paper_reproduction.md); with contact as a state
the fast method carries the run on, and the ground truth says which pads touched and when.
"""

from dataclasses import replace

import numpy as np
import pytest

from rotor_sim_ros import paths
from rotor_sim_ros.core.ground_truth import chunk_truth
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Simulation

pytestmark = pytest.mark.slow

CHUNK = 0.05


def test_case2_with_dampers_runs_on_through_its_contacts():
    sc = load_scenario(paths.resolve_scenario("case2_32x_sfd"), paths.resolve_model)
    model = load_model(sc.model)
    assert all(s.tilting_pad.contact is not None for s in model.tilting_pad_supports)
    step_time = sc.events[0].time
    sim = Simulation(model, replace(sc, duration=step_time + 0.1), method="rosw")
    truths = []
    for _ in range(round((step_time + 0.1) / CHUNK)):
        chunk = sim.advance(round(CHUNK / sim.dt))
        assert all(np.all(np.isfinite(v)) for v in chunk.data.values())
        truths.append(chunk_truth(chunk, sim, chunk.first_index, chunk.n))
    before = [t for t in truths if t["t0"] + CHUNK <= step_time]
    after = [t for t in truths if t["t0"] >= step_time]
    assert before and all(not t["films"]["contacts"] for t in before)
    contacts = [c for t in after for c in t["films"]["contacts"]]
    assert contacts, "the step brings the pads' leading edges onto the journal"
    pads = {f"{s.name}/pad{k + 1}" for s in model.tilting_pad_supports
            for k in range(len(s.tilting_pad.pads))}
    assert {c["film"] for c in contacts} <= pads
    assert min(c["first"] for c in contacts) > step_time
    # the housings stay off their damper walls, and no film overlaps by a clearance
    cp = min(s.tilting_pad.pad_clearance for s in model.tilting_pad_supports)
    assert all(t["films"]["damper_contact_fraction"] == 0.0 for t in truths)
    assert min(t["films"]["min_pad_film"] for t in truths) > -cp
