"""Ground truth: what was wrong with the simulated machine, chunk by chunk.

What a labeller needs and a monitoring algorithm must infer, taken from the simulator's own
state, never from its output signals: the fault schedule (:func:`schedule_description`,
latched) and per chunk (:func:`chunk_truth`) every fault's severity and the derived truths of
its kind (for a rub: the fraction of samples in contact, the smallest clearance left, the
largest normal force and the whirl direction of the rubbing node; for a damaged pad its tilt
and pivot motion and thinnest film; for a damper fault its housing's motion and thinnest
film; for a loose pedestal its contact with its mount and its motion), the films' minimum
thickness and contact fraction and every pad's tilt motion (an unloaded pad's flutter), and
on journal bearings the linear stability at the current speed (oil whirl and whip).  Healthy
runs report it too (no faults).
"""

from __future__ import annotations

import numpy as np

from .crack import Crack
from .damper_faults import DAMPER_FAULTS
from .fault_kernels import FR_FORCE, FR_GAP, FR_SEV, FR_X, FR_Y
from .fault_schedule import Fault
from .looseness import PedestalLooseness
from .misalignment import CouplingMisalignment
from .pad_damage import PAD_FAULTS, MissingPad
from .rub import Rub
from .simulation import Chunk, Simulation
from .squeeze_film import D_CD, D_CONTACT, D_SOLID
from .tilting_pad import FILM_FLOOR, P_CONTACT, P_CP, P_SOLID

WHIRL_TOLERANCE = 1e-3
"""Whirl with ``|⟨x ẏ − y ẋ⟩|`` below this fraction of ``⟨r²⟩ Ω`` is reported as ``none``."""


def schedule_description(faults: tuple[Fault, ...]) -> dict:
    """Describe a run's faults for the latched topic: kind, location, size, growth of each."""
    return {"faults": [f.describe() for f in faults]}


def whirl_direction(x: np.ndarray, y: np.ndarray, dt: float, speed: float) -> str:
    """``forward``, ``backward`` or ``none``: the orbit's sense relative to the rotation.

    From the orbit's angular momentum ``⟨x' ẏ' − y' ẋ'⟩`` about its mean (``x' = x − ⟨x⟩``),
    compared with the rotation's sign; ``none`` when it is below :data:`WHIRL_TOLERANCE` of
    ``⟨r'²⟩ |Ω|`` (a line or no orbit).
    """
    if x.size < 3 or speed == 0.0:
        return "none"
    xc = x - x.mean()
    yc = y - y.mean()
    xd = np.gradient(xc, dt)
    yd = np.gradient(yc, dt)
    h = float(np.mean(xc * yd - yc * xd))
    scale = float(np.mean(xc * xc + yc * yc)) * abs(speed)
    if scale == 0.0 or abs(h) < WHIRL_TOLERANCE * scale:
        return "none"
    return "forward" if h * speed > 0 else "backward"


def _touching(h_min: np.ndarray, threshold: np.ndarray, clearance: np.ndarray,
              solid: np.ndarray) -> np.ndarray:
    """``(films, samples)``: whether each film is in solid contact at each sample.

    ``h_min`` is ``(films, samples)``; a film touches at or below its contact threshold, or,
    where contact is a state, at :func:`.tilting_pad.solid_threshold` of its clearance.
    """
    touch = np.where(solid > 0.0, np.maximum(threshold, FILM_FLOOR * clearance), threshold)
    return h_min <= touch[:, None]


def film_names(sim: Simulation) -> list[str]:
    """Names of the films in the order of the records.

    ``<support>/pad<k>`` for every pad, then ``<support>/damper`` for every damper.
    """
    return [f"{b}/pad{k}" for b, k in _pads(sim)] + [f"{s.name}/damper"
                                                     for s in sim.model.damper_supports]


