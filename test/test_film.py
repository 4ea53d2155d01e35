"""Reynolds-equation solver (eqs (5), (A4)): linear algebra, complementarity, limits."""

import numpy as np
import pytest

from rotor_sim_ros.core import film
from rotor_sim_ros.core.film import CAV_GUMBEL, CAV_NONE, CAV_REYNOLDS


def random_system(n, periodic, rng):
    """An SPD M-matrix tridiagonal system like the film's (positive weights a, c)."""
    a = rng.uniform(0.5, 2.0, n if periodic else n - 1)
    c = rng.uniform(0.0, 0.05, n if periodic else n - 1)
    sub, dia, sup = np.zeros(n), np.zeros(n), np.zeros(n)
    for e in range(len(a)):
        i, j = e, (e + 1) % n
        dia[i] += a[e] + 2 * c[e]
        dia[j] += a[e] + 2 * c[e]
        sup[i] += -a[e] + c[e]
        sub[j] += -a[e] + c[e]
    rhs = rng.normal(size=n)
    return sub, dia, sup, rhs


def dense(sub, dia, sup, periodic):
    n = len(dia)
    A = np.diag(dia) + np.diag(sub[1:], -1) + np.diag(sup[:-1], 1)
    if periodic:
        A[0, n - 1] = sub[0]
        A[n - 1, 0] = sup[n - 1]
    return A


@pytest.mark.parametrize("periodic", [False, True])
def test_tridiagonal_and_cyclic_solvers(periodic):
    rng = np.random.default_rng(3)
    sub, dia, sup, rhs = random_system(25, periodic, rng)
    x = np.zeros(25)
    ws = np.zeros((4, 25))
    if periodic:
        film.solve_cyclic(sub, dia, sup, rhs, x, ws[0], ws[1], ws[2], ws[3])
    else:
        film.solve_tridiagonal(sub, dia, sup, rhs, x, ws[0])
    assert np.allclose(dense(sub, dia, sup, periodic) @ x, rhs, atol=1e-12)


def lcp_by_enumeration_check(A, b, p, free_mask):
    """KKT conditions of min ½pᵀAp − bᵀp over p ≥ 0 on the free nodes."""
    lam = A @ p - b
    assert np.all(p[free_mask] >= -1e-12)
    assert np.all(lam[free_mask] >= -1e-10)
    assert np.all(np.abs(p[free_mask] * lam[free_mask]) < 1e-10)


@pytest.mark.parametrize("periodic", [False, True])
@pytest.mark.parametrize("seed", range(5))
def test_reynolds_cavitation_solves_the_complementarity_problem(periodic, seed):
    rng = np.random.default_rng(seed)
    n = 31
    sub, dia, sup, rhs = random_system(n, periodic, rng)
    p = np.zeros(n)
    fixed = np.zeros(n, dtype=bool)
    ws = np.zeros((8, n))
    it = film.solve_film(sub, dia, sup, rhs, periodic, CAV_REYNOLDS, p, fixed, ws)
    assert it > 0
    free = np.ones(n, dtype=bool)
    A = dense(sub, dia, sup, periodic)
    if not periodic:
        free[[0, -1]] = False
        assert p[0] == 0 and p[-1] == 0
        # edge rows are Dirichlet: check KKT on the interior system
        A = A[1:-1, 1:-1]
        lcp_by_enumeration_check(A, rhs[1:-1], p[1:-1], free[1:-1])
    else:
        lcp_by_enumeration_check(A, rhs, p, free)
    # a warm start from the final set gives the same solution
    p2 = np.zeros(n)
    film.solve_film(sub, dia, sup, rhs, periodic, CAV_REYNOLDS, p2, fixed.copy(), ws)
    assert np.allclose(p2, p, atol=1e-14)


def test_gumbel_and_full_film_options():
    rng = np.random.default_rng(7)
    n = 21
    sub, dia, sup, rhs = random_system(n, False, rng)
    ws = np.zeros((8, n))
    full = np.zeros(n)
    film.solve_film(sub, dia, sup, rhs, False, CAV_NONE, full, np.zeros(n, bool), ws)
    gumbel = np.zeros(n)
    film.solve_film(sub, dia, sup, rhs, False, CAV_GUMBEL, gumbel, np.zeros(n, bool), ws)
    A = dense(sub, dia, sup, False)[1:-1, 1:-1]
    assert np.allclose(A @ full[1:-1], rhs[1:-1], atol=1e-12)
    assert np.any(full < 0)
    assert np.array_equal(gumbel, np.maximum(full, 0.0))


def test_no_load_gives_no_pressure():
    rng = np.random.default_rng(1)
    n = 15
    sub, dia, sup, _ = random_system(n, True, rng)
    rhs = -np.abs(rng.normal(size=n))
    p = np.ones(n)
    film.solve_film(sub, dia, sup, rhs, True, CAV_REYNOLDS, p, np.zeros(n, bool), np.zeros((8, n)))
    assert np.all(p == 0.0)


def test_element_weights_are_exact_for_linear_fields():
    th = np.linspace(0.2, 1.5, 11)
    W = film.element_weights(th, [np.cos, lambda t: np.ones_like(t)], periodic=False)
    p = 2.0 + 3.0 * th
    # ∫ (2 + 3θ) cos θ dθ and ∫ (2 + 3θ) dθ in closed form
    a, b = th[0], th[-1]
    exact_cos = (2 * np.sin(b) + 3 * (b * np.sin(b) + np.cos(b))) - \
        (2 * np.sin(a) + 3 * (a * np.sin(a) + np.cos(a)))
    exact_one = 2 * (b - a) + 1.5 * (b**2 - a**2)
    assert W[0] @ p == pytest.approx(exact_cos, rel=1e-12)
    assert W[1] @ p == pytest.approx(exact_one, rel=1e-12)


def test_axial_factors_as_printed():
    # eq (6): B1 = (n+4)/(n+3), B2 = (n+1)/n; ∫₀¹ (1 − zⁿ) dz = n/(n+1)
    b1, b2, frac = film.axial_factors(2.25)
    assert b1 == pytest.approx(6.25 / 5.25)
    assert b2 == pytest.approx(3.25 / 2.25)
    z = np.linspace(0, 1, 200001)
    assert frac == pytest.approx(np.trapezoid(1 - z**2.25, z), rel=1e-8)


def test_compiled_kernels_equal_python_reference():
    rng = np.random.default_rng(11)
    n = 31
    sub, dia, sup, rhs = random_system(n, True, rng)
    out = []
    for fn in (film.solve_film, film.solve_film.py_func):
        p = np.zeros(n)
        fn(sub, dia, sup, rhs, True, CAV_REYNOLDS, p, np.zeros(n, bool), np.zeros((8, n)))
        out.append(p)
    assert np.allclose(out[0], out[1], rtol=1e-13, atol=1e-15)
