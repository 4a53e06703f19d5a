"""A deterministic controller on an x0 x x_T grid: steps to the target per pair (Fig. 5's data).

Every pair is one episode from rest; all pairs step together through one batched
environment (see :func:`bubblerep.agents.evaluate.evaluate_pairs`), in chunks of
at most ``chunk`` pairs. Pairs in the same state taking the same action (a constant
push from one x0 toward many targets) are simulated once (:func:`~bubblerep.solvers.batch.solve_batch`),
so ``seconds_per_decision`` here is the map's average, not the online cost of a decision.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ...agents.evaluate import PairEvaluation, evaluate_pairs, grid_pairs
from ...controllers import TimedController
from ...envs.vector_env import BubblePositionVectorEnv
from ...io import cf_attrs


def agent_returns(agent) -> dict[str, float | bool]:
    """:func:`evaluation_map`'s return keywords from the ``agent`` section: the return a map records is the
    training's (its discount and whether a reached target ends it).

    Args:
        agent: the ``agent`` section (:class:`~bubblerep.agents.settings.DDPGSettings`).

    Returns:
        ``gamma`` and ``success_absorbing``.
    """
    return {"gamma": agent.gamma, "success_absorbing": agent.success_end == "absorbing"}


def evaluation_map(controller, system, solver, env_settings, points: int, max_steps: int, *, gamma: float = 0.99,
                   success_absorbing: bool = True, chunk: int = 16384) -> xr.Dataset:
    """A deterministic controller from rest at every (x0, x_target) of a grid (Fig. 5's data).

    Args:
        controller: ``(obs, simulation state) -> amplitudes`` in bar (see :mod:`bubblerep.controllers`).
        system, solver, env_settings: the physics, the integrator, the ``env`` section (its window).
        points: grid points per axis.
        max_steps: the step limit of every episode.
        gamma: the discount of the recorded return.
        success_absorbing: whether a reached target ends the return.
        chunk: at most this many pairs step together.

    Returns:
        dims (x0, x_target): success, steps, final distance (λ0), failures and return; the summary as
        attributes (read by :func:`map_summary`).
    """
    lo, hi = env_settings.x_min_over_lambda, env_settings.x_max_over_lambda
    x0, x_target = grid_pairs(lo, hi, points)
    env = BubblePositionVectorEnv(1, system, solver, env_settings)
    start = time.perf_counter()
    timed = TimedController(controller)
    parts = [evaluate_pairs(timed, env, x0[i:i + chunk], x_target[i:i + chunk], max_steps, gamma=gamma,
                            success_absorbing=success_absorbing) for i in range(0, x0.size, chunk)]
    seconds = time.perf_counter() - start
    res = PairEvaluation.pooled(parts)
    axis = np.linspace(lo, hi, points)
    shape = (points, points)
    dims = ("x0", "x_target")

    def grid(values):
        return np.asarray(values).reshape(shape)

    steps_to_target = np.where(res.success, res.steps, -1)
    ds = xr.Dataset(
        {
            "success": (dims, grid(res.success).astype(np.int8),
                        cf_attrs("1", "target reached within the step limit (1) or not (0)")),
            "steps": (dims, grid(steps_to_target),
                      cf_attrs("1", "actions until the target was reached; -1: not reached")),
            "cycles": (dims, grid(np.where(res.success, res.steps * env_settings.step_cycles, -1)),
                       cf_attrs("acoustic cycles", "acoustic cycles to the target; -1: not reached")),
            "final_distance": (dims, grid(res.final_distance),
                               cf_attrs("lambda0", "|x - x_T| at the episode's end")),
            "failed": (dims, grid(res.failed).astype(np.int8),
                       cf_attrs("1", "a simulation failed (1) or not (0)")),
            "discounted_return": (dims, grid(res.discounted_return),
                                  cf_attrs("1", "discounted return with the hold tail")),
        },
        coords={
            "x0": ("x0", axis, cf_attrs("lambda0", "initial position x0/lambda0")),
            "x_target": ("x_target", axis, cf_attrs("lambda0", "target position x_T/lambda0")),
        },
        attrs={"controller": getattr(controller, "name", "policy"), "max_steps": int(max_steps),
               "success_rate": res.success_rate, "decisions": int(res.steps.sum()), "seconds": seconds,
               "seconds_per_decision": timed.seconds / max(1, int(res.steps.sum())),
               "mean_steps_to_target": res.mean_steps_to_target,
               "success_within_15_steps": float((res.success & (res.steps <= 15)).mean()),
               "failed_simulations": int(res.failed.sum())},
    )
    return ds


@dataclass(frozen=True)
class MapSummary:
    """What an evaluation map's attributes say about it (written by :func:`evaluation_map`)."""

    controller: str
    points: int                     # cells per axis
    max_steps: int                  # actions allowed per episode
    success_rate: float             # share of the cells that reach the target
    mean_steps_to_target: float     # over the cells that reach it (NaN if none)
    success_within_15_steps: float  # share reaching it within 15 actions (the paper's "under 15 steps")
    failed_simulations: int
    seconds: float                  # the map's wall time
    seconds_per_decision: float     # the map's average (shared simulations make it less than one decision's)


def map_summary(ds: xr.Dataset) -> MapSummary:
    """The summary of an :func:`evaluation_map` (or ``evaluate policy-grid``) dataset.

    Args:
        ds: what :func:`evaluation_map` returned (or its NetCDF file, opened).

    Returns:
        controller, points, step limit, success rate, mean steps to the target, success within 15 steps,
        failed simulations, seconds.
    """
    a = ds.attrs
    return MapSummary(controller=str(a["controller"]), points=int(ds.sizes["x0"]), max_steps=int(a["max_steps"]),
                      success_rate=float(a["success_rate"]), mean_steps_to_target=float(a["mean_steps_to_target"]),
                      success_within_15_steps=float(a["success_within_15_steps"]),
                      failed_simulations=int(a["failed_simulations"]), seconds=float(a["seconds"]),
                      seconds_per_decision=float(a["seconds_per_decision"]))
