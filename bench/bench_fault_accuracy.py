"""The fast method's time-integration error on the shipped fault scenarios, and its cost.

Each scenario is run with the fast method (Craig–Bampton basis, Rosenbrock-W at 1/6400 s)
until every fault has grown to its last severity plus 0.05 s (``bench_common.at_full_size``);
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

The first scenario's machine is also run without its faults (the healthy row).  First the
bench prints what one step of the fast method does to a free vibration (its stability function
on the imaginary axis): the damping it adds and the phase it loses.

``--steps N`` then takes the first scenario's steps apart: ``N`` grid steps from its full-size
state, each tried once by the fast method (a Jacobian assembled at its start) and compared
with RK4 at ``dt/256`` from the same state, in the error test's own norm (positions and
velocities of the film DOFs, 1 = the tolerance):
the steps that hold a pad film switching between loaded and unloaded, those accepted with a
true error above the tolerance, and for each of these the coordinate that holds it and whether
its pad was loading, unloading, loaded or free.

Usage: ``python bench/bench_fault_accuracy.py [--window 0.1] [--tolerances 1e-3 1e-4 1e-5]
[--scenarios NAME ...] [--steps 640]``
"""

from __future__ import annotations

import argparse
import copy
import os
import time
from collections import Counter

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from bench_common import FAULTS, at_full_size  # noqa: E402

from rotor_sim_ros.core.dynamics import rhs  # noqa: E402
from rotor_sim_ros.core.integrators import (  # noqa: E402
    JAC_ASSEMBLE,
    ROSW,
    ROSW_ALPHA,
    ROSW_B,
    ROSW_BHAT,
    ROSW_GAMMA,
    ROSW_GAMMA_IJ,
    _rk4_substeps,
    _rosw_step,
)
from rotor_sim_ros.core.simulation import Simulation  # noqa: E402

CONVERGED = {"tolerance": 1e-7, "jac_interval": 1, "max_split": 512}
"""The converged run's integrator settings."""


def window(start: Simulation, seconds: float, tolerance: float,
           **settings) -> tuple[dict, float]:
    """The recorded outputs of ``seconds`` from a copy of ``start`` (a scenario at its full
    size), and the CPU time they took, with the fast method at ``tolerance`` (and other
    integrator settings)."""
    sim = copy.deepcopy(start)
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


def stability_function(z: complex) -> complex:
    """The fast method's stability function ``R(z) = 1 + z bᵀ (I − z B)⁻¹ 𝟙`` (``B`` = its
    ``α_ij + γ_ij``, ``γ`` on the diagonal): one step of ``ẏ = λ y`` multiplies ``y`` by
    ``R(hλ)``."""
    B = ROSW_ALPHA + ROSW_GAMMA_IJ + ROSW_GAMMA * np.eye(4)
    return complex(1.0 + z * ROSW_B @ np.linalg.solve(np.eye(4) - z * B, np.ones(4)))


def print_free_vibration(dt: float = ROSW.default_dt) -> None:
    """What one grid step does to an undamped free vibration: the amplitude kept, the
    damping ratio that equals its loss, and the phase lag (from :func:`stability_function`)."""
    print(f"free vibration at the fast method's step {dt:.4g} s: |R(iωh)| per step, the "
          "damping ratio it adds, phase error per period, amplitude kept after 0.1 s")
    for f in (133.3, 400.0, 1000.0, 2000.0):
        wh = 2 * np.pi * f * dt
        r = stability_function(1j * wh)
        steps = 0.1 / dt
        print(f"  {f:7.1f} Hz  ωh {wh:5.3f}  |R| {abs(r):.6f}  ζ {-np.log(abs(r)) / wh:.2e}  "
              f"phase {(np.angle(r) - wh) * 2 * np.pi / wh:+.2e} rad/period  "
              f"kept {abs(r) ** steps:.3f}")


