"""Real-time factor of the simulation core: reference RK4 against the fast method.

Prints, side by side,

* the real-time factor (simulated s per wall-clock s, one core) of (a) the Jeffcott rotor,
  (b) the compressor on tilting-pad bearings, (c) the compressor on tilting-pad bearings in
  squeeze-film dampers, (d) the flexible Jeffcott rotor on plain journal bearings of the oil
  whip scenario, (e) the Jeffcott rotor in squeeze-film dampers on centering springs of the
  damper's jump, for the paper's RK4 on the full model and for the fast method
  (Craig–Bampton + Rosenbrock-W), for the integration alone and for the node's pipeline
  (integration + anti-alias resampling to 25.6 kHz + message packing);
* the time of one force evaluation (all pads and dampers) and of one full right-hand side;
* the accuracy of the fast method: probe displacements and pad forces over 0.2 s after a
  sudden 4× API unbalance (films stay open) against RK4 on the full model at a step shown
  converged by halving (RK4 at 1 µs; the table shows RK4 at 2 µs and at the paper's 8 µs
  against it), error = max |x − x_ref| / max |x_ref| over each group's channels;

* the fast method's real-time factor with each shipped fault scenario's fault active against
  the same run without it (wall clock, and CPU time in alternating stretches), and over
  ``fault_sfd_jump`` on its two orbits at one speed;

and ends with one summary line ``rtf_compressor_tpb_sfd=… err=…``.

Usage: ``python bench/bench_realtime.py [--quick]`` (``--quick`` skips the accuracy runs).
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np
from bench_common import FAULTS, at_full_size, loop_rhs

from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.output import OutputStage
from rotor_sim_ros.core.scenario import Event, Scenario
from rotor_sim_ros.core.scenariofile import load_scenario
from rotor_sim_ros.core.simulation import Simulation, unbalance_scaled
from rotor_sim_ros.core.squeeze_film import damper_films
from rotor_sim_ros.core.tilting_pad import pad_films
from rotor_sim_ros.messages.streams import OutputStreams
from rotor_sim_ros.paths import resolve_model, resolve_scenario

MODELS = (("a) jeffcott", "jeffcott"), ("b) compressor TPB", "compressor8_tpb"),
          ("c) compressor TPB+SFD", "compressor8_tpb_sfd"), ("d) jeffcott plain", "jeffcott_plain"),
          ("e) jeffcott SFD", "jeffcott_sfd"))


def rtf(model, method, sim_seconds, pipeline, chunk=0.05, repeats=3):
    """(real-time factor, dt): the real-time factor of ``sim_seconds`` of simulation after a
    warm-up chunk, the best of ``repeats`` consecutive stretches (the machine's other load only
    slows a stretch down), and the method's step."""
    sim = Simulation(model, method=method)
    stage = OutputStage(sim, 25600.0) if pipeline else None
    streams = OutputStreams(stage) if pipeline else None
    n_chunk = max(1, int(round(min(chunk, sim_seconds) / sim.dt)))
    warm = sim.advance(n_chunk)
    if pipeline:
        streams.pack(stage.process(warm))
    n = max(1, int(round(sim_seconds / (n_chunk * sim.dt))))
    best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n):
            c = sim.advance(n_chunk)
            if pipeline:
                streams.pack(stage.process(c))
        best = max(best, n * n_chunk * sim.dt / (time.perf_counter() - t0))
    return best, sim.dt


@numba.njit(nogil=True)
def _loop_films(n, S, W, om):
    for _ in range(n):
        if S.pad_params.shape[0]:
            pad_films(W.journal, W.pads, om, S.pad_params, S.pad_bearing, S.pad_node_off,
                      S.pad_trig, S.pad_weights, W.pad_dmg, W.pad_res, W.pad_pressure,
                      W.pad_work, W.pad_fixed)
        if S.damper_dyn.shape[0]:
            damper_films(W.housing, S.dmp_params, S.dmp_node_off, S.dmp_trig, S.dmp_weights,
                         W.dmp_dmg, W.dmp_res, W.dmp_pressure, W.dmp_work, W.dmp_fixed)


