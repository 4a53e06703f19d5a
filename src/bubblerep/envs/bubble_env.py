"""The position-control environment: one bubble, one Gymnasium ``Env``.

Observation ``[s x_T, s x_t, s x_{t-1}]`` (s = ``env.observation_scale``, paper 4,
positions in lambda0 clipped to the window), action ``[PA0, PA1]`` in bar. One
step integrates ``env.step_cycles`` acoustic cycles at fixed amplitudes from
the carried state (radius, its velocity, position, translational velocity),
acoustic phase and step size, so steps join into one continuous trajectory.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from ..params import ParameterError, Solver, System
from ..solvers.batch import solve_trajectory
from ..solvers.status import Status
from .randomization import Randomization
from .settings import EnvSettings


def spaces(settings: EnvSettings) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """(observation space, action space) of one environment."""
    s = settings
    obs = gym.spaces.Box(s.observation_scale * s.x_min_over_lambda, s.observation_scale * s.x_max_over_lambda,
                         shape=(3,), dtype=np.float32)
    act = gym.spaces.Box(s.pa_min_bar, s.pa_max_bar, shape=(2,), dtype=np.float32)
    return obs, act


def draw_start(rng: np.random.Generator, settings: EnvSettings, options: Mapping[str, Any] | None):
    """Initial and target position: uniform in the window, or fixed by ``options`` x0 / x_target.

    Both are always drawn, so fixing one does not shift the random stream.
    """
    lo, hi = settings.x_min_over_lambda, settings.x_max_over_lambda
    x0, x_target = rng.uniform(lo, hi), rng.uniform(lo, hi)
    options = options or {}
    unknown = set(options) - {"x0", "x_target"}
    if unknown:
        raise ParameterError(f"unknown reset option(s) {sorted(unknown)}; allowed: x0, x_target")
    for key in ("x0", "x_target"):
        if key in options:
            value = float(options[key])
            if not lo <= value <= hi:
                raise ParameterError(f"reset option {key} = {value} must be in [{lo}, {hi}] lambda0")
    return float(options.get("x0", x0)), float(options.get("x_target", x_target))


def step_outcome(settings: EnvSettings, x_new, x_target, status):
    """(reward, terminated, success, failed, left_window) of a step, for arrays of environments."""
    failed = np.asarray(status) != Status.OK
    success = ~failed & (np.abs(np.asarray(x_new) - x_target) < settings.success_tolerance_over_lambda)
    left = ~failed & ~settings.in_window(x_new) if settings.window_exit == "terminate" else np.zeros_like(failed)
    shaped = settings.reward(x_new, x_target) + np.where(success, settings.success_reward, 0.0)
    reward = np.where(failed | left, settings.failure_penalty, shaped)
    return reward, success | failed | left, success, failed, left


class BubblePositionEnv(gym.Env):
    """Move the bubble to the target: one bubble of ``system``, integrated with ``solver`` (default: the paper's).

    From a config mapping (sections liquid, bubble, drive, model, solver, env):
    ``gymnasium.make("bubblerep/BubblePosition-v0", config=...)`` or
    :func:`bubblerep.envs.make_env`. Truncation at ``settings.max_episode_steps``
    comes from the TimeLimit wrapper that ``make`` adds.
    """

    metadata = {"render_modes": []}

    def __init__(self, system: System | None = None, solver: Solver | None = None,
                 settings: EnvSettings | None = None, randomization: Randomization | None = None):
        self.system, self.solver, self.settings = system or System(), solver or Solver(), settings or EnvSettings()
        self.randomization = randomization or Randomization()
        self.observation_space, self.action_space = spaces(self.settings)
        self._y = self._tau = self._h = self._x_target = None
        self._radius_um, self._offset, self._x_seen = self.system.bubble.equilibrium_radius_um, 0.0, None

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        super().reset(seed=seed)
        x0, self._x_target = draw_start(self.np_random, self.settings, options)
        self._radius_um, self._offset = self.randomization.draw_episode(self.np_random,
                                                                        self.system.bubble.equilibrium_radius_um)
        self._y = np.array([1.0, 0.0, x0, 0.0])  # at rest, R = R0
        self._tau = 0.0
        self._h = self.solver.h_init_cycles
        self._x_seen = self.randomization.observed(self.np_random, x0, self._offset)
        return self.settings.observe(self._x_target, self._x_seen, self._x_seen), {
            "x": x0, "x_target": self._x_target, "radius_um": self._radius_um}

    def step(self, action):
        if self._y is None:
            raise RuntimeError("call reset() before step()")
        s, dr = self.settings, self.randomization
        pa = np.clip(np.asarray(action, dtype=float).reshape(2), s.pa_min_bar, s.pa_max_bar)
        applied = pa * dr.amplitude_factors(self.np_random) if dr.amplitude_error > 0 else pa
        applied = np.maximum(applied, 0.0)
        traj = solve_trajectory(self.system, self.solver, self._y, s.step_cycles, applied[0], applied[1],
                                tau0=self._tau, h0_cycles=self._h, radius_um=self._radius_um)
        x_before = float(self._y[2])
        x_new = traj.x_final if traj.ok else x_before
        reward, terminated, success, failed, left = step_outcome(s, x_new, self._x_target, traj.status)
        if traj.ok:
            self._y, self._tau, self._h = traj.state, traj.tau, traj.h_next_cycles
        seen_before, self._x_seen = self._x_seen, dr.observed(self.np_random, x_new, self._offset)
        obs = s.observe(self._x_target, self._x_seen, seen_before)
        info = {
            "x": x_new, "x_target": self._x_target, "pa_bar": pa, "pa_applied_bar": applied,
            "radius_um": self._radius_um,
            "x_mean_cycles": traj.x_mean, "r_min": float(np.nanmin(traj.r_min)) if traj.ok else np.nan,
            "r_max": float(np.nanmax(traj.r_max)) if traj.ok else np.nan,
            "solver_steps": traj.accepted_steps + traj.rejected_steps, "status": traj.status.name,
            "success": bool(success), "failed": bool(failed), "left_window": bool(left),
        }
        return obs, float(reward), bool(terminated), False, info
