"""``rotor-sim export``: a bag's streams and vectors as tables (CSV, Parquet or NumPy ``.npz``).

One table per waveform topic (``probes``, ``keyphasor``, ``journal``, ``bearing_forces``,
``pads``, ``dampers``, ``nodes``): a row per sample, columns ``sample_index``, ``time_s`` and
one per channel named ``<channel>_<unit>``. The simulator's ``ground_truth``: a row per chunk
and fault (:func:`truth_table`). One table each for the FFT node's ``vectors`` and
``orbits``: a row per block and probe (pair), columns ``sequence``, ``t_start_s``, ``t_end_s``,
``speed_rad_per_s``, ``channel`` and the fields with their units. The vectors and orbits are
the bag's own (a ``rotor-sim monitor`` bag) or, for a simulator bag, computed with the FFT
node's defaults by :func:`~rotor_sim_ros.tools.monitor.monitor_scan`. Values are SI.
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np

from ..messages.ground_truth import truth_span
from ..messages.spectrum import TableInfo, unpack_result
from ..messages.waveform import LayoutError
from ..monitoring import MonitorConfig
from .bag import BagError, BagScan, read_streams, scan_bag
from .common import EXIT_OK, UsageError
from .monitor import find_input, monitor_scan

FORMATS = ("csv", "parquet", "npz")
TABLE_KINDS = ("vectors", "orbits")
_UNIT_WORDS = {"/": "_per_", "*": "_", "·": "_", "^": "", "²": "2", "³": "3", " ": ""}


def unit_suffix(unit: str) -> str:
    """Column-name suffix of an SI unit: ``m`` → ``_m``, ``rad/s`` → ``_rad_per_s``.

    ``N*m`` and ``N·m`` → ``_N_m``; dimensionless (``1`` or empty) → no suffix.
    """
    if unit in ("", "1"):
        return ""
    for old, new in _UNIT_WORDS.items():
        unit = unit.replace(old, new)
    return "_" + unit


Table = dict[str, np.ndarray]
"""Column name → values (one row per element)."""


def waveform_tables(path: Path, t0: float | None = None, t1: float | None = None
                    ) -> dict[str, Table]:
    """Return one table per waveform topic of the bag, named after its last component.

    A bag with the simulator's ground truth also gets the ``ground_truth`` table
    (:func:`truth_table`).
    """
    rec = read_streams(path, t0, t1)
    tables = {}
    for topic, stream in rec.streams.items():
        table: Table = {"sample_index": stream.index.astype(np.int64), "time_s": stream.times}
        for name, unit, values in zip(stream.channels, stream.units, stream.data, strict=True):
            table[name + unit_suffix(unit)] = values
        tables[topic.rsplit("/", 1)[-1]] = table
    for topic, truths in rec.truths.items():
        tables[topic.rsplit("/", 1)[-1]] = truth_table(truths)
    return tables


TRUTH_FLOATS = (("severity", "1"), ("contact_fraction", "1"), ("min_gap", "m"),
                ("max_normal_force", "N"), ("force", "N"), ("stiffness_loss", "1"),
                ("tilt_pk_pk", "rad"), ("pivot_pk_pk", "m"), ("min_film", "m"),
                ("housing_pk_pk", "m"), ("pedestal_pk_pk", "m"))
"""Per-fault values of the ground truth (``docs/topics.md``) and their units."""
TRUTH_FILMS = (("min_pad_film", "m"), ("min_damper_film", "m"), ("pad_contact_fraction", ""),
               ("damper_contact_fraction", ""), ("max_pad_tilt_pk_pk", "rad"))
TRUTH_STABILITY = (("log_decrement", ""), ("frequency", "Hz"), ("whirl_ratio", ""))
"""The truth's ``stability`` (journal bearings), as columns ``stability_<name>``."""


def _location(location: dict) -> str:
    return " ".join(f"{k}={v}" for k, v in sorted(location.items()))


def truth_table(truths: list[dict]) -> Table:
    """Return the ground-truth table: one row per chunk and fault.

    Columns ``sequence``, ``first_index``, ``n_samples``, ``t_start_s``, ``t_end_s`` (the
    chunk's first and last output sample), ``t0_s`` (its integration start), ``healthy``,
    ``fault``, ``kind``, ``location`` (``node=4``), ``active``, ``whirl``, then
    :data:`TRUTH_FLOATS`, :data:`TRUTH_FILMS` and :data:`TRUTH_STABILITY` with their units
    (``min_gap_m``, ``max_normal_force_N``, ``stability_frequency_Hz``), and ``film_contacts``
    (the films that touched, each as ``left/pad2=0.19``: its fraction of the chunk's samples).
    A value a fault's kind does not have is NaN (``whirl``: empty), and so is the stability of
    a model without journal bearings.
    A chunk without faults (a healthy run) has one row with empty ``fault`` and ``kind``.
    """
    rows = []
    for t in truths:
        start, end = truth_span(t)
        chunk = {"sequence": t["sequence"], "first_index": t["first_index"], "n_samples": t["n"],
                 "t_start_s": start, "t_end_s": end, "t0_s": t["t0"], "healthy": t["healthy"]}
        films = {name + unit_suffix(unit): _float(t["films"].get(name))
                 for name, unit in TRUTH_FILMS}
        films["film_contacts"] = " ".join(f"{c['film']}={c['fraction']:.4g}"
                                          for c in t["films"].get("contacts", []))
        stability = t.get("stability") or {}
        films.update({"stability_" + name + unit_suffix(unit): _float(stability.get(name))
                      for name, unit in TRUTH_STABILITY})
        for f in t["faults"] or [None]:
            f = f or {}
            row = {**chunk, "fault": f.get("name", ""), "kind": f.get("kind", ""),
                   "location": _location(f.get("location", {})),
                   "active": bool(f.get("active", False)), "whirl": f.get("whirl", "")}
            row.update({name + unit_suffix(unit): _float(f.get(name))
                        for name, unit in TRUTH_FLOATS})
            rows.append({**row, **films})
    names = ["sequence", "first_index", "n_samples", "t_start_s", "t_end_s", "t0_s", "healthy",
             "fault", "kind", "location", "active", "whirl",
             *(n + unit_suffix(u) for n, u in TRUTH_FLOATS + TRUTH_FILMS), "film_contacts",
             *("stability_" + n + unit_suffix(u) for n, u in TRUTH_STABILITY)]
    kinds = {"sequence": np.int64, "first_index": np.int64, "n_samples": np.int64,
             "healthy": bool, "active": bool, "fault": str, "kind": str, "location": str,
             "whirl": str, "film_contacts": str}
    return {n: np.array([r[n] for r in rows], dtype=kinds.get(n, float)) for n in names}


