"""Adaptive Runge-Kutta-Cash-Karp 4(5), the one integrator core of bubblerep.

Written once, with scalar state (no heap, no arrays but the coefficient
vector), so the same source compiles for the CPU (``numba.njit``) and for the
GPU (called from a ``numba.cuda`` kernel, see :mod:`bubblerep.solvers.cuda`).

Error control as in MPGOS (docs/model.md): per component
``tol_i = max(rtol * max(|y_new_i|, |y_i|), atol)``; a step is accepted iff
``err_i < tol_i`` for every component; the next step is
``0.9 * min_i(tol_i/err_i)^(1/5)`` (accepted) or ``^(1/4)`` (rejected) times
the last, clamped to ``[0.1, 5]``. The fifth-order solution is propagated.

The integrator advances whole acoustic cycles (``tau`` in units of the f0
period): steps are clipped to land exactly on the cycle end, and the integral
of the position over the cycle is a fifth state component, so the per-cycle
mean position is exact to tolerance.
"""

from __future__ import annotations

import math

import numba

from ..physics.model import rhs
from .status import Status

OK = int(Status.OK)
NONFINITE = int(Status.NONFINITE)
STEP_UNDERFLOW = int(Status.STEP_UNDERFLOW)
MAX_STEPS = int(Status.MAX_STEPS)

# Cash-Karp tableau.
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

SAFETY, FACTOR_MIN, FACTOR_MAX = 0.9, 0.1, 5.0


@numba.njit(cache=True, inline="always")
def _axpy(y, k, s):
    """y + s * k for 5-tuples."""
    return (y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2], y[3] + s * k[3], y[4] + s * k[4])


@numba.njit(cache=True, inline="always")
def _rhs5(tau, y, c):
    return rhs(tau, y[0], y[1], y[2], y[3], c)


@numba.njit(cache=True)
def rkck_step(tau, y, h, c, atol, rtol):
    """One Cash-Karp trial step from the 5-tuple ``y``.

    Returns ``(y_new, ratio)`` where ``ratio = min_i tol_i / err_i`` (> 1 means
    accept); ``ratio`` is NaN when the trial state is not finite or has R <= 0.
    """
    k1 = _rhs5(tau, y, c)
    k2 = _rhs5(tau + NODE2 * h, _axpy(y, k1, h * A21), c)
    k3 = _rhs5(tau + NODE3 * h, _axpy(_axpy(y, k1, h * A31), k2, h * A32), c)
    k4 = _rhs5(tau + NODE4 * h, _axpy(_axpy(_axpy(y, k1, h * A41), k2, h * A42), k3, h * A43), c)
    k5 = _rhs5(tau + NODE5 * h, _axpy(_axpy(_axpy(_axpy(y, k1, h * A51), k2, h * A52), k3, h * A53),
                                   k4, h * A54), c)
    k6 = _rhs5(tau + NODE6 * h, _axpy(_axpy(_axpy(_axpy(_axpy(y, k1, h * A61), k2, h * A62), k3, h * A63),
                                         k4, h * A64), k5, h * A65), c)
    y_new = _axpy(_axpy(_axpy(_axpy(y, k1, h * B1), k3, h * B3), k4, h * B4), k6, h * B6)
    zero = (0.0, 0.0, 0.0, 0.0, 0.0)
    err = _axpy(_axpy(_axpy(_axpy(_axpy(zero, k1, h * E1), k3, h * E3), k4, h * E4), k5, h * E5), k6, h * E6)

    ratio = math.inf
    for i in range(5):
        if not math.isfinite(y_new[i]) or not math.isfinite(err[i]):
            return y_new, math.nan
        tol = max(rtol * max(abs(y_new[i]), abs(y[i])), atol)
        e = abs(err[i])
        if e * ratio > tol:  # e > 0 here, so ratio = tol / e without a division by zero
            ratio = tol / e
    if y_new[0] <= 0.0:
        return y_new, math.nan
    return y_new, ratio


