"""What the bench scripts share: a compiled loop of right-hand sides, the shipped fault
scenarios and a simulation of one of them at its full size."""

from __future__ import annotations

from dataclasses import replace

import numba

from rotor_sim_ros.core.dynamics import rhs
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.scenario import Scenario
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.paths import resolve_model, resolve_scenario

FAULTS = ("fault_rub_partial", "fault_misalignment", "fault_crack_growth", "fault_thermal_bow",
          "fault_pad_wear", "fault_pivot_damage", "fault_sfd_lockup", "fault_sfd_starvation",
          "fault_looseness")
"""The shipped fault scenarios timed against their healthy runs (the full rub is a contact
study: its steps are set by the contacts, not by the fault's cost; oil whip has no fault to
add: ``bench_realtime.py`` times its model and its run-up through the instability)."""


@numba.njit(nogil=True)
def loop_rhs(n, t, y, dy, S, W, ctrl, unb):
    """``n`` right-hand sides at ``(t, y)`` in one compiled loop."""
    for _ in range(n):
        rhs(t, y, dy, S, W, ctrl, unb)


def fault_grown(sc: Scenario) -> float:
    """Time at which every fault of ``sc`` has grown to its last severity, s."""
    return max((f.growth.points[-1][0] for f in sc.faults), default=0.0)


def at_full_size(name: str, faulty: bool) -> Simulation:
    """The fast method on a shipped fault scenario (without its faults unless ``faulty``),
    advanced to 0.05 s after every fault has grown to its last severity."""
    full = load_scenario(resolve_scenario(name), resolve_model)
    sc = full if faulty else replace(full, faults=())
    sim = Simulation(load_model(sc.model), sc, method="rosw")
    sim.advance(int(round((fault_grown(full) + 0.05) / sim.dt)))
    return sim
