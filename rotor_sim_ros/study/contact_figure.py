"""The contact figure: the touching bearing's pads from the unbalance step to the film closing.

Eq (7) films along the pads (:func:`~rotor_sim_ros.study.contact.pad_film`) from the raw tail
of a run that ended in a pad contact.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from ..tools.plots import new_figure
from .contact import pad_film, pad_state
from .figures import clearance_circle, study_orbit
from .runs import UM, RunResult, select


def fig_contact(result: RunResult, t_event: float, title: str) -> Figure:
    """Draw the pads of the touching bearing from the step at ``t_event`` (s) to the contact.

    ``result`` is a run that ended in a pad contact, its raw tail covering the step.  The
    figure, titled ``title``, has the journal orbit and the eq (7) film profiles of the
    touching pad on the left and, on the right, the force, tilt, pivot and leading- and
    trailing-edge film of every pad of the bearing.
    """
    f = result.failure
    sup = next(s for s in result.model.supports if s.name == f.support)
    brg = sup.tilting_pad
    tail = result.tail
    chunk = select(tail, tail.times >= t_event - 0.0015)
    fig = new_figure(12.0, 10.0)
    gs = fig.add_gridspec(5, 2, width_ratios=(1.0, 1.35))
    ax = fig.add_subplot(gs[0:3, 0])
    x = result.channel(chunk, "journal", f"{f.support}_x")
    y = result.channel(chunk, "journal", f"{f.support}_y")
    clearance_circle(ax, brg.bearing_clearance, f"Cb = {brg.bearing_clearance * UM:.1f} µm")
    study_orbit(ax, x, y, f"journal in bearing '{f.support}', {chunk.times[0]:.4f}–"
                f"{chunk.times[-1]:.4f} s")
    ax.plot(x[-1] * UM, y[-1] * UM, "s", color="k", ms=4, label="last sample")
    rp = 1.08 * brg.bearing_clearance * UM
    for k, p in enumerate(brg.pads, start=1):
        th = brg.node_angles(p)
        ax.plot(rp * np.cos(th), rp * np.sin(th), color="0.5", lw=2.5, alpha=0.5)
        ax.text(1.15 * rp * math.cos(p.pivot_angle), 1.15 * rp * math.sin(p.pivot_angle),
                f"pad {k}", fontsize="x-small", ha="center", va="center")
    ax.legend(fontsize="x-small", loc="lower left")
    ax2 = fig.add_subplot(gs[3:5, 0])
    st = pad_state(result, chunk, f.support, f.pad)
    n = st["t"].size
    idx = [min(int(frac * (n - 1)), n - 1) for frac in (0.5, 0.75, 0.9, 1.0)]
    th, films = pad_film(brg, f.pad, st["x"][idx], st["y"][idx], st["tilt"][idx],
                         st["pivot"][idx])
    for i, h in zip(idx, films, strict=True):
        ax2.plot(np.degrees(th), h * UM, label=f"t = {st['t'][i]:.5f} s")
    p = brg.pads[f.pad - 1]
    ax2.axvline(math.degrees(p.pivot_angle), color="0.5", ls=":", lw=0.8)
    ax2.text(math.degrees(p.leading_edge), 0.0, " leading edge", fontsize="x-small",
             va="bottom")
    ax2.set_xlabel("θ (from +x towards +y), deg; rotation →")
    ax2.set_ylabel("film thickness h, µm (eq 7)")
    ax2.set_title(f"film along pad {f.pad} ('{f.support}') before the contact",
                  fontsize="small")
    ax2.set_ylim(bottom=0.0)
    ax2.grid(True, lw=0.3)
    ax2.legend(fontsize="x-small")
    rows = (("force", "pivot force F_p, kN", 1e-3), ("tilt", "tilt δ, mrad", 1e3),
            ("pivot", "pivot γ, µm", UM), ("h_lead", "leading-edge film, µm", UM),
            ("h_trail", "trailing-edge film, µm", UM))
    axes = [fig.add_subplot(gs[i, 1]) for i in range(5)]
    t_ms = (chunk.times - t_event) * 1e3
    for k in range(1, len(brg.pads) + 1):
        st = pad_state(result, chunk, f.support, k)
        _, h = pad_film(brg, k, st["x"], st["y"], st["tilt"], st["pivot"])
        st["h_lead"], st["h_trail"] = h[:, 0], h[:, -1]
        for ax3, (key, label, scale) in zip(axes, rows, strict=True):
            ax3.plot(t_ms, st[key] * scale, lw=0.9, label=f"pad {k}",
                     ls="-" if k == f.pad else "--")
            ax3.set_ylabel(label, fontsize="small")
    for ax3 in axes:
        ax3.grid(True, lw=0.3)
        ax3.set_xlabel(f"time after the step at {t_event:g} s, ms")
    axes[0].legend(fontsize="x-small", ncols=4)
    fig.suptitle(title, fontsize="medium")
    return fig

