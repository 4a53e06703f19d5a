"""The integrator core: adaptive steps over whole acoustic cycles, per trajectory, for CPU and GPU.

Written once, with scalar state (no heap, no arrays but the coefficient
vector), so the same source compiles for the CPU (``numba.njit``) and for the
GPU (called from a ``numba.cuda`` kernel, see :mod:`bubblerep.solvers.cuda`).
Two embedded Runge-Kutta pairs share it (``solver.method``): Cash-Karp 4(5),
the paper's (:mod:`~bubblerep.solvers.rkck`), and Dormand-Prince 8(5,3)
(:mod:`~bubblerep.solvers.dop853`).

Error control as in MPGOS (docs/model.md): per component
``tol_i = max(rtol * max(|y_new_i|, |y_i|), atol)``; a step is accepted iff
``err_i < tol_i`` for every component; the next step is
``safety * min_i(tol_i/err_i)^(1/p)`` times the last, clamped, with p the
method's order (RKCK45: 1/5 accepted, 1/4 rejected, clamp [0.1, 5]; DOP853:
1/8, clamp [0.333, 6] as in Hairer's code). The higher-order solution is propagated.
The first stage at a state is evaluated once, however many trials start there.

The integrator advances whole acoustic cycles (``tau`` in units of the f0
period): steps are clipped to land exactly on the cycle end, and the integral
of the position over the cycle is a fifth state component, so the per-cycle
mean position is exact to tolerance.
"""

from __future__ import annotations

import math

import numba

from . import dop853, rkck
from .dop853 import dop853_step
from .rk import rhs5
from .rkck import rkck_step
from .status import Status

OK = int(Status.OK)
NONFINITE = int(Status.NONFINITE)
STEP_UNDERFLOW = int(Status.STEP_UNDERFLOW)
MAX_STEPS = int(Status.MAX_STEPS)

#: solver.method -> the code the compiled core branches on
METHODS = {"rkck45": 0, "dop853": 1}
#: solver.method -> RHS evaluations of an accepted step (a rejected one takes one fewer: the first stage is kept)
STAGES = {"rkck45": rkck.STAGES, "dop853": dop853.STAGES}
RKCK45, DOP853 = METHODS["rkck45"], METHODS["dop853"]
SAFETY = 0.9
RKCK_FACTOR_MIN, RKCK_FACTOR_MAX = 0.1, 5.0
DOP_FACTOR_MIN, DOP_FACTOR_MAX = 0.333, 6.0
DOP_EXPONENT = 1.0 / dop853.ORDER


@numba.njit(cache=True, inline="always")
def grown_factor(ratio, method):
    """The next step over an accepted one: safety * ratio^(1/p), capped (RKCK45: p = 5, at most 5; DOP853:
    p = 8, at most 6).

    Args:
        ratio: the accepted trial's tolerance ratio (> 1).
        method: the method code (:data:`METHODS`).

    Returns:
        the factor on the step.
    """
    if method == DOP853:
        return min(DOP_FACTOR_MAX, SAFETY * ratio ** DOP_EXPONENT)
    return min(RKCK_FACTOR_MAX, SAFETY * ratio ** 0.2)


@numba.njit(cache=True, inline="always")
def shrunk_factor(ratio, method):
    """The retry over a rejected step: safety * ratio^(1/p), floored (RKCK45: p = 4, at least 0.1; DOP853:
    p = 8, at least 0.333); the floor itself when the trial was not finite (ratio NaN).

    Args:
        ratio: the rejected trial's tolerance ratio (<= 1, or NaN).
        method: the method code (:data:`METHODS`).

    Returns:
        the factor on the step.
    """
    if math.isnan(ratio):
        return RKCK_FACTOR_MIN if method == RKCK45 else DOP_FACTOR_MIN
    if method == DOP853:
        return max(DOP_FACTOR_MIN, SAFETY * ratio ** DOP_EXPONENT)
    return max(RKCK_FACTOR_MIN, SAFETY * ratio ** 0.25)


