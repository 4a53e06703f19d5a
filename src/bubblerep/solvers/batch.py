"""Drivers around the integrator core: many independent trajectories in one call, on CPU threads or a GPU.

:func:`solve_batch` is what every later stage uses (bifurcation diagrams,
velocity maps, the batched environment); :func:`solve_trajectory` is the
single-run form, a batch of one. Both run the compiled per-trajectory integrator
(:func:`bubblerep.solvers.core.integrate_one`, with the method of ``solver.method``);
a failing trajectory gets a status and leaves its neighbours alone.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable
from typing import Literal

import numba
import numpy as np

from ..params import InitialState, ParameterError, Solver, System, state_vector
from ..physics.model import coefficients
from ..progress import progress_bar
from .core import STAGES, integrate_rows_parallel, step_settings
from .results import BatchResult, Trajectory
from .status import Status

Backend = Literal["cpu", "cuda"]

# numba's OpenMP layer would share torch's libgomp, and numba setting its thread count
# then also sets torch's; numba's own workqueue pool keeps the two apart. Read at the
# first parallel launch; NUMBA_THREADING_LAYER in the environment still wins.
if "NUMBA_THREADING_LAYER" not in os.environ:
    numba.config.THREADING_LAYER = "workqueue"


@contextlib.contextmanager
def numba_threads(threads: int | None):
    """Run numba parallel regions on ``threads`` threads with dynamic scheduling, then restore.

    Trajectories differ in cost (strong driving takes many more steps), so rows are handed out one at a
    time rather than in equal static blocks.

    Args:
        threads: numba threads, in [1, NUMBA_NUM_THREADS]; None keeps the current number.

    Raises:
        ParameterError: ``threads`` out of range.
    """
    previous_threads = numba.get_num_threads()
    if threads is not None:
        if not 1 <= threads <= numba.config.NUMBA_NUM_THREADS:
            raise ParameterError(
                f"threads = {threads} is out of range: must be in [1, {numba.config.NUMBA_NUM_THREADS}]")
        numba.set_num_threads(threads)
    previous_chunk = numba.set_parallel_chunksize(1)
    try:
        yield
    finally:
        numba.set_parallel_chunksize(previous_chunk)
        numba.set_num_threads(previous_threads)


def _per_run(value, n: int, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise ParameterError(f"{name} has shape {arr.shape}; expected a scalar or ({n},)")
    return arr.copy()


def _unique_problems(*columns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows equal in every input bit: the first row of each distinct problem, and each row's problem.

    Compared as raw bytes, so NaNs match and -0.0 differs from 0.0: rows called equal are
    the same computation, and the integrator is deterministic, so sharing the result is exact.
    """
    key = np.ascontiguousarray(np.column_stack(columns), dtype=float)
    raw = key.view(np.dtype((np.void, key.dtype.itemsize * key.shape[1]))).ravel()
    _, first, inverse = np.unique(raw, return_index=True, return_inverse=True)
    return first, inverse.ravel()


def _rows_runner(backend: Backend) -> Callable[..., None]:
    if backend == "cpu":
        return integrate_rows_parallel
    if backend == "cuda":
        from .cuda import run_rows_cuda

        return run_rows_cuda
    raise ParameterError(f"backend = {backend!r} is not one of 'cpu', 'cuda'")


