"""Demonstrations from the direct search (the agents study's ``demos`` variant; the training stage makes them):
its one-step choices, played from random starts to random targets, recorded as the transitions a replay buffer
holds.

Each episode starts at a uniform (x0, x_T) pair of the window, from rest, and the direct search (every pair of its
candidates simulated one step ahead from the true state, the closest end taken) acts until the target is reached
or the episode's step limit; every step is one transition (observation, action in bar, reward, next observation,
terminated, success). The trainer stores them in its replay buffer before its first step
(``training.demonstrations: direct_search``); they are not environment steps of the run, and their cost is the
stage's (the dataset's ``seconds`` attribute).
"""

from __future__ import annotations

import time

import numpy as np
import xarray as xr
from gymnasium.vector import AutoresetMode

from ...controllers.direct_search import DirectSearch
from ...envs.vector_env import BubblePositionVectorEnv
from ...io import cf_attrs


def demonstrations(system, solver, env_settings, episodes: int, candidates: int, seed: int,
                   threads: int | None = None) -> xr.Dataset:
    """The direct search's transitions over ``episodes`` episodes from uniform random (x0, x_T) pairs.

    Args:
        system, solver, env_settings: the physics, the solver and the env section (window, step, reward).
        episodes: how many episodes (all played in one batched env).
        candidates: the direct search's candidates per amplitude (``evaluation.search_candidates``).
        seed: the draws of the pairs.
        threads: numba threads.

    Returns:
        dims ``transition`` and ``obs_dim``/``act_dim``: ``obs``, ``action`` (bar), ``reward``, ``next_obs``,
        ``terminated``, ``success``; attributes ``episodes``, ``seconds`` and ``successes``.
    """
    rng = np.random.default_rng(seed)
    lo, hi = env_settings.x_min_over_lambda, env_settings.x_max_over_lambda
    x0, x_target = rng.uniform(lo, hi, episodes), rng.uniform(lo, hi, episodes)
    env = BubblePositionVectorEnv(episodes, system, solver, env_settings, autoreset_mode=AutoresetMode.DISABLED)
    search = DirectSearch(system, solver, candidates, (env_settings.pa_min_bar, env_settings.pa_max_bar),
                          env_settings.step_cycles, threads)
    obs, _ = env.reset(seed=seed, options={"x0": x0, "x_target": x_target})
    running = np.ones(episodes, bool)
    parts: dict[str, list] = {k: [] for k in ("obs", "action", "reward", "next_obs", "terminated", "success")}
    start = time.perf_counter()
    while running.any():
        now = env.simulation_state()
        actions = np.zeros((episodes, 2), np.float32)
        actions[running] = search(obs[running], {key: value[running] for key, value in now.items()})
        next_obs, reward, terminated, truncated, info = env.step(actions)
        for key, value in (("obs", obs), ("action", actions), ("reward", reward), ("next_obs", next_obs),
                           ("terminated", terminated), ("success", info["success"])):
            parts[key].append(np.asarray(value)[running])
        running &= ~(terminated | truncated)
        obs = next_obs
    data = {key: np.concatenate(values) for key, values in parts.items()}
    successes = int(data["success"].sum())
    return xr.Dataset(
        {"obs": (("transition", "obs_dim"), data["obs"].astype(np.float32), cf_attrs("1", "observation")),
         "action": (("transition", "act_dim"), data["action"], cf_attrs("bar", "the direct search's (PA0, PA1)")),
         "reward": ("transition", data["reward"].astype(np.float32), cf_attrs("1", "reward")),
         "next_obs": (("transition", "obs_dim"), data["next_obs"].astype(np.float32),
                      cf_attrs("1", "the next observation")),
         "terminated": ("transition", data["terminated"].astype(np.int8), cf_attrs("1", "the episode ended here")),
         "success": ("transition", data["success"].astype(np.int8), cf_attrs("1", "the target was reached here"))},
        attrs={"episodes": episodes, "successes": successes, "seconds": time.perf_counter() - start,
               "search_candidates": candidates})


def transitions(ds: xr.Dataset) -> tuple[np.ndarray, ...]:
    """A demonstrations dataset as the replay buffer's arrays.

    Args:
        ds: what :func:`demonstrations` returned (or its file, loaded).

    Returns:
        (obs, actions, rewards, next_obs, terminated, success): float32 arrays and two bool arrays, one row a
        transition.
    """
    return (ds.obs.values.astype(np.float32), ds.action.values.astype(np.float32),
            ds.reward.values.astype(np.float32), ds.next_obs.values.astype(np.float32),
            ds.terminated.values.astype(bool), ds.success.values.astype(bool))
