"""Contact and numerical-failure events of a simulation.

When a film closes (thickness at or below the contact threshold at any node of a pad or
damper, in any integrator stage), the state becomes non-finite or diverges, the integrator
stops *before* taking the offending step.  :class:`FailureEvent` says what, when and where;
:class:`SimulationFailure` carries it together with the valid data computed before it.

A film that closes is told apart from a numerical blow-up: a physical contact is resolved by
the step (the film thins over several steps), whereas a film that falls by a large part of
its clearance within one step, or overshoots far through it, means the step is too large for
the model (kind ``unstable_step``, see :data:`~.simulation.FILM_JUMP`).
"""

from __future__ import annotations

from dataclasses import dataclass

CONTACT = "contact"
NON_FINITE = "non_finite"
DIVERGED = "diverged"
UNSTABLE_STEP = "unstable_step"
STEP_ADVICE = ("the step is too large for this model: try a smaller dt (the model file's "
               "integration.dt for rk4) or the rosw method")


@dataclass(frozen=True)
class FailureEvent:
    """A stop of the integration.

    ``kind`` is ``"contact"`` (a film closed), ``"unstable_step"`` (a film jumped shut within
    one step: the integration is unstable), ``"non_finite"`` or ``"diverged"``; ``time`` the
    sim time of the offending state or stage (s); ``support`` and ``pad`` (1-based, ``None``
    for a damper film or a non-film failure) locate the thinnest film; ``element`` is
    ``"pad"``, ``"lobe"`` (of a journal bearing) or ``"damper"``;
    ``min_film`` its minimum film thickness (m, ``≤ 0`` when the
    surfaces touch); ``film_before`` the same film one step earlier (m) and ``dt`` the step (s).
    """

    kind: str
    time: float
    support: str | None
    element: str | None
    pad: int | None
    min_film: float
    film_before: float | None = None
    dt: float | None = None

    @property
    def numerical(self) -> bool:
        """Whether the integration failed (the step), not the machine (a contact)."""
        return self.kind != CONTACT

    @property
    def location(self) -> str:
        """Human-readable location, e.g. ``left/pad4`` or ``right/damper``."""
        if self.support is None:
            return "system"
        if self.element in ("pad", "lobe"):
            return f"{self.support}/{self.element}{self.pad}"
        return f"{self.support}/{self.element}"

    def describe(self) -> str:
        """One-line description for logs and diagnostics (film in µm)."""
        if self.kind == UNSTABLE_STEP:
            before = self.film_before
            start = f"from {before * 1e6:.3f} µm " if before == before else ""
            return (f"unstable integration at t = {self.time:.6f} s, {self.location}: the "
                    f"minimum film fell {start}to {self.min_film * 1e6:.3f} µm within one step "
                    f"of {self.dt:g} s, which no contact does; {STEP_ADVICE}")
        what = {CONTACT: "film closed (contact)", NON_FINITE: "non-finite state",
                DIVERGED: "state diverged"}[self.kind]
        text = (f"{what} at t = {self.time:.6f} s, {self.location}, minimum film "
                f"{self.min_film * 1e6:.3f} µm")
        return text if self.kind == CONTACT else f"{text}; {STEP_ADVICE}"


class SimulationFailure(RuntimeError):  # noqa: N818 - an event, raised
    """Raised by :meth:`~.simulation.Simulation.advance` when the integration stops.

    ``event`` is the :class:`FailureEvent`; ``partial`` the chunk of valid samples computed
    in this call before the failure (possibly empty).
    """

    def __init__(self, event: FailureEvent, partial):
        super().__init__(event.describe())
        self.event = event
        self.partial = partial
