"""Film shape and contact: where a pad's film closed and how (eqs (5), (7)–(9) of the paper).

:func:`pad_film` evaluates eq (7) along a pad from recorded journal and pad states;
:func:`contact_location` finds the pad, edge and angle where the film closed and
:func:`closing_mechanism` the touching pad's last loaded instant and the wedge and squeeze
terms at its thinnest node.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..core.simulation import Chunk
from ..core.tilting_pad import PadFilmKernel, TiltingPadBearing
from .runs import RunResult


def pad_film(bearing: TiltingPadBearing, pad: int, x: ArrayLike, y: ArrayLike,
             tilt: ArrayLike, pivot: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Film thickness along one pad, eq (7) (:meth:`PadFilmKernel.geometry`), dimensional.

    Parameters
    ----------
    bearing : TiltingPadBearing
        The bearing.
    pad : int
        Pad number, 1-based.
    x, y : float or array_like
        Journal centre relative to the housing, m (one state, or one per sample).
    tilt, pivot : float or array_like
        Pad tilt δ (rad) and pivot displacement γ (m), broadcast against ``x``.

    Returns
    -------
    tuple of ndarray
        Node angles θ (rad in [0, 2π), leading to trailing edge) and film thickness h (m),
        of shape ``x.shape + θ.shape``.

    """
    x, y, tilt, pivot = np.broadcast_arrays(x, y, tilt, pivot)
    kernel = PadFilmKernel((bearing,))
    pads = np.zeros((len(bearing.pads), 4))
    films = []
    for state in np.stack([x, y, tilt, pivot], axis=-1).reshape(-1, 4):
        pads[pad - 1, :2] = state[2:]
        th, h, _, _ = kernel.geometry([state[0], state[1], 0.0, 0.0], pads)[pad - 1]
        films.append(h)
    return th, np.reshape(films, x.shape + th.shape)


def pad_state(result: RunResult, chunk: Chunk, support: str, pad: int) -> dict:
    """Journal and pad channels of one pad from a recorded chunk (arrays over samples)."""
    base = f"{support}_pad{pad}_"
    out = {"t": chunk.times,
           "x": result.channel(chunk, "journal", f"{support}_x"),
           "y": result.channel(chunk, "journal", f"{support}_y")}
    for key in ("tilt", "pivot", "force"):
        out[key] = result.channel(chunk, "pads", base + key)
    return out


def contact_location(result: RunResult) -> dict | None:
    """Where the film closed, from the last raw sample before the contact (eq (7)).

    Parameters
    ----------
    result : RunResult
        A run that ended in a contact.

    Returns
    -------
    dict or None
        ``support``, ``pad``, ``edge`` (``"leading"``, ``"trailing"`` or ``"interior"``),
        ``theta_deg`` of the thinnest node, ``h_lead``, ``h_trail`` (m) at that sample, its
        time, the tilt and pivot there and ``lead_at_min_pct``: the minimum's position along
        the arc (0 leading, 100 trailing).  ``None`` for a run without contact.

    """
    f = result.failure
    if f is None or f.element != "pad" or result.tail is None:
        return None
    sup = next(s for s in result.model.supports if s.name == f.support)
    st = pad_state(result, result.tail, f.support, f.pad)
    i = -1
    th, h = pad_film(sup.tilting_pad, f.pad, st["x"][i], st["y"][i], st["tilt"][i],
                     st["pivot"][i])
    k = int(np.argmin(h))
    edge = "leading" if k == 0 else "trailing" if k == len(h) - 1 else "interior"
    return {"support": f.support, "pad": f.pad, "edge": edge,
            "theta_deg": math.degrees(th[k]) % 360.0, "h_lead": float(h[0]),
            "h_trail": float(h[-1]), "t": float(st["t"][i]), "tilt": float(st["tilt"][i]),
            "pivot": float(st["pivot"][i]), "lead_at_min_pct": 100.0 * k / (len(h) - 1)}


