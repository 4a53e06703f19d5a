"""The Runge-Kutta-Cash-Karp 4(5) step (the pair of the paper's GPU direct search), six stages, fifth order propagated.

Cash & Karp, ACM TOMS 16 (1990) 201. The step controller around it is in
:mod:`bubblerep.solvers.core`.
"""

from __future__ import annotations

import numba

from .rk import axpy, rhs5, tolerance_ratio

STAGES = 6
ORDER = 5  # of the error estimate's leading term minus one: the controller uses 1/ORDER

A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 3.0 / 10.0, -9.0 / 10.0, 6.0 / 5.0
A51, A52, A53, A54 = -11.0 / 54.0, 5.0 / 2.0, -70.0 / 27.0, 35.0 / 27.0
A61, A62, A63, A64, A65 = 1631.0 / 55296.0, 175.0 / 512.0, 575.0 / 13824.0, 44275.0 / 110592.0, 253.0 / 4096.0
NODE2, NODE3, NODE4, NODE5, NODE6 = 1.0 / 5.0, 3.0 / 10.0, 3.0 / 5.0, 1.0, 7.0 / 8.0
B1, B3, B4, B6 = 37.0 / 378.0, 250.0 / 621.0, 125.0 / 594.0, 512.0 / 1771.0  # fifth order (B2 = B5 = 0)
E1 = B1 - 2825.0 / 27648.0  # fifth minus fourth order weights
E3 = B3 - 18575.0 / 48384.0
E4 = B4 - 13525.0 / 55296.0
E5 = -277.0 / 14336.0
E6 = B6 - 1.0 / 4.0


@numba.njit(cache=True)
def rkck_step(tau, y, k1, h, c, atol, rtol):
    """One Cash-Karp trial step from the 5-tuple ``y`` with ``k1 = f(tau, y)`` given.

    Returns ``(y_new, ratio)``, ``ratio`` from :func:`~bubblerep.solvers.rk.tolerance_ratio`.
    """
    k2 = rhs5(tau + NODE2 * h, axpy(y, k1, h * A21), c)
    k3 = rhs5(tau + NODE3 * h, axpy(axpy(y, k1, h * A31), k2, h * A32), c)
    k4 = rhs5(tau + NODE4 * h, axpy(axpy(axpy(y, k1, h * A41), k2, h * A42), k3, h * A43), c)
    k5 = rhs5(tau + NODE5 * h, axpy(axpy(axpy(axpy(y, k1, h * A51), k2, h * A52), k3, h * A53),
                                   k4, h * A54), c)
    k6 = rhs5(tau + NODE6 * h, axpy(axpy(axpy(axpy(axpy(y, k1, h * A61), k2, h * A62), k3, h * A63),
                                         k4, h * A64), k5, h * A65), c)
    y_new = axpy(axpy(axpy(axpy(y, k1, h * B1), k3, h * B3), k4, h * B4), k6, h * B6)
    zero = (0.0, 0.0, 0.0, 0.0, 0.0)
    err = axpy(axpy(axpy(axpy(axpy(zero, k1, h * E1), k3, h * E3), k4, h * E4), k5, h * E5), k6, h * E6)
    return y_new, tolerance_ratio(y, y_new, err, atol, rtol)
