"""How the fast method's cost scales: pads per bearing, elements per pad, shaft elements, and
several simulated machines at once on this machine.

Each variant of the compressor on tilting-pad bearings in squeeze-film dampers is run for
``--seconds`` of simulated time with the fast method (best of three stretches); the table gives
the real-time factor and the time per step.  The last part starts 1, 2 and 3 independent
processes (one simulated machine each) at once and prints the real-time factor of each.

Usage: ``python bench/bench_scaling.py [--seconds 0.3]``
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
import time
from dataclasses import replace

from rotor_sim_ros.core.failures import SimulationFailure
from rotor_sim_ros.core.model import Probe, Support, Unbalance
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.rotor import Rotor
from rotor_sim_ros.core.shaft import Disk
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.core.tilting_pad import Pad, pad_mass_properties
from rotor_sim_ros.paths import resolve_model

BASE = "compressor8_tpb_sfd"
SETTLE = 0.1


def with_pads(model, n_pads: int):
    """The same bearings with ``n_pads`` load-between-pads pads of the same arc ratio."""
    sups = []
    for s in model.supports:
        b = s.tilting_pad
        p0 = b.pads[0]
        arc = p0.arc * 4 / n_pads
        mass, inertia = pad_mass_properties(b.radius, b.pad_clearance, b.length, arc, 0.5,
                                            0.0254)
        pads = tuple(Pad((2 * k + 1) * math.pi / n_pads, arc, 0.5, p0.preload, mass, inertia,
                         p0.pivot_stiffness, p0.pivot_damping, p0.rot_stiffness, p0.rot_damping)
                     for k in range(n_pads))
        sups.append(replace(s, tilting_pad=replace(b, pads=pads)))
    return replace(model, supports=tuple(sups))


def with_pad_elements(model, n: int):
    """The same bearings with ``n`` finite elements per pad."""
    sups = tuple(replace(s, tilting_pad=replace(s.tilting_pad, n_elements=n))
                 for s in model.supports)
    return replace(model, supports=sups)


def refined_shaft(model, k: int):
    """Every shaft element split into ``k`` equal elements (nodes renumbered ×k)."""
    rot = model.rotor
    z = [rot.nodes_z[0]]
    els = []
    for i, el in enumerate(rot.elements):
        for j in range(1, k + 1):
            z.append(rot.nodes_z[i] + (rot.nodes_z[i + 1] - rot.nodes_z[i]) * j / k)
            els.append(replace(el, length=el.length / k))
    disks = tuple(Disk(d.node * k, d.m, d.Id, d.Ip) for d in rot.disks)
    new_rot = Rotor(tuple(z), tuple(els), disks, rot.damping)

    def renode(s):
        tp = replace(s.tilting_pad, node=s.tilting_pad.node * k)
        dm = replace(s.damper, node=s.damper.node * k) if s.damper else None
        return Support(s.name, tilting_pad=tp, damper=dm)

    return replace(model, rotor=new_rot, supports=tuple(renode(s) for s in model.supports),
                   unbalance=tuple(Unbalance(u.node * k, u.magnitude, u.phase)
                                   for u in model.unbalance),
                   probes=tuple(Probe(p.name, p.node * k, p.angle, p.mount, p.support)
                                for p in model.probes),
                   record_nodes=tuple(n * k for n in model.record_nodes))


def measure(model, seconds: float) -> tuple[float, float]:
    """(real-time factor, µs per step), best of three stretches of ``seconds / 3`` after the
    first :data:`SETTLE` s (the start-up transient from the static equilibrium)."""
    sim = Simulation(model, method="rosw")
    sim.advance(int(round(SETTLE / sim.dt)))
    n = max(1, int(round(seconds / 3 / sim.dt)))
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        sim.advance(n)
        best = min(best, time.perf_counter() - t0)
    return n * sim.dt / best, best / n * 1e6


MACHINE = ("import time, sys\n"
           "from rotor_sim_ros.core.modelfile import load_model\n"
           "from rotor_sim_ros.paths import resolve_model\n"
           "from rotor_sim_ros.core.simulation import Simulation\n"
           "sim = Simulation(load_model(resolve_model(sys.argv[1])), method='rosw')\n"
           "sim.advance(int(round(0.1 / sim.dt))); n = int(round(float(sys.argv[2]) / sim.dt))\n"
           "time.sleep(max(0.0, float(sys.argv[3]) - time.time()))\n"
           "t0 = time.perf_counter(); sim.advance(n)\n"
           "print(n * sim.dt / (time.perf_counter() - t0))\n")


def machines(k: int, seconds: float) -> list[float]:
    """Real-time factor of each of ``k`` simulations run at once in separate processes (all
    start integrating at the same wall-clock time, after their set-up)."""
    start = time.time() + 20.0
    procs = [subprocess.Popen([sys.executable, "-c", MACHINE, BASE, str(seconds), str(start)],
                              stdout=subprocess.PIPE, text=True) for _ in range(k)]
    return [float(p.communicate()[0]) for p in procs]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=0.3, help="simulated s per measurement")
    args = ap.parse_args()
    base = load_model(resolve_model(BASE))
    rows = [("pads per bearing", n, with_pads(base, n)) for n in (3, 4, 5, 6)]
    rows += [("elements per pad", n, with_pad_elements(base, n)) for n in (10, 20, 30, 60)]
    rows += [("shaft elements", 30 * k, refined_shaft(base, k)) for k in (1, 2, 4)]
    print(f"{'variant':18s} {'value':>6s} {'RTF':>7s} {'µs/step':>9s}")
    for label, value, model in rows:
        try:
            rtf, us = measure(model, args.seconds)
        except SimulationFailure as failure:
            print(f"{label:18s} {value:6d}  {failure.event.describe()}", flush=True)
            continue
        print(f"{label:18s} {value:6d} {rtf:7.2f} {us:9.1f}", flush=True)
    for k in (1, 2, 3):
        r = machines(k, 4 * args.seconds)
        print(f"{'machines at once':18s} {k:6d} " + " ".join(f"{v:.2f}" for v in r), flush=True)


if __name__ == "__main__":
    main()