def closing_mechanism(result: RunResult) -> dict | None:
    """How the touching pad closed: its last loaded instant and the film terms at the end.

    The rates come from finite differences of the raw tail.  At the thinnest node of the last
    sample the load of eq (5) is ``−(½ ω ∂h̄/∂θ + ∂h̄/∂t)`` (wedge and squeeze, 1/s; eqs (9), (8)
    by :meth:`PadFilmKernel.geometry`); the film can only build pressure where it is positive.

    Parameters
    ----------
    result : RunResult
        A run that ended in a pad contact.

    Returns
    -------
    dict or None
        ``t_unloaded`` (last sample with ``F_p > 0``, s), ``tilt_unloaded`` (rad),
        ``rate_unloaded`` and ``rate_end`` (tilt rate, rad/s), ``tilt_end`` (rad), ``wedge``
        and ``squeeze`` (the two terms at the thinnest node, 1/s), ``edge_speed`` (m/s, the
        film's rate of change there, negative when closing), ``free_swing`` (rad: the tilt
        amplitude of a free pad leaving the load with that rate, ``|δ̇|/ω_n``).

    """
    c = contact_location(result)
    if c is None:
        return None
    sup = next(s for s in result.model.supports if s.name == c["support"])
    brg = sup.tilting_pad
    pad = brg.pads[c["pad"] - 1]
    st = pad_state(result, result.tail, c["support"], c["pad"])
    t = st["t"]
    rate = {k: np.gradient(st[k], t) for k in ("x", "y", "tilt", "pivot")}
    loaded = np.flatnonzero(st["force"] > 0.0)
    i_u = int(loaded[-1]) if loaded.size else 0
    i = -1
    pads = np.zeros((len(brg.pads), 4))
    pads[c["pad"] - 1] = st["tilt"][i], st["pivot"][i], rate["tilt"][i], rate["pivot"][i]
    _, h, dh_dth, dh_dt = PadFilmKernel((brg,)).geometry(
        [st["x"][i], st["y"][i], rate["x"][i], rate["y"][i]], pads)[c["pad"] - 1]
    k = int(np.argmin(h))
    wn = math.sqrt(pad.rot_stiffness / pad.inertia)
    return {"t_unloaded": float(t[i_u]), "tilt_unloaded": float(st["tilt"][i_u]),
            "rate_unloaded": float(rate["tilt"][i_u]), "tilt_end": float(st["tilt"][i]),
            "rate_end": float(rate["tilt"][i]),
            "wedge": 0.5 * result.model.speed * float(dh_dth[k]), "squeeze": float(dh_dt[k]),
            "edge_speed": float(dh_dt[k]) * brg.pad_clearance,
            "free_swing": abs(float(rate["tilt"][i_u])) / wn, "omega_n": wn}


def describe_closing(result: RunResult) -> str:
    """One paragraph on :func:`closing_mechanism` (empty for a run without pad contact)."""
    c, k = contact_location(result), closing_mechanism(result)
    if k is None:
        return ""
    return (f"pad {c['pad']} of '{c['support']}' last carried load at {k['t_unloaded']:.5f} s "
            f"(tilt {k['tilt_unloaded'] * 1e3:.2f} mrad, tilt rate "
            f"{k['rate_unloaded']:.2f} rad/s; a free pad, ω_n = {k['omega_n']:.0f} rad/s, "
            f"would swing {k['free_swing'] * 1e3:.1f} mrad), then moved unloaded to "
            f"{k['tilt_end'] * 1e3:.2f} mrad at {k['rate_end']:.2f} rad/s; at its thinnest "
            f"node the wedge term ½ω∂h̄/∂θ = {k['wedge']:.0f} 1/s against the squeeze term "
            f"∂h̄/∂t = {k['squeeze']:.0f} 1/s (film closing at "
            f"{-k['edge_speed'] * 1e3:.1f} mm/s): load −(sum) = "
            f"{-(k['wedge'] + k['squeeze']):.0f} 1/s "
            + ("≤ 0, so no film pressure resists the closing" if k['wedge'] + k['squeeze'] >= 0
               else "> 0: squeeze pressure, too little to stop it"))

