"""Spectra, full spectra, order vectors and orbits as ``std_msgs/Float64MultiArray``.

Layout (``docs/fft.md``), the pattern of :mod:`.waveform`:

* ``layout.dim[0] = (row_label, R, R·K)``, ``layout.dim[1] = (col_label, K, K)`` with the labels
  of :data:`KINDS`: ``spectrum`` ("channel", "frequency"), ``full_spectrum`` ("pair",
  "frequency"), ``vectors`` ("channel", "field"), ``orbits`` ("pair", "field");
* ``layout.data_offset = HEADER_LEN``: the first ``HEADER_LEN`` values of ``data`` are the
  header ``(layout_version, sequence, t_start, t_end, n_rows, n_cols, info_id, aux)``; then the
  values row-major (``data[H + r·K + k]``);
* ``t_start``, ``t_end``: sim times (s) of the first and last input sample behind the values
  (for averaged spectra, of the earliest block in the average);
* ``aux``: the number of spectra in the average (``spectrum``, ``full_spectrum``) or the mean
  shaft speed over the block in rad/s (``vectors``, ``orbits``);
* ``info_id``: CRC-32 of the JSON description latched on ``<topic>/info``
  (:class:`SpectrumInfo` or :class:`TableInfo`): row names, units, frequency axis or fields,
  scaling, window, averaging.

Values are SI (m, rad, Hz); vectors may hold NaN where an order is undefined.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
from std_msgs.msg import Float64MultiArray

from ..monitoring import ConditionMonitor, MonitorResult
from ..monitoring.spectrum import scale_peak
from .waveform import (
    HEADER_LEN,
    LAYOUT_VERSION,
    ChannelInfo,
    LayoutError,
    TopicDescription,
    pack_array,
    unpack_array,
)

H_VERSION, H_SEQ, H_T_START, H_T_END, H_ROWS, H_COLS, H_INFO, H_AUX = range(HEADER_LEN)

#: Dimension labels (rows, columns) of each message kind.
KINDS = {
    "spectrum": ("channel", "frequency"),
    "full_spectrum": ("pair", "frequency"),
    "vectors": ("channel", "field"),
    "orbits": ("pair", "field"),
}


def _canonical(d: dict) -> str:
    return json.dumps(d, sort_keys=True)


def _parse(text: str, kinds: Sequence[str]) -> dict:
    try:
        d = json.loads(text)
        if d.get("kind") not in kinds:
            raise ValueError(f"kind {d.get('kind')!r} is not one of {list(kinds)}")
    except (ValueError, AttributeError) as exc:
        raise LayoutError(f"bad description: {exc}") from exc
    return d


@dataclass(frozen=True)
class SpectrumInfo(TopicDescription):
    """Description of a ``spectrum`` or ``full_spectrum`` topic (sent on ``<topic>/info``).

    Line ``k`` is at ``f0 + k·df`` Hz; a one-sided spectrum has ``lines + 1`` lines from DC, a
    full spectrum ``2·lines + 1`` from ``-lines·df`` (positive = forward whirl).
    """

    kind: str
    channels: tuple[str, ...]
    units: tuple[str, ...]
    f0: float
    df: float
    lines: int
    scaling: str
    window: str
    averaging: str
    averages: int
    overlap: float
    block_samples: int
    sample_interval: float
    enbw_bins: float
    amplitude_correction: float
    extra: tuple[tuple[str, object], ...] = ()

    @property
    def n_bins(self) -> int:
        """Number of lines per row."""
        return self.lines + 1 if self.kind == "spectrum" else 2 * self.lines + 1

    @property
    def frequencies(self) -> np.ndarray:
        """Frequency of each line, Hz."""
        return self.f0 + self.df * np.arange(self.n_bins)

    def to_json(self) -> str:
        """Canonical JSON text of the description."""
        d = {"kind": self.kind, "layout_version": LAYOUT_VERSION, "channels": list(self.channels),
             "units": list(self.units), "f0": self.f0, "df": self.df, "lines": self.lines,
             "n_bins": self.n_bins, "scaling": self.scaling, "window": self.window,
             "averaging": self.averaging, "averages": self.averages, "overlap": self.overlap,
             "block_samples": self.block_samples, "sample_interval": self.sample_interval,
             "enbw_bins": self.enbw_bins, "amplitude_correction": self.amplitude_correction}
        d.update(dict(self.extra))
        return _canonical(d)

    @classmethod
    def from_json(cls, text: str) -> SpectrumInfo:
        """Parse a description; raises :class:`LayoutError` if fields are missing."""
        d = _parse(text, ("spectrum", "full_spectrum"))
        try:
            info = cls(d.pop("kind"), tuple(d.pop("channels")), tuple(d.pop("units")),
                       float(d.pop("f0")), float(d.pop("df")), int(d.pop("lines")),
                       str(d.pop("scaling")), str(d.pop("window")), str(d.pop("averaging")),
                       int(d.pop("averages")), float(d.pop("overlap")),
                       int(d.pop("block_samples")), float(d.pop("sample_interval")),
                       float(d.pop("enbw_bins")), float(d.pop("amplitude_correction")))
        except (KeyError, TypeError, ValueError) as exc:
            raise LayoutError(f"bad spectrum description: {exc}") from exc
        d.pop("layout_version", None)
        d.pop("n_bins", None)
        if len(info.channels) != len(info.units):
            raise LayoutError(f"{len(info.channels)} channels but {len(info.units)} units")
        return replace(info, extra=tuple(sorted(d.items())))


@dataclass(frozen=True)
class TableInfo(TopicDescription):
    """Description of a ``vectors`` or ``orbits`` topic: rows, and a name and unit per field."""

    kind: str
    channels: tuple[str, ...]
    fields: tuple[str, ...]
    units: tuple[str, ...]
    scaling: str
    orders: tuple[float, ...]
    extra: tuple[tuple[str, object], ...] = ()

    def to_json(self) -> str:
        """Canonical JSON text of the description."""
        d = {"kind": self.kind, "layout_version": LAYOUT_VERSION, "channels": list(self.channels),
             "fields": list(self.fields), "units": list(self.units), "scaling": self.scaling,
             "orders": list(self.orders)}
        d.update(dict(self.extra))
        return _canonical(d)

    @classmethod
    def from_json(cls, text: str) -> TableInfo:
        """Parse a description; raises :class:`LayoutError` if fields are missing."""
        d = _parse(text, ("vectors", "orbits"))
        try:
            info = cls(d.pop("kind"), tuple(d.pop("channels")), tuple(d.pop("fields")),
                       tuple(d.pop("units")), str(d.pop("scaling")),
                       tuple(float(o) for o in d.pop("orders")))
        except (KeyError, TypeError, ValueError) as exc:
            raise LayoutError(f"bad table description: {exc}") from exc
        d.pop("layout_version", None)
        if len(info.fields) != len(info.units):
            raise LayoutError(f"{len(info.fields)} fields but {len(info.units)} units")
        return replace(info, extra=tuple(sorted(d.items())))


def _order_name(order: float) -> str:
    return f"{order:g}X"


def vector_fields(orders: Sequence[float], unit: str = "m") -> tuple[tuple[str, ...],
                                                                     tuple[str, ...]]:
    """Field names and units of a ``vectors`` row (see :func:`vector_table`)."""
    fields, units = [], []
    for o in orders:
        fields += [f"{_order_name(o)}_amplitude", f"{_order_name(o)}_phase_lag"]
        units += [unit, "rad"]
    return tuple(fields) + ("direct_pk_pk", "subsync_rms"), tuple(units) + (unit, unit)


def vector_table(amplitude: np.ndarray, phase_lag: np.ndarray, direct_pkpk: np.ndarray,
                 subsync_rms: np.ndarray) -> np.ndarray:
    """Rows ``[A_1, β_1, A_2, β_2, …, direct pk-pk, sub-synchronous RMS]`` per channel.

    ``amplitude`` and ``phase_lag`` are ``(C, O)``; the amplitudes already in the topic's
    scaling, the lags in rad.
    """
    amplitude, phase_lag = np.atleast_2d(amplitude), np.atleast_2d(phase_lag)
    pairs = np.stack([amplitude, phase_lag], axis=-1).reshape(amplitude.shape[0], -1)
    return np.column_stack([pairs, direct_pkpk, subsync_rms])


ORBIT_FIELDS = ("forward", "reverse", "major", "minor", "major_angle", "precession")


def orbit_fields(orders: Sequence[float], unit: str = "m") -> tuple[tuple[str, ...],
                                                                    tuple[str, ...]]:
    """Field names and units of an ``orbits`` row (see :func:`orbit_table`)."""
    fields, units = [], []
    for o in orders:
        fields += [f"{_order_name(o)}_{f}" for f in ORBIT_FIELDS]
        units += [unit, unit, unit, unit, "rad", "1"]
    return tuple(fields), tuple(units)


def orbit_table(forward: np.ndarray, reverse: np.ndarray, major: np.ndarray, minor: np.ndarray,
                major_angle: np.ndarray, precession: np.ndarray) -> np.ndarray:
    """Rows of ``ORBIT_FIELDS`` per order, per pair; every argument is ``(P, O)``.

    ``forward``, ``reverse``, ``major`` and ``minor`` are in the topic's scaling (0-pk: the
    phasor radii and semi-axes), ``major_angle`` in rad, ``precession`` +1 / −1 / 0.
    """
    cols = [np.atleast_2d(a) for a in (forward, reverse, major, minor, major_angle, precession)]
    return np.stack(cols, axis=-1).reshape(cols[0].shape[0], -1)


@dataclass(frozen=True, eq=False)
class ResultFrame:
    """An unpacked result message: ``values[row, col]`` in SI units."""

    kind: str
    sequence: int
    t_start: float
    t_end: float
    values: np.ndarray
    info_id: int
    aux: float


def pack_result(kind: str, sequence: int, t_start: float, t_end: float, values: np.ndarray,
                info_id: int, aux: float = 0.0) -> Float64MultiArray:
    """Pack ``values[row, col]`` of message ``kind`` (a key of :data:`KINDS`)."""
    if kind not in KINDS:
        raise LayoutError(f"kind {kind!r} is not one of {list(KINDS)}")
    values = np.asarray(values, dtype=np.float64)
    r, k = values.shape if values.ndim == 2 else (0, 0)
    header = [LAYOUT_VERSION, sequence, t_start, t_end, r, k, info_id, aux]
    return pack_array(KINDS[kind], header, values)


def unpack_result(kind: str, msg: Float64MultiArray,
                  info: SpectrumInfo | TableInfo | None = None) -> ResultFrame:
    """Unpack and check a result message of ``kind``.

    Raises :class:`LayoutError` on any mismatch (labels, sizes, header; row and column counts
    and ``info_id`` against ``info``).
    """
    if kind not in KINDS:
        raise LayoutError(f"kind {kind!r} is not one of {list(KINDS)}")
    h, values = unpack_array(msg, KINDS[kind], (H_ROWS, H_COLS))
    r, k = values.shape
    if info is not None:
        cols = info.n_bins if isinstance(info, SpectrumInfo) else len(info.fields)
        if info.kind != kind or len(info.channels) != r or cols != k:
            raise LayoutError(f"{r} × {k} {kind} values, the description gives "
                              f"{len(info.channels)} × {cols} {info.kind}")
        if int(h[H_INFO]) != info.info_id:
            raise LayoutError(f"info_id {int(h[H_INFO])} does not match the description's "
                              f"({info.info_id})")
    if not all(math.isfinite(v) for v in h):
        raise LayoutError("non-finite header")
    return ResultFrame(kind, int(h[H_SEQ]), float(h[H_T_START]), float(h[H_T_END]), values,
                       int(h[H_INFO]), float(h[H_AUX]))


def result_messages(r: MonitorResult, scaling: str, sequence: int,
                    info_ids: Mapping[str, int]) -> dict[str, Float64MultiArray]:
    """Pack one analysed block as the FFT node publishes it: ``kind → message``.

    ``spectrum`` and ``vectors`` always; ``full_spectrum`` and ``orbits`` when ``info_ids``
    (the descriptions' ``info_id`` per kind) has them — the monitor has X/Y probe pairs.
    Amplitudes in ``scaling``.
    """
    out = {
        "spectrum": pack_result("spectrum", sequence, r.t_start, r.t_end,
                                r.spectrum.amplitude(scaling), info_ids["spectrum"],
                                r.spectrum.n_averages),
        "vectors": pack_result("vectors", sequence, r.block_t_start, r.t_end, vector_table(
            scale_peak(r.vectors.amplitude, scaling), r.vectors.phase_lag, r.direct_pkpk,
            r.subsync_rms), info_ids["vectors"], r.vectors.speed),
    }
    if "full_spectrum" in info_ids:
        o = r.orbits
        out["full_spectrum"] = pack_result(
            "full_spectrum", sequence, r.t_start, r.t_end, r.full_spectrum.amplitude(scaling),
            info_ids["full_spectrum"], r.full_spectrum.n_averages)
        out["orbits"] = pack_result("orbits", sequence, r.block_t_start, r.t_end, orbit_table(
            *(scale_peak(v, scaling) for v in (abs(o.forward), abs(o.reverse), o.semi_major,
                                                o.semi_minor)),
            o.major_angle, o.precession), info_ids["orbits"], r.vectors.speed)
    return out


PHASE_TEXT = "API phase lag, keyphasor pulse to positive peak, rad in [0, 2pi)"
WHIRL_TEXT = "z = x + j*y in the fixed frame; f > 0 is forward"


def result_descriptions(monitor: ConditionMonitor, probe_info: ChannelInfo
                        ) -> dict[str, SpectrumInfo | TableInfo]:
    """Return the descriptions of the FFT node's result topics for ``monitor`` on the probes.

    ``spectrum`` and ``vectors`` always; ``full_spectrum`` and ``orbits`` when the probes have
    X/Y pairs. The FFT node latches them and ``rotor-sim monitor`` writes them, so both carry
    the same ``info_id``.
    """
    cfg, probes = monitor.config, monitor.probes
    unit = probe_info.units[0]
    source = (("source_info_id", probe_info.info_id),)
    common = dict(lines=cfg.lines, scaling=cfg.scaling, window=cfg.window,
                  averaging=cfg.averaging, averages=cfg.averages, overlap=cfg.overlap,
                  block_samples=monitor.block, sample_interval=monitor.sample_interval,
                  enbw_bins=monitor.window.enbw_bins,
                  amplitude_correction=monitor.window.amplitude_correction)
    infos: dict[str, SpectrumInfo | TableInfo] = {
        "spectrum": SpectrumInfo("spectrum", probes.channels, probe_info.units, 0.0,
                                 monitor.df, extra=source, **common),
        "vectors": TableInfo("vectors", probes.channels, *vector_fields(cfg.orders, unit),
                             cfg.scaling, cfg.orders, extra=source + (("phase", PHASE_TEXT),)),
    }
    if probes.pairs:
        whirl = source + (("whirl", WHIRL_TEXT),)
        infos["full_spectrum"] = SpectrumInfo(
            "full_spectrum", probes.pair_names, (unit,) * len(probes.pairs),
            -cfg.lines * monitor.df, monitor.df, extra=whirl, **common)
        infos["orbits"] = TableInfo("orbits", probes.pair_names, *orbit_fields(cfg.orders, unit),
                                    cfg.scaling, cfg.orders, extra=whirl)
    return infos
