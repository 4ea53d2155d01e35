"""Reproduction of the paper's Section VI with the reconstructed compressor.

Runs the paper's CASE 1 (16x API unbalance at t = 3.0 s, tilting-pad bearings only) and
CASE 2 (32x at t = 0.2 s, with and without the Table 2 squeeze-film dampers), checks the
contact times against the time step, runs the variants that decide whether a pad touches the
journal, prints the tables of ``docs/paper_reproduction.md`` and writes its figures::

    python scripts/paper_study.py [--quick] [--out docs/figures/paper] [--only PART ...]

``--quick`` shortens every run (smoke test, about 4.5 min, figures to /tmp/paper_study_quick);
the parts are ``readings`` (the unbalance and bearing-model readings against the paper's
cases), ``case1``, ``steps1``, ``variants1``, ``checks1``, ``through1``, ``case2``,
``steps2``, ``variants2``, ``checks2``, ``through2`` (all of them: about 47 min on 2 shared
cores).  A run in which a journal or housing moves by more than half its clearance between two
recorded samples is labelled NOT PHYSICAL (a fast-method step accepted beyond its tolerance).
"""

from __future__ import annotations

import argparse
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

from .contact_study import part_case1, part_case2, part_checks, part_steps, part_variants
from .readings import part_readings
from .report import Study
from .through_case1 import part_through1
from .through_case2 import part_through2

ROOT = Path(__file__).resolve().parents[2]
"""The source tree (the report names its last commit of ``rotor_sim_ros/core``)."""

PARTS: dict[str, Callable[[Study], None]] = {
    "readings": part_readings,
    "case1": part_case1,
    "steps1": lambda study: part_steps(study, "case1"),
    "variants1": lambda study: part_variants(study, "case1"),
    "checks1": lambda study: part_checks(study, "case1"),
    "through1": part_through1,
    "case2": part_case2,
    "steps2": lambda study: part_steps(study, "case2"),
    "variants2": lambda study: part_variants(study, "case2"),
    "checks2": lambda study: part_checks(study, "case2"),
    "through2": part_through2,
}
"""The parts of the study in their order, each a function of the :class:`Study`."""


def main(argv: list[str] | None = None) -> int:
    """Command line entry point (see the module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="short runs (smoke test)")
    ap.add_argument("--out", type=Path, default=None,
                    help="figure directory (default docs/figures/paper; quick: "
                         "/tmp/paper_study_quick)")
    ap.add_argument("--only", nargs="+", choices=list(PARTS), default=list(PARTS),
                    help="parts to run")
    args = ap.parse_args(argv)
    out = args.out or (Path("/tmp/paper_study_quick") if args.quick else
                       ROOT / "docs" / "figures" / "paper")
    study = Study(out, args.quick)
    rev = subprocess.run(["git", "log", "-1", "--format=%h %cI", "--", "rotor_sim_ros/core"],
                         capture_output=True, text=True, cwd=ROOT)
    study.emit(f"# paper_study ({'quick' if args.quick else 'full'}), core at "
               f"{rev.stdout.strip() or 'unknown'}\n")
    wall0 = time.perf_counter()
    for part in args.only:
        t0 = time.perf_counter()
        PARTS[part](study)
        study.emit(f"[{part}: {time.perf_counter() - t0:.0f} s wall]\n")
    for p in study.figures:
        study.emit(f"wrote {p} ({p.stat().st_size / 1024:.0f} kB)")
    study.emit(f"total wall {time.perf_counter() - wall0:.0f} s")
    return 0