def eval_times(model, method, n=2000, repeats=5):
    """(force evaluation, full right-hand side) in µs at a state 0.02 s into a run, best of
    ``repeats``."""
    sim = Simulation(model, method=method)
    sim.advance(int(round(0.02 / sim.dt)))
    it = sim.integrator
    dy = np.zeros_like(it.y)
    om = float(it.ctrl[2])
    loop_rhs(1, 0.0, it.y, dy, it.S, it.W, it.ctrl, it.unbalance)
    _loop_films(1, it.S, it.W, om)
    t_rhs = t_film = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        loop_rhs(n, 0.0, it.y, dy, it.S, it.W, it.ctrl, it.unbalance)
        t_rhs = min(t_rhs, (time.perf_counter() - t0) / n)
        t0 = time.perf_counter()
        _loop_films(n, it.S, it.W, om)
        t_film = min(t_film, (time.perf_counter() - t0) / n)
    return t_film * 1e6, t_rhs * 1e6


def accuracy(model, t_event=0.05, window=0.2, ref_dt=1e-6):
    """Fast-method error after a 4× unbalance step, and the reference's own convergence
    (RK4 at ``ref_dt`` against ``2·ref_dt``)."""
    big = unbalance_scaled(model.unbalance, 4.0)
    scn = Scenario("x4", "", None, 1.0, None, (Event(t_event, "x4", big),))
    t_end = t_event + window

    def run(method, dt=None, basis=None):
        sim = Simulation(model, scn, method=method, dt=dt, basis=basis)
        c = sim.advance(int(round(t_end / sim.dt)))
        k0 = int(round(t_event / sim.dt))
        return c.times[k0:], c.data["probes"][:, k0:], c.data["pads"][2::5, k0:]

    def err(a, ref):
        t, p, f = a
        tr, pr, fr = ref
        pi = np.array([np.interp(t, tr, r) for r in pr])
        fi = np.array([np.interp(t, tr, r) for r in fr])
        return (np.abs(p - pi).max() / np.abs(pi).max(), np.abs(f - fi).max() / np.abs(fi).max())

    ref = run("rk4", ref_dt, "full")
    coarse = run("rk4", 2 * ref_dt, "full")
    paper = run("rk4", 8e-6, "full")
    fast = run("rosw")
    return {"fast": err(fast, ref), "ref_halving": err(coarse, ref), "paper_dt": err(paper, ref)}


def whip_rtf(repeats: int = 3) -> tuple[float, float]:
    """Core real-time factor of the fast method over ``fault_oil_whip``: (stable, whipping).

    The best of ``repeats`` runs of its first 1.5 s (below the threshold) and of 1.5 s from
    4 s (the whip growing); the films' cost rises with the orbit.
    """
    sc = load_scenario(resolve_scenario("fault_oil_whip"), resolve_model)
    model = load_model(sc.model)
    best = [0.0, 0.0]
    for _ in range(repeats):
        sim = Simulation(model, sc, method="rosw")
        n = int(round(1.5 / sim.dt))
        for k, skip in enumerate((0, int(round(2.5 / sim.dt)))):
            sim.advance(skip)
            t0 = time.perf_counter()
            sim.advance(n)
            best[k] = max(best[k], 1.5 / (time.perf_counter() - t0))
    return best[0], best[1]


def jump_rtf(stretch: float = 0.1, repeats: int = 3) -> tuple[float, float]:
    """Core real-time factor of the fast method over ``fault_sfd_jump`` near 2540 rpm:
    (the run-up's large orbit, the coast-down's small one).

    The best of ``repeats`` consecutive stretches of ``stretch`` s from 2.93 s (run-up) and from
    8.53 s (coast-down), where the speed passes 266 rad/s; the damper films' cost rises with
    the orbit.
    """
    sc = load_scenario(resolve_scenario("fault_sfd_jump"), resolve_model)
    sim = Simulation(load_model(sc.model), sc, method="rosw")
    n = int(round(stretch / sim.dt))
    best = [0.0, 0.0]
    for k, start in enumerate((2.93, 8.53)):
        sim.advance(int(round(start / sim.dt)) - sim.step_index)
        for _ in range(repeats):
            t0 = time.perf_counter()
            sim.advance(n)
            best[k] = max(best[k], stretch / (time.perf_counter() - t0))
    return best[0], best[1]


def fault_rtf(name: str, faulty: bool, seconds: float = 0.3, repeats: int = 3) -> float:
    """Core real-time factor of the fast method on a shipped fault scenario at full size.

    ``faulty`` False runs the same scenario without its faults; the best of ``repeats``
    stretches of ``seconds`` once every fault has grown to its last severity.
    """
    sim = at_full_size(name, faulty)
    n = int(round(seconds / sim.dt))
    best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        sim.advance(n)
        best = max(best, seconds / (time.perf_counter() - t0))
    return best


