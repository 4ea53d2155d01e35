"""Exact film derivatives against central differences of the nonlinear films.

``pad_film_derivatives`` and ``damper_film_derivatives`` differentiate the film forces for the
cavitated set of the last evaluation; where that set does not change nearby they are the
derivatives of the films, so central differences of the full evaluations (eqs (5), (7)–(13);
(A4)–(A9)) must reproduce them on open, partly cavitated and unloaded films.

Tolerance: input ``c`` is stepped by ``±STEP · scale_c`` (its scale: the clearance for a
position, ``Cp/R`` for a tilt, ``Ω`` times those for a rate), and derivatives are compared
scaled the same way, against the largest scaled derivative of that output.  The differences err
by truncation, ``h² F'''/6``: the forces vary like ``h̄⁻³``, so relatively ``≈ STEP²/h̄_min³``,
about 1e-9 for the thinnest film here (``h̄_min ≈ 0.2``), and by rounding, ``≈ ε/STEP`` times
the cancellation in ``F(x + h) − F(x − h)`` (about 10), about 1e-9; ``STEP = 3e-6`` balances
the two (measured: at most 5e-10), and the kernels solve exactly to rounding.  ``RTOL = 1e-8``
leaves a margin of ten over the estimates and is far below the effect of a missing term (the
turbulence slope alone is 3–12 % of ``d(h̄³/k)/dh̄`` here).  Every difference is taken with the
same cavitated set as the derivative (checked), so the film is smooth across the step.
"""

import numpy as np
import pytest
from test_damper import TABLE2
from test_tilting_pad import CP, OMEGA, R, table1_bearing

from rotor_sim_ros.core.squeeze_film import (
    N_DAMPER_INPUTS,
    N_DAMPER_OUTPUTS,
    DamperFilmKernel,
    SqueezeFilmDamper,
    damper_film_derivatives,
)
from rotor_sim_ros.core.tilting_pad import (
    N_PAD_INPUTS,
    N_PAD_OUTPUTS,
    PadFilmKernel,
    pad_film_derivatives,
)

STEP = 3e-6
RTOL = 1e-8
WHIRL = 837.76  # rad/s, the velocity scale of the damper


def central_differences(outputs, scales):
    """``∂outputs/∂x`` at ``x = 0`` (inputs as last axis) by central differences."""
    cols = []
    for c, s in enumerate(scales):
        h = STEP * s
        dx = np.zeros(len(scales))
        dx[c] = h
        cols.append((outputs(dx) - outputs(-dx)) / (2 * h))
    return np.stack(cols, axis=-1)


def assert_derivatives_match(exact, reference, scales):
    """Scaled derivatives agree to RTOL of each output's largest scaled derivative."""
    exact = exact * scales
    reference = reference * scales
    size = np.abs(reference).max(axis=-1, keepdims=True)
    assert np.all(np.abs(exact - reference) <= RTOL * size)


def pad_case(name):
    """(bearing, journal, pads) of an open, a partly cavitated and a partly unloaded state."""
    if name == "open":
        # centred journal, pads tilted into a wedge over their whole arc (δ̄ = 0.3, no preload)
        brg = table1_bearing()
        journal = [[0.0, 0.0, 0.01 * OMEGA * CP, -0.01 * OMEGA * CP]]
        pads = [[0.3 * CP / R, 0.05 * CP, 0.01 * OMEGA * CP / R, 0.005 * OMEGA * CP]] * 4
    elif name == "cavitated":
        # preloaded pads: the films of pads 1 and 4 rupture part-way along the pad
        brg = table1_bearing(preload=0.5)
        journal = [[0.1 * CP, -0.3 * CP, 0.01, -0.02]]
        pads = [[2e-5, 1e-6, 0.02, 1e-3]] * 4
    else:
        # journal down: the films of the untilted pads 1 and 4 diverge and carry no pressure
        brg = table1_bearing()
        journal = [[0.0, -0.3 * CP, 0.0, 0.0]]
        pads = np.zeros((4, 4))
    return brg, np.array(journal, dtype=float), np.array(pads, dtype=float)


