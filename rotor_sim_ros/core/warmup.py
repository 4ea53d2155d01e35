"""Compile and cache every numba kernel once (``python -m rotor_sim_ros.core.warmup``).

The kernels are compiled with ``cache=True``; the cache keys on argument types, so a small
built-in model that has a tilting-pad bearing, a squeeze-film damper, a linear bearing and an
unbalance exercises every specialisation the shipped models use.  ``make`` runs this once after
installing, so the first simulator start does not pay the compilation.
"""

from __future__ import annotations

import time

import numpy as np

from .model import LinearBearing, Model, Support, Unbalance
from .rotor import Rotor
from .shaft import Disk, ShaftElement
from .squeeze_film import SqueezeFilmDamper
from .tilting_pad import Pad, TiltingPadBearing


def tiny_model() -> Model:
    """Build a tiny rotor exercising every kernel specialisation."""
    z = (0.0, 0.1, 0.2, 0.3, 0.4)
    els = tuple(ShaftElement(0.1, 0.05, 0.0, 2.1e11, 8.1e10, 7800.0) for _ in range(4))
    pads = tuple(Pad(np.pi / 4 + k * np.pi / 2, np.deg2rad(70), 0.5, 0.0, 0.3, 1e-4, 2e8, 100.0,
                     50.0, 0.05) for k in range(4))
    brg = TiltingPadBearing(0, 0.05, 0.025, 5e-5, 0.02, 860.0, pads, n_elements=8)
    sfd = SqueezeFilmDamper(0, 0.08, 0.02, 2e-4, 0.03, 3.0, n_elements=12,
                            centering_stiffness=1e6)
    sup = (Support("a", tilting_pad=brg, damper=sfd),
           Support("b", linear=LinearBearing(4, 1e7, 0.0, 0.0, 1e7, 1e3, 0.0, 0.0, 1e3)))
    return Model("tiny", "warm-up model", Rotor(z, els, (Disk(2, 5.0, 0.01, 0.02),)), sup, 300.0,
                 (Unbalance(2, 1e-5),), (), dt=1e-5)


def main() -> None:
    """Compile the kernels of every integration method and the output stage."""
    from .output import OutputStage
    from .simulation import METHODS, Simulation

    t0 = time.perf_counter()
    model = tiny_model()
    for method in METHODS:
        sim = Simulation(model, method=method)
        out = OutputStage(sim)
        out.process(sim.advance(20))
    print(f"rotor_sim_ros: numba kernels compiled and cached in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
