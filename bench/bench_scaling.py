"""How the fast method's cost scales: pads, elements, shaft DOFs, faults active, the split of a
step, and how many simulated machines one core keeps in real time.

Parts (``--part``, all by default), each run with the fast method (Craig–Bampton +
Rosenbrock-W) for ``--seconds`` of simulated time per measurement, in ``--repeats`` stretches
of which the best is taken:

* ``variants``: the compressor on tilting-pad bearings in squeeze-film dampers with 3–6 pads
  per bearing, 10–60 elements per pad and 30–120 shaft elements;
* ``dofs``: the same machine with more or fewer reduced structural coordinates ``n_q`` (the
  Craig–Bampton basis' cut-off frequency, and the full basis on 30 and 60 shaft elements);
  each row gives ``n_q``, the Jacobian's size ``nu`` and the time of one Jacobian assembly and
  of its inverse alone;
* ``faults``: the compressor on tilting-pad bearings with 0, 1, 2, … of the shipped fault
  scenarios' faults active at once (measured once every fault has grown to its last
  severity);
* ``split``: one step's time taken apart: one right-hand side, one Jacobian assembly (the
  films' derivatives, the stage matrix' inverse), one stage solve, one Jacobian product, and
  the rest of the step;
* ``machines``: 1, 2 and 3 independent processes (one simulated machine each) integrating at
  the same moment, and the machines per core that keep real time.

Every time is given as wall-clock and as CPU time of the process (``time.process_time``): the
machine may be shared with other work, which stretches the wall-clock time of a measurement
(and, less, its CPU time: caches and memory are shared too).  The real-time factor (RTF) is
simulated s per s.

Usage: ``python bench/bench_scaling.py [--seconds 0.3] [--repeats 5] [--part dofs faults …]``
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import replace

# one BLAS thread, as the simulator has one core per machine: for a Jacobian above 64 rows
# OpenBLAS inverts with a second thread, which doubles the CPU time of the inverse and, on a
# busy machine, waits for the other core (``OPENBLAS_NUM_THREADS=2`` to see it)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numba  # noqa: E402
import numpy as np  # noqa: E402
from bench_common import fault_grown, loop_rhs  # noqa: E402

from rotor_sim_ros.core.failures import SimulationFailure  # noqa: E402
from rotor_sim_ros.core.integrators import ROSW_GAMMA  # noqa: E402
from rotor_sim_ros.core.jacobian import (  # noqa: E402
    assemble_jacobian,
    jacobian_times,
    solve_stage,
    system_film_derivatives,
)
from rotor_sim_ros.core.model import Model, Probe, Support, Unbalance  # noqa: E402
from rotor_sim_ros.core.modelfile import load_model  # noqa: E402
from rotor_sim_ros.core.rotor import Rotor  # noqa: E402
from rotor_sim_ros.core.scenario import Scenario  # noqa: E402
from rotor_sim_ros.core.scenariofile import load_scenario  # noqa: E402
from rotor_sim_ros.core.shaft import Disk  # noqa: E402
from rotor_sim_ros.core.simulation import Simulation  # noqa: E402
from rotor_sim_ros.core.tilting_pad import Pad, pad_mass_properties  # noqa: E402
from rotor_sim_ros.paths import resolve_model, resolve_scenario  # noqa: E402

BASE = "compressor8_tpb_sfd"
TPB = "compressor8_tpb"
SETTLE = 0.1
PARTS = ("variants", "dofs", "faults", "split", "machines")

FAULT_ORDER = ("fault_crack_growth", "fault_thermal_bow", "fault_pad_wear", "fault_pivot_damage",
               "fault_rub_partial", "fault_looseness", "fault_misalignment")
"""The shipped fault scenarios (all on ``compressor8_tpb``) whose faults are added one by one;
the runs take the unbalance and speed of the first (the model's: 8000 rpm, API unbalance).  The
misalignment comes last: at its full offset it makes the fast method split about one step in
six into sub-steps, which would hide what the others cost."""


def with_pads(model: Model, n_pads: int) -> Model:
    """The same bearings with ``n_pads`` load-between-pads pads of the same arc ratio (and the
    first pad's thickness: 25.4 mm if it has none)."""
    sups = []
    for s in model.supports:
        b = s.tilting_pad
        p0 = b.pads[0]
        arc = p0.arc * 4 / n_pads
        thickness = p0.thickness or 0.0254
        mass, inertia = pad_mass_properties(b.radius, b.pad_clearance, b.length, arc, 0.5,
                                            thickness, pivot_location=b.pivot_location)
        pads = tuple(Pad((2 * k + 1) * math.pi / n_pads, arc, 0.5, p0.preload, mass, inertia,
                         p0.pivot_stiffness, p0.pivot_damping, p0.rot_stiffness, p0.rot_damping,
                         thickness)
                     for k in range(n_pads))
        sups.append(replace(s, tilting_pad=replace(b, pads=pads)))
    return replace(model, supports=tuple(sups))


def with_pad_elements(model: Model, n: int) -> Model:
    """The same bearings with ``n`` finite elements per pad."""
    sups = tuple(replace(s, tilting_pad=replace(s.tilting_pad, n_elements=n))
                 for s in model.supports)
    return replace(model, supports=sups)


def refined_shaft(model: Model, k: int) -> Model:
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


REPEATS = [5]
"""Stretches (and loops) of which the best is taken (``--repeats``)."""


def best_of(fn: Callable[[], object], repeats: int = 0) -> tuple[float, float]:
    """(wall-clock s, CPU s) of ``fn()``, each the best of ``repeats`` calls (default
    :data:`REPEATS`): the machine's other work only ever slows a call down."""
    repeats = repeats or REPEATS[0]
    wall = cpu = math.inf
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu


class Measured:
    """One run's step cost: real-time factor and µs per step (wall-clock and CPU, each the best
    of the stretches run so far), the share of grid steps split into sub-steps, ``n_q`` and the
    Jacobian's size ``nu``.  :meth:`stretch` runs one more stretch of ``seconds / REPEATS``."""

    def __init__(self, sim: Simulation, settle: float, seconds: float):
        sim.advance(int(round(settle / sim.dt)))
        self.sim = sim
        self.n = max(1, int(round(seconds / REPEATS[0] / sim.dt)))
        self.wall = self.cpu = math.inf
        self.steps = self.splits = self.subs = 0
        self.failure: SimulationFailure | None = None
        self.n_q = sim.system.n_q
        self.nu = sim.integrator.J.Sm.shape[0]

    def stretch(self) -> None:
        """Run one more stretch (nothing once the run has failed)."""
        if self.failure is not None:
            return
        it = self.sim.integrator
        split0, sub0 = int(it.stats[0]), int(it.stats[1])
        w0, c0 = time.perf_counter(), time.process_time()
        try:
            self.sim.advance(self.n)
        except SimulationFailure as failure:
            self.failure = failure
            return
        self.wall = min(self.wall, time.perf_counter() - w0)
        self.cpu = min(self.cpu, time.process_time() - c0)
        self.steps += self.n
        self.splits += int(it.stats[0]) - split0
        self.subs += int(it.stats[1]) - sub0

    @property
    def us_wall(self) -> float:
        """Wall-clock µs per grid step."""
        return self.wall / self.n * 1e6

    @property
    def us_cpu(self) -> float:
        """CPU µs per grid step."""
        return self.cpu / self.n * 1e6

    @property
    def rtf_wall(self) -> float:
        """Wall-clock real-time factor."""
        return self.n * self.sim.dt / self.wall

    @property
    def rtf_cpu(self) -> float:
        """CPU real-time factor (simulated s per CPU s)."""
        return self.n * self.sim.dt / self.cpu

    @property
    def split(self) -> float:
        """Share of the grid steps split into sub-steps."""
        return self.splits / max(self.steps, 1)

    @property
    def extra_sub(self) -> float:
        """Sub-steps per grid step (beyond the grid step itself)."""
        return self.subs / max(self.steps, 1)

    def cols(self) -> str:
        """The table columns RTF wall, RTF CPU, µs/step wall, µs/step CPU, split steps."""
        return (f"{self.rtf_wall:6.2f} {self.rtf_cpu:6.2f} {self.us_wall:8.1f} "
                f"{self.us_cpu:8.1f} {100 * self.split:6.2f}%")


COLS = f"{'RTF':>6s} {'RTF':>6s} {'µs/step':>8s} {'µs/step':>8s} {'split':>7s}"
COLS2 = f"{'wall':>6s} {'CPU':>6s} {'wall':>8s} {'CPU':>8s} {'steps':>7s}"


def start(model: Model, seconds: float, scenario: Scenario | None = None,
          settle: float = SETTLE, **kwargs) -> Measured | SimulationFailure:
    """A fast-method run of ``model`` past its first ``settle`` s (the start-up transient from
    the static equilibrium), ready for its stretches; ``kwargs`` go to :class:`Simulation`
    (``basis``, ``max_frequency``).  The failure instead if it fails on the way."""
    try:
        return Measured(Simulation(model, scenario, method="rosw", **kwargs), settle, seconds)
    except SimulationFailure as failure:
        return failure


def interleaved(runs: list[Measured | SimulationFailure]) -> None:
    """:data:`REPEATS` rounds of one stretch of every run in turn, so that the machine's other
    work spreads over all the rows instead of slowing down a few."""
    for _ in range(REPEATS[0]):
        for m in runs:
            if isinstance(m, Measured):
                m.stretch()


def measure(model: Model, seconds: float, scenario: Scenario | None = None,
            settle: float = SETTLE, **kwargs) -> Measured:
    """Step cost of the fast method on ``model``: best of :data:`REPEATS` stretches that make up
    ``seconds`` after the first ``settle`` s; raises the failure if the run fails."""
    m = start(model, seconds, scenario, settle, **kwargs)
    if isinstance(m, SimulationFailure):
        raise m
    for _ in range(REPEATS[0]):
        m.stretch()
    if m.failure is not None:
        raise m.failure
    return m


def failure_of(m: Measured | SimulationFailure) -> SimulationFailure | None:
    """The failure of a run, if any."""
    return m if isinstance(m, SimulationFailure) else m.failure


# --- the parts of a step, each in a compiled loop -------------------------------------------

@numba.njit(nogil=True)
def _loop_jac(n, t, y, S, W, J, ctrl, hg):
    for _ in range(n):
        assemble_jacobian(t, y, S, W, J, ctrl, hg)


@numba.njit(nogil=True)
def _loop_film_derivatives(n, om, S, W, J):
    for _ in range(n):
        system_film_derivatives(om, S, W, J)


@numba.njit(nogil=True)
def _loop_inv(n, A):
    s = 0.0
    for _ in range(n):
        s += np.linalg.inv(A)[0, 0]
    return s


@numba.njit(nogil=True)
def _loop_solve(n, J, hg, r, k, nu):
    for _ in range(n):
        solve_stage(J, hg, r, k, nu)


@numba.njit(nogil=True)
def _loop_jtimes(n, J, z, out, nu):
    for _ in range(n):
        jacobian_times(J, z, out, nu)


def components(sim: Simulation, n: int = 0) -> dict[str, tuple[float, float]]:
    """(wall-clock µs, CPU µs) of each part of a step at the simulation's current state, each
    the best of :data:`REPEATS` loops of ``n`` calls (default: about 0.05 s of work each).

    Keys: ``rhs`` (one right-hand side: forces of every pad, damper and fault and the
    structure), ``jacobian`` (one :func:`assemble_jacobian`: film derivatives, chaining, the
    stage matrix and its inverse), ``film_derivatives`` and ``inverse`` (those two parts alone),
    ``solve`` (one stage solve with the inverse), ``jtimes`` (one Jacobian product).
    """
    it = sim.integrator
    y = it.y.copy()
    dy = np.zeros_like(y)
    nu = it.J.Sm.shape[0]
    hg = it.dt * ROSW_GAMMA
    om = float(it.ctrl[2])
    r = np.ones_like(y) * 1e-9
    k = np.zeros_like(y)
    A = it.J.Sm.copy()
    calls = {
        "rhs": lambda m: loop_rhs(m, it.t, y, dy, it.S, it.W, it.ctrl, it.unbalance),
        "jacobian": lambda m: _loop_jac(m, it.t, y, it.S, it.W, it.J, it.ctrl, hg),
        "film_derivatives": lambda m: _loop_film_derivatives(m, om, it.S, it.W, it.J),
        "inverse": lambda m: _loop_inv(m, A),
        "solve": lambda m: _loop_solve(m, it.J, hg, r, k, nu),
        "jtimes": lambda m: _loop_jtimes(m, it.J, r, k, nu),
    }
    # the films' state (cavitated sets, pressures) of the state y, as in a step
    loop_rhs(1, it.t, y, dy, it.S, it.W, it.ctrl, it.unbalance)
    out = {}
    for name, call in calls.items():
        call(1)  # compile
        if name == "jacobian":
            A = it.J.Sm.copy()
        m = n
        if m <= 0:
            w, _ = best_of(lambda call=call: call(20), 1)
            m = max(50, int(0.05 / max(w / 20, 1e-9)))
        w, c = best_of(lambda call=call, m=m: call(m))
        out[name] = (w / m * 1e6, c / m * 1e6)
    loop_rhs(1, it.t, y, dy, it.S, it.W, it.ctrl, it.unbalance)
    return out


def split_report(name: str, seconds: float, rounds: int = 3) -> None:
    """Print the µs-per-step decomposition of ``name``'s fast-method step: ``rounds`` times a
    new run's step and its parts, one after the other, each figure the best of all rounds
    (so that the parts and the step are measured under the same conditions)."""
    model = load_model(resolve_model(name))
    m = measure(model, seconds)
    comp = components(m.sim)
    for _ in range(rounds - 1):
        m2 = measure(model, seconds)
        m.wall, m.cpu = min(m.wall, m2.wall * m.n / m2.n), min(m.cpu, m2.cpu * m.n / m2.n)
        for key, (w, c) in components(m2.sim).items():
            comp[key] = (min(w, comp[key][0]), min(c, comp[key][1]))
    ji = m.sim.integrator.jac_interval
    # a grid step: 4 right-hand sides, 4 stage solves, 3 Jacobian products (stages 2-4), a
    # Jacobian assembly every jac_interval steps; sub-steps repeat all of it with fresh
    # Jacobians
    parts = (("rhs", 4.0), ("jacobian", 1.0 / ji), ("solve", 4.0), ("jtimes", 3.0))
    print(f"\n{name}: n_q {m.n_q}, nu {m.nu}, jac_interval {ji}, split steps "
          f"{100 * m.split:.2f} % ({m.extra_sub:.3f} sub-steps per grid step)")
    print(f"{'part':28s} {'µs wall':>8s} {'µs CPU':>8s} {'per step':>9s} "
          f"{'µs/step wall':>13s} {'µs/step CPU':>12s}")
    sw = sc = 0.0
    for key, per in parts:
        w, c = comp[key]
        sw += per * w
        sc += per * c
        print(f"{key:28s} {w:8.1f} {c:8.1f} {per:9.2f} {per * w:13.1f} {per * c:12.1f}")
        if key == "jacobian":
            for sub, label in (("film_derivatives", "  of which film derivatives"),
                               ("inverse", "  of which inverse (nu×nu)")):
                w2, c2 = comp[sub]
                print(f"{label:28s} {w2:8.1f} {c2:8.1f} {per:9.2f} {per * w2:13.1f} "
                      f"{per * c2:12.1f}")
    print(f"{'sum of the parts':28s} {'':8s} {'':8s} {'':9s} {sw:13.1f} {sc:12.1f}")
    print(f"{'rest (sums, error, records)':28s} {'':8s} {'':8s} {'':9s} "
          f"{m.us_wall - sw:13.1f} {m.us_cpu - sc:12.1f}")
    print(f"{'measured step':28s} {'':8s} {'':8s} {'':9s} {m.us_wall:13.1f} {m.us_cpu:12.1f}"
          f"   (RTF {m.rtf_wall:.2f} wall, {m.rtf_cpu:.2f} CPU)", flush=True)


# --- the parts ------------------------------------------------------------------------------

def part_variants(seconds: float) -> None:
    """Pads per bearing, elements per pad, shaft elements on the TPB+SFD compressor."""
    base = load_model(resolve_model(BASE))
    rows = [("pads per bearing", n, lambda n=n: with_pads(base, n)) for n in (3, 4, 5, 6)]
    rows += [("elements per pad", n, lambda n=n: with_pad_elements(base, n))
             for n in (10, 20, 30, 60)]
    rows += [("shaft elements", 30 * k, lambda k=k: refined_shaft(base, k)) for k in (1, 2, 4)]
    print(f"\n{BASE}: variants\n{'variant':18s} {'value':>6s} {'n_q':>4s} {'nu':>4s} {COLS}\n"
          f"{'':18s} {'':6s} {'':4s} {'':4s} {COLS2}")
    runs = [start(make(), seconds) for _, _, make in rows]
    interleaved(runs)
    for (label, value, _), m in zip(rows, runs, strict=True):
        if (failure := failure_of(m)) is not None:
            print(f"{label:18s} {value:6d}  {failure.event.describe()}", flush=True)
            continue
        print(f"{label:18s} {value:6d} {m.n_q:4d} {m.nu:4d} {m.cols()}", flush=True)


def part_dofs(seconds: float) -> None:
    """Reduced structural coordinates ``n_q``: the basis' cut-off frequency, the full basis."""
    base = load_model(resolve_model(BASE))
    rows = [(f"CB ≤ {f:g} Hz", base, {"max_frequency": 2.0 * math.pi * f})
            for f in (0, 1000, 2000, 4000, 8000, 16000)]
    rows += [("full, 30 el.", base, {"basis": "full"}),
             ("full, 60 el.", refined_shaft(base, 2), {"basis": "full"})]
    print(f"\n{BASE}: shaft DOFs (default: Craig–Bampton modes ≤ 2000 Hz)\n"
          f"{'basis':16s} {'n_q':>4s} {'nu':>4s} {COLS} {'jac µs':>8s} {'inv µs':>8s}\n"
          f"{'':16s} {'':4s} {'':4s} {COLS2} {'CPU':>8s} {'CPU':>8s}")
    runs = [start(model, seconds, **kw) for _, model, kw in rows]
    interleaved(runs)
    for (label, _, _), m in zip(rows, runs, strict=True):
        if (failure := failure_of(m)) is not None:
            print(f"{label:16s}  {failure.event.describe()}", flush=True)
            continue
        comp = components(m.sim)
        print(f"{label:16s} {m.n_q:4d} {m.nu:4d} {m.cols()} {comp['jacobian'][1]:8.1f} "
              f"{comp['inverse'][1]:8.1f}", flush=True)


def part_faults(seconds: float) -> None:
    """The TPB compressor with 0, 1, 2, … shipped faults active at once."""
    scs = [load_scenario(resolve_scenario(name), resolve_model) for name in FAULT_ORDER]
    if len({sc.model for sc in scs}) != 1:
        raise SystemExit(f"the fault scenarios {FAULT_ORDER} are not on one model")
    model = load_model(scs[0].model)
    print(f"\n{os.path.basename(scs[0].model)}: faults active at once (unbalance and speed of "
          f"{FAULT_ORDER[0]}), measured once grown\n"
          f"{'faults':>6s} {'added':22s} {'n_q':>4s} {'nu':>4s} {COLS} {'rhs µs':>7s}\n"
          f"{'':6s} {'':22s} {'':4s} {'':4s} {COLS2} {'CPU':>7s}")
    faults: tuple = ()
    runs = []
    for k in range(len(scs) + 1):
        if k:
            faults += scs[k - 1].faults
        sc = replace(scs[0], faults=faults)
        runs.append(start(model, seconds, sc, settle=fault_grown(sc) + 0.05))
    interleaved(runs)
    for k, m in enumerate(runs):
        added = FAULT_ORDER[k - 1].removeprefix("fault_") if k else "(healthy)"
        if (failure := failure_of(m)) is not None:
            print(f"{k:6d} {added:22s}  {failure.event.describe()}", flush=True)
            continue
        comp = components(m.sim)
        print(f"{k:6d} {added:22s} {m.n_q:4d} {m.nu:4d} {m.cols()} {comp['rhs'][1]:7.1f}",
              flush=True)


MACHINE = ("import sys, time\n"
           "from rotor_sim_ros.core.modelfile import load_model\n"
           "from rotor_sim_ros.paths import resolve_model\n"
           "from rotor_sim_ros.core.simulation import Simulation\n"
           "sim = Simulation(load_model(resolve_model(sys.argv[1])), method='rosw')\n"
           "sim.advance(int(round(0.1 / sim.dt))); n = int(round(float(sys.argv[2]) / sim.dt))\n"
           "print('ready', flush=True); sys.stdin.readline()\n"
           "w0, c0 = time.perf_counter(), time.process_time(); sim.advance(n)\n"
           "w, c = time.perf_counter() - w0, time.process_time() - c0\n"
           "print(n * sim.dt / w, n * sim.dt / c, flush=True)\n")


def machines(name: str, k: int, seconds: float) -> list[tuple[float, float]]:
    """(wall-clock RTF, CPU RTF) of each of ``k`` simulations of model ``name`` run at once in
    separate processes (all start integrating together, once every one is set up)."""
    procs = [subprocess.Popen([sys.executable, "-c", MACHINE, name, str(seconds)],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
             for _ in range(k)]
    for p in procs:
        if p.stdout.readline().strip() != "ready":
            raise RuntimeError(f"machine process {p.pid} did not start")
    for p in procs:
        p.stdin.write("go\n")
        p.stdin.flush()
    out = []
    for p in procs:
        w, c = p.communicate()[0].split()
        out.append((float(w), float(c)))
    return out


def part_machines(seconds: float) -> None:
    """1, 2, 3 machines at once per model, and the machines per core that keep real time."""
    cores = os.cpu_count() or 1
    print(f"\nmachines at once ({cores} cores; {seconds:g} s simulated each; RTF wall / CPU)")
    for name in (TPB, BASE):
        runs = {k: machines(name, k, seconds) for k in (1, 2, 3)}
        for k, r in runs.items():
            print(f"{name:20s} {k:2d} at once: " + "  ".join(f"{w:.2f}/{c:.2f}" for w, c in r),
                  flush=True)
        alone_cpu = runs[1][0][1]
        # the CPU time a machine takes per simulated second is its share of a core at real
        # time; with one machine per core (k = cores) the cores do not slow each other
        per_core = [sum(c for _, c in runs[k]) / k for k in runs if k <= cores]
        print(f"{name:20s} machines per core at RTF ≥ 1: {math.floor(min(per_core))} "
              f"(CPU RTF {alone_cpu:.2f} alone, {min(per_core):.2f}–{max(per_core):.2f} per "
              f"machine with up to one per core: a machine takes "
              f"{1 / alone_cpu:.2f} of a core at real time)", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    ap.add_argument("--seconds", type=float, default=0.3, help="simulated s per measurement")
    ap.add_argument("--repeats", type=int, default=REPEATS[0],
                    help="stretches per measurement, of which the best is taken")
    ap.add_argument("--part", nargs="+", choices=PARTS, default=list(PARTS),
                    help="the parts to run (default: all)")
    args = ap.parse_args()
    REPEATS[0] = max(1, args.repeats)
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}, "
          f"{os.cpu_count()} cores", flush=True)
    for part in PARTS:
        if part not in args.part:
            continue
        if part == "split":
            for name in (BASE, TPB):
                split_report(name, args.seconds)
        elif part == "machines":
            part_machines(4 * args.seconds)
        else:
            {"variants": part_variants, "dofs": part_dofs, "faults": part_faults}[part](
                args.seconds)
    print(f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}", flush=True)


if __name__ == "__main__":
    main()
