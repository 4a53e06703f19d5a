"""Two coupled bubbles through the integrator: the pair's ten-component state (:mod:`bubblerep.physics.two_bubbles`)
advanced over whole acoustic cycles by the single bubble's embedded pairs and step control, rows on numba's threads.

Why a second form of the step: the single bubble's keeps its five components in registers (tuples), one source for
the CPU and the GPU; ten components as tuples would need every helper written twice. Here the stages live in small
arrays allocated once per trajectory, the tableaus are read from the single bubble's modules
(:mod:`~bubblerep.solvers.dop853`, :mod:`~bubblerep.solvers.rkck`), and the step-size factors are
:mod:`~bubblerep.solvers.core`'s, so one bubble and two are integrated by the same method and controller (the
uncoupled pair follows two single bubbles to 1e-9, tests/test_pair_solver.py; not bit for bit, since the pair
shares one step sequence). The error test takes every component of both bubbles. CPU only.

Bubbles that touch (D <= R_a + R_b, :func:`~bubblerep.physics.two_bubbles.touching`) stop the integration at the
first accepted step that finds them so, with the status ``TOUCHING``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..params import ParameterError, Solver, System
from ..physics.two_bubbles import pair_coefficients, rhs_pair, touching
from . import dop853, rkck
from .batch import _per_run, numba_threads
from .core import DOP853, STAGES, grown_factor, shrunk_factor, step_settings
from .results import BatchResult
from .rk import tolerance
from .status import Status

STATE = 10  # bubble a's (R/R0, R', x/lambda0, x', integral of x) then bubble b's
RADIUS_A, X_A, X_INTEGRAL_A = 0, 2, 4
OFFSET_B = 5
OK, NONFINITE, STEP_UNDERFLOW, MAX_STEPS, TOUCHING = (int(s) for s in (
    Status.OK, Status.NONFINITE, Status.STEP_UNDERFLOW, Status.MAX_STEPS, Status.TOUCHING))


def _tableau(module, stages: int, error: str, error_low: str | None = None):
    """A step's Butcher tableau as arrays, from the module's named coefficients (a name not there is a zero).

    Args:
        module: :mod:`~bubblerep.solvers.dop853` or :mod:`~bubblerep.solvers.rkck`.
        stages: its stages.
        error, error_low: the name prefixes of the error estimate's weights and of the lower-order estimate's
            that Hairer's blend uses (None: a step without one).

    Returns:
        ``(a, c, b, e, e_low)``: a (stages, stages), the nodes, the propagated weights, the error weights, the
        lower-order error weights (zeros for a step without them).
    """
    a = np.zeros((stages, stages))
    c = np.zeros(stages)
    for i in range(2, stages + 1):
        c[i - 1] = getattr(module, f"C{i}")
        for j in range(1, i):
            a[i - 1, j - 1] = getattr(module, f"A{i}_{j}", 0.0)
    def weights(prefix):
        return np.array([getattr(module, f"{prefix}{j}", 0.0) if prefix else 0.0 for j in range(1, stages + 1)])

    return a, c, weights("B"), weights(error), weights(error_low)


TABLEAUS = {
    "dop853": _tableau(dop853, dop853.STAGES, "E5_", "E3_"),
    "rkck45": _tableau(rkck, rkck.STAGES, "E"),
}


@numba.njit(cache=True)
def _derivative(tau, y, ca, cb, k, out):
    d = rhs_pair(tau, y[0], y[1], y[2], y[3], y[5], y[6], y[7], y[8], ca, cb, k)
    for i in range(STATE):
        out[i] = d[i]


@numba.njit(cache=True)
def _trial(tau, y, h, ca, cb, k, tableau, method, atol, rtol, stage, scratch, y_new):
    """One trial step from ``y`` (``stage[0]`` holds f(tau, y)): fills ``y_new``, returns the tolerance ratio.

    As the single bubble's steps: stage i at y + sum_j (h a_ij) k_j, the propagated solution, the error estimate
    (DOP853's blended by Hairer's one factor), and the ratio min_i tol_i / |err_i| (> 1 accepts; NaN for a state
    that is not finite or a radius <= 0). ``scratch``: (3, STATE) work space.
    """
    a, c, b, e, e_low = tableau
    stages = c.shape[0]
    work, err, err_low = scratch[0], scratch[1], scratch[2]
    for s in range(1, stages):
        work[:] = y
        for j in range(s):
            weight = h * a[s, j]
            if weight != 0.0:
                for i in range(STATE):
                    work[i] += weight * stage[j, i]
        _derivative(tau + c[s] * h, work, ca, cb, k, stage[s])
    y_new[:] = y
    err[:] = 0.0
    err_low[:] = 0.0
    for j in range(stages):
        wb, we, we_low = h * b[j], h * e[j], h * e_low[j]
        for i in range(STATE):
            y_new[i] += wb * stage[j, i]
            err[i] += we * stage[j, i]
            err_low[i] += we_low * stage[j, i]
    factor = 1.0
    if method == DOP853:
        s_high = 0.0
        s_low = 0.0
        for i in range(STATE):
            tol = tolerance(y[i], y_new[i], atol, rtol)
            s_high += (err[i] / tol) ** 2
            s_low += (err_low[i] / tol) ** 2
        d = s_high + 0.01 * s_low
        factor = math.sqrt(s_high / d) if d > 0.0 else 1.0
    ratio = math.inf
    for i in range(STATE):
        e_i = abs(factor * err[i])
        if not math.isfinite(y_new[i]) or not math.isfinite(e_i):
            return math.nan
        tol = tolerance(y[i], y_new[i], atol, rtol)
        if e_i * ratio > tol:
            ratio = tol / e_i
    if y_new[RADIUS_A] <= 0.0 or y_new[OFFSET_B + RADIUS_A] <= 0.0:
        return math.nan
    return ratio


@numba.njit(cache=True)
def _advance_cycle(tau, y, h, ca, cb, k, settings, tableau, steps_left, stage, scratch, y_new, extremes):
    """Integrate the pair over one cycle, from ``tau`` to exactly ``tau + 1``, in place.

    ``y``: the state (its integrals are reset here); ``extremes``: (r_min_a, r_max_a, r_min_b, r_max_b), reset
    here and updated at every accepted step. Returns ``(tau, h_next, accepted, rejected, status)``.
    """
    atol, rtol, h_min, h_max, method = settings
    tau_end = tau + 1.0
    y[X_INTEGRAL_A] = 0.0
    y[OFFSET_B + X_INTEGRAL_A] = 0.0
    for m in range(2):
        extremes[2 * m] = y[m * OFFSET_B + RADIUS_A]
        extremes[2 * m + 1] = y[m * OFFSET_B + RADIUS_A]
    _derivative(tau, y, ca, cb, k, stage[0])
    accepted = 0
    rejected = 0
    h = min(h, h_max)
    while tau < tau_end:
        if accepted + rejected >= steps_left:
            return tau, h, accepted, rejected, MAX_STEPS
        last = tau + h >= tau_end
        h_try = tau_end - tau if last else h
        ratio = _trial(tau, y, h_try, ca, cb, k, tableau, method, atol, rtol, stage, scratch, y_new)
        if ratio > 1.0:
            accepted += 1
            tau = tau_end if last else tau + h_try
            y[:] = y_new
            for m in range(2):
                extremes[2 * m] = min(extremes[2 * m], y[m * OFFSET_B + RADIUS_A])
                extremes[2 * m + 1] = max(extremes[2 * m + 1], y[m * OFFSET_B + RADIUS_A])
            if touching(y, k):
                return tau, h, accepted, rejected, TOUCHING
            if last:
                break  # as the single bubble's core: a clipped step says little about the right size
            h = min(h_try * grown_factor(ratio, method), h_max)
            _derivative(tau, y, ca, cb, k, stage[0])
        else:
            rejected += 1
            h = h_try * shrunk_factor(ratio, method)
            if h < h_min:
                return tau, h, accepted, rejected, STEP_UNDERFLOW
    return tau, h, accepted, rejected, OK


@numba.njit(cache=True)
def _integrate_row(i, y0, tau0, h0, ca, cb, k, n_cycles, n_record, settings, tableau, step_budget, out):
    """Row ``i``'s pair over ``n_cycles`` cycles, the last ``n_record`` recorded into ``out`` (the arrays
    :func:`solve_pair_batch` unpacks: state, tau, h, accepted, rejected, status, x_mean, r_min, r_max)."""
    y_out, tau_out, h_out, accepted_out, rejected_out, status_out, x_mean, r_min, r_max = out
    y = np.zeros(STATE)
    for m in range(2):
        for j in range(4):
            y[m * OFFSET_B + j] = y0[i, 4 * m + j]
    stage = np.empty((tableau[1].shape[0], STATE))
    scratch, y_new, extremes = np.empty((3, STATE)), np.empty(STATE), np.empty(4)
    tau, h = tau0[i], h0[i]
    accepted = 0
    rejected = 0
    status = OK
    finite = math.isfinite(tau)
    for j in range(8):
        finite = finite and math.isfinite(y0[i, j])
    if not finite or y[RADIUS_A] <= 0.0 or y[OFFSET_B + RADIUS_A] <= 0.0:
        status = NONFINITE
    elif touching(y, k):
        status = TOUCHING
    first_recorded = n_cycles - n_record
    cycle = 0
    while status == OK and cycle < n_cycles:
        tau, h, acc, rej, status = _advance_cycle(tau, y, h, ca, cb, k, settings, tableau,
                                                  step_budget[i] - accepted - rejected, stage, scratch, y_new, extremes)
        accepted += acc
        rejected += rej
        if status == OK:
            tau = tau0[i] + (cycle + 1)  # whole cycles, without accumulated rounding
        if cycle >= first_recorded:
            for m in range(2):
                x_mean[i, cycle - first_recorded, m] = y[m * OFFSET_B + X_INTEGRAL_A] if status == OK else math.nan
                r_min[i, cycle - first_recorded, m] = extremes[2 * m]
                r_max[i, cycle - first_recorded, m] = extremes[2 * m + 1]
        cycle += 1
    for m in range(2):
        for j in range(4):
            y_out[i, 4 * m + j] = y[m * OFFSET_B + j]
    tau_out[i] = tau
    h_out[i] = h
    accepted_out[i] = accepted
    rejected_out[i] = rejected
    status_out[i] = status


@numba.njit(cache=True, parallel=True)
def _integrate_rows(y0, tau0, h0, ca, cb, k, n_cycles, n_record, settings, tableau, step_budget, out):
    for i in numba.prange(y0.shape[0]):
        _integrate_row(i, y0, tau0, h0, ca[i], cb[i], k[i], n_cycles, n_record, settings, tableau, step_budget, out)


def solve_pair_batch(system: System, solver: Solver, pa0_bar, pa1_bar, y0: np.ndarray, n_cycles: int,
                     n_record: int | None = None, tau0=0.0, h0_cycles=None, *, radii_um, coupled: bool = True,
                     phase1_rad=0.0, threads: int | None = None) -> BatchResult:
    """Integrate ``n`` independent pairs of coupled bubbles for ``n_cycles`` acoustic cycles each.

    Args:
        system: the physics (the bubble's radius is replaced by ``radii_um``).
        solver: the method (rkck45 or dop853), tolerances and step limits (cycles), as for one bubble.
        pa0_bar, pa1_bar: scalar or (n,) amplitudes of the f0 and f1 components, bar.
        y0: (n, 8) dimensionless initial states, bubble a's (R/R0a, its tau-derivative, x/lambda0, its
            tau-derivative) then bubble b's (radius over R0b).
        n_cycles: cycles of f0 to integrate.
        n_record: record the last ``n_record`` cycles (default: all).
        tau0: scalar or (n,) start times, cycles.
        h0_cycles: scalar or (n,) first step proposals (default: ``solver.h_init_cycles``).
        radii_um: the equilibrium radii (R0a, R0b), um: a pair, or (n, 2) one pair per row.
        coupled: False integrates the two bubbles side by side without their coupling.
        phase1_rad: scalar or (n,) phase of the f1 wave, rad (0: the single bubble's field).
        threads: numba threads (default: numba's current setting).

    Returns:
        a :class:`~bubblerep.solvers.results.BatchResult` with ``state`` (n, 8) and the per-cycle records
        ``x_mean``, ``r_min``, ``r_max`` of shape (n, n_record, 2) (the last axis: bubble a, b); a pair that
        touched has status ``TOUCHING`` and its state at that step.

    Raises:
        ParameterError: inputs of the wrong shape or range.
    """
    y0 = np.array(y0, dtype=float, ndmin=2)
    if y0.ndim != 2 or y0.shape[1] != 8:
        raise ParameterError(f"y0 has shape {y0.shape}; expected (n, 8): two bubbles' four components each")
    n, n_cycles = y0.shape[0], int(n_cycles)
    n_record = n_cycles if n_record is None else int(n_record)
    if n_cycles < 0 or not 0 <= n_record <= n_cycles:
        raise ParameterError(f"n_cycles = {n_cycles}, n_record = {n_record}: need 0 <= n_record <= n_cycles")
    radii = np.asarray(radii_um, float)
    if radii.shape not in ((2,), (n, 2)):
        raise ParameterError(f"radii_um has shape {radii.shape}; expected (2,) or ({n}, 2)")
    radii = np.broadcast_to(radii, (n, 2))
    pa0, pa1 = _per_run(pa0_bar, n, "pa0_bar"), _per_run(pa1_bar, n, "pa1_bar")
    tau = _per_run(tau0, n, "tau0")
    h = _per_run(solver.h_init_cycles if h0_cycles is None else h0_cycles, n, "h0_cycles")
    phase = _per_run(phase1_rad, n, "phase1_rad")
    ca, cb, k = (np.ascontiguousarray(np.reshape(a, (n, -1))) for a in pair_coefficients(
        system, pa0, pa1, radii[:, 0], radii[:, 1], coupled, phase))
    out = (np.empty((n, 8)), np.empty(n), np.empty(n), *(np.empty(n, np.int64) for _ in range(3)),
           *(np.full((n, n_record, 2), np.nan) for _ in range(3)))
    budget = np.full(n, int(solver.max_steps), np.int64)
    with numba_threads(threads):
        _integrate_rows(y0, tau, h, ca, cb, k, n_cycles, n_record, step_settings(solver), TABLEAUS[solver.method],
                        budget, out)
    state, tau_end, h_next, accepted, rejected, status, x_mean, r_min, r_max = out
    return BatchResult(state=state, tau=tau_end, h_next_cycles=h_next, x_mean=x_mean, r_min=r_min, r_max=r_max,
                       accepted_steps=accepted, rejected_steps=rejected, status=status, stages=STAGES[solver.method])
