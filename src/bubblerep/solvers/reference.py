"""The paper's reference path: SciPy's LSODA on the same compiled right-hand side.

The paper integrated each environment step with ``solve_ivp(method="LSODA")``
at atol = rtol = 1e-10. LSODA's error norm is a weighted RMS, so "the same
tolerance" is not the same accuracy as the per-component RKCK control; this
path is the independent check of the RKCK core, not a second production solver.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import odeint, solve_ivp

from ..params import InitialState, Solver, System, state_vector
from ..physics.model import coefficients, rhs_vector
from .results import Trajectory
from .status import Status


def _initial_vector(system: System, initial) -> np.ndarray:
    return np.append(state_vector(system, initial), 0.0)  # fifth component: integral of x/lambda0


def solve_trajectory_lsoda(
    system: System,
    solver: Solver,
    initial: InitialState | np.ndarray,
    n_cycles: int,
    pa0_bar: float,
    pa1_bar: float,
    tau0: float = 0.0,
) -> Trajectory:
    """One trajectory with ``solve_ivp(method="LSODA")``, the independent reference; all cycles recorded.

    Per-cycle mean positions come from the integral component evaluated with LSODA's dense output at the
    cycle ends; radius extrema from its step points.

    Args:
        system: the physics.
        solver: tolerances and step limits (its method is not read).
        initial: an :class:`InitialState` or a dimensionless state vector of 4.
        n_cycles: cycles of f0 to integrate.
        pa0_bar, pa1_bar: the two pressure amplitudes, bar.
        tau0: the start time, cycles.

    Returns:
        the trajectory (``rejected_steps`` None: LSODA does not report it).
    """
    coef = coefficients(system, pa0_bar, pa1_bar)
    y0 = _initial_vector(system, initial)
    n_cycles = int(n_cycles)
    sol = solve_ivp(rhs_vector, (tau0, tau0 + n_cycles), y0, method="LSODA", args=(coef,),
                    atol=solver.atol, rtol=solver.rtol, first_step=solver.h_init_cycles,
                    min_step=solver.h_min_cycles, max_step=solver.h_max_cycles, dense_output=True)
    status = Status.OK if sol.success else Status.SCIPY_FAILED
    edges = tau0 + np.arange(n_cycles + 1)
    if sol.success and n_cycles:
        x_mean = np.diff(sol.sol(edges)[4])
        cycle_of_point = np.clip(np.floor(sol.t - tau0).astype(int), 0, n_cycles - 1)
        r_min = np.full(n_cycles, np.inf)
        r_max = np.full(n_cycles, -np.inf)
        np.minimum.at(r_min, cycle_of_point, sol.y[0])
        np.maximum.at(r_max, cycle_of_point, sol.y[0])
    else:
        x_mean = r_min = r_max = np.full(n_cycles, np.nan)
    return Trajectory(
        state=sol.y[:4, -1].copy(), tau=float(sol.t[-1]), h_next_cycles=float(np.diff(sol.t[-2:])[0])
        if sol.t.size > 1 else solver.h_init_cycles,
        x_mean=x_mean, r_min=r_min, r_max=r_max, accepted_steps=sol.t.size - 1, rejected_steps=None,
        status=status, rhs_evaluations=int(sol.nfev),
    )


def final_state_odeint(
    system: System,
    solver: Solver,
    initial: InitialState | np.ndarray,
    n_cycles: int,
    pa0_bar: float,
    pa1_bar: float,
) -> tuple[np.ndarray, int]:
    """Final state and RHS evaluations with ``scipy.integrate.odeint`` (ODEPACK LSODA, Fortran loop).

    Used by the benchmark as a third, compiled-loop baseline.

    Args:
        system: the physics.
        solver: tolerances and step limits.
        initial: an :class:`InitialState` or a dimensionless state vector of 4.
        n_cycles: cycles of f0 to integrate.
        pa0_bar, pa1_bar: the two pressure amplitudes, bar.

    Returns:
        (the final dimensionless state (4,), RHS evaluations).
    """
    coef = coefficients(system, pa0_bar, pa1_bar)
    y0 = _initial_vector(system, initial)
    y, info = odeint(rhs_vector, y0, [0.0, float(n_cycles)], args=(coef,), tfirst=True,
                     atol=solver.atol, rtol=solver.rtol, h0=solver.h_init_cycles,
                     hmax=solver.h_max_cycles, mxstep=10**8, full_output=True)
    if info["message"] != "Integration successful.":
        raise RuntimeError(f"odeint failed: {info['message']}")
    return y[-1, :4], int(info["nfe"][-1])