@numba.njit(cache=True)
def advance_cycle(tau, y1, y2, y3, y4, h, c, settings, steps_left):
    """Integrate one acoustic cycle, from ``tau`` to exactly ``tau + 1``.

    Args:
        tau: the start time, cycles.
        y1, y2, y3, y4: the dimensionless state R/R0, d(R/R0)/dτ, x/λ0, d(x/λ0)/dτ.
        h: the proposed first step, cycles (e.g. the one returned by the previous cycle).
        c: the trajectory's coefficient vector (:func:`~bubblerep.physics.model.coefficients`).
        settings: ``(atol, rtol, h_min, h_max, method)`` (:func:`step_settings`).
        steps_left: the steps (accepted + rejected) this cycle may take.

    Returns:
        ``(tau, y1, y2, y3, y4, h_next, accepted, rejected, status, x_mean, r_min, r_max)``: time and state
        at the cycle end (or at the failure point), the step proposal for the next cycle, the step counts,
        a :class:`Status` code, the cycle-mean of x/λ0 (NaN on failure) and the min/max of R/R0 over the
        accepted step points.
    """
    atol, rtol, h_min, h_max, method = settings
    tau_end = tau + 1.0
    y = (y1, y2, y3, y4, 0.0)  # y[4]: integral of x/lambda0 since the cycle start
    k1 = rhs5(tau, y, c)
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
        if method == DOP853:
            y_new, ratio = dop853_step(tau, y, k1, h_try, c, atol, rtol)
        else:
            y_new, ratio = rkck_step(tau, y, k1, h_try, c, atol, rtol)
        if ratio > 1.0:
            accepted += 1
            tau = tau_end if last else tau + h_try
            y = y_new
            r_min = min(r_min, y[0])
            r_max = max(r_max, y[0])
            if last:
                break  # a step clipped at the cycle end says little about the right size: keep the proposal
            h = min(h_try * grown_factor(ratio, method), h_max)
            k1 = rhs5(tau, y, c)
        else:
            rejected += 1
            h = h_try * shrunk_factor(ratio, method)
            if h < h_min:
                status = STEP_UNDERFLOW
                break
    x_mean = y[4] if status == OK else math.nan
    return tau, y[0], y[1], y[2], y[3], h, accepted, rejected, status, x_mean, r_min, r_max


def step_settings(solver) -> tuple[float, float, float, float, int]:
    """The solver settings the core reads, as one tuple.

    Args:
        solver: the ``solver`` section.

    Returns:
        ``(atol, rtol, h_min, h_max, method code)``, step sizes in cycles.
    """
    return (float(solver.atol), float(solver.rtol), float(solver.h_min_cycles), float(solver.h_max_cycles),
            METHODS[solver.method])


def integrate_one(i, y0, tau0, h0, c, n_cycles, n_record, settings, step_budget, out):
    """Integrate trajectory ``i`` over ``n_cycles`` cycles; record the last ``n_record``.

    Plain Python, compiled twice: for the CPU (:data:`integrate_one_cpu`) and as a CUDA device function.

    Args:
        i: the row.
        y0: (n, 4) dimensionless initial states.
        tau0, h0: (n,) start times and first step proposals, cycles.
        c: this trajectory's coefficient vector.
        n_cycles, n_record: cycles to integrate and to record.
        settings: :func:`step_settings`.
        step_budget: (n,) steps allowed, accepted + rejected.
        out: the tuple ``(y, tau, h, accepted, rejected, status, x_mean, r_min, r_max)`` of output arrays:
            row ``i`` is written; recorded cycles not reached stay as preset.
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
    """All rows of a batch on numba's thread pool (dynamic scheduling set by the caller).

    Args:
        y0, tau0, h0, coef: per-row initial states, times (cycles), step proposals (cycles), coefficients.
        n_cycles, n_record, settings, step_budget: as :func:`integrate_one`.
        out: the output arrays of :func:`integrate_one`, written row by row.
    """
    for i in numba.prange(y0.shape[0]):
        integrate_one_cpu(i, y0, tau0, h0, coef[i], n_cycles, n_record, settings, step_budget, out)
