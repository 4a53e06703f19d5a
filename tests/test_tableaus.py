"""The Runge-Kutta tableaus: order conditions, and the order seen in a convergence test."""

import math
from fractions import Fraction

import numpy as np
import pytest

from bubblerep.solvers import dop853, rkck


def dop853_tableau():
    """(A, b, c, e5, e3) from the module's named constants (absent a_ij are zero)."""
    n = dop853.STAGES
    a = np.zeros((n, n))
    for i in range(1, n):
        for j in range(i):
            a[i, j] = getattr(dop853, f"A{i + 1}_{j + 1}", 0.0)
    b = np.array([getattr(dop853, f"B{j + 1}", 0.0) for j in range(n)])
    c = np.array([0.0] + [getattr(dop853, f"C{i + 1}") for i in range(1, n)])
    e5 = np.array([getattr(dop853, f"E5_{j + 1}", 0.0) for j in range(n)])
    e3 = np.array([getattr(dop853, f"E3_{j + 1}", 0.0) for j in range(n)])
    return a, b, c, e5, e3


def rkck_tableau():
    a = np.zeros((6, 6))
    rows = [(rkck.A2_1,), (rkck.A3_1, rkck.A3_2), (rkck.A4_1, rkck.A4_2, rkck.A4_3),
            (rkck.A5_1, rkck.A5_2, rkck.A5_3, rkck.A5_4), (rkck.A6_1, rkck.A6_2, rkck.A6_3, rkck.A6_4, rkck.A6_5)]
    for i, row in enumerate(rows, start=1):
        a[i, :i] = row
    b = np.array([rkck.B1, 0.0, rkck.B3, rkck.B4, 0.0, rkck.B6])
    c = np.array([0.0, rkck.C2, rkck.C3, rkck.C4, rkck.C5, rkck.C6])
    return a, b, c


@pytest.mark.parametrize("tableau, order", [(dop853_tableau()[:3], 8), (rkck_tableau(), 5)])
def test_consistency_quadrature_and_linear_order_conditions(tableau, order):
    a, b, c = tableau
    np.testing.assert_allclose(a.sum(axis=1), c, atol=1e-14)  # row sums are the nodes
    for k in range(1, order + 1):
        # quadrature: sum b_i c_i^(k-1) = 1/k; linear problem y' = y: b A^(k-1) 1 = 1/k!
        assert b @ c ** (k - 1) == pytest.approx(1.0 / k, abs=1e-13)
        assert b @ np.linalg.matrix_power(a, k - 1) @ np.ones(len(b)) == pytest.approx(
            1.0 / math.factorial(k), abs=1e-13)
    # a few non-linear (tree) conditions of order 4..order: b_i c_i a_ij c_j = 1/8, b A c^2 = 1/12, ...
    assert b @ (c * (a @ c)) == pytest.approx(1 / 8, abs=1e-13)
    assert b @ (a @ c ** 2) == pytest.approx(1 / 12, abs=1e-13)
    assert b @ (a @ (a @ c)) == pytest.approx(1 / 24, abs=1e-13)
    if order >= 8:
        # root with three leaves and a child with three leaves: order 8, density gamma = 8 * 4
        assert b @ (c ** 3 * (a @ c ** 3)) == pytest.approx(float(Fraction(1, 32)), abs=1e-12)
        assert b @ (a @ (a @ (a @ (a @ (a @ (a @ c)))))) == pytest.approx(1 / math.factorial(8), abs=1e-13)


def test_dop853_embedded_estimates_have_their_orders():
    """e5 and e3 are differences of solutions of order >= 5 and 3: they vanish on the lower conditions."""
    a, b, c, e5, e3 = dop853_tableau()
    for k in range(1, 6):
        assert e5 @ c ** (k - 1) == pytest.approx(0.0, abs=1e-12)
    for k in range(1, 4):
        assert e3 @ c ** (k - 1) == pytest.approx(0.0, abs=1e-12)
    assert abs(e3 @ c ** 3) > 1e-6  # ...and not on the next one: a real third-order estimate


def rk_solve(tableau, f, y0, t_end, n):
    a, b, c = tableau
    h, y, t = t_end / n, np.array(y0, float), 0.0
    for _ in range(n):
        k = np.zeros((len(b), len(y)))
        for i in range(len(b)):
            k[i] = f(t + c[i] * h, y + h * a[i, :i] @ k[:i])
        y, t = y + h * b @ k, t + h
    return y


@pytest.mark.parametrize("tableau, order", [(dop853_tableau()[:3], 8), (rkck_tableau(), 5)])
def test_convergence_order_on_a_linear_oscillator(tableau, order):
    """y'' = -y with fixed steps: halving the step divides the global error by ~2^order."""
    def f(t, y):
        return np.array([y[1], -y[0]])

    exact = np.array([math.cos(2.0), -math.sin(2.0)])
    errors = [np.abs(rk_solve(tableau, f, [1.0, 0.0], 2.0, n) - exact).max() for n in (4, 8, 16)]
    observed = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert (observed > order - 0.5).all(), observed


def test_compiled_step_has_local_order_nine_on_the_model(system):
    """The compiled DOP853 step on the bubble model: local error ~ h^9 against a fine reference."""
    from bubblerep.physics.model import coefficients
    from bubblerep.solvers.rk import rhs5

    c = coefficients(system, 0.5, 0.3)
    y = (1.0, 0.0, 0.05, 0.0, 0.0)

    def step(h):
        return np.array(dop853.dop853_step(0.0, y, rhs5(0.0, y, c), h, c, 1.0, 1.0)[0])

    def fine(h, n=64):
        state, t = y, 0.0
        for _ in range(n):
            state = dop853.dop853_step(t, state, rhs5(t, state, c), h / n, c, 1.0, 1.0)[0]
            t += h / n
        return np.array(state)

    hs = np.array([0.04, 0.02])
    errors = np.array([np.abs(step(h) - fine(h)).max() for h in hs])
    assert math.log2(errors[0] / errors[1]) > 7.5, errors
