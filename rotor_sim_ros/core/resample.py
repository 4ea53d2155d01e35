"""Streaming band-limited resampling of integrator-rate samples to output times.

The output at time ``t`` is ``y(t) = Σ_n x[n] h(t/T − n)`` over the ``2W`` input samples
nearest to ``t`` (``T`` = input interval), with the Kaiser-windowed sinc lowpass

    h(u) = 2 f_c T · sinc(2 f_c T u) · I0(β √(1 − (u/W)²)) / I0(β),   |u| < W

tabulated at ``OVERSAMPLING`` points per input interval (linear interpolation between them).
The cut-off ``f_c`` is ``CUTOFF`` × the lower of the input and output Nyquist frequencies, so
decimation is anti-aliased and interpolation band-limited.  The same kernel serves uniform
output rates (any ratio, e.g. 125 kHz → 25.6 kHz) and synchronous (angle-domain) sampling.

Each output depends only on the global indices of its input window, so results do not depend
on how the input is split into chunks; the resampler holds back the last ``W`` input samples
(latency ``W·T``).  Before the first input sample the signal is held at its first value.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import njit

CUTOFF = 0.9
ZERO_CROSSINGS = 16
OVERSAMPLING = 512
KAISER_BETA = 8.0


def lowpass_table(ratio: float) -> tuple[np.ndarray, int]:
    """Tabulate the Kaiser-windowed sinc lowpass.

    Tabulated ``h`` for a cut-off of ``CUTOFF · ratio`` × the input Nyquist frequency
    (``ratio = min(1, f_out/f_in)``); returns ``(table, W)`` with ``table[i] = h(i/OVERSAMPLING)``.
    """
    fc_t = 0.5 * CUTOFF * min(1.0, ratio)
    w = int(math.ceil(ZERO_CROSSINGS / (2.0 * fc_t)))
    u = np.arange(w * OVERSAMPLING + 2) / OVERSAMPLING
    arg = np.clip(1.0 - (u / w) ** 2, 0.0, None)
    win = np.i0(KAISER_BETA * np.sqrt(arg)) / np.i0(KAISER_BETA)
    h = 2.0 * fc_t * np.sinc(2.0 * fc_t * u) * win
    h[u >= w] = 0.0
    return h, w


@njit
def interpolate(buf, buf_first, pos, table, w, out):
    """Band-limited interpolation of buffered samples at positions ``pos``.

    ``out[m, c] = Σ_n buf[n − buf_first, c] h(pos[m] − n)`` for the 2W samples around
    ``pos[m]`` (positions in input-sample units); indices before ``buf_first`` use the first
    buffered sample (held history).  Time-major arrays, so the channel loop is contiguous.
    """
    n_ch = buf.shape[1]
    os = OVERSAMPLING
    for m in range(pos.shape[0]):
        u = pos[m]
        n0 = int(math.floor(u))
        for c in range(n_ch):
            out[m, c] = 0.0
        for n in range(n0 - w + 1, n0 + w + 1):
            d = abs(u - n) * os
            i = int(d)
            if i >= table.shape[0] - 1:
                continue
            f = d - i
            hw = table[i] + f * (table[i + 1] - table[i])
            j = n - buf_first
            if j < 0:
                j = 0
            for c in range(n_ch):
                out[m, c] += hw * buf[j, c]


class Resampler:
    """Streaming resampler of ``n_channels`` signals from input interval ``dt_in``.

    Feed contiguous input blocks with :meth:`push`; ask for outputs at increasing times with
    :meth:`take` (only times whose whole window has arrived are produced).
    """

    def __init__(self, n_channels: int, dt_in: float, rate_ratio: float):
        self.dt_in = float(dt_in)
        self.table, self.w = lowpass_table(rate_ratio)
        self.buf = np.zeros((0, n_channels))      # time-major
        self.buf_first = 0
        self.started = False

    @property
    def available_until(self) -> float:
        """Latest time (s) whose output can be computed from the input received."""
        last = self.buf_first + self.buf.shape[0] - 1
        return (last - self.w) * self.dt_in

    def push(self, first_index: int, data: np.ndarray) -> None:
        """Append input samples ``data[c, n]`` starting at global index ``first_index``."""
        block = np.ascontiguousarray(np.asarray(data, dtype=float).T)
        if not self.started:
            self.buf = block
            self.buf_first = int(first_index)
            self.started = True
            return
        if first_index != self.buf_first + self.buf.shape[0]:
            raise ValueError(f"input not contiguous: got index {first_index}, expected "
                             f"{self.buf_first + self.buf.shape[0]}")
        self.buf = np.concatenate([self.buf, block], axis=0)

    def take(self, times: np.ndarray) -> np.ndarray:
        """Compute the outputs at ``times``.

        Outputs ``(channels, len(times))`` at ``times`` (s; all ``≤ available_until``);
        drops input no longer needed.
        """
        pos = np.asarray(times, dtype=float) / self.dt_in
        out = np.zeros((pos.shape[0], self.buf.shape[1]))
        if pos.size:
            interpolate(self.buf, self.buf_first, pos, self.table, self.w, out)
            keep_from = int(math.floor(pos[-1])) - self.w
            drop = keep_from - self.buf_first
            if 0 < drop < self.buf.shape[0]:
                self.buf = self.buf[drop:]
                self.buf_first += drop
        return out.T
