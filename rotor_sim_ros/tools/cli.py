"""``rotor-sim``: offline simulation to ROS 2 MCAP bags, plots, modes and bearing coefficients.

Subcommands (``rotor-sim <command> --help`` for each; ``docs/offline.md``):

* ``simulate`` runs a model (and scenario) without a ROS graph and writes the topics the live
  simulator publishes to an MCAP bag, stamped with sim time;
* ``record`` writes the live simulator's topics from a running graph to such a bag;
* ``plot`` draws orbits, time histories, a spectrum and a waterfall from such a bag;
* ``modes`` prints the damped natural frequencies, log decrements and whirl directions;
* ``coefficients`` prints the 8 frequency-reduced coefficients of each tilting-pad bearing;
* ``sweep`` runs a sweep file's design on Dask, one bag and one index row per run.
* ``monitor`` runs a bag through the FFT node's monitoring code and writes its results to a bag;
* ``export`` writes a bag's streams and vectors as CSV, Parquet or ``.npz`` tables.

This module holds the parser, its argument types and :func:`main`; each subcommand runs in its
own module of :mod:`rotor_sim_ros.tools` (:data:`COMMANDS`), which :func:`main` imports only
when it is chosen.

Exit codes (:mod:`~rotor_sim_ros.tools.common`): 0 success, 2 bad arguments / model / scenario
/ file, 3 the simulation stopped on a contact or numerical failure (the bag holds everything up
to it), 130 interrupted by SIGINT and 143 by SIGTERM (the bag is closed properly and holds every
chunk computed so far).
"""

from __future__ import annotations

import argparse
import importlib
import math
import re
import sys
from collections.abc import Sequence

from ..core import run_config
from .common import (
    DEFAULT_CHUNK_DURATION,
    DEFAULT_DURATION,
    DEFAULT_SAMPLE_RATE,
    EXIT_FAILURE,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_USAGE,
    UsageError,
)

METHOD_NAMES = run_config.METHOD_NAMES
"""The integration methods (``--help`` and ``plot`` do not load the physics core)."""
COMMANDS = {"simulate": "simulate", "record": "record", "plot": "plot_command",
            "modes": "linear", "coefficients": "linear", "sweep": "sweep_command",
            "monitor": "monitor", "export": "export"}
"""The module of :mod:`rotor_sim_ros.tools` whose ``cmd_<command>`` runs each subcommand; only
the chosen one is imported, so that ``--help`` and ``plot`` do not load the physics core or
rclpy's node machinery."""


# -- argument types -----------------------------------------------------------------------------

def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number")
    return value


def _positive(text: str) -> float:
    value = _number(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number > 0")
    return value


def _non_negative(text: str) -> float:
    value = _number(text)
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number >= 0")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def _count(text: str) -> int:
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 1")
    return value


def _setting(name: str):
    """Argument type of a run setting: a number inside its range (:mod:`~..core.run_config`).

    The message is the simulator node's for the same parameter.
    """
    setting = run_config.SETTINGS[name]
    parse = _integer if isinstance(setting.default, int) else _number

    def checked(text: str) -> float | int:
        value = parse(text)
        problem = setting.problem(value)
        if problem:
            raise argparse.ArgumentTypeError(f"{value:g}: {problem}")
        return value

    checked.__name__ = name  # argparse names the type in some messages
    return checked


def _bounded_count(lo: int, hi: int):
    """Argument type of an integer in ``[lo, hi]``."""
    def checked(text: str) -> int:
        value = _integer(text)
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value}: must be in [{lo}, {hi}]")
        return value

    return checked


_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)$", re.IGNORECASE)


def join_negative_values(argv: Sequence[str]) -> list[str]:
    """Attach a negative number to the long option before it (``--dt -1e-6`` → ``--dt=-1e-6``).

    argparse takes ``-1e-6`` for an option (it knows only plain negative literals as values), so
    the option would be reported as missing its value instead of the value as out of range.
    """
    out: list[str] = []
    for token in argv:
        if out and _NEGATIVE_NUMBER.match(token) and out[-1].startswith("--") \
                and "=" not in out[-1]:
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


