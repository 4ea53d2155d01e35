"""Cavitation without re-formation (``cavitation: reynolds_no_reformation``).

The reference is the complementarity (Reynolds) solution of the same film: on a pad it must be
kept from the leading edge up to the first interior node held at zero, and zero after it; in a
damper the pressure zone with the peak is kept and the others are held at zero.  The exact
derivatives for the held set are checked against central differences, as for the other models.
"""

from dataclasses import replace

import numpy as np
import pytest
from test_damper import TABLE2, cco_state
from test_film_derivatives import (
    WHIRL,
    assert_derivatives_match,
    central_differences,
    damper_derivatives,
    damper_differences,
    pad_case,
)
from test_tilting_pad import CP, OMEGA, R, table1_bearing

from rotor_sim_ros.core.film import hold_after_rupture
from rotor_sim_ros.core.squeeze_film import DamperFilmKernel, SqueezeFilmDamper
from rotor_sim_ros.core.tilting_pad import (
    N_PAD_INPUTS,
    N_PAD_OUTPUTS,
    PadFilmKernel,
    SolidContact,
    pad_film_derivatives,
)

NO_REFORMATION = "reynolds_no_reformation"


def test_a_pad_film_stays_ruptured_after_its_first_rupture():
    kern = PadFilmKernel((table1_bearing(),))
    journal = np.array([[0.2 * CP, -0.1 * CP, 0.0, 0.0]])
    pads = np.zeros((4, 4))
    reyn = kern.evaluate(journal, pads, OMEGA)
    held = [kern.fixed[s].copy() for s in kern.slices]
    once = kern.evaluate(journal, pads, OMEGA, cavitation=NO_REFORMATION)
    for k, (p, q, h) in enumerate(zip(reyn.pressure, once.pressure, held, strict=True)):
        interior = np.flatnonzero(h[1:-1]) + 1
        cut = interior[0] if interior.size else len(p)
        assert np.allclose(q[:cut], p[:cut], rtol=1e-12, atol=0.0), k
        assert np.all(q[cut:] == 0.0), k
    # the upper-left pad (pivot 135°): its inlet diverges and ruptures, and the Reynolds film
    # re-forms where the film converges again near the trailing edge; without re-formation
    # that pad carries nothing
    p2 = reyn.pressure[1]
    assert held[1][1] and p2.max() > 0.0 and np.argmax(p2) > len(p2) // 2
    assert np.all(once.pressure[1] == 0.0) and once.fx[1] == 0.0
    assert abs(reyn.fx[1]) > 1.0  # N: what re-formation adds
    for k in (0, 2, 3):
        assert once.fx[k] == pytest.approx(reyn.fx[k], rel=1e-12, abs=1e-12)


def test_a_damper_keeps_the_pressure_zone_of_its_peak():
    # two zones on a ring of 12 nodes: the one holding the peak stays
    p = np.array([0, 2, 3, 1, 0, 0, 5, 7, 0, 0, 0, 1.0])
    fixed = p == 0.0
    hold_after_rupture(p, fixed, True)
    assert list(np.flatnonzero(p)) == [6, 7]
    assert list(np.flatnonzero(~fixed)) == [6, 7]
    # a zone across the ring's seam
    p = np.array([4, 0, 0, 1, 0, 0, 0, 0, 0, 0, 2, 3.0])
    fixed = p == 0.0
    hold_after_rupture(p, fixed, True)
    assert list(np.flatnonzero(p)) == [0, 10, 11]
    # a full ring is one zone, a film without pressure is held everywhere
    p = np.ones(8)
    fixed = np.zeros(8, dtype=bool)
    hold_after_rupture(p, fixed, True)
    assert np.all(p == 1.0) and not fixed.any()
    p = np.zeros(8)
    fixed = np.ones(8, dtype=bool)
    hold_after_rupture(p, fixed, True)
    assert np.all(p == 0.0) and fixed.all()


def test_a_circular_centred_orbit_has_one_zone_either_way():
    # the π film of a circular centred orbit is a single zone: both readings agree
    housing = cco_state(0.4, WHIRL, TABLE2["clearance"])[0].reshape(1, 4)
    reyn = DamperFilmKernel((SqueezeFilmDamper(**TABLE2),)).evaluate(housing)
    once = DamperFilmKernel((SqueezeFilmDamper(**TABLE2, cavitation=NO_REFORMATION),)
                            ).evaluate(housing)
    assert np.array_equal(once.pressure[0], reyn.pressure[0])
    assert 0 < np.count_nonzero(reyn.pressure[0]) < len(reyn.pressure[0])


@pytest.mark.parametrize("case", ["open", "cavitated", "unloaded"])
def test_pad_derivatives_without_reformation_equal_central_differences(case):
    brg, journal, pads = pad_case(case)
    check_pad_derivatives(PadFilmKernel((replace(brg, cavitation=NO_REFORMATION),)), journal,
                          pads)


def check_pad_derivatives(kern, journal, pads):
    """The exact pad derivatives at ``journal``, ``pads`` against central differences."""
    kern.evaluate(journal, pads, OMEGA)
    fixed = kern.fixed.copy()
    exact = np.zeros((kern.n_pads, N_PAD_OUTPUTS, N_PAD_INPUTS))
    pad_film_derivatives(journal, pads, OMEGA, *kern.args(), kern.fixed, exact,
                         np.zeros(kern.node_off[-1]), kern.work)
    same_set = []

    def outputs(dx):
        f = kern.evaluate(journal + dx[[0, 1, 4, 5]], pads + dx[[2, 3, 6, 7]], OMEGA)
        same_set.append(np.array_equal(kern.fixed, fixed))
        return np.stack([f.fx, f.fy, f.fp, f.mp, f.ft], axis=1)

    scales = np.array([CP, CP, CP / R, CP, OMEGA * CP, OMEGA * CP, OMEGA * CP / R, OMEGA * CP])
    reference = central_differences(outputs, scales)
    assert all(same_set)
    assert_derivatives_match(exact, reference, scales)


def test_damper_derivatives_without_reformation_equal_central_differences():
    cd = TABLE2["clearance"]
    housing = np.array([[0.2 * cd, -0.3 * cd, 0.1 * cd * WHIRL, 0.05 * cd * WHIRL]])
    kern, exact = damper_derivatives(SqueezeFilmDamper(**TABLE2, cavitation=NO_REFORMATION),
                                     housing)
    assert kern.fixed.any() and not kern.fixed.all()
    scales = np.array([cd, cd, cd * WHIRL, cd * WHIRL])
    assert_derivatives_match(exact, damper_differences(kern, housing, scales), scales)


def test_derivatives_of_a_pad_in_solid_contact_equal_central_differences():
    # a pad whose film is held at the touching thickness over part of its arc, with the
    # lining's pressure and friction: the film (held nodes fixed) and the lining together
    brg = replace(table1_bearing(), contact=SolidContact(stiffness=1e13, damping=1e8,
                                                         friction=0.15))
    kern = PadFilmKernel((brg,))
    journal = np.array([[0.0, -0.992 * CP, 0.0, -0.02 * OMEGA * CP]])
    pads = np.zeros((4, 4))
    f0 = kern.evaluate(journal, pads, OMEGA)
    assert f0.h_min.min() < 0.02 * CP        # pads 3 and 4 touch
    check_pad_derivatives(kern, journal, pads)
