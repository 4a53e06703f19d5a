"""Evaluate a deterministic controller: fixed (x0, x_T) pairs, or fresh episodes of a Gymnasium env.

:func:`evaluate_pairs` steps all pairs together through one batched environment
(autoreset disabled, so a finished episode is not simulated again) and records
per pair whether and when the target was reached; training calls it on a small
grid, the evaluation map on a large one. A pair is one bubble's (x0, x_T) or, in
the two-bubble environment, both bubbles' ((x0_a, x0_b), (x_T,a, x_T,b)).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields

import gymnasium as gym
import numpy as np

from ..progress import progress_bar


@dataclass
class PairEvaluation:
    """Per pair (first axis): the outcome of one deterministic episode."""

    x0: np.ndarray                 # initial position, x/lambda0 ((n, 2) for two bubbles)
    x_target: np.ndarray           # target position, x/lambda0 (as x0)
    success: np.ndarray            # bool: the target was reached within the step limit
    failed: np.ndarray             # bool: a simulation failed (or the bubbles touched)
    touching: np.ndarray           # bool: two bubbles touched (coalescence); always False for one
    steps: np.ndarray              # actions taken until the episode ended (success, failure or limit)
    x_final: np.ndarray            # the position at the end, lambda0 (as x0)
    final_distance: np.ndarray     # |x - x_T| at the end, lambda0 (as x0)
    discounted_return: np.ndarray  # sum gamma^k r_k, plus the hold tail (see evaluate_pairs)
    first_obs: np.ndarray          # (n, obs_dim) observation at reset
    actions: np.ndarray            # (n, max_steps, action width): bar (and a phase); NaN after the episode's end
    # with record_trajectories (else empty): each step's start state [the env's y (R/R0, its tau-derivative,
    # x/lambda0, its tau-derivative per bubble), tau (cycles), h (cycles)] and the per-cycle mean positions
    # (lambda0); NaN after the end
    start_states: np.ndarray       # (n, max_steps, 6) ((n, max_steps, 10) for two bubbles), or (n, 0, 6)
    x_cycles: np.ndarray           # (n, max_steps * step_cycles) ((..., 2) for two bubbles), or (n, 0)

    @property
    def success_rate(self) -> float:
        return float(self.success.mean())

    def cycles_to_target(self, step_cycles: int) -> np.ndarray:
        """Per pair the acoustic cycles to the target.

        Args:
            step_cycles: acoustic cycles per step.

        Returns:
            steps x ``step_cycles``, -1 where the target was not reached.
        """
        return np.where(self.success, self.steps * step_cycles, -1)

    @property
    def mean_steps_to_target(self) -> float:
        """Mean steps over the successful pairs (NaN if none)."""
        return float(self.steps[self.success].mean()) if self.success.any() else float("nan")

    @classmethod
    def pooled(cls, parts: list[PairEvaluation]) -> PairEvaluation:
        """Several evaluations as one, their pairs in order (one part: itself).

        Args:
            parts: evaluations with the same step limit.

        Returns:
            every pair of every part.
        """
        if len(parts) == 1:
            return parts[0]
        return cls(**{f.name: np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(cls)})


def grid_pairs(lo: float, hi: float, points: int) -> tuple[np.ndarray, np.ndarray]:
    """Every (x0, x_T) of a ``points`` x ``points`` grid over [lo, hi], x0 the slow index.

    Args:
        lo, hi: the grid's ends, λ0.
        points: points per axis.

    Returns:
        (x0, x_target), each of ``points**2`` positions in λ0.
    """
    axis = np.linspace(lo, hi, points)
    x0, x_target = np.meshgrid(axis, axis, indexing="ij")
    return x0.ravel(), x_target.ravel()


def training_configurations(env, points: int) -> tuple[np.ndarray, np.ndarray]:
    """What a training run's evaluations play: one bubble's ``points`` x ``points`` grid of (x0, x_T) over the
    window (:func:`grid_pairs`), or for two bubbles ``points``^2 configurations drawn as the task draws them
    from ``two_bubbles.validation_seed`` (kept apart from the sample the controllers are judged on).

    Args:
        env: the training's batched environment.
        points: ``training.eval_grid_points``.

    Returns:
        (x0, x_target): (points^2,) each, or (points^2, 2) for two bubbles, lambda0.
    """
    task = getattr(env, "task", None)  # only the two-bubble environment has one
    if task is not None:
        return env.drawn_configurations(points ** 2, task.validation_seed)
    return grid_pairs(env.settings.x_min_over_lambda, env.settings.x_max_over_lambda, points)


def evaluate_pairs(act: Callable[[np.ndarray, dict], np.ndarray], env_like, x0, x_target, max_steps: int, *,
                   gamma: float = 0.99, success_absorbing: bool = True, seed: int = 0,
                   record_trajectories: bool = False, progress: bool = False) -> PairEvaluation:
    """Run ``act`` from each (x0, x_T) for at most ``max_steps`` steps, all pairs in one batched env.

    The discounted return adds, for an episode whose end is not absorbing (the step limit, or a reached
    target when ``success_absorbing`` is false), the tail γ^T r_T / (1 - γ) of holding the last reward
    forever, so it is comparable with a critic trained to bootstrap there.

    Args:
        act: batched observations and simulation state -> actions in bar (a :mod:`bubblerep.controllers`
            controller, or a policy); the state holds ``rows``, which pairs are asked.
        env_like: a batched environment (:class:`~bubblerep.envs.vector_env.BubblePositionVectorEnv` or
            :class:`~bubblerep.envs.two_bubble_env.TwoBubblePositionVectorEnv`) whose ``evaluation_copy`` is played:
            its system, solver, env settings (and numba threads), randomisation or two-bubble task.
        x0, x_target: the pairs' start and target positions, λ0: (n,), or (n, 2) for two bubbles.
        max_steps: the step limit.
        gamma: the discount of the returned return.
        success_absorbing: whether a reached target ends the return (no tail).
        seed: pair i's environment is seeded with ``seed + i`` (what the randomisation draws).
        record_trajectories: keep each step's start state and the per-cycle mean positions (an ensemble's
            trajectories; a map does without).
        progress: show a bar over the steps.

    Returns:
        the per-pair outcome.
    """
    x0, x_target = np.asarray(x0, float), np.asarray(x_target, float)
    n = x0.shape[0]
    env = env_like.evaluation_copy(n, max_steps)
    obs, _ = env.reset(seed=seed, options={"x0": x0, "x_target": x_target})
    first_obs = obs.copy()
    running = np.ones(n, bool)
    out = {k: np.zeros(n, bool) for k in ("success", "failed", "touching")}
    steps, ret = np.zeros(n, np.int64), np.zeros(n)
    last_reward, absorbing = np.zeros(n), np.zeros(n, bool)
    x_final = x0.copy()
    width = env.single_action_space.shape[0]
    actions = np.full((n, max_steps, width), np.nan)
    cycles = env.settings.step_cycles
    recorded = max_steps if record_trajectories else 0
    start_states = np.full((n, recorded, env.simulation_state()["y"].shape[1] + 2), np.nan)
    x_cycles = np.full((n, recorded * cycles, *x0.shape[1:]), np.nan)
    bar = progress_bar(total=max_steps, unit="step", desc="episodes", disable=not progress)
    for k in range(max_steps):
        # only the running episodes are asked (a finished one is held by the env, its action ignored)
        now = env.simulation_state()
        if record_trajectories:
            start_states[running, k] = np.column_stack([now["y"], now["tau"], now["h"]])[running]
        state = {key: value[running] for key, value in now.items()}
        state["rows"] = np.flatnonzero(running)  # which environments these are (for stateful controllers)
        a = np.zeros((n, width), np.float32)
        a[running] = np.asarray(act(obs[running], state), np.float32)
        actions[running, k] = a[running]
        obs, reward, terminated, truncated, info = env.step(a)
        ret[running] += gamma ** k * reward[running]
        last_reward[running] = reward[running]
        steps[running] += 1
        x_final[running] = info["x"][running]
        if record_trajectories:
            x_cycles[running, k * cycles:(k + 1) * cycles] = info["x_mean_cycles"][running]
        for key in out:
            out[key] |= info.get(key, False) & running
        ended = running & (terminated | truncated)
        absorbing |= ended & terminated & (success_absorbing | ~info["success"])
        running &= ~ended
        bar.update(1)
        bar.set_postfix(running=int(running.sum()), reached=int(out["success"].sum()))
        if not running.any():
            break
    bar.close()
    tail = np.where(absorbing, 0.0, gamma ** steps * last_reward / (1.0 - gamma))
    return PairEvaluation(x0=x0, x_target=x_target, success=out["success"], failed=out["failed"],
                          touching=out["touching"], steps=steps,
                          x_final=x_final, final_distance=np.abs(x_final - x_target), discounted_return=ret + tail,
                          first_obs=first_obs, actions=actions, start_states=start_states, x_cycles=x_cycles)


def evaluate(act: Callable[[np.ndarray], np.ndarray], env_id: str, episodes: int, seed: int,
             **make_kwargs) -> np.ndarray:
    """Undiscounted returns of fresh episodes of a registered Gymnasium env; episode i is reset with ``seed + i``.

    Args:
        act: batched observations (1, obs_dim) -> actions (1, act_dim).
        env_id: the Gymnasium id, e.g. ``bubblerep/BubblePosition-v0``.
        episodes: how many episodes.
        seed: the first episode's reset seed.
        **make_kwargs: passed to ``gymnasium.make`` (``config=``, ``max_episode_steps=``).

    Returns:
        (episodes,) returns.
    """
    env = gym.make(env_id, **make_kwargs)
    returns = np.zeros(episodes)
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        done = False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(act(obs[None])[0])
            returns[i] += reward
            done = terminated or truncated
    env.close()
    return returns