# -- parser -------------------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    """Build the ``rotor-sim`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="rotor-sim", description="Offline tools of rotor_sim_ros: simulate to ROS 2 MCAP "
        "bags, plot them, linear modes and bearing coefficients (docs/offline.md).",
        epilog="Exit codes: 0 ok, 2 bad arguments/model/scenario/file, 3 simulation stopped on "
        "contact or numerical failure, 130 interrupted.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    sim = sub.add_parser(
        "simulate", help="run a model offline and write the simulator's topics to an MCAP bag",
        description="Run MODEL (and SCENARIO) without a ROS graph and write exactly the topics "
        "the live simulator publishes (waveform topics, their latched /info, /clock, "
        "/diagnostics) to a ROS 2 MCAP bag. Every message is logged at the sim time of its "
        "chunk's end, so 'ros2 bag play --clock FILE.mcap' replays it in sim time.",
        epilog="MODEL and SCENARIO are shipped names (e.g. compressor8_tpb_sfd, case2_32x_sfd) "
        "or YAML files. Exit codes: 0 done, 2 bad arguments/model/scenario/output, 3 contact or "
        "numerical failure (bag closed with the valid data and an ERROR diagnostic), "
        "130 interrupted by SIGINT (bag closed with everything computed so far).")
    sim.add_argument("model", nargs="?", metavar="MODEL",
                     help="model name or file; may be omitted (or '-') when --scenario names "
                     "its model")
    sim.add_argument("--scenario", "-s", metavar="S",
                     help="scenario name or file (initial unbalance, timed events, duration)")
    sim.add_argument("--method", choices=METHOD_NAMES, default="rosw",
                     help="integrator: rosw (fast Rosenbrock-W, default) or rk4 (the paper's)")
    sim.add_argument("--dt", type=_positive, metavar="DT",
                     help="integrator step, s (default: 1/6400 for rosw, the model's for rk4)")
    sim.add_argument("--tolerance", type=_setting("tolerance"), metavar="TOL",
                     help="rosw's error tolerance per step, a fraction of each film's clearance "
                     f"(default {run_config.default('tolerance'):g}; smaller is slower and more "
                     "accurate where pads load and unload, docs/performance.md)")
    sim.add_argument("--duration", "-t", type=_positive, metavar="T",
                     help=f"sim time to run, s (default: the scenario's, else "
                     f"{DEFAULT_DURATION:g})")
    sim.add_argument("--sample-rate", type=_setting("sample_rate"), default=DEFAULT_SAMPLE_RATE,
                     metavar="HZ",
                     help=f"output sample rate, Hz (default {DEFAULT_SAMPLE_RATE:g})")
    sim.add_argument("--chunk-duration", type=_setting("chunk_duration"),
                     default=DEFAULT_CHUNK_DURATION,
                     metavar="S", help=f"sim time per published chunk, s (default "
                     f"{DEFAULT_CHUNK_DURATION:g})")
    sim.add_argument("--seed", type=_setting("seed"), default=run_config.default("seed"),
                     metavar="N",
                     help="seed of the probe noise (default 0)")
    sim.add_argument("--out", "-o", required=True, metavar="FILE.mcap", help="bag file to write")
    sim.add_argument("--force", "-f", action="store_true",
                     help="overwrite FILE.mcap if it exists")
    sim.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                     help="show a progress line on stderr (default: only on a terminal)")

    record = sub.add_parser(
        "record", help="record the live simulator's topics into an MCAP bag",
        description="Subscribe to the live simulator's topics (the waveform topics and their "
        "latched /info under NAMESPACE, /clock, /diagnostics) and write every message, as "
        "received, to a ROS 2 MCAP bag in the layout of 'rotor-sim simulate'. Messages are "
        "logged at the recorder's sim time (from /clock; latched descriptions received before "
        "the first /clock at 0) unless --system-time. Stops on Ctrl-C (exit 0) or after "
        "--duration seconds of wall time.")
    record.add_argument("--out", "-o", required=True, metavar="FILE.mcap",
                        help="bag file to write")
    record.add_argument("--force", "-f", action="store_true",
                        help="overwrite FILE.mcap if it exists")
    record.add_argument("--namespace", default="", metavar="NS",
                        help="namespace of the simulator's data topics (default: none)")
    record.add_argument("--duration", "-t", type=_positive, metavar="T",
                        help="stop after T seconds of wall time (default: at Ctrl-C)")
    record.add_argument("--system-time", action="store_true",
                        help="log messages at the system time instead of sim time")

    plot = sub.add_parser(
        "plot", help="draw orbits, time histories, spectrum and waterfall from a bag",
        description="Read a bag written by 'rotor-sim simulate' (or recorded from the live "
        "simulator) and write PNGs: bearing, node and damper-housing orbits with their "
        "clearance circles, probe, bearing-force and pad time histories, a probe spectrum and "
        "a waterfall. Prints the files written.")
    plot.add_argument("bag", metavar="FILE.mcap", help="the bag to read")
    plot.add_argument("--out", "-o", required=True, metavar="DIR",
                      help="directory for the PNGs (created if missing)")
    plot.add_argument("--probe", metavar="NAME",
                      help="probe for the spectrum and waterfall (default: the first)")
    plot.add_argument("--t0", type=_non_negative, metavar="T", help="start time, s")
    plot.add_argument("--t1", type=_positive, metavar="T", help="end time, s")
    plot.add_argument("--dpi", type=_bounded_count(10, 1200), default=110,
                      help="resolution, dots per inch, 10-1200 (default 110)")
    _add_spectrum_units(plot)

    for name, what in (("modes", "damped natural frequencies (Hz, rpm), log decrements and "
                        "whirl directions of the linearised system"),
                       ("coefficients", "the 8 frequency-reduced stiffness and damping "
                        "coefficients of each tilting-pad bearing (SI)")):
        p = sub.add_parser(name, help=what.split(" of ")[0] if name == "modes" else
                           "8 stiffness/damping coefficients per bearing",
                           description=f"Print {what}, about the static equilibrium at the "
                           "given speed (default: the model's).")
        p.add_argument("model", metavar="MODEL", help="model name or file")
        speed = p.add_mutually_exclusive_group()
        speed.add_argument("--speed", type=_positive, metavar="RAD_S",
                           help="shaft speed, rad/s")
        speed.add_argument("--rpm", type=_positive, metavar="N", help="shaft speed, rpm")
        p.add_argument("--json", action="store_true",
                       help="print the core's as_dict() data as JSON instead of a table")
        if name == "modes":
            p.add_argument("--n-modes", type=_count, default=12, metavar="N",
                           help="number of modes, lowest first (default 12)")
            _add_campbell(p)
        else:
            p.add_argument("--whirl-ratio", type=_positive, default=1.0, metavar="R",
                           help="whirl frequency / shaft speed of the pad condensation "
                           "(default 1: synchronous)")
    sweep = sub.add_parser(
        "sweep", help="run a sweep of many labelled runs on Dask, one bag per run",
        description="Read SPEC.yaml (a base model and scenario, the factors to vary and the "
        "design: grid, random or latin_hypercube; docs/sweep.md), check every run, and run "
        "those that have no bag in DIR yet on a Dask cluster: DIR/runs/<run id>.mcap per run "
        "(the simulator's topics and /run_parameters) and DIR/index.parquet (run id, factor "
        "values, outcome completed|contact|failed with its message, wall time, real-time "
        "factor). Run again to resume; Ctrl-C stops after the runs in progress (twice: at "
        "once), leaving complete bags and a consistent index.",
        epilog="Exit codes: 0 done (failed runs are recorded in the index, not fatal), 2 bad "
        "arguments, sweep, model or scenario, or no cluster, 130/143 interrupted by SIGINT/"
        "SIGTERM.")
    sweep.add_argument("spec", metavar="SPEC.yaml", help="the sweep file")
    sweep.add_argument("--out", "-o", required=True, metavar="DIR",
                       help="directory of the bags and the index (created if missing)")
    sweep.add_argument("--scheduler", metavar="tcp://HOST:8786",
                       help="run on the Dask cluster of this scheduler (default: a local "
                       "cluster)")
    sweep.add_argument("--workers", type=_count, metavar="N",
                       help="worker processes of the local cluster (default: one per core)")
    sweep.add_argument("--bags", choices=("shared", "client"),
                       help="shared: workers write into DIR (the same path on every worker; "
                       "default for the local cluster); client: workers send each bag back "
                       "(default with --scheduler)")
    sweep.add_argument("--dry-run", action="store_true",
                       help="check and list the runs (id, done or to run, factor values) "
                       "without running them")
    sweep.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                       help="show a progress line on stderr (default: only on a terminal)")
    _add_monitor(sub)
    _add_export(sub)
    return parser