def step_analysis(name: str, n_steps: int) -> None:
    """Take ``n_steps`` grid steps of a scenario at full size apart (module docstring)."""
    sim = at_full_size(name, True)
    it = sim.integrator
    S, W = it.S, it.W
    n_y = it.y.size
    nu, nq, n_sup = n_y // 2, S.n_q, S.Tj.shape[0]
    y_try, y_true, f = np.zeros(n_y), np.zeros(n_y), np.zeros(n_y)
    rec = (np.zeros((1, len(it.obs[0]) - 1)), np.zeros((1,) + W.pad_res.shape),
           np.zeros((1,) + W.dmp_res.shape), np.zeros((1,) + W.flt_res.shape))
    scratch = np.zeros((9, n_y))

    def loaded(t, y):
        rhs(t, y, f, S, W, it.ctrl, it.unbalance)
        return np.hypot(W.pad_res[:, 0], W.pad_res[:, 1]) > 0.0

    counts: Counter = Counter()
    where: Counter = Counter()  # of the steps accepted beyond the tolerance
    for _ in range(n_steps):
        t, y0 = it.t, it.y.copy()
        _rk4_substeps(t, it.dt, 256, y0, y_true, S, W, it.ctrl, it.unbalance, scratch)
        ok, err, _, _ = _rosw_step(t, it.dt, y0, y_try, S, W, it.ctrl, it.unbalance, it.J,
                                   ROSW_ALPHA, ROSW_GAMMA_IJ, ROSW_B, ROSW_BHAT, ROSW_GAMMA,
                                   it._stage, it._scale, -1, *it.obs, *rec, JAC_ASSEMBLE)
        sim.advance(1)
        if not (ok and err <= 1.0):
            counts["rejected"] += 1
            continue
        l0, l1 = loaded(t, y0), loaded(t + it.dt, y_true)
        switch = bool((l0 != l1).any())
        counts["accepted"] += 1
        counts["accepted, with a switch"] += switch
        d = y_try - y_true
        e = np.abs(np.concatenate([S.Tj @ d[:nq], d[nq:nu], S.Tj @ d[nu:nu + nq],
                                   d[nu + nq:]])) / it._scale
        if e.max() <= 1.0:
            continue
        counts["accepted beyond the tolerance"] += 1
        counts["  of which with a switch"] += switch
        i = int(np.argmax(e))
        what = "velocity" if i >= e.size // 2 else "position"
        i %= e.size // 2
        if i < n_sup:
            where[f"a journal's {what}"] += 1
        elif i < n_sup + 2 * S.pad_dyn.shape[0]:
            k = (i - n_sup) // 2
            state = ("loading" if l1[k] and not l0[k] else "unloading" if l0[k] and not l1[k]
                     else "loaded" if l0[k] else "free")
            where[f"a pad's {'tilt' if (i - n_sup) % 2 == 0 else 'pivot'} {what}, "
                  f"the pad {state}"] += 1
        else:
            where[f"a damper housing's {what}"] += 1
    print(f"\n{name}: {n_steps} grid steps from its full-size state, each against RK4 at "
          "dt/256 from the same state")
    for key in ("rejected", "accepted", "accepted, with a switch",
                "accepted beyond the tolerance", "  of which with a switch"):
        print(f"  {key}: {counts[key]}")
    for key, value in sorted(where.items(), key=lambda kv: -kv[1]):
        print(f"    largest in {key}: {value}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--window", type=float, default=0.1, help="compared span, s (0.1)")
    ap.add_argument("--tolerances", type=float, nargs="+", default=[1e-3, 1e-4, 1e-5, 1e-6])
    ap.add_argument("--scenarios", nargs="+", default=["fault_misalignment"] + [
        f for f in FAULTS if f != "fault_misalignment"], help="the first one's machine is also "
        "run without its faults")
    ap.add_argument("--steps", type=int, default=0, help="grid steps of the first scenario "
                    "to take apart (0: none)")
    args = ap.parse_args()
    print_free_vibration()
    print(f"window {args.window:g} s from each scenario at full size; error against the fast "
          f"method converged ({CONVERGED})")
    print(f"{'scenario':22s} {'tolerance':>9s} {'probes rms':>10s} {'max':>8s} "
          f"{'pad Fp rms':>10s} {'max':>8s} {'cpu/sim s':>9s}")
    # the healthy machine first: the compressor TPB of the misalignment scenario, no fault
    for name, faulty in [(args.scenarios[0], False)] + [(n, True) for n in args.scenarios]:
        start = at_full_size(name, faulty)
        ref, cpu_ref = window(start, args.window, **CONVERGED)
        label = name if faulty else f"{name} (healthy)"
        for tol in args.tolerances:
            data, cpu = window(start, args.window, tol)
            p = errors(data["probes"], ref["probes"])
            f = errors(data["pads"][2::5], ref["pads"][2::5]) if ref["pads"].size else (0, 0)
            print(f"{label:22s} {tol:9.0e} {p[0]:10.2e} {p[1]:8.2e} {f[0]:10.2e} {f[1]:8.2e} "
                  f"{cpu / args.window:9.2f}", flush=True)
        print(f"{label:22s} {'converged':>9s} {'':10s} {'':8s} {'':10s} {'':8s} "
              f"{cpu_ref / args.window:9.2f}", flush=True)
    if args.steps:
        step_analysis(args.scenarios[0], args.steps)


if __name__ == "__main__":
    main()