@numba.njit(cache=True)
def advance_cycle(tau, y1, y2, y3, y4, h, c, settings, steps_left):
    """Integrate one acoustic cycle, from ``tau`` to exactly ``tau + 1``.

    ``h`` is the proposed first step (cycles), e.g. the one returned by the
    previous cycle; ``settings`` is ``(atol, rtol, h_min, h_max)`` (see
    :func:`step_settings`). Returns ``(tau, y1, y2, y3, y4, h_next, accepted,
    rejected, status, x_mean, r_min, r_max)``: time and state at the cycle end
    (or at the failure point), the step proposal for the next cycle, the step counts,
    a :class:`Status` code, the cycle-mean of x/lambda0 (NaN on failure) and
    the min/max of R/R0 over the accepted step points.
    """
    atol, rtol, h_min, h_max = settings
    tau_end = tau + 1.0
    y = (y1, y2, y3, y4, 0.0)  # y[4]: integral of x/lambda0 since the cycle start
    r_min = y1
    r_max = y1
    accepted = 0
    rejected = 0
    status = OK
    h = min(h, h_max)
    while tau < tau_end:
        if accepted + rejected >= steps_left:
            status = MAX_STEPS
            break
        last = tau + h >= tau_end
        h_try = tau_end - tau if last else h
        y_new, ratio = rkck_step(tau, y, h_try, c, atol, rtol)
        if ratio > 1.0:
            accepted += 1
            tau = tau_end if last else tau + h_try
            y = y_new
            r_min = min(r_min, y[0])
            r_max = max(r_max, y[0])
            factor = min(FACTOR_MAX, SAFETY * ratio ** 0.2)
            # a step clipped at the cycle end says little about the right size: keep the proposal
            if not last:
                h = min(h_try * factor, h_max)
        else:
            rejected += 1
            factor = FACTOR_MIN if math.isnan(ratio) else max(FACTOR_MIN, SAFETY * ratio ** 0.25)
            h = h_try * factor
            if h < h_min:
                status = STEP_UNDERFLOW
                break
    x_mean = y[4] if status == OK else math.nan
    return tau, y[0], y[1], y[2], y[3], h, accepted, rejected, status, x_mean, r_min, r_max


def step_settings(solver) -> tuple[float, float, float, float]:
    """The solver settings the core reads, as one tuple: ``(atol, rtol, h_min, h_max)`` (cycles)."""
    return (float(solver.atol), float(solver.rtol), float(solver.h_min_cycles), float(solver.h_max_cycles))


def integrate_one(i, y0, tau0, h0, c, n_cycles, n_record, settings, step_budget, out):
    """Integrate trajectory ``i`` over ``n_cycles`` cycles; record the last ``n_record``.

    Plain Python, compiled twice: for the CPU (:data:`integrate_one_cpu`) and as
    a CUDA device function. Inputs are row ``i`` of ``y0 (n, 4)``, ``tau0 (n,)``,
    ``h0 (n,)``, ``step_budget (n,)`` (steps allowed, accepted + rejected), ``c``
    (this trajectory's coefficient vector) and ``settings`` (:func:`step_settings`).
    ``out`` is the tuple ``(y, tau, h, accepted, rejected, status, x_mean, r_min, r_max)``
    of output arrays: row ``i`` is written; recorded cycles not reached stay as preset.
    """
    y_out, tau_out, h_out, accepted_out, rejected_out, status_out, x_mean, r_min, r_max = out
    y1, y2, y3, y4 = y0[i, 0], y0[i, 1], y0[i, 2], y0[i, 3]
    tau = tau0[i]
    h = h0[i]
    accepted = 0
    rejected = 0
    status = OK
    if not (math.isfinite(y1) and math.isfinite(y2) and math.isfinite(y3) and math.isfinite(y4)
            and math.isfinite(tau) and y1 > 0.0):
        status = NONFINITE
    for j in range(c.shape[0]):
        if not math.isfinite(c[j]):
            status = NONFINITE
    first_recorded = n_cycles - n_record
    cycle = 0
    while status == OK and cycle < n_cycles:
        tau, y1, y2, y3, y4, h, acc, rej, status, xm, rmin, rmax = advance_cycle(
            tau, y1, y2, y3, y4, h, c, settings, step_budget[i] - accepted - rejected)
        accepted += acc
        rejected += rej
        if status == OK:
            tau = tau0[i] + (cycle + 1)  # whole cycles, without accumulated rounding
        if cycle >= first_recorded:
            x_mean[i, cycle - first_recorded] = xm
            r_min[i, cycle - first_recorded] = rmin
            r_max[i, cycle - first_recorded] = rmax
        cycle += 1
    y_out[i, 0] = y1
    y_out[i, 1] = y2
    y_out[i, 2] = y3
    y_out[i, 3] = y4
    tau_out[i] = tau
    h_out[i] = h
    accepted_out[i] = accepted
    rejected_out[i] = rejected
    status_out[i] = status


integrate_one_cpu = numba.njit(cache=True)(integrate_one)


@numba.njit(cache=True, parallel=True)
def integrate_rows_parallel(y0, tau0, h0, coef, n_cycles, n_record, settings, step_budget, out):
    """All rows of a batch on numba's thread pool (dynamic scheduling set by the caller)."""
    for i in numba.prange(y0.shape[0]):
        integrate_one_cpu(i, y0, tau0, h0, coef[i], n_cycles, n_record, settings, step_budget, out)
