"""The controller interface, and the trained policy as a controller."""

from __future__ import annotations

import time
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


class TimedController:
    """``controller``, adding up the wall seconds spent in its decisions (``seconds``)."""

    def __init__(self, controller: Controller):
        self.controller, self.seconds = controller, 0.0

    def __call__(self, obs, state):
        start = time.perf_counter()
        out = self.controller(obs, state)
        self.seconds += time.perf_counter() - start
        return out