def solve_batch(
    system: System,
    solver: Solver,
    pa0_bar,
    pa1_bar,
    y0: np.ndarray,
    n_cycles: int,
    n_record: int | None = None,
    tau0=0.0,
    h0_cycles=None,
    *,
    threads: int | None = None,
    backend: Backend = "cpu",
    chunk_cycles: int | None = None,
    progress: bool | str = False,
    radius_um=None,
) -> BatchResult:
    """Integrate ``n`` independent trajectories for ``n_cycles`` acoustic cycles each.

    Rows identical in every input are integrated once and share the result.

    This driver stays whole (longer than the house's 80 lines): it is the one entry to both backends,
    and its steps (validate, deduplicate, chunk, launch, gather) share the per-run arrays they check.

    Args:
        system: the physics (liquid, bubble, drive, model switches).
        solver: the method (rkck45 or dop853), tolerances and step limits (cycles).
        pa0_bar, pa1_bar: scalar or (n,) pressure amplitudes of the f0 and f1 components, bar.
        y0: (n, 4) dimensionless initial states (see :meth:`InitialState.dimensionless`).
        n_cycles: cycles of f0 to integrate.
        n_record: record per-cycle data for the last ``n_record`` cycles (default: all).
        tau0: scalar or (n,) start times in cycles; integers are at acoustic phase 0.
        h0_cycles: scalar or (n,) first step proposals, e.g. ``h_next_cycles`` of a previous call
            (default: ``solver.h_init_cycles``).
        threads: numba threads for the CPU backend (default: numba's current setting).
        backend: ``cpu`` (numba's thread pool) or ``cuda`` (one GPU thread per row).
        chunk_cycles: integrate in chunks of this many cycles (progress and GPU launch size).
        progress: show a tqdm bar (a string is used as its description).
        radius_um: scalar or (n,) equilibrium radius per trajectory, µm (default: the system's); the
            state is dimensionless (R/R0), so each row is in units of its own radius.

    Returns:
        the batch's final states, times, step proposals, per-cycle records, step counts and statuses.

    Raises:
        ParameterError: inputs of the wrong shape or range.
    """
    y0 = np.array(y0, dtype=float, ndmin=2)
    if y0.ndim != 2 or y0.shape[1] != 4:
        raise ParameterError(f"y0 has shape {y0.shape}; expected (n, 4)")
    n = y0.shape[0]
    n_cycles = int(n_cycles)
    n_record = n_cycles if n_record is None else int(n_record)
    if n_cycles < 0:
        raise ParameterError(f"n_cycles = {n_cycles} must be >= 0")
    if not 0 <= n_record <= n_cycles:
        raise ParameterError(f"n_record = {n_record} must be in [0, n_cycles = {n_cycles}]")
    pa0, pa1 = _per_run(pa0_bar, n, "pa0_bar"), _per_run(pa1_bar, n, "pa1_bar")
    tau = _per_run(tau0, n, "tau0")
    h = _per_run(solver.h_init_cycles if h0_cycles is None else h0_cycles, n, "h0_cycles")
    radius = _per_run(system.bubble.equilibrium_radius_um if radius_um is None else radius_um, n, "radius_um")
    first, inverse = _unique_problems(pa0, pa1, y0, tau, h, radius)
    if first.size < n:  # identical problems (e.g. one state, one action, many targets): solve each once
        unique = solve_batch(system, solver, pa0[first], pa1[first], y0[first], n_cycles, n_record, tau[first],
                             h[first], threads=threads, backend=backend, chunk_cycles=chunk_cycles,
                             progress=progress, radius_um=radius[first])
        return unique.take(inverse)
    coef = np.ascontiguousarray(coefficients(system, pa0, pa1, radius))
    run_rows = _rows_runner(backend)

    state = y0.copy()
    accepted = np.zeros(n, np.int64)
    rejected = np.zeros(n, np.int64)
    status = np.zeros(n, np.int64)
    x_mean, r_min, r_max = (np.full((n, n_record), np.nan) for _ in range(3))
    first_recorded = n_cycles - n_record

    if chunk_cycles is None:
        chunk_cycles = max(1, -(-n_cycles // 100)) if progress else max(1, n_cycles)
    bar = progress_bar(total=n_cycles, unit="cycle", desc=progress if isinstance(progress, str) else "integrating",
                       disable=not progress)
    with numba_threads(threads), bar:
        for start in range(0, max(n_cycles, 1), chunk_cycles):
            stop = min(start + chunk_cycles, n_cycles)
            rows = np.flatnonzero(status == Status.OK) if start else np.arange(n)
            if rows.size == 0:
                break
            rec_start = max(start, first_recorded)
            n_rec = max(0, stop - rec_start)
            out_state = np.empty((rows.size, 4))
            out_tau, out_h = np.empty(rows.size), np.empty(rows.size)
            out_acc, out_rej, out_status = (np.empty(rows.size, np.int64) for _ in range(3))
            out_rec = [np.full((rows.size, n_rec), np.nan) for _ in range(3)]
            budget = solver.max_steps - accepted[rows] - rejected[rows]
            run_rows(np.ascontiguousarray(state[rows]), tau[rows], h[rows], coef[rows], stop - start, n_rec,
                     step_settings(solver), budget,
                     (out_state, out_tau, out_h, out_acc, out_rej, out_status, *out_rec))
            state[rows], tau[rows], h[rows], status[rows] = out_state, out_tau, out_h, out_status
            accepted[rows] += out_acc
            rejected[rows] += out_rej
            cols = slice(rec_start - first_recorded, rec_start - first_recorded + n_rec)
            for full, part in zip((x_mean, r_min, r_max), out_rec):
                full[rows, cols] = part
            bar.update(stop - start)
            bar.set_postfix(failed=int(np.count_nonzero(status)))
    return BatchResult(state=state, tau=tau, h_next_cycles=h, x_mean=x_mean, r_min=r_min, r_max=r_max,
                       accepted_steps=accepted, rejected_steps=rejected, status=status, stages=STAGES[solver.method])


def solve_trajectory(
    system: System,
    solver: Solver,
    initial: InitialState | np.ndarray,
    n_cycles: int,
    pa0_bar: float,
    pa1_bar: float,
    n_record: int | None = None,
    tau0: float = 0.0,
    h0_cycles: float | None = None,
    radius_um: float | None = None,
) -> Trajectory:
    """One trajectory: :func:`solve_batch` with a batch of one, on one thread.

    Args:
        system: the physics.
        solver: the method and tolerances.
        initial: an :class:`InitialState` or a dimensionless state vector of 4.
        n_cycles: cycles of f0 to integrate.
        pa0_bar, pa1_bar: the two pressure amplitudes, bar.
        n_record: record the last ``n_record`` cycles (default: all).
        tau0: start time, cycles.
        h0_cycles: the first step proposal, cycles (default: ``solver.h_init_cycles``).
        radius_um: the bubble's equilibrium radius, µm, if not the system's.

    Returns:
        the trajectory.
    """
    y0 = state_vector(system, initial)
    return solve_batch(system, solver, pa0_bar, pa1_bar, y0[None], n_cycles, n_record, tau0, h0_cycles,
                       threads=1, radius_um=radius_um).trajectory(0)
