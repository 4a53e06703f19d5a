"""The controller interface, and the trained policy as a controller."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Protocol

import numpy as np


class Controller(Protocol):
    """(obs (n, 3), simulation state) -> amplitudes (n, 2) in bar; ``name`` labels its results."""

    name: str

    def __call__(self, obs: np.ndarray, state: Mapping[str, np.ndarray]) -> np.ndarray: ...


class PolicyController:
    """A deterministic policy (e.g. :class:`bubblerep.agents.policy.Policy`): observation in, action out."""

    name = "policy"

    def __init__(self, policy: Callable[[np.ndarray], np.ndarray]):
        self.policy = policy

    def __call__(self, obs, state):
        return np.asarray(self.policy(obs), float)
