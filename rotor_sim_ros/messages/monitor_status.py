"""The FFT node's ``/diagnostics`` statuses, shared with ``rotor-sim monitor``.

Pure builders (no node): one status per probe with its alarm level against the API 617 or the
configured limit, and the key/values of the input status (``docs/fft.md#diagnostics``).
"""

from __future__ import annotations

from collections.abc import Mapping

from diagnostic_msgs.msg import DiagnosticStatus

from ..monitoring import ConditionMonitor, MonitorResult
from ..monitoring.spectrum import scale_peak
from .diagnostics import status


def probe_statuses(node_name: str, hardware_id: str, channels: tuple[str, ...],
                   result: MonitorResult, scaling: str,
                   orders: tuple[float, ...]) -> list[DiagnosticStatus]:
    """One status ``<node_name>: probe <channel>`` per probe of the newest block.

    Level and message from the probe's alarm; values in SI (``direct_pk_pk_m``, limits, the
    orders' amplitudes in ``scaling`` and phase lags in degrees, the block's times).
    """
    amplitude = scale_peak(result.vectors.amplitude, scaling)
    lag = result.vectors.phase_lag_deg
    statuses = []
    for c, (name, a) in enumerate(zip(channels, result.alarms, strict=True)):
        values = {"direct_pk_pk_m": f"{a.value:.6g}", "alarm_limit_m": f"{a.alarm:.6g}",
                  "danger_limit_m": f"{a.danger:.6g}", "limit_source": a.source,
                  "speed_rpm": f"{a.speed_rpm:.1f}", "scaling": scaling}
        for k, o in enumerate(orders):
            values[f"{o:g}X_amplitude_m"] = f"{amplitude[c, k]:.6g}"
            values[f"{o:g}X_phase_lag_deg"] = f"{lag[c, k]:.2f}"
        values.update(subsync_rms_m=f"{result.subsync_rms[c]:.6g}",
                      t_start_s=f"{result.block_t_start:.6f}", t_end_s=f"{result.t_end:.6f}")
        statuses.append(status(f"{node_name}: probe {name}", bytes([int(a.level)]), a.message,
                               values, hardware_id))
    return statuses


def input_values(monitor: ConditionMonitor | None, counts: Mapping[str, int],
                 last_rejection: str) -> dict[str, object]:
    """Key/values of the input status: chunk counts, discontinuities, block geometry."""
    values: dict[str, object] = {f"chunks_{k}": v for k, v in counts.items()}
    values["last_rejection"] = last_rejection
    if monitor is not None:
        values.update({c.value: n for c, n in monitor.discontinuities.items()})
        values["chunks_unmatched"] = monitor.unmatched
        values.update(blocks=monitor.blocks, block_samples=monitor.block,
                      hop_samples=monitor.hop, df_hz=f"{monitor.df:g}",
                      sample_rate_hz=f"{1.0 / monitor.sample_interval:g}")
    return values
