"""The Runge-Kutta-Cash-Karp 4(5) step, six stages, fifth order propagated (the paper's GPU direct search's pair).

Cash & Karp, ACM TOMS 16 (1990) 201. The step controller around it is in
:mod:`bubblerep.solvers.core`.
"""

from __future__ import annotations

import numba

from .rk import axpy, rhs5, tolerance_ratio

STAGES = 6
ORDER = 5  # of the error estimate's leading term minus one: the controller uses 1/ORDER

# the Butcher tableau, named as in dop853.py: Ai_j the weight of stage j in stage i, Ci the node of stage i,
# Bi the propagated (fifth-order) weights, Ei the fifth minus fourth order weights (the error estimate)
A2_1 = 1.0 / 5.0
A3_1, A3_2 = 3.0 / 40.0, 9.0 / 40.0
A4_1, A4_2, A4_3 = 3.0 / 10.0, -9.0 / 10.0, 6.0 / 5.0
A5_1, A5_2, A5_3, A5_4 = -11.0 / 54.0, 5.0 / 2.0, -70.0 / 27.0, 35.0 / 27.0
A6_1, A6_2, A6_3, A6_4, A6_5 = 1631.0 / 55296.0, 175.0 / 512.0, 575.0 / 13824.0, 44275.0 / 110592.0, 253.0 / 4096.0
C2, C3, C4, C5, C6 = 1.0 / 5.0, 3.0 / 10.0, 3.0 / 5.0, 1.0, 7.0 / 8.0
B1, B3, B4, B6 = 37.0 / 378.0, 250.0 / 621.0, 125.0 / 594.0, 512.0 / 1771.0  # fifth order (B2 = B5 = 0)
E1 = B1 - 2825.0 / 27648.0  # fifth minus fourth order weights
E3 = B3 - 18575.0 / 48384.0
E4 = B4 - 13525.0 / 55296.0
E5 = -277.0 / 14336.0
E6 = B6 - 1.0 / 4.0


@numba.njit(cache=True)
def rkck_step(tau, y, k1, h, c, atol, rtol):
    """One Cash-Karp trial step from the 5-tuple ``y`` with ``k1 = f(tau, y)`` given.

    Stages k_i = f(τ + C_i h, y + h Σ_j A_ij k_j), the fifth-order solution y_new = y + h Σ_i B_i k_i and
    the error y_new - y_4th = h Σ_i E_i k_i (E_i: fifth- minus fourth-order weights).

    Args:
        tau: the time, cycles.
        y: the 5-tuple state.
        k1: f(tau, y), kept from the previous accepted step.
        h: the trial step, cycles.
        c: the coefficient vector.
        atol, rtol: the tolerances.

    Returns:
        ``(y_new, ratio)``, ``ratio`` from :func:`~bubblerep.solvers.rk.tolerance_ratio` (> 1 accepts).
    """
    k2 = rhs5(tau + C2 * h, axpy(y, k1, h * A2_1), c)
    k3 = rhs5(tau + C3 * h, axpy(axpy(y, k1, h * A3_1), k2, h * A3_2), c)
    k4 = rhs5(tau + C4 * h, axpy(axpy(axpy(y, k1, h * A4_1), k2, h * A4_2), k3, h * A4_3), c)
    k5 = rhs5(tau + C5 * h, axpy(axpy(axpy(axpy(y, k1, h * A5_1), k2, h * A5_2), k3, h * A5_3),
                                   k4, h * A5_4), c)
    k6 = rhs5(tau + C6 * h, axpy(axpy(axpy(axpy(axpy(y, k1, h * A6_1), k2, h * A6_2), k3, h * A6_3),
                                         k4, h * A6_4), k5, h * A6_5), c)
    y_new = axpy(axpy(axpy(axpy(y, k1, h * B1), k3, h * B3), k4, h * B4), k6, h * B6)
    zero = (0.0, 0.0, 0.0, 0.0, 0.0)
    err = axpy(axpy(axpy(axpy(axpy(zero, k1, h * E1), k3, h * E3), k4, h * E4), k5, h * E5), k6, h * E6)
    return y_new, tolerance_ratio(y, y_new, err, atol, rtol)
