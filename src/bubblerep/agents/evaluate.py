"""Evaluate a deterministic policy (no exploration noise) on fresh episodes of a Gymnasium env."""

from __future__ import annotations

from typing import Callable

import gymnasium as gym
import numpy as np


def evaluate(act: Callable[[np.ndarray], np.ndarray], env_id: str, episodes: int, seed: int,
             **make_kwargs) -> np.ndarray:
    """Undiscounted return of each of ``episodes`` episodes; episode i is reset with ``seed + i``."""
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