def chunk_truth(raw: Chunk, sim: Simulation, first_index: int, n: int) -> dict:
    """Return the ground truth of a chunk.

    ``raw`` is the chunk at the integrator rate, published as the output samples
    ``first_index … first_index + n − 1``.

    Faults: ``name``, ``kind``, ``severity`` (at the chunk's end), ``active``; a rub adds
    ``contact_fraction`` (of the samples inside the ring's clearance while the ring is engaged,
    severity > 0), ``min_gap`` (m, geometric: negative where the orbit crosses the ring's
    circle), ``max_normal_force`` (N) and ``whirl``; a coupling
    its static ``force`` (N); a crack its ``stiffness_loss``; a pad fault its pad's
    ``tilt_pk_pk`` (rad) and ``pivot_pk_pk`` (m), the peak-to-peak tilt and pivot motion over
    the chunk, and ``min_film`` (m); a damper fault its housing's ``housing_pk_pk`` (m, the
    larger of its x and y peak-to-peak) and its damper's ``min_film`` (m); a loose pedestal its
    ``contact_fraction`` (of the samples on its mount's stop, the gap closed), ``min_gap`` (m,
    the gap left, negative in contact), ``max_normal_force`` (N, the stop's) and
    ``pedestal_pk_pk`` (m, the larger of its x and y peak-to-peak).  Films:
    ``min_pad_film`` and ``min_damper_film`` (m), ``pad_contact_fraction`` and
    ``damper_contact_fraction`` (the fraction of samples with any film of that kind in
    contact; all ``None`` without such films), ``contacts``: where and when, one entry per
    film that touched in the chunk (``film``: :func:`film_names`, ``fraction`` of the samples,
    ``first``: the sim time of its first sample in contact, s, ``min_film``: m), and
    ``pad_tilt_pk_pk`` (rad, per pad ``<support>_pad<k>``: an unloaded pad's flutter shows
    here) with its largest value ``max_pad_tilt_pk_pk`` (``None`` without pads).  Stability
    (a model on journal bearings, ``None`` otherwise): the least stable mode of the
    linearisation at the chunk's mean speed (:class:`.stability.StabilityTable`):
    ``log_decrement``, ``frequency`` (Hz), ``whirl_ratio``, ``whirl``, ``unstable`` — oil
    whirl and whip are an instability of a healthy machine, so ``healthy`` stays true.
    """
    speed = float(np.mean(raw.data["keyphasor"][1])) if raw.n else 0.0
    pad_rows = raw.data["pads"]
    S = sim.system.arrays
    faults = []
    for i, f in enumerate(sim.faults):
        r = raw.faults[i]
        sev = r[FR_SEV]
        entry = {"name": f.name, "kind": f.kind, "location": f.model.location(),
                 "severity": float(sev[-1]), "active": bool(sev.max() > 0.0)}
        if isinstance(f.model, Rub):
            gap = r[FR_GAP]
            # in contact: inside the ring's circle while the ring is engaged (severity > 0;
            # at severity 0 the kernel applies no force, whatever the geometry)
            contact = (gap < 0.0) & (sev > 0.0)
            entry.update(contact_fraction=float(np.mean(contact)), min_gap=float(gap.min()),
                         max_normal_force=float(r[FR_FORCE].max()),
                         whirl=whirl_direction(r[FR_X], r[FR_Y], raw.dt, speed))
        elif isinstance(f.model, PedestalLooseness):
            gap = r[FR_GAP]
            entry.update(contact_fraction=float(np.mean(gap < 0.0)),
                         min_gap=float(gap.min()) if raw.n else 0.0,
                         max_normal_force=float(r[FR_FORCE].max()) if raw.n else 0.0,
                         pedestal_pk_pk=max(_pk_pk(r[FR_X]), _pk_pk(r[FR_Y])))
        elif isinstance(f.model, CouplingMisalignment):
            entry["force"] = float(r[FR_FORCE][-1])
        elif isinstance(f.model, Crack):
            entry["stiffness_loss"] = float(r[FR_FORCE].mean())
        elif isinstance(f.model, PAD_FAULTS):
            k = S.flt_pad[i]           # the fault's pad in the kernel's (and records') order
            entry.update(tilt_pk_pk=_pk_pk(pad_rows[5 * k]),
                         pivot_pk_pk=_pk_pk(pad_rows[5 * k + 1]),
                         min_film=float(pad_rows[5 * k + 4].min()))
        elif isinstance(f.model, DAMPER_FAULTS):
            d = S.flt_sup[i]           # the fault's damper
            rows = raw.data["dampers"]
            entry.update(housing_pk_pk=max(_pk_pk(rows[5 * d]), _pk_pk(rows[5 * d + 1])),
                         min_film=float(rows[5 * d + 4].min()) if raw.n else 0.0)
        faults.append(entry)
    pads = raw.data["pads"][4::5]
    dmp = raw.data["dampers"][4::5]
    n_pads = sim.system.n_pads      # the pads' films; a journal bearing's lobes are not recorded
    present = np.ones(pads.shape, dtype=bool)  # a missing pad has no film (share 1 − s = 0)
    for i, f in enumerate(sim.faults):
        if isinstance(f.model, MissingPad):
            present[S.flt_pad[i]] &= raw.faults[i][FR_SEV] < 1.0
    pad_touch = present & _touching(pads, S.pad_params[:n_pads, P_CONTACT],
                                    S.pad_params[:n_pads, P_CP], S.pad_params[:n_pads, P_SOLID])
    dmp_touch = _touching(dmp, S.dmp_params[:, D_CONTACT], S.dmp_params[:, D_CD],
                          S.dmp_params[:, D_SOLID])
    h_all = np.vstack([pads, dmp])
    touch_all = np.vstack([pad_touch, dmp_touch])
    any_of = lambda t: float(np.mean(np.any(t, axis=0))) if t.size else None  # noqa: E731
    films = {"min_pad_film": float(pads.min(where=present, initial=np.inf)) if pads.size
             else None,
             "min_damper_film": float(dmp.min()) if dmp.size else None,
             "pad_contact_fraction": any_of(pad_touch),
             "damper_contact_fraction": any_of(dmp_touch),
             "contacts": [{"film": name, "fraction": float(np.mean(touch_all[i])),
                           "first": float(raw.times[np.argmax(touch_all[i])]),
                           "min_film": float(h_all[i].min())}
                          for i, name in enumerate(film_names(sim)) if touch_all[i].any()],
             "pad_tilt_pk_pk": {f"{b}_pad{j}": _pk_pk(pad_rows[5 * k])
                                for k, (b, j) in enumerate(_pads(sim))}}
    films["max_pad_tilt_pk_pk"] = max(films["pad_tilt_pk_pk"].values(), default=None)
    stability = sim.stability.at(speed) if sim.stability is not None else None
    return {"first_index": int(first_index), "n": int(n), "t0": float(raw.t0),
            "healthy": not any(e["active"] for e in faults), "faults": faults, "films": films,
            "stability": stability}


def _pads(sim: Simulation) -> list[tuple[str, int]]:
    """``(support, k)`` of every pad (``k`` 1-based), in the kernel's and the records' order."""
    return [(s.name, k + 1) for s in sim.model.tilting_pad_supports
            for k in range(len(s.tilting_pad.pads))]


def _pk_pk(x: np.ndarray) -> float:
    """Peak-to-peak of a chunk's samples (0 for an empty chunk)."""
    return float(x.max() - x.min()) if x.size else 0.0


def contact_summary(truth: dict | None) -> str:
    """One line of what is in contact in a chunk's truth, for diagnostics (``none``).

    Each film that touched (``left/pad1 8.5 %``: its share of the chunk's samples) and each
    rub in contact with its ring (``seal_rub 22 %``).
    """
    if truth is None:
        return "none"
    parts = [f"{c['film']} {100 * c['fraction']:.1f} %" for c in truth["films"]["contacts"]]
    parts += [f"{f['name']} {100 * f['contact_fraction']:.1f} %" for f in truth["faults"]
              if f.get("contact_fraction")]
    return ", ".join(parts) or "none"