def _add_campbell(modes: argparse.ArgumentParser) -> None:
    """Add the Campbell diagram options of ``modes``."""
    modes.add_argument("--campbell", metavar="FILE.png",
                       help="also write the Campbell diagram (modes over a speed sweep, rotor "
                       "and pad modes apart, 1X/2X lines) and print the critical speeds")
    modes.add_argument("--max-rpm", type=_positive, metavar="N",
                       help="top of the Campbell sweep, rpm (default 1.2 x the model's speed)")
    modes.add_argument("--points", type=_bounded_count(2, 200), default=16, metavar="N",
                       help="speeds of the Campbell sweep, 2-200 (default 16)")


def _add_spectrum_units(plot: argparse.ArgumentParser) -> None:
    """Add the spectra's axis options of ``plot``."""
    plot.add_argument("--freq-units", choices=("hz", "cpm", "orders"), default="hz",
                      help="frequency axis of the spectra: Hz, cycles per minute or orders of "
                      "running speed (default hz; waterfall and cascade: hz or cpm)")
    plot.add_argument("--amplitude", choices=("linear", "log"), default="linear",
                      help="amplitude axis of the spectra, Bode and trend (default linear)")


def _add_monitor(sub: argparse._SubParsersAction) -> None:
    """Add the ``monitor`` subcommand: the FFT node's parameters as options."""
    p = sub.add_parser(
        "monitor", help="run a bag through the FFT node's monitoring code into a bag",
        description="Feed the probes and keyphasor chunks of FILE.mcap, in file order, to the "
        "code the live FFT node runs and write what it would publish (spectrum, full_spectrum, "
        "vectors, orbits with their latched /info, and /diagnostics with the API 617 alarm "
        "levels) to OUT.mcap. The options are the FFT node's parameters, with their ranges "
        "and defaults (docs/fft.md).")
    p.add_argument("bag", metavar="FILE.mcap", help="the bag to read (simulate or record)")
    p.add_argument("--out", "-o", required=True, metavar="OUT.mcap", help="bag file to write")
    p.add_argument("--force", "-f", action="store_true", help="overwrite OUT.mcap if it exists")
    p.add_argument("--lines", type=_integer, metavar="N",
                   help="spectral lines from DC to fmax, 100-6400 (default 800)")
    p.add_argument("--fmax", type=_number, metavar="HZ",
                   help="upper frequency, Hz, 1-1e6 (default 1000)")
    p.add_argument("--window", metavar="W", help="hann, flattop or rectangular (default hann)")
    p.add_argument("--overlap", type=_number, metavar="F",
                   help="fraction of a block shared with the next, 0-0.9 (default 0.5)")
    p.add_argument("--averaging", metavar="A",
                   help="none, linear, exponential or peak_hold (default none)")
    p.add_argument("--averages", type=_integer, metavar="N",
                   help="spectra per average, 1-1000 (default 8)")
    p.add_argument("--scaling", metavar="S",
                   help="peak, peak_to_peak or rms (default peak_to_peak)")
    p.add_argument("--orders", type=_positive, nargs="+", metavar="X",
                   help="orders of running speed for vectors and orbits (default 0.5 1 2)")
    p.add_argument("--alarm-limit", type=_number, metavar="M",
                   help="direct pk-pk alarm limit, m, 0-0.01; 0 = API 617 (default)")
    p.add_argument("--danger-limit", type=_number, metavar="M",
                   help="direct pk-pk danger limit, m, 0-0.01; 0 = 1.5 x alarm (default)")


