"""``rotor-sim plot``: the PNGs of a bag (figures from :mod:`~rotor_sim_ros.tools.plots`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..messages.waveform import LayoutError
from .bag import BagError, MissingDataError, read_streams
from .common import EXIT_OK, UsageError
from .plots import PlotError, build_figures, save_figures


def cmd_plot(args: argparse.Namespace) -> int:
    """Run ``rotor-sim plot``."""
    path = Path(args.bag)
    if not path.is_file():
        raise UsageError(f"bag {path} does not exist (or is not a file)")
    if args.t0 is not None and args.t1 is not None and args.t1 <= args.t0:
        raise UsageError(f"--t1 {args.t1} must be greater than --t0 {args.t0}")
    try:
        rec = read_streams(path, args.t0, args.t1, ground_truth=False)  # waveforms only
    except (BagError, LayoutError) as exc:
        raise UsageError(str(exc)) from None
    if rec.truncated:
        print(f"rotor-sim plot: note: {rec.truncated}", file=sys.stderr)
    if not rec.streams:
        raise UsageError(f"{path}: no waveform topics (Float64MultiArray) in the bag")
    empty = [t for t, s in rec.streams.items() if s.data.shape[1] == 0]
    if len(empty) == len(rec.streams):
        raise UsageError(f"{path}: no samples in the selected time range")
    try:
        figures = build_figures(rec, probe=args.probe, freq_units=args.freq_units,
                                log=args.amplitude == "log")
    except (MissingDataError, PlotError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    try:
        written = save_figures(figures, args.out, dpi=args.dpi)
    except OSError as exc:
        raise UsageError(f"--out {args.out}: cannot write the figures: {exc}") from None
    for path_written in written:
        print(path_written)
    return EXIT_OK
