"""The fast method's time-integration error on the shipped fault scenarios, and its cost.

Each scenario is run with the fast method (Craig–Bampton basis, Rosenbrock-W at 1/6400 s)
until every fault has grown to its last severity plus 0.05 s (``bench_realtime.at_full_size``);
from that one state the same integrator then runs ``--window`` s (0.1) at each tolerance of
``--tolerances`` and once converged: tolerance 1e-7, the Jacobian at every step and sub-steps
down to 1/512 of a step (its own error is printed as the row ``1e-06`` against it: about 1e-4
of the converged one's on the worst scenario).  The error is the RMS of the difference over
the window divided by the RMS of the converged signal about its mean (its AC part: the
gravity sag and the static pad loads would hide an error in the vibration), for the probes and
the pads' pivot forces, and the largest difference over the largest AC excursion.  Both runs
share the basis, so this is the time step's and the error control's part alone; the basis's
is measured on the linear problem (``docs/performance.md``).  ``cpu`` is the process time of
the window per simulated second's window: its inverse is the core real-time factor.

Usage: ``python bench/bench_fault_accuracy.py [--window 0.1] [--tolerances 1e-3 1e-4 1e-5]
[--scenarios NAME ...]``
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402
from bench_realtime import FAULTS, at_full_size  # noqa: E402

CONVERGED = {"tolerance": 1e-7, "jac_interval": 1, "max_split": 512}
"""The converged run's integrator settings."""


def window(name: str, seconds: float, tolerance: float, **settings) -> tuple[dict, float]:
    """The recorded outputs of ``seconds`` from the scenario's full-size state, and the CPU
    time they took, with the fast method at ``tolerance`` (and other integrator settings)."""
    sim = at_full_size(name, True)
    it = sim.integrator
    it.tolerance = tolerance
    for key, value in settings.items():
        setattr(it, key, value)
    t0 = time.process_time()
    chunk = sim.advance(int(round(seconds / sim.dt)))
    return chunk.data, time.process_time() - t0


def errors(fast: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """(RMS error / AC RMS, max error / max AC excursion) of ``fast`` against ``ref``."""
    ac = ref - ref.mean(axis=1, keepdims=True)
    diff = fast - ref
    return (float(np.sqrt(np.mean(diff**2) / np.mean(ac**2))),
            float(np.abs(diff).max() / np.abs(ac).max()))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--window", type=float, default=0.1, help="compared span, s (0.1)")
    ap.add_argument("--tolerances", type=float, nargs="+", default=[1e-3, 1e-4, 1e-5, 1e-6])
    ap.add_argument("--scenarios", nargs="+", default=list(FAULTS))
    args = ap.parse_args()
    print(f"window {args.window:g} s from each scenario at full size; error against the fast "
          f"method converged ({CONVERGED})")
    print(f"{'scenario':22s} {'tolerance':>9s} {'probes rms':>10s} {'max':>8s} "
          f"{'pad Fp rms':>10s} {'max':>8s} {'cpu/sim s':>9s}")
    for name in args.scenarios:
        ref, cpu_ref = window(name, args.window, **CONVERGED)
        for tol in args.tolerances:
            data, cpu = window(name, args.window, tol)
            p = errors(data["probes"], ref["probes"])
            f = errors(data["pads"][2::5], ref["pads"][2::5]) if ref["pads"].size else (0, 0)
            print(f"{name:22s} {tol:9.0e} {p[0]:10.2e} {p[1]:8.2e} {f[0]:10.2e} {f[1]:8.2e} "
                  f"{cpu / args.window:9.2f}", flush=True)
        print(f"{name:22s} {'converged':>9s} {'':10s} {'':8s} {'':10s} {'':8s} "
              f"{cpu_ref / args.window:9.2f}", flush=True)


if __name__ == "__main__":
    main()
