"""The predictability horizon: how much one 50-cycle step amplifies a tiny shift of the bubble's position.

A finite-time Lyapunov view of the control problem. For every amplitude pair (PA0, PA1) of a grid, a
step from rest at x0 and one from x0 + δ (δ = 1e-9 λ0, below what the solver resolves) end
|Δx_end| apart; the growth |Δx_end| / δ is about 1 where the dynamics are regular (the ensemble of
starts stays one trajectory) and 1e6 or more where they are chaotic (one step already decorrelates
it: a single trajectory is one draw). The same growth along the case study's trajectory, at each
step's state and action, says how often the agent plays where its outcome is not predictable. Where
the growth is large, the velocity map's optimum is not a converged quantity either: the two
integrators' maps at one point, compared cell by cell, show how far apart they end.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import xarray as xr

from ...io import cf_attrs
from ...solvers.batch import solve_batch
from .settings import ChaosSettings


def step_growth(system, solver, states: np.ndarray, pa0_bar, pa1_bar, step_cycles: int, shift: float, *,
                threads: int | None = None, backend: str = "cpu", progress: bool | str = False) -> np.ndarray:
    """The growth of a position shift over one step, per state and action.

    Args:
        system, solver: the physics and the integrator.
        states: (n, 6) [R/R0, its τ-derivative, x/λ0, its τ-derivative, τ (cycles), h (cycles)].
        pa0_bar, pa1_bar: (n,) or scalar amplitudes held over the step, bar.
        step_cycles: cycles of one step.
        shift: δ, the position shift, λ0.
        threads, backend, progress: as :func:`~bubblerep.solvers.batch.solve_batch`.

    Returns:
        (n,) |x_end(x + δ) - x_end(x)| / δ; NaN where either simulation failed.
    """
    states = np.atleast_2d(np.asarray(states, float))
    n = states.shape[0]
    shifted = states.copy()
    shifted[:, 2] += shift
    both = np.concatenate([states, shifted])
    pa0, pa1 = (np.tile(np.broadcast_to(np.asarray(p, float), (n,)), 2) for p in (pa0_bar, pa1_bar))
    result = solve_batch(system, solver, pa0, pa1, both[:, :4], step_cycles, step_cycles, tau0=both[:, 4],
                         h0_cycles=both[:, 5], threads=threads, backend=backend, progress=progress)
    growth = np.abs(result.state[n:, 2] - result.state[:n, 2]) / shift
    growth[(result.status[:n] != 0) | (result.status[n:] != 0)] = np.nan
    return growth


def rest_state(x0: float, h_init_cycles: float) -> np.ndarray:
    """A bubble at rest at its equilibrium size.

    Args:
        x0: its position, λ0.
        h_init_cycles: the first step proposal, cycles.

    Returns:
        [R/R0, dR/dτ, x/λ0, dx/dτ, τ, h] = [1, 0, x0, 0, 0, h_init_cycles].
    """
    return np.array([1.0, 0.0, x0, 0.0, 0.0, h_init_cycles])


def grid_growth(policy, system, solver, env_settings, settings: ChaosSettings, *,
                threads: int | None = None) -> np.ndarray:
    """How often the agent plays where it is chaotic: the growth at every step it takes on a grid of episodes.

    Args:
        policy: the case-study policy (a controller: observations, state -> actions).
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        settings: the ``chaos`` section (``grid_points``, ``grid_max_steps``, the shift).
        threads: numba threads.

    Returns:
        (pairs, grid_max_steps) growth of each step taken from rest at every (x0, x_T); NaN after an episode's end.
    """
    from ...agents.evaluate import evaluate_pairs, grid_pairs
    from ...envs.vector_env import BubblePositionVectorEnv

    env = BubblePositionVectorEnv(1, system, solver, env_settings)
    x0, x_target = grid_pairs(env_settings.x_min_over_lambda, env_settings.x_max_over_lambda, settings.grid_points)
    played = evaluate_pairs(policy, env, x0, x_target, settings.grid_max_steps, record_trajectories=True)
    taken = np.isfinite(played.actions[..., 0])
    growth = np.full(taken.shape, np.nan)
    growth[taken] = step_growth(system, solver, played.start_states[taken], played.actions[taken][:, 0],
                                played.actions[taken][:, 1], env_settings.step_cycles, settings.shift_over_lambda,
                                threads=threads)
    return growth


def chaos_study(system, solvers: dict, case: xr.Dataset, settings: ChaosSettings, step_cycles: int, *,
                grid: np.ndarray | None = None, threads: int | None = None, backend: str = "cpu",
                progress: bool = False) -> xr.Dataset:
    """The growth map from rest at each position, the growth along the case study, and both integrators' maps.

    Args:
        system: the physics.
        solvers: ``{"dop853": ..., "rkck45": ...}``, the config's integrator first (the maps' and the case study's).
        case: the case study (:func:`~bubblerep.experiments.evaluate.evaluation.case_study`): its unperturbed
        members' step
            states and actions, and its point 2 (one start of the integrators' comparison).
        settings: the ``chaos`` section.
        step_cycles: cycles of one step.
        grid: :func:`grid_growth` of the case-study policy (optional).
        threads, backend: as :func:`~bubblerep.solvers.batch.solve_batch`.
        progress: show a progress bar per batch.

    Returns:
        ``growth`` (x0, pa0, pa1); ``trajectory_growth`` (controller, step) along each controller's unperturbed
        member; ``integrator_x_final`` (start, integrator, pa0, pa1) from point 2 and from the first controller's
        most chaotic step, and per start the share of cells where they disagree by more than
        ``settings.disagreement_over_lambda``.
    """
    names = list(solvers)
    solver = solvers[names[0]]
    axis = np.linspace(0.0, settings.pa_max_bar, settings.pa_points)
    pa0, pa1 = (a.ravel() for a in np.meshgrid(axis, axis, indexing="ij"))
    shape = (axis.size, axis.size)
    growth = np.stack([step_growth(system, solver, np.repeat(rest_state(x0, solver.h_init_cycles)[None], pa0.size, 0),
                                   pa0, pa1, step_cycles, settings.shift_over_lambda, threads=threads,
                                   backend=backend, progress=progress and f"growth from rest at {x0:g}").reshape(shape)
                       for x0 in settings.x0_over_lambda])
    along = np.full((case.sizes["controller"], case.sizes["case_step"]), np.nan)
    for i, name in enumerate(case.controller.values):
        run = case.sel(controller=name)
        taken = np.isfinite(run.step_action.values[:, 0])
        along[i, taken] = step_growth(system, solver, run.step_state.values[taken], run.step_action.values[taken, 0],
                                      run.step_action.values[taken, 1], step_cycles, settings.shift_over_lambda,
                                      threads=threads)
    # the integrators from point 2 (Fig. 7's) and from the first controller's most chaotic step's start
    steepest = int(np.nanargmax(along[0]))
    states = {"point 2": case.point_state.sel(point=min(2, case.sizes["point"])).values,
              f"step {steepest + 1}": case.step_state.values[0, steepest]}
    ends = np.stack([np.stack([solve_batch(system, s, pa0, pa1, np.repeat(state[None, :4], pa0.size, 0), step_cycles,
                                           step_cycles, tau0=float(state[4]), h0_cycles=float(state[5]),
                                           threads=threads, backend=backend).state[:, 2].reshape(shape)
                               for s in solvers.values()]) for state in states.values()])
    apart = np.abs(ends[:, 0] - ends[:, 1])
    chaotic = growth >= settings.chaotic_growth
    extra = {} if grid is None else {"grid_growth": (("pair", "grid_step"), grid, cf_attrs(
        "1", f"the growth at each step of the case-study policy from every pair of a {settings.grid_points}^2 grid"))}
    return xr.Dataset(
        {"growth": (("x0", "pa0", "pa1"), growth, cf_attrs("1", "|x_end(x0 + shift) - x_end(x0)| / shift over one step "
                                                          "from rest")),
         "chaotic": (("x0", "pa0", "pa1"), chaotic.astype(np.int8), cf_attrs("1", "growth >= chaotic_growth")),
         "trajectory_growth": (("controller", "case_step"), along,
                               cf_attrs("1",
                                        "the same growth at each step's state and action of the unperturbed member")),
         "integrator_x_final": (("start", "integrator", "pa0", "pa1"), ends,
                                cf_attrs("lambda0", "position after one step from each start, each integrator")),
         "integrator_apart": (("start", "pa0", "pa1"), apart,
                              cf_attrs("lambda0", "the integrators' end positions apart")),
         "integrators_disagree": ("start", np.mean(apart > settings.disagreement_over_lambda, axis=(1, 2)),
                                  cf_attrs("1", "share of the cells where the integrators end further apart than "
                                          "disagreement_over_lambda")),
         **extra},
        coords={"x0": ("x0", np.asarray(settings.x0_over_lambda), cf_attrs("lambda0", "start, at rest")),
                "pa0": ("pa0", axis, cf_attrs("bar", "pressure amplitude at f0")),
                "pa1": ("pa1", axis, cf_attrs("bar", "pressure amplitude at f1")),
                "controller": ("controller", case.controller.values),
                "case_step": ("case_step", case.case_step.values), "integrator": ("integrator", names),
                "start": ("start", list(states))},
        attrs={"shift_over_lambda": settings.shift_over_lambda, "chaotic_growth": settings.chaotic_growth,
               "step_cycles": step_cycles, "disagreement_over_lambda": settings.disagreement_over_lambda},
    )


def other_integrator(solver):
    """The config's integrator and the other one, with the same tolerances.

    Args:
        solver: the ``solver`` section.

    Returns:
        ``{method: solver}``, the config's first.
    """
    other = "rkck45" if solver.method == "dop853" else "dop853"
    return {solver.method: solver, other: replace(solver, method=other)}
