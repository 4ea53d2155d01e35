"""The fast method on a linear problem, against its exact solution.

The compressor (``compressor8_tpb``) on linear bearings: each tilting-pad bearing replaced by
its synchronously reduced coefficients at the static equilibrium (``bearing_coefficients``),
started from its static equilibrium with the model's API unbalance acting from ``t = 0``.  The
system is then ``ẏ = A y + g + Re(G e^{jΩt})``, with the exact solution

    y(t) = e^{At} (y₀ − y_s − Re Y) + y_s + Re(Y e^{jΩt}),   y_s = −A⁻¹ g,  Y = (jΩ − A)⁻¹ G

(``e^{At}`` from the eigenvectors of ``A``), computed on the full finite-element model: the
reference.  The error of a run is the largest difference of its four probes from the exact
ones over 0.1 s, over the largest dynamic excursion of the exact probes (``|x − x_s|``: the
gravity sag is left out).  Rows:

* the fast method as it runs (Craig–Bampton basis to 2 kHz, ROS34PW2 at 1/6400 s);
* its basis alone: the exact solution on the Craig–Bampton basis against the full one;
* its step alone: the fast method against the exact solution on its own basis;
* the fast method at half and a quarter of its step, and on a 4 kHz basis;
* RK4 at 8 µs on the full model (the paper's method).

Usage: ``python bench/bench_linear.py [--seconds 0.1]``
"""

from __future__ import annotations

import argparse
import copy
import os
import time
from dataclasses import replace

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy.sparse  # noqa: E402

from rotor_sim_ros.core.linearize import bearing_coefficients, system_jacobian  # noqa: E402
from rotor_sim_ros.core.model import LinearBearing, Model, Support  # noqa: E402
from rotor_sim_ros.core.modelfile import load_model  # noqa: E402
from rotor_sim_ros.core.simulation import Simulation  # noqa: E402
from rotor_sim_ros.core.system import RotorSystem  # noqa: E402
from rotor_sim_ros.paths import resolve_model  # noqa: E402


def linear_compressor() -> Model:
    """``compressor8_tpb`` with each bearing replaced by its synchronous coefficients."""
    model = replace(load_model(resolve_model("compressor8_tpb")), probe_noise=0.0)
    coef = {b.support: b for b in bearing_coefficients(RotorSystem(model))}
    supports = tuple(Support(s.name, linear=LinearBearing(
        s.node, *coef[s.name].K.ravel(), *coef[s.name].C.ravel())) for s in model.supports)
    return replace(model, supports=supports)


def exact_probes(sim: Simulation, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The probes of the exact solution (module docstring) on ``sim``'s basis at ``times``, and
    those of its static part ``y_s``."""
    sys_ = sim.system
    om = sim.model.speed
    S = sys_.arrays
    nu, nq = sys_.n_u, sys_.n_q
    A = system_jacobian(sys_, sim.equilibrium.state, om)
    g = np.zeros(sys_.n_y)
    g[nu:nu + nq] = S.gravity * S.ag
    G = np.zeros(sys_.n_y, complex)
    for i, (U, ph) in enumerate(sim._unb):
        fx = U * om**2 * np.exp(1j * ph)
        G[nu:nu + nq] += S.Bu[:, 2 * i] * fx + S.Bu[:, 2 * i + 1] * (-1j * fx)
    ys = -np.linalg.solve(A, g)
    Y = np.linalg.solve(1j * om * np.eye(len(A)) - A, G)
    lam, V = np.linalg.eig(A)
    c = np.linalg.solve(V, sim.equilibrium.state - ys - Y.real)
    y = (V @ (np.exp(np.outer(lam, times)) * c[:, None])).real + ys[:, None] \
        + (Y[:, None] * np.exp(1j * om * times)).real
    indptr, indices, data = sim._obs
    O = scipy.sparse.csr_matrix((data, indices, indptr), shape=(len(indptr) - 1, sys_.n_y))
    n_p = len(sim.model.probes)
    return (O @ y)[:n_p], (O @ ys)[:n_p]


def run(model: Model, method: str, seconds: float, **settings) -> tuple[Simulation, np.ndarray,
                                                                          np.ndarray, float]:
    """A run of ``seconds``: (its simulation at the start, times, probes, CPU s)."""
    sim = Simulation(model, method=method, **settings)
    start = copy.deepcopy(sim)
    t0 = time.process_time()
    chunk = sim.advance(int(round(seconds / sim.dt)))
    return start, chunk.times, chunk.data["probes"], time.process_time() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=0.1, help="compared span, s (0.1)")
    args = ap.parse_args()
    model = linear_compressor()
    for method in ("rosw", "rk4"):   # load the kernels before anything is timed
        Simulation(model, method=method).advance(2)
    full, times, rk4, cpu_rk4 = run(model, "rk4", args.seconds, dt=8e-6)

    def reference(t):
        return exact_probes(full, t)[0]

    ref_rk4, sag = exact_probes(full, times)
    amplitude = float(np.abs(ref_rk4 - sag[:, None]).max())

    def error(x, ref):
        return float(np.abs(x - ref).max() / amplitude)

    print(f"linear compressor (TPB coefficients), API unbalance from rest, {args.seconds:g} s; "
          f"error = max |x − x_exact| / max dynamic excursion ({amplitude * 1e6:.2f} µm) over "
          "the four probes")
    print(f"{'run':52s} {'error':>9s} {'cpu s/s':>8s}")
    fast, t_f, p_f, cpu = run(model, "rosw", args.seconds)
    print(f"{'fast method (CB 2 kHz, rosw 1/6400 s, default)':52s} "
          f"{error(p_f, reference(t_f)):9.2e} {cpu / args.seconds:8.2f}")
    print(f"{'  its basis alone (exact on CB 2 kHz vs exact)':52s} "
          f"{error(exact_probes(fast, t_f)[0], reference(t_f)):9.2e}")
    print(f"{'  its step alone (rosw vs exact on CB 2 kHz)':52s} "
          f"{error(p_f, exact_probes(fast, t_f)[0]):9.2e}")
    for label, settings in (("fast method at 1/12800 s", {"dt": 1.0 / 12800.0}),
                            ("fast method at 1/25600 s", {"dt": 1.0 / 25600.0}),
                            ("fast method on a 4 kHz basis",
                             {"max_frequency": 2 * np.pi * 4000.0})):
        _, t_v, p_v, cpu = run(model, "rosw", args.seconds, **settings)
        print(f"{label:52s} {error(p_v, reference(t_v)):9.2e} {cpu / args.seconds:8.2f}")
    print(f"{'RK4 at 8 µs, full model (the paper)':52s} {error(rk4, ref_rk4):9.2e} "
          f"{cpu_rk4 / args.seconds:8.2f}")


if __name__ == "__main__":
    main()