def _add_export(sub: argparse._SubParsersAction) -> None:
    """Add the ``export`` subcommand."""
    p = sub.add_parser(
        "export", help="write a bag's streams and vectors as CSV, Parquet or .npz tables",
        description="Write one table per waveform topic (probes, keyphasor, journal, "
        "bearing_forces, pads, dampers, nodes; a row per sample) and the vectors and orbits "
        "(a row per block and probe; the bag's own, or computed with the FFT node's defaults) "
        "to DIR/<topic>.<format>. Columns carry their SI unit: time_s, left_x_m, "
        "shaft_speed_rad_per_s, 1X_phase_lag_rad.")
    p.add_argument("bag", metavar="FILE.mcap", help="the bag to read")
    p.add_argument("--format", choices=("csv", "parquet", "npz"), required=True,
                   help="table format")
    p.add_argument("--out", "-o", required=True, metavar="DIR",
                   help="directory for the tables (created if missing)")
    p.add_argument("--force", "-f", action="store_true", help="overwrite existing tables")
    p.add_argument("--t0", type=_non_negative, metavar="T", help="start time, s")
    p.add_argument("--t1", type=_positive, metavar="T", help="end time, s")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``rotor-sim`` command line; returns the exit code."""
    argv = join_negative_values(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2, message already printed)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    args.argv = argv
    try:
        command = importlib.import_module(f".{COMMANDS[args.command]}", __package__)
        return getattr(command, f"cmd_{args.command}")(args)
    except UsageError as exc:
        print(f"rotor-sim {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"rotor-sim {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except MemoryError:  # the sizes are checked first; a tighter limit (ulimit, cgroup) remains
        print(f"rotor-sim {args.command}: error: out of memory (a process memory limit "
              "lower than the memory available?); a bag written so far is closed",
              file=sys.stderr)
        return EXIT_FAILURE
    except BrokenPipeError:
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
