"""How much two busy cores of this machine slow each other: the ceiling of a 2-worker sweep.

Runs the same work in one process, then in two processes at once (one per core), and prints
each variant's time per repetition alone and side by side, and the resulting two-process
efficiency (time alone / time side by side):

* ``register``: a compiled loop of dependent multiply-adds on a few scalars (no memory
  traffic): what the cores' clock does when both are busy;
* ``stream``: a compiled sum over a 64 MB array (memory bandwidth shared by the cores);
* ``simulate``: the fast method's chunk loop of ``--model`` (integration only, no output
  stage), the work of a sweep's run.

Wall and CPU time per process: the CPU time leaves out the time other jobs take the cores,
so its efficiency is the cores' own mutual slow-down even on a busy machine.

A 2-worker sweep cannot scale better than ``simulate``'s efficiency; if ``register`` shows
the same loss, it is the machine (its clock with both cores busy), not the code.

Usage: ``python bench/bench_cores.py [--model compressor8_tpb] [--repeats 3]``
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import statistics
import time
from collections.abc import Callable

import numpy as np


def _register() -> Callable[[], object]:
    from numba import njit

    @njit(cache=False)
    def chain(n):
        a, b, c = 1.0, 1e-9, 0.999999
        for _ in range(n):
            a = a * c + b
            b = b * c + a * 1e-12
        return a + b
    chain(10)
    return lambda: chain(400_000_000)


def _stream() -> Callable[[], object]:
    from numba import njit

    @njit(cache=False)
    def total(x, reps):
        s = 0.0
        for _ in range(reps):
            for i in range(x.size):
                s += x[i]
        return s
    x = np.ones(8_000_000)
    total(x[:10], 1)
    return lambda: total(x, 40)


def _simulate(model_name: str, sim_time: float) -> Callable[[], object]:
    from rotor_sim_ros import paths
    from rotor_sim_ros.core.modelfile import load_model
    from rotor_sim_ros.core.simulation import Simulation
    sim = Simulation(load_model(paths.resolve_model(model_name)), method="rosw")
    sim.integrator.advance(10)
    return lambda: sim.integrator.advance(int(round(sim_time / sim.dt)))


def _work(kind: str, model: str, sim_time: float, ready, out) -> None:
    job = {"register": _register, "stream": _stream}[kind]() if kind != "simulate" \
        else _simulate(model, sim_time)
    ready.wait()  # every process prepared: start together
    t0, c0 = time.perf_counter(), time.process_time()
    job()
    out.put((time.perf_counter() - t0, time.process_time() - c0))


def _timed(kind: str, args, n_proc: int) -> list[tuple[float, float]]:
    ctx = mp.get_context("spawn")
    ready = ctx.Barrier(n_proc)
    out = ctx.Queue()
    procs = [ctx.Process(target=_work, args=(kind, args.model, args.sim_time, ready, out))
             for _ in range(n_proc)]
    for p in procs:
        p.start()
    times = [out.get() for _ in procs]
    for p in procs:
        p.join()
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--model", default="compressor8_tpb")
    parser.add_argument("--sim-time", type=float, default=1.0, help="s of simulation")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"{'work':>9} {'wall alone':>11} {'wall pair':>10} {'cpu alone':>10} {'cpu pair':>9} "
          f"{'efficiency wall':>16} {'cpu':>6}")
    for kind in ("register", "stream", "simulate"):
        alone, pair = [], []
        for _ in range(args.repeats):  # alternate, so that drifts of the machine hit both
            alone += _timed(kind, args, 1)
            pair += _timed(kind, args, 2)
        wa, ca = (statistics.median(v) for v in zip(*alone, strict=True))
        wp, cp = (statistics.median(v) for v in zip(*pair, strict=True))
        print(f"{kind:>9} {wa:10.3f}s {wp:9.3f}s {ca:9.3f}s {cp:8.3f}s {wa / wp:16.1%} "
              f"{ca / cp:6.1%}")
    print("medians per process; efficiency = alone / side by side (1 = no loss). The CPU "
          "times leave out the time other jobs on the machine take the cores: on a busy "
          "machine read the cpu column")


if __name__ == "__main__":
    main()
