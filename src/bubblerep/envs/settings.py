"""The ``env`` config section: the control problem of the paper's Table 2, as data."""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import ClassVar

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
    observe_radius: bool = field(default=False, metadata={
        "doc": "append the bubble's equilibrium radius to the observation, as (R0 - radius_observation_center_um) "
               "/ radius_observation_um (the episode's R0, with randomization.radius_measurement_error): the "
               "universal policy's input"})
    radius_observation_um: float = bounded(60.0, 0.0, lo_open=True, unit="um",
                                           doc="the observed radius is (R0 - centre) / this: order 1 (centre 0: "
                                               "54-66 um read 0.9-1.1)")
    radius_observation_center_um: float = bounded(
        0.0, 0.0, unit="um", doc="subtracted from R0 before the scaling (0: R0 / scale; 60 with scale 6: 54-66 um "
                                 "read -1 to 1, the positions' spread)")
    threads: int = bounded(1, 1, doc="numba threads of the batched environment")

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.x_min_over_lambda < self.x_max_over_lambda:
            raise ParameterError(f"env.x_min_over_lambda = {self.x_min_over_lambda} must be below "
                                 f"env.x_max_over_lambda = {self.x_max_over_lambda}")
        if not self.pa_min_bar < self.pa_max_bar:
            raise ParameterError(f"env.pa_min_bar = {self.pa_min_bar} must be below env.pa_max_bar = {self.pa_max_bar}")

    def reward(self, x, x_target):
        """The shaped reward of a step, r = 1 - (d / d_max)^k (arrays welcome).

        d = |x_T - x| and d_max = max(x_max - x_T, x_T - x_min), in lambda0; k = ``reward_exponent``. The
        step's full reward (:func:`~bubblerep.envs.bubble_env.step_outcome`) adds ``success_reward`` when
        d < ``success_tolerance_over_lambda`` and is ``failure_penalty`` instead when the simulation failed
        (or, with ``window_exit: terminate``, when the bubble left the window):

            r_step = failure_penalty                     if failed (or left),
                     1 - (d / d_max)^k + success_reward  if d < tolerance,
                     1 - (d / d_max)^k                   otherwise.

        Args:
            x: the bubble's position(s) at the end of the step, lambda0.
            x_target: the target(s), lambda0.

        Returns:
            the shaped reward(s), float64, in (-inf, 1].
        """
        return _shaped_reward_ufunc()(x, x_target, self.x_min_over_lambda, self.x_max_over_lambda,
                                      self.reward_exponent)

    def observe(self, x_target, x, x_prev, radius_um=None) -> np.ndarray:
        """The observation of positions (and with ``observe_radius`` the size), any leading batch shape.

        Args:
            x_target: the target(s), λ0.
            x: the observed position(s) now, λ0.
            x_prev: the observed position(s) one step before, λ0.
            radius_um: the observed R0, µm (read only with ``observe_radius``).

        Returns:
            float32 array, last axis [s x_T, s x_t, s x_{t-1}] with s = ``observation_scale`` and positions
            clipped to the window, and with ``observe_radius`` a fourth value
            ``(radius_um - radius_observation_center_um) / radius_observation_um``.
        """
        stacked = np.stack(np.broadcast_arrays(x_target, x, x_prev), axis=-1)
        clipped = np.clip(stacked, self.x_min_over_lambda, self.x_max_over_lambda)
        obs = (self.observation_scale * clipped).astype(np.float32)
        if not self.observe_radius:
            return obs
        centred = np.asarray(radius_um, float) - self.radius_observation_center_um  # exact for the centre 0
        size = np.broadcast_to(centred / self.radius_observation_um, obs.shape[:-1])
        return np.concatenate([obs, size[..., None].astype(np.float32)], axis=-1)

    @property
    def observation_layout(self) -> tuple[str, ...]:
        """What each observed value is, in order (a policy file and its card record it)."""
        s = f"{self.observation_scale:g}"
        layout = (f"{s} x_T/lambda0", f"{s} x_t/lambda0", f"{s} x_(t-1)/lambda0")
        if not self.observe_radius:
            return layout
        centre = self.radius_observation_center_um
        radius = f"(R0-{centre:g}um)" if centre else "R0"
        return (*layout, f"{radius}/{self.radius_observation_um:g}um")

    def in_window(self, x) -> np.ndarray:
        """Whether positions lie in the window [x_min_over_lambda, x_max_over_lambda].

        Args:
            x: position(s), λ0.

        Returns:
            boolean array of the shape of ``x``.
        """
        return (np.asarray(x) >= self.x_min_over_lambda) & (np.asarray(x) <= self.x_max_over_lambda)


@functools.cache
def _shaped_reward_ufunc():
    """:func:`_shaped_reward` as a float64 ufunc, compiled (or read from numba's cache) on the first reward: every
    command reads the env section of the config, most never compute a reward (1.2 s of numba's start-up)."""
    import numba

    return numba.vectorize(["float64(float64, float64, float64, float64, float64)"], cache=True)(_shaped_reward)


def _shaped_reward(x, x_target, x_min, x_max, k):
    # element by element with the scalar pow: a batch of any size gives the single env's bits
    d_max = max(x_max - x_target, x_target - x_min)
    return 1.0 - (abs(x_target - x) / d_max) ** k
