"""N position-control environments stepped together: one call of the parallel batch driver per step.

Equal to N :class:`~bubblerep.envs.bubble_env.BubblePositionEnv` seeded with
``seed + i`` and given the same actions. Autoreset is Gymnasium 1.x NEXT_STEP by default:
the step after an episode ends resets that environment and ignores its action
(reward 0, not terminated, not truncated); a learner must not store that
transition. With ``AutoresetMode.SAME_STEP`` (what Stable-Baselines3 expects) an episode that
ends is reset in the same step: the step's reward, flags and ``info`` are the ended episode's, its
observation is the new episode's first, and the ended episode's last observation is in
``info["final_obs"]`` (rows ``info["_final_obs"]``); each row draws its episodes from its own
generator in the same order, so both modes play the same episodes. With
``autoreset_mode=AutoresetMode.DISABLED`` (evaluation) an environment whose episode has ended
holds: it is not simulated again, its reward is 0 and its flags are false, until the next
``reset``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..params import ParameterError, Solver, System
from ..solvers.batch import solve_batch
from ..solvers.status import Status
from .batch_state import BatchState
from .bubble_env import checked_amplitudes, draw_start, reset_info, spaces, step_info, step_outcome
from .randomization import Randomization
from .settings import EnvSettings

# the simulation state of the n environments, one array each (attributes ``_<key>``): what a checkpoint holds
# besides the generators
STATE_KEYS = ("y", "tau", "h", "x_target", "elapsed", "autoreset", "radius_um", "offset", "x_seen", "radius_seen_um")


class BubblePositionVectorEnv(BatchState, VectorEnv):
    """N environments of :class:`~bubblerep.params.System`, ``Solver`` and ``EnvSettings`` (default: the paper's).

    From a config mapping: ``gymnasium.make_vec("bubblerep/BubblePosition-v0", num_envs=N, config=...)``
    or :func:`bubblerep.envs.vector_from_config`. ``max_episode_steps`` given here wins over
    ``settings.max_episode_steps``.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    STATE_KEYS = STATE_KEYS

    def __init__(self, num_envs: int = 1, system: System | None = None, solver: Solver | None = None,
                 settings: EnvSettings | None = None, max_episode_steps: int | None = None,
                 autoreset_mode: AutoresetMode = AutoresetMode.NEXT_STEP, randomization: Randomization | None = None):
        """N environments of one physics, solver and env settings.

        Args:
            num_envs: how many environments step together (>= 1).
            system: the physics (default: the paper's).
            solver: the integrator and its tolerances (default: :class:`~bubblerep.params.Solver`).
            settings: the ``env`` section (default: the package defaults).
            max_episode_steps: truncate after this many steps (default: ``settings.max_episode_steps``).
            autoreset_mode: NEXT_STEP (training), SAME_STEP (an ended row starts over in the step that ended
                it: Stable-Baselines3) or DISABLED (evaluation: an ended row holds).
            randomization: domain randomisation (default: off).
        """
        self._setup(system or System(), solver or Solver(), settings or EnvSettings(), num_envs,
                    max_episode_steps, autoreset_mode, randomization or Randomization())

    def evaluation_copy(self, num_envs: int, max_episode_steps: int) -> BubblePositionVectorEnv:
        """Environments of this physics, solver, settings and randomisation whose ended episodes hold (DISABLED
        autoreset): what an evaluation plays.

        Args:
            num_envs: how many.
            max_episode_steps: the evaluation's step limit.

        Returns:
            a new batched environment.
        """
        return type(self)(num_envs, self.system, self.solver, self.settings, max_episode_steps=max_episode_steps,
                          autoreset_mode=AutoresetMode.DISABLED, randomization=self.randomization)

    def _setup(self, system, solver, settings, num_envs, max_episode_steps, autoreset_mode, randomization) -> None:
        if int(num_envs) < 1:
            raise ParameterError(f"num_envs = {num_envs} must be >= 1")
        if autoreset_mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED):
            raise ParameterError(f"autoreset_mode {autoreset_mode} not supported: NEXT_STEP, SAME_STEP or DISABLED")
        self.metadata = {**self.metadata, "autoreset_mode": autoreset_mode}
        self.system, self.solver, self.settings, self.randomization = system, solver, settings, randomization
        self.num_envs = n = int(num_envs)
        self.max_episode_steps = int(max_episode_steps or self.settings.max_episode_steps)
        self.single_observation_space, self.single_action_space = spaces(self.settings)
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        self._rngs = [np.random.default_rng() for _ in range(n)]
        self._y = np.zeros((n, 4))
        self._tau = np.zeros(n)
        self._h = np.full(n, self.solver.h_init_cycles)
        self._x_target = np.zeros(n)
        self._elapsed = np.zeros(n, np.int64)
        self._autoreset = np.zeros(n, bool)
        # domain randomisation: the episode's radius and camera offset, the last observed position
        self._radius_um = np.full(n, system.bubble.equilibrium_radius_um)
        self._offset = np.zeros(n)
        self._x_seen = np.zeros(n)
        self._radius_seen_um = self._radius_um.copy()  # the observed R0 (env.observe_radius)

    def _reset_rows(self, rows, options=None) -> None:
        dr, radius = self.randomization, self.system.bubble.equilibrium_radius_um
        for i in rows:
            x0, self._x_target[i] = draw_start(self._rngs[i], self.settings, options and {
                k: np.broadcast_to(v, (self.num_envs,))[i] for k, v in options.items()})
            self._radius_um[i], self._offset[i], self._radius_seen_um[i] = dr.draw_episode(self._rngs[i], radius)
            self._y[i] = (1.0, 0.0, x0, 0.0)
            self._x_seen[i] = dr.observed(self._rngs[i], x0, self._offset[i])
        self._restart_clocks(rows)

    def reset(self, *, seed: int | list[int] | None = None, options: Mapping[str, Any] | None = None):
        """Reset all environments; ``seed`` int seeds env i with ``seed + i`` (as Gymnasium's SyncVectorEnv).

        Args:
            seed: an int, or one seed per environment, or None to keep the generators.
            options: ``x0`` and/or ``x_target`` (λ0), scalars or one value per environment.

        Returns:
            (observations (n, obs_dim) float32, info of :func:`~bubblerep.envs.bubble_env.reset_info`, batched).
        """
        self._seed_rows(seed)
        self._reset_rows(np.arange(self.num_envs), options)
        x, seen = self._y[:, 2].copy(), self._x_seen.copy()
        return self.settings.observe(self._x_target, seen, seen, self._radius_seen_um), reset_info(
            x=x, x_target=self._x_target.copy(), radius_um=self._radius_um.copy())

    def step(self, actions):
        """Step every environment once: one call of the parallel batch driver for the rows that simulate.

        Args:
            actions: (n, 2) amplitudes (PA0, PA1) in bar; clipped to the action space; ignored for rows
                that reset (NEXT_STEP) or hold (DISABLED) this step.

        Returns:
            (observations, rewards float64, terminated, truncated, info): info as
            :func:`~bubblerep.envs.bubble_env.step_info`, batched, plus ``reset`` (the rows that started over).
        """
        s, n = self.settings, self.num_envs
        pa = checked_amplitudes(actions, s, n)
        holding = self.metadata["autoreset_mode"] == AutoresetMode.DISABLED
        # rows whose episode ended last step are not simulated: they reset now (NEXT_STEP) or hold (DISABLED)
        idle = np.flatnonzero(self._autoreset)
        resetting = idle[:0] if holding else idle
        active = np.flatnonzero(~self._autoreset)
        dr = self.randomization
        applied = pa
        if dr.amplitude_error > 0:
            applied = pa.copy()
            for i in active:
                applied[i] = np.maximum(pa[i] * dr.amplitude_factors(self._rngs[i]), 0.0)
        seen_before = self._x_seen.copy()

        status = np.full(n, int(Status.OK))
        x_mean = np.full((n, s.step_cycles), np.nan)
        r_min, r_max, steps = np.full(n, np.nan), np.full(n, np.nan), np.zeros(n, np.int64)
        if active.size:
            batch = solve_batch(self.system, self.solver, applied[active, 0], applied[active, 1], self._y[active],
                                s.step_cycles, tau0=self._tau[active], h0_cycles=self._h[active],
                                threads=s.threads, radius_um=self._radius_um[active])
            ok = batch.status == Status.OK
            good = active[ok]
            self._y[good], self._tau[good], self._h[good] = batch.state[ok], batch.tau[ok], batch.h_next_cycles[ok]
            status[active], x_mean[active] = batch.status, batch.x_mean
            r_min[good], r_max[good] = batch.r_min[ok].min(axis=1), batch.r_max[ok].max(axis=1)
            steps[active] = batch.accepted_steps + batch.rejected_steps
        x_new = self._y[:, 2].copy()
        reward, terminated, success, failed, left = step_outcome(s, x_new, self._x_target, status)
        self._elapsed[active] += 1
        truncated = ~terminated & (self._elapsed >= self.max_episode_steps)

        if dr.position_noise_over_lambda > 0:  # a draw per environment, from its own generator
            for i in active:
                self._x_seen[i] = dr.observed(self._rngs[i], x_new[i], self._offset[i])
        else:  # nothing to draw: no Python loop over the environments in the step
            self._x_seen[active] = x_new[active] + self._offset[active]
        # NEXT_STEP autoreset: these environments start over and ignored their action
        self._reset_rows(resetting)
        reward[idle] = 0.0
        for flags in (terminated, truncated, success, failed, left):
            flags[idle] = False
        x_new[idle] = self._y[idle, 2]
        seen_before[idle] = self._x_seen[idle]

        obs = s.observe(self._x_target, self._x_seen, seen_before, self._radius_seen_um)
        self._autoreset[active] = terminated[active] | truncated[active]
        ended = np.flatnonzero(self._autoreset) if self.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP else []
        info = step_info(x=x_new, x_target=self._x_target.copy(), pa_bar=pa, pa_applied_bar=applied,
                         radius_um=self._radius_um.copy(), x_mean_cycles=x_mean, r_min=r_min, r_max=r_max,
                         solver_steps=steps, status=status, success=success, failed=failed, left_window=left)
        info["reset"] = np.isin(np.arange(n), resetting)  # the batched env's own: these rows started over
        if len(ended):  # SAME_STEP: the ended rows start over now; their last observation goes to the info
            info["final_obs"], info["_final_obs"] = obs.copy(), np.isin(np.arange(n), ended)
            self._reset_rows(ended)
            obs[ended] = s.observe(self._x_target, self._x_seen, self._x_seen, self._radius_seen_um)[ended]
        return obs, reward.astype(np.float64), terminated, truncated, info

    def simulation_state(self) -> dict[str, np.ndarray]:
        """What a controller may read besides the observation (copies).

        Returns:
            ``{"y": (n, 4) dimensionless state, "tau": time in cycles, "h": step proposal in cycles,
            "x_target": targets in λ0}``.
        """
        return {"y": self._y.copy(), "tau": self._tau.copy(), "h": self._h.copy(), "x_target": self._x_target.copy()}
