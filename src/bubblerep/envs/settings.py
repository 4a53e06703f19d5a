"""The ``env`` config section: the control problem of the paper's Table 2, as data."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numba
import numpy as np

from ..params import ParameterError, Section, bounded, choice


@dataclass(frozen=True)
class EnvSettings(Section):
    """Position-control environment (paper Section 3, Table 2)."""

    SECTION: ClassVar[str] = "env"
    step_cycles: int = bounded(50, 1, unit="acoustic cycles per action")
    max_episode_steps: int = bounded(12, 1, unit="actions per episode")
    x_min_over_lambda: float = bounded(0.05, 0.0, 0.5, unit="lambda0")
    x_max_over_lambda: float = bounded(0.25, 0.0, 0.5, unit="lambda0")
    pa_min_bar: float = bounded(0.0, 0.0, unit="bar")
    pa_max_bar: float = bounded(1.0, 0.0, lo_open=True, unit="bar")
    reward_exponent: float = bounded(0.2, 0.0, lo_open=True, doc="k in r = 1 - (d/d_max)^k")
    success_tolerance_over_lambda: float = bounded(0.01, 0.0, 0.5, lo_open=True, unit="lambda0")
    failure_penalty: float = bounded(-1.0, doc="reward of a step whose simulation failed")
    success_reward: float = bounded(0.0, doc="added to the shaped reward on the step that reaches the target "
                                             "(the authors' code: 100; not in the paper)")
    window_exit: str = choice("clip", ("clip", "terminate"),
                              doc="bubble outside [x_min, x_max]: clip the observation and go on, "
                                  "or terminate with failure_penalty")
    observation_scale: float = bounded(4.0, 0.0, lo_open=True,
                                       doc="observations are scale * x/lambda0 (paper: 4 = 1/x_max)")
    threads: int = bounded(1, 1, doc="numba threads of the batched environment")

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.x_min_over_lambda < self.x_max_over_lambda:
            raise ParameterError(f"env.x_min_over_lambda = {self.x_min_over_lambda} must be below "
                                 f"env.x_max_over_lambda = {self.x_max_over_lambda}")
        if not self.pa_min_bar < self.pa_max_bar:
            raise ParameterError(f"env.pa_min_bar = {self.pa_min_bar} must be below env.pa_max_bar = {self.pa_max_bar}")

    def reward(self, x, x_target):
        """r = 1 - (d/d_max)^k with d = |x_T - x|, d_max = max(x_max - x_T, x_T - x_min) (arrays welcome)."""
        return _shaped_reward(x, x_target, self.x_min_over_lambda, self.x_max_over_lambda, self.reward_exponent)

    def observe(self, x_target, x, x_prev) -> np.ndarray:
        """[s x_T, s x_t, s x_{t-1}] as float32, positions clipped to the window (last axis: the three)."""
        stacked = np.stack(np.broadcast_arrays(x_target, x, x_prev), axis=-1)
        clipped = np.clip(stacked, self.x_min_over_lambda, self.x_max_over_lambda)
        return (self.observation_scale * clipped).astype(np.float32)

    def in_window(self, x) -> np.ndarray:
        return (np.asarray(x) >= self.x_min_over_lambda) & (np.asarray(x) <= self.x_max_over_lambda)


@numba.vectorize(["float64(float64, float64, float64, float64, float64)"], cache=True)
def _shaped_reward(x, x_target, x_min, x_max, k):
    # element by element with the scalar pow: a batch of any size gives the single env's bits
    d_max = max(x_max - x_target, x_target - x_min)
    return 1.0 - (abs(x_target - x) / d_max) ** k