def _float(value: object) -> float:
    return math.nan if value is None else float(value)


def result_tables(scan: BagScan, t0: float | None = None, t1: float | None = None
                  ) -> dict[str, Table]:
    """Return the ``vectors`` and ``orbits`` tables of the bag, or computed from its probes.

    A bag without result topics but with ``probes`` and ``keyphasor`` is run through the FFT
    node's code with its default settings; a bag with neither gives no tables. Blocks are kept
    when they lie within ``[t0, t1]`` (s; ``None``: unbounded).
    """
    messages: dict[str, list] = {k: [] for k in TABLE_KINDS}
    infos: dict[str, str] = {}
    own = [t for t in scan.arrays if t.rsplit("/", 1)[-1] in TABLE_KINDS]
    if own:
        for topic in own:
            kind = topic.rsplit("/", 1)[-1]
            messages[kind] = [m for _, m in scan.arrays[topic]]
            if f"{topic}/info" in scan.strings:
                infos[kind] = scan.strings[f"{topic}/info"][0][1]
    else:
        try:
            find_input(scan)
        except UsageError:
            return {}
        for topic, _, msg in monitor_scan(scan, MonitorConfig()):
            parts = topic.split("/")
            if parts[-1] == "info" and parts[-2] in TABLE_KINDS:
                infos[parts[-2]] = msg.data
            elif parts[-1] in TABLE_KINDS:
                messages[parts[-1]].append(msg)
    tables = {}
    for kind, msgs in messages.items():
        if kind not in infos:
            continue
        info = TableInfo.from_json(infos[kind])
        frames = [f for f in (unpack_result(kind, m, info) for m in msgs)
                  if (t0 is None or f.t_start >= t0) and (t1 is None or f.t_end <= t1)]
        rows = len(info.channels)
        table: Table = {
            "sequence": np.repeat([f.sequence for f in frames], rows).astype(np.int64),
            "t_start_s": np.repeat([f.t_start for f in frames], rows),
            "t_end_s": np.repeat([f.t_end for f in frames], rows),
            "speed_rad_per_s": np.repeat([f.aux for f in frames], rows),
            "channel": np.tile(np.array(info.channels), len(frames)),
        }
        values = (np.concatenate([f.values for f in frames]) if frames
                  else np.zeros((0, len(info.fields))))
        for k, (name, unit) in enumerate(zip(info.fields, info.units, strict=True)):
            table[name + unit_suffix(unit)] = values[:, k]
        tables[kind] = table
    return tables


def write_table(table: Table, path: Path, fmt: str) -> None:
    """Write one table as ``csv`` (header row; floats as ``repr``), ``parquet`` or ``npz``."""
    if fmt == "csv":
        with open(path, "w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(table)
            columns = [c.tolist() for c in table.values()]
            writer.writerows(zip(*columns, strict=True))
    elif fmt == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq
        pq.write_table(pa.table({k: pa.array(v) for k, v in table.items()}), path)
    else:
        np.savez_compressed(path, **table)


def cmd_export(args: argparse.Namespace) -> int:
    """Run ``rotor-sim export``."""
    path = Path(args.bag)
    if not path.is_file():
        raise UsageError(f"bag {path} does not exist (or is not a file)")
    if args.t0 is not None and args.t1 is not None and args.t1 <= args.t0:
        raise UsageError(f"--t1 {args.t1} must be greater than --t0 {args.t0}")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} is a file, not a directory")
    try:
        tables = waveform_tables(path, args.t0, args.t1)
        tables.update(result_tables(scan_bag(path), args.t0, args.t1))
    except (BagError, LayoutError) as exc:
        raise UsageError(str(exc)) from None
    if not tables:
        raise UsageError(f"{path}: no waveform or vector topics to export")
    targets = {name: out / f"{name}.{args.format}" for name in tables}
    existing = [str(p) for p in targets.values() if p.exists()]
    if existing and not args.force:
        raise UsageError(f"--out {out}: {', '.join(existing)} exist; refusing to overwrite "
                         "them (use --force)")
    try:
        out.mkdir(parents=True, exist_ok=True)
        for name, table in tables.items():
            write_table(table, targets[name], args.format)
            print(targets[name])
    except OSError as exc:
        raise UsageError(f"--out {out}: cannot write the tables: {exc}") from None
    return EXIT_OK