@pytest.mark.parametrize("case", ["open", "cavitated", "unloaded"])
def test_pad_film_derivatives_equal_central_differences(case):
    brg, journal, pads = pad_case(case)
    kern = PadFilmKernel((brg,))
    kern.evaluate(journal, pads, OMEGA)
    fixed = kern.fixed.copy()
    exact = np.zeros((kern.n_pads, N_PAD_OUTPUTS, N_PAD_INPUTS))
    pad_film_derivatives(journal, pads, OMEGA, *kern.args(), kern.fixed, exact,
                         np.zeros(kern.node_off[-1]), kern.work)
    interior = [fixed[s][1:-1] for s in kern.slices]
    if case == "open":
        assert not any(f.any() for f in interior)
    elif case == "cavitated":
        assert [bool(f.any() and not f.all()) for f in interior] == [True, False, False, True]
    else:
        assert [bool(f.all()) for f in interior] == [True, False, False, True]
        assert np.all(exact[[0, 3]] == 0.0)
    same_set = []

    def outputs(dx):
        # (X, Y, δ, γ, Ẋ, Ẏ, δ̇, γ̇): every pad's own δ, γ move with the pad inputs
        j = journal + dx[[0, 1, 4, 5]]
        p = pads + dx[[2, 3, 6, 7]]
        f = kern.evaluate(j, p, OMEGA)
        same_set.append(np.array_equal(kern.fixed, fixed))
        return np.stack([f.fx, f.fy, f.fp, f.mp, f.ft], axis=1)

    rate = OMEGA
    scales = np.array([CP, CP, CP / R, CP, rate * CP, rate * CP, rate * CP / R, rate * CP])
    reference = central_differences(outputs, scales)
    assert all(same_set)
    assert_derivatives_match(exact, reference, scales)


def damper_derivatives(damper, housing):
    kern = DamperFilmKernel((damper,))
    kern.evaluate(housing)
    exact = np.zeros((1, N_DAMPER_OUTPUTS, N_DAMPER_INPUTS))
    damper_film_derivatives(housing, *kern.args(), kern.fixed, exact,
                            np.zeros(kern.node_off[-1]), kern.work)
    return kern, exact


def damper_differences(kern, housing, scales):
    fixed = kern.fixed.copy()
    same_set = []

    def outputs(dx):
        f = kern.evaluate(housing + dx)
        same_set.append(np.array_equal(kern.fixed, fixed))
        return np.stack([f.fx, f.fy], axis=1)

    reference = central_differences(outputs, scales)
    assert all(same_set)
    return reference


@pytest.mark.parametrize("cavitation", ["none", "reynolds"])
def test_damper_film_derivatives_equal_central_differences(cavitation):
    cd = TABLE2["clearance"]
    housing = np.array([[0.2 * cd, -0.3 * cd, 0.1 * cd * WHIRL, 0.05 * cd * WHIRL]])
    kern, exact = damper_derivatives(SqueezeFilmDamper(**TABLE2, cavitation=cavitation),
                                     housing)
    # the full film is open everywhere; the Reynolds film ruptures on part of the circle
    assert kern.fixed.any() == (cavitation == "reynolds") and not kern.fixed.all()
    scales = np.array([cd, cd, cd * WHIRL, cd * WHIRL])
    assert_derivatives_match(exact, damper_differences(kern, housing, scales), scales)


def test_damper_at_rest_derivatives_are_those_of_the_first_motion():
    # a housing at rest carries no load in any position (∂/∂x = 0), and the film is not yet
    # ruptured: the rate derivatives are those of the full film (set_unloaded leaves every
    # node of a film at rest free)
    cd = TABLE2["clearance"]
    housing = np.array([[0.2 * cd, -0.3 * cd, 0.0, 0.0]])
    kern, exact = damper_derivatives(SqueezeFilmDamper(**TABLE2), housing)
    assert not kern.fixed.any()
    scales = np.array([cd, cd, cd * WHIRL, cd * WHIRL])
    full = DamperFilmKernel((SqueezeFilmDamper(**TABLE2, cavitation="none"),))
    full.evaluate(housing)
    reference = damper_differences(full, housing, scales)
    assert np.all(exact[..., :2] == 0.0) and np.all(reference[..., :2] == 0.0)
    assert_derivatives_match(exact, reference, scales)
    assert np.abs(exact[..., 2:]).max() > 0
