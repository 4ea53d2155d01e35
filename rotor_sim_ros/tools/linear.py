"""``rotor-sim modes`` and ``coefficients``: the linearised system of a model, printed."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from ..core.linearize import (
    bearing_coefficients,
    campbell,
    modal_analysis,
    refine_critical_speed,
)
from ..core.system import RotorSystem
from .common import EXIT_OK, UsageError
from .inputs import load_inputs

RPM = 60.0 / (2.0 * math.pi)


def _speed_arg(args: argparse.Namespace) -> float | None:
    if args.rpm is not None:
        return args.rpm * 2.0 * math.pi / 60.0
    return args.speed


def _system(args: argparse.Namespace):
    model, _, _ = load_inputs(args.model, None)
    return model, RotorSystem(model)


def cmd_modes(args: argparse.Namespace) -> int:
    """Run ``rotor-sim modes``."""
    model, system = _system(args)
    try:
        modes = modal_analysis(system, speed=_speed_arg(args), n_modes=args.n_modes)
    except (ValueError, RuntimeError) as exc:  # numpy's LinAlgError is a ValueError
        raise UsageError(f"modal analysis of {model.name!r} failed: {exc}") from None
    if args.json:
        print(json.dumps(modes.as_dict(), indent=2))
        return EXIT_OK
    speed = modes.speed
    print(f"model {model.name}: damped modes at {speed:.2f} rad/s "
          f"({speed * 60 / (2 * math.pi):.0f} rpm), linearised about the static equilibrium")
    print(f"{'mode':>4}  {'f (Hz)':>10}  {'f (rpm)':>10}  {'order':>6}  {'log dec':>8}  "
          f"{'zeta':>7}  {'whirl':<8}  kind")
    for i, (f, ld, z, w, kind, where) in enumerate(zip(
            modes.frequency_hz, modes.log_decrement, modes.damping_ratio, modes.whirl,
            modes.kind, modes.location, strict=True)):
        order = f * 2 * math.pi / speed if speed > 0 else float("nan")
        print(f"{i + 1:>4}  {f:>10.3f}  {f * 60:>10.1f}  {order:>6.3f}  {ld:>8.4f}  "
              f"{z:>7.4f}  {w:<8}  {kind}{f' ({where})' if where else ''}")
    if not len(modes.frequency):
        print("(no oscillatory modes found)")
    if args.campbell is not None:
        _campbell(args, model, system)
    return EXIT_OK


def _campbell(args: argparse.Namespace, model, system: RotorSystem) -> None:
    """Write the Campbell diagram of ``--campbell`` and print the critical speeds."""
    from .diagnostic_plots import campbell_plot

    out = Path(args.campbell)
    if out.suffix != ".png":
        raise UsageError(f"--campbell {out}: the file name must end in .png")
    if not out.parent.is_dir():
        raise UsageError(f"--campbell {out}: directory {out.parent} does not exist")
    top = (args.max_rpm * 2 * math.pi / 60) if args.max_rpm is not None else 1.2 * model.speed
    speeds = np.linspace(top / args.points, top, args.points)
    data = campbell(system, speeds, args.n_modes)
    for w, reason in data.failed:
        print(f"note: no equilibrium at {w * RPM:.0f} rpm ({reason}); left out")
    crit, notes = [], []
    for w in data.critical_speeds():
        try:
            crit.append(refine_critical_speed(system, w, n_modes=args.n_modes))
        except ValueError as exc:
            crit.append(float(w))
            notes.append(f"{w * RPM:.0f} rpm is the sweep's estimate ({exc})")
    try:
        campbell_plot(data, model.name, crit).savefig(out, dpi=110)
    except OSError as exc:
        raise UsageError(f"--campbell {out}: cannot write the figure: {exc}") from None
    found = ", ".join(f"{w * RPM:.0f} rpm" for w in crit) or "none in the sweep"
    for note in notes:
        print(f"note: {note}")
    print(f"{out}: Campbell diagram, {args.points} speeds up to {top * RPM:.0f} rpm; "
          f"critical speeds (forward rotor modes, undamped natural frequency = 1X, refined "
          f"to 0.1 %): {found}")


def cmd_coefficients(args: argparse.Namespace) -> int:
    """Run ``rotor-sim coefficients``."""
    model, system = _system(args)
    try:
        coefs = bearing_coefficients(system, speed=_speed_arg(args),
                                     whirl_ratio=args.whirl_ratio)
    except (ValueError, RuntimeError) as exc:
        raise UsageError(f"bearing coefficients of {model.name!r} failed: {exc}") from None
    if args.json:
        print(json.dumps([c.as_dict() for c in coefs], indent=2))
        return EXIT_OK
    if not coefs:
        print(f"model {model.name}: no tilting-pad bearings")
        return EXIT_OK
    for c in coefs:
        d = c.as_dict()
        print(f"bearing {c.support}: speed {c.speed:.2f} rad/s "
              f"({c.speed * 60 / (2 * math.pi):.0f} rpm), pads condensed at whirl "
              f"{c.whirl:.2f} rad/s; static film force on the journal "
              f"({c.load[0]:.4g}, {c.load[1]:.4g}) N")
        print(f"  {'':3}{'K (N/m)':^28}   {'C (N*s/m)':^28}".rstrip())
        print(f"  {'':3}{'x':>14}{'y':>14}   {'x':>14}{'y':>14}")
        for r in "xy":
            print(f"  {r:<3}{d['k' + r + 'x']:>14.5g}{d['k' + r + 'y']:>14.5g}   "
                  f"{d['c' + r + 'x']:>14.5g}{d['c' + r + 'y']:>14.5g}")
    print("force on the journal f = -K (x, y) - C (x', y'); rows/columns x (horizontal), "
          "y (vertical, up)")
    return EXIT_OK