def fault_pair_cpu(name: str, stretch: float = 0.1,
                   rounds: int = 5) -> tuple[float, float, float, float, float]:
    """CPU-time core real-time factors of a shipped fault scenario at full size, healthy and
    faulty, in ``rounds`` alternating stretches of ``stretch`` s in one process (the machine's
    other work then falls on both alike): (best healthy, best faulty, ratio of the medians,
    and over the faulty stretches the share of grid steps split and the Jacobian assemblies
    per grid step)."""
    sims = [at_full_size(name, False), at_full_size(name, True)]
    it = sims[1].integrator
    split0, asm0 = int(it.stats[0]), int(it.J.assemblies[0])
    n = int(round(stretch / sims[0].dt))
    rtfs: list[list[float]] = [[], []]
    for _ in range(rounds):
        for k, sim in enumerate(sims):
            t0 = time.process_time()
            sim.advance(n)
            rtfs[k].append(n * sim.dt / (time.process_time() - t0))
    steps = rounds * n
    return (max(rtfs[0]), max(rtfs[1]), float(np.median(rtfs[1]) / np.median(rtfs[0])),
            (int(it.stats[0]) - split0) / steps, (int(it.J.assemblies[0]) - asm0) / steps)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="skip the accuracy runs")
    args = ap.parse_args()
    models = {label: load_model(resolve_model(name)) for label, name in MODELS}
    print(f"{'model':24s} {'method':6s} {'dt (s)':>10s} {'RTF core':>9s} {'RTF node':>9s} "
          f"{'films µs':>9s} {'rhs µs':>8s}")
    summary = {}
    for label, model in models.items():
        for method, seconds in (("rk4", 0.02), ("rosw", 0.5)):
            core, dt = rtf(model, method, seconds, pipeline=False)
            node, _ = rtf(model, method, seconds, pipeline=True)
            t_film, t_rhs = eval_times(model, method)
            print(f"{label:24s} {method:6s} {dt:10.3e} {core:9.3f} {node:9.3f} {t_film:9.1f} "
                  f"{t_rhs:8.1f}", flush=True)
            summary[(label, method)] = node
    print("\nfaults: the fast method's core RTF with each shipped fault active (goal: at "
          "least 85 % of the healthy run's)")
    print(f"{'scenario':24s} {'healthy':>8s} {'faulty':>8s} {'ratio':>6s}   {'CPU: healthy':>12s} "
          f"{'faulty':>7s} {'ratio':>6s} {'medians':>8s} {'split':>6s} {'jac/step':>8s}")
    for name in FAULTS:
        healthy, faulty = fault_rtf(name, False), fault_rtf(name, True)
        h_cpu, f_cpu, r_med, split, jac = fault_pair_cpu(name)
        print(f"{name:24s} {healthy:8.3f} {faulty:8.3f} {faulty / healthy:6.2f}   {h_cpu:12.3f} "
              f"{f_cpu:7.3f} {f_cpu / h_cpu:6.2f} {r_med:8.2f} {split:6.1%} {jac:8.2f}",
              flush=True)
    stable, whipping = whip_rtf()
    print(f"{'fault_oil_whip':24s} {stable:8.3f} {whipping:8.3f} {whipping / stable:6.2f}"
          "   (below the threshold / whipping)", flush=True)
    large, small = jump_rtf()
    print(f"{'fault_sfd_jump':24s} {small:8.3f} {large:8.3f} {large / small:6.2f}"
          "   (2540 rpm: small orbit / large orbit)", flush=True)
    err_line = ""
    if not args.quick:
        print("\naccuracy: 0.2 s after a 4x API unbalance step, vs RK4 full model at 1 µs")
        print(f"{'model':24s} {'fast probes':>12s} {'fast pads':>10s} {'RK4 2µs probes':>15s} "
              f"{'RK4 2µs pads':>13s} {'RK4 8µs pads':>13s}")
        for label in ("b) compressor TPB", "c) compressor TPB+SFD"):
            a = accuracy(models[label])
            print(f"{label:24s} {a['fast'][0]:12.2e} {a['fast'][1]:10.2e} "
                  f"{a['ref_halving'][0]:15.2e} {a['ref_halving'][1]:13.2e} "
                  f"{a['paper_dt'][1]:13.2e}", flush=True)
            if label.startswith("c)"):
                err_line = f" err={max(a['fast']):.4f}"
    print(f"rtf_compressor_tpb_sfd={summary[('c) compressor TPB+SFD', 'rosw')]:.2f}{err_line}")


if __name__ == "__main__":
    main()

