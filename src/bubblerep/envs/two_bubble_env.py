"""Two coupled bubbles' position control: N environments stepped together, and the single Gymnasium ``Env``.

The batched class holds the dynamics (one call of the pair's parallel integrator per step); the single env is a
batch of one, so the two cannot drift apart. The spec is :class:`TwoBubblePositionEnv`'s docstring.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..params import ParameterError, Solver, System
from ..solvers.pair import solve_pair_batch
from ..solvers.status import Status
from .batch_state import BatchState
from .bubble_env import checked_amplitudes
from .settings import EnvSettings
from .two_bubble_settings import TwoBubbleTask

BUBBLES = 2
STATE_KEYS = ("y", "tau", "h", "x_target", "x_prev", "elapsed", "autoreset")  # what a checkpoint holds


def pair_spaces(settings: EnvSettings, task: TwoBubbleTask) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """The observation (each bubble's target, position and previous position, scaled) and action spaces.

    Args:
        settings: the ``env`` section (the window, the scale, the amplitudes' range).
        task: the ``two_bubbles`` section (``phase_control`` adds the 50 kHz wave's phase to the action).

    Returns:
        (observation Box (6,) float32, action Box (2,) in bar, or (3,) with the phase in [0, 1] cycles of f1).

    Raises:
        ParameterError: ``env.observe_radius`` (the pair's sizes are fixed by the task, not observed).
    """
    if settings.observe_radius:
        raise ParameterError("env.observe_radius is the single bubble's: the two-bubble task's radii are fixed")
    s = settings
    obs = gym.spaces.Box(np.float32(s.observation_scale * s.x_min_over_lambda),
                         np.float32(s.observation_scale * s.x_max_over_lambda), shape=(3 * BUBBLES,), dtype=np.float32)
    low, high = [s.pa_min_bar] * 2, [s.pa_max_bar] * 2
    if task.phase_control:
        low, high = [*low, 0.0], [*high, 1.0]
    return obs, gym.spaces.Box(np.array(low, np.float32), np.array(high, np.float32), dtype=np.float32)


def checked_action(action, settings: EnvSettings, task: TwoBubbleTask, envs: int) -> np.ndarray:
    """A batch of actions: the amplitudes clipped to the action space (:func:`checked_amplitudes`) and, with
    ``phase_control``, the phase (in cycles of the f1 wave, taken modulo 1) as radians; a one-line ``ValueError``
    for a wrong shape or a NaN.

    Args:
        action: (envs, 2) amplitudes in bar, or (envs, 3) with the phase in cycles of f1.
        settings, task: the ``env`` and ``two_bubbles`` sections.
        envs: the number of environments.

    Returns:
        (envs, 3): PA0, PA1 (bar) and the phase (rad; 0 without ``phase_control``).
    """
    if not task.phase_control:
        return np.column_stack([checked_amplitudes(action, settings, envs), np.zeros(envs)])
    a = np.asarray(action, dtype=float)
    if a.size != 3 * envs or not np.isfinite(a).all():
        raise ValueError(f"action {a.tolist()}: the env takes shape ({envs}, 3), finite: (PA0, PA1) in "
                         f"[{settings.pa_min_bar:g}, {settings.pa_max_bar:g}] bar and the 50 kHz wave's phase in "
                         f"cycles, [0, 1]")
    a = a.reshape(envs, 3)
    return np.column_stack([checked_amplitudes(a[:, :2], settings, envs), 2.0 * np.pi * np.mod(a[:, 2], 1.0)])


def pair_outcome(settings: EnvSettings, task: TwoBubbleTask, x_new, x_target, status):
    """The reward and end flags of a step for arrays of pairs (:class:`TwoBubblePositionEnv` states the reward).

    Args:
        settings, task: the ``env`` section and the ``two_bubbles`` section (its tolerance, ``pair_reward``,
            ``window_exit``).
        x_new, x_target: (n, 2) positions at the end of the step and targets, lambda0.
        status: (n,) the integrator's status codes (``TOUCHING`` when the bubbles met).

    Returns:
        (reward float64, terminated, success, failed, touching, left_window): (n,) arrays.
    """
    status = np.asarray(status)
    failed = status != Status.OK
    touching = status == Status.TOUCHING
    arrived = np.abs(x_new - x_target) < task.success_tolerance_over_lambda
    success = ~failed & arrived.all(axis=1)
    left = ~failed & ~settings.in_window(x_new).all(axis=1) if task.window_exit == "terminate" \
        else np.zeros_like(failed)
    each = settings.reward(x_new, x_target)
    shaped = (each.min(axis=1) if task.pair_reward == "worst" else each.mean(axis=1)) \
        + np.where(success, settings.success_reward, 0.0)
    reward = np.where(failed | left, settings.failure_penalty, shaped)
    return reward, success | failed | left, success, failed, touching, left


class TwoBubblePositionVectorEnv(BatchState, VectorEnv):
    """N two-bubble environments (:class:`TwoBubblePositionEnv`, one per row), one integrator call per step.

    Row i seeded ``seed + i`` plays what a single env seeded ``seed + i`` plays. Autoreset as the single
    bubble's batched env (:class:`~bubblerep.envs.vector_env.BubblePositionVectorEnv`): NEXT_STEP (default),
    SAME_STEP (Stable-Baselines3: the ended episode's last observation in ``info["final_obs"]``) or DISABLED
    (evaluation: an ended row holds until the next reset).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    STATE_KEYS = STATE_KEYS

    def __init__(self, num_envs: int = 1, system: System | None = None, solver: Solver | None = None,
                 settings: EnvSettings | None = None, task: TwoBubbleTask | None = None,
                 max_episode_steps: int | None = None, autoreset_mode: AutoresetMode = AutoresetMode.NEXT_STEP):
        """N environments of one physics, solver, env settings and task.

        Args:
            num_envs: how many environments step together (>= 1).
            system: the physics (default: the paper's; the bubbles' radii are the task's).
            solver: the integrator and its tolerances (default: :class:`~bubblerep.params.Solver`).
            settings: the ``env`` section: window, step, reward, episode length (default: the package's).
            task: the ``two_bubbles`` section (default: the package's).
            max_episode_steps: truncate after this many steps (default: ``settings.max_episode_steps``).
            autoreset_mode: NEXT_STEP, SAME_STEP or DISABLED.
        """
        if int(num_envs) < 1:
            raise ParameterError(f"num_envs = {num_envs} must be >= 1")
        if autoreset_mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP, AutoresetMode.DISABLED):
            raise ParameterError(f"autoreset_mode {autoreset_mode} not supported: NEXT_STEP, SAME_STEP or DISABLED")
        self.metadata = {**self.metadata, "autoreset_mode": autoreset_mode}
        self.system, self.solver = system or System(), solver or Solver()
        self.settings, self.task = settings or EnvSettings(), task or TwoBubbleTask()
        self.num_envs = n = int(num_envs)
        self.max_episode_steps = int(max_episode_steps or self.settings.max_episode_steps)
        self.single_observation_space, self.single_action_space = pair_spaces(self.settings, self.task)
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        self._rngs = [np.random.default_rng() for _ in range(n)]
        self._y = np.zeros((n, 4 * BUBBLES))
        self._tau = np.zeros(n)
        self._h = np.full(n, self.solver.h_init_cycles)
        self._x_target = np.zeros((n, BUBBLES))
        self._x_prev = np.zeros((n, BUBBLES))
        self._elapsed = np.zeros(n, np.int64)
        self._autoreset = np.zeros(n, bool)

    def evaluation_copy(self, num_envs: int, max_episode_steps: int) -> TwoBubblePositionVectorEnv:
        """Environments of this physics, solver, settings and task whose ended episodes hold (DISABLED autoreset):
        what an evaluation plays.

        Args:
            num_envs: how many.
            max_episode_steps: the evaluation's step limit.

        Returns:
            a new batched environment.
        """
        return type(self)(num_envs, self.system, self.solver, self.settings, self.task,
                          max_episode_steps=max_episode_steps, autoreset_mode=AutoresetMode.DISABLED)

    def drawn_configurations(self, size: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
        """``size`` (start, target) configurations as this task draws them: row i of a batch seeded ``seed``.

        Args:
            size: how many configurations.
            seed: the batch's seed.

        Returns:
            (x0, x_target), (size, 2) each, lambda0.
        """
        _, info = type(self)(size, self.system, self.solver, self.settings, self.task).reset(seed=seed)
        return info["x"], info["x_target"]

    @property
    def positions(self) -> np.ndarray:
        """(n, 2) the bubbles' positions now, lambda0 (a view)."""
        return self._y[:, 2::4]

    def _observe(self) -> np.ndarray:
        obs = self.settings.observe(self._x_target, self.positions, self._x_prev)  # (n, 2, 3)
        return obs.reshape(self.num_envs, 3 * BUBBLES)

    def _reset_rows(self, rows, options=None) -> None:
        lo, hi = self.settings.x_min_over_lambda, self.settings.x_max_over_lambda
        unknown = set(options or {}) - {"x0", "x_target"}
        if unknown:
            raise ParameterError(f"unknown reset option(s) {sorted(unknown)}; allowed: x0, x_target (two each)")
        for i in rows:
            given = {key: np.asarray(value, float) for key, value in (options or {}).items()}
            given = {key: self.task.check_pair(key, value[i] if value.ndim == 2 else value, lo, hi)
                     for key, value in given.items()}
            x0 = self.task.draw_pair(self._rngs[i], lo, hi)  # always drawn, so fixing it keeps the stream
            x0 = given.get("x0", x0)
            self._y[i] = (1.0, 0.0, x0[0], 0.0, 1.0, 0.0, x0[1], 0.0)
            self._x_target[i] = given.get("x_target") or self._draw_target(i)
        self._x_prev[rows] = self.positions[rows]
        self._restart_clocks(rows)

    def _draw_target(self, i: int) -> tuple[float, float]:
        """Row i's targets: a uniform pair in the start's order, or where ``target_steps`` random steps take the
        pair from its start (redrawn while the pair touches, fails, leaves the window or ends outside the
        separations)."""
        s, task, rng = self.settings, self.task, self._rngs[i]
        if task.targets == "uniform":
            x_a, x_b = task.draw_pair(rng, s.x_min_over_lambda, s.x_max_over_lambda)
            start_a, start_b = self._y[i, 2::4]
            # on one axis the bubbles cannot pass each other without touching: a swapped pair is unreachable
            return (x_a, x_b) if (x_b > x_a) == (start_b > start_a) else (x_b, x_a)
        while True:
            y, tau, h = self._y[i:i + 1], 0.0, self.solver.h_init_cycles
            for _ in range(task.target_steps):
                pa = rng.uniform(s.pa_min_bar, s.pa_max_bar, size=2)
                batch = solve_pair_batch(self.system, self.solver, pa[0], pa[1], y, s.step_cycles, 0, tau, h,
                                         radii_um=task.radii_um, coupled=task.coupled, threads=1)
                if batch.status[0] != Status.OK:
                    break
                y, tau, h = batch.state, batch.tau[0], batch.h_next_cycles[0]
            x = y[0, 2::4]
            gap = abs(x[1] - x[0])
            travel = np.abs(x - self._y[i, 2::4]).max()
            if (batch.status[0] == Status.OK and s.in_window(x).all() and travel >= task.target_distance_min_over_lambda
                    and task.separation_min_over_lambda <= gap <= task.separation_max_over_lambda):
                return float(x[0]), float(x[1])

    def reset(self, *, seed: int | list[int] | None = None, options: Mapping[str, Any] | None = None):
        """Reset all environments; ``seed`` int seeds env i with ``seed + i``.

        Args:
            seed: an int, one seed per environment, or None to keep the generators.
            options: ``x0`` and/or ``x_target``: (x_a, x_b) in lambda0, one pair or one per environment.

        Returns:
            (observations (n, 6) float32, info ``{"x", "x_target"}``, (n, 2) each).
        """
        self._seed_rows(seed)
        self._reset_rows(np.arange(self.num_envs), options)
        return self._observe(), {"x": self.positions.copy(), "x_target": self._x_target.copy()}

    def step(self, actions):
        """Step every environment once: the rows that simulate in one call of the pair's integrator.

        Args:
            actions: (n, 2) amplitudes (PA0, PA1) in bar, (n, 3) with ``phase_control`` (the phase, cycles);
                clipped to the action space; ignored for rows that reset (NEXT_STEP) or hold (DISABLED) this step.

        Returns:
            (observations, rewards float64, terminated, truncated, info): info as the single env's, batched,
            plus ``reset`` (the rows that started over).
        """
        s, n = self.settings, self.num_envs
        action = checked_action(actions, s, self.task, n)
        pa = action[:, :2]
        idle = np.flatnonzero(self._autoreset)
        resetting = idle[:0] if self.metadata["autoreset_mode"] == AutoresetMode.DISABLED else idle
        active = np.flatnonzero(~self._autoreset)
        status = np.full(n, int(Status.OK))
        x_mean = np.full((n, s.step_cycles, BUBBLES), np.nan)
        r_min, r_max = np.full((n, BUBBLES), np.nan), np.full((n, BUBBLES), np.nan)
        steps = np.zeros(n, np.int64)
        x_before = self.positions.copy()
        if active.size:
            batch = solve_pair_batch(self.system, self.solver, pa[active, 0], pa[active, 1], self._y[active],
                                     s.step_cycles, tau0=self._tau[active], h0_cycles=self._h[active],
                                     radii_um=self.task.radii_um, coupled=self.task.coupled,
                                     phase1_rad=action[active, 2], threads=s.threads)
            ok = batch.status == Status.OK
            good = active[ok]
            self._y[good], self._tau[good], self._h[good] = batch.state[ok], batch.tau[ok], batch.h_next_cycles[ok]
            status[active], x_mean[active] = batch.status, batch.x_mean
            r_min[active], r_max[active] = np.nanmin(batch.r_min, axis=1), np.nanmax(batch.r_max, axis=1)
            steps[active] = batch.accepted_steps + batch.rejected_steps
        x_new = self.positions.copy()
        reward, terminated, success, failed, touching, left = pair_outcome(s, self.task, x_new, self._x_target, status)
        self._elapsed[active] += 1
        truncated = ~terminated & (self._elapsed >= self.max_episode_steps)
        self._x_prev[active] = x_before[active]
        self._reset_rows(resetting)  # NEXT_STEP: these start over and ignored their action
        reward[idle] = 0.0
        for flags in (terminated, truncated, success, failed, touching, left):
            flags[idle] = False
        x_new[idle] = self.positions[idle]
        obs = self._observe()
        self._autoreset[active] = terminated[active] | truncated[active]
        info = {"x": x_new, "x_target": self._x_target.copy(), "pa_bar": pa, "phase1_rad": action[:, 2],
                "x_mean_cycles": x_mean,
                "r_min": r_min, "r_max": r_max, "separation": np.abs(x_new[:, 1] - x_new[:, 0]),
                "solver_steps": steps, "status": status, "success": success, "failed": failed, "touching": touching,
                "left_window": left, "reset": np.isin(np.arange(n), resetting)}
        if self.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP and self._autoreset.any():
            ended = np.flatnonzero(self._autoreset)
            info["final_obs"], info["_final_obs"] = obs.copy(), self._autoreset.copy()
            self._reset_rows(ended)
            obs[ended] = self._observe()[ended]
        return obs, reward.astype(np.float64), terminated, truncated, info

    def simulation_state(self) -> dict[str, np.ndarray]:
        """What a controller may read besides the observation (copies).

        Returns:
            ``{"y": (n, 8) the pair's dimensionless state, "tau": time in cycles, "h": step proposal in cycles,
            "x_target": (n, 2) targets in λ0}``.
        """
        return {"y": self._y.copy(), "tau": self._tau.copy(), "h": self._h.copy(), "x_target": self._x_target.copy()}


class TwoBubblePositionEnv(gym.Env):
    """Move two coupled acoustic cavitation bubbles, each to its own target, with two standing waves.

    Two gas bubbles of equilibrium radii ``two_bubbles.radii_um`` (60 and 80 µm: either side of the 50 kHz
    resonance near 66 µm) sit in the single-bubble task's dual-frequency standing wave (f0 = 25 kHz, f1 = 2 f0,
    both with a pressure node at x = 0). Each bubble follows its Keller-Miksis and translational equations, and
    with ``two_bubbles.coupled`` the two feel each other through the pressure each radiates: in the radial
    equations and as the secondary Bjerknes force (docs/model.md: valid for separations well below
    0.08 λ0). Every step the agent sets the two amplitudes, held for ``env.step_cycles`` (50) cycles of f0, and
    the pair is integrated from the carried state. The 60 µm bubble is pushed by the 50 kHz wave toward its
    antinode (0.125 λ0), the 80 µm one toward its nodes, and both by the 25 kHz wave toward 0.25 λ0: the two
    amplitudes act on the two bubbles differently, which is what makes both targets reachable.

    **Action space**: ``Box(pa_min_bar, pa_max_bar, (2,), float32)``, [0, 1] bar: PA0 (f0) and PA1 (f1);
    values outside are clipped. With ``two_bubbles.phase_control`` a third value, the phase of the 50 kHz wave
    in cycles of that wave, [0, 1] (taken modulo 1): p1 ∝ sin(k1 x) sin(ω1 t + 2π value), MPDRL's extra control,
    held with the amplitudes for the step.

    **Observation space**: ``Box(s x_min, s x_max, (6,), float32)``, s = ``env.observation_scale`` (4), every
    position in λ0 clipped to the window [``env.x_min_over_lambda``, ``env.x_max_over_lambda``] = [0.05, 0.25]:

    | index | observation |
    |---|---|
    | 0, 1, 2 | bubble a: s x_T, s x_t (now), s x_{t-1} (one step before; at reset x_0) |
    | 3, 4, 5 | bubble b: the same |

    **Reward**: with r_i = 1 - (d_i / d_max,i)^k each bubble's shaped reward of the single task (d_i = |x_T,i -
    x_t,i|, d_max,i = max(x_max - x_T,i, x_T,i - x_min), k = ``env.reward_exponent``):

    * a step that simulated: (r_a + r_b) / 2 (``two_bubbles.pair_reward: mean``, the default) or min(r_a, r_b)
      (``worst``), plus ``env.success_reward`` on the step that brings both within
      ``two_bubbles.success_tolerance_over_lambda`` of their targets;
    * a step whose simulation failed, or in which the bubbles touched (D <= R_a + R_b, coalescence):
      ``env.failure_penalty``;
    * with ``two_bubbles.window_exit: terminate``, a step that takes either bubble out of the window:
      ``env.failure_penalty``.

    **Starting state**: both bubbles at rest (R = R0, no velocity), acoustic phase 0; the two start positions
    uniform in the window with their distance in [``two_bubbles.separation_min_over_lambda``,
    ``separation_max_over_lambda``] = [0.01, 0.05] λ0 (by rejection; either bubble may be the left one). The
    targets (``two_bubbles.targets``): *uniform* (default), drawn as the starts and put in the start's order (on
    one axis the bubbles cannot pass each other without touching); or *reachable*, where
    ``two_bubbles.target_steps`` (3) steps of random amplitudes take the pair from its start, redrawn while it
    touches, leaves the window, ends outside the separations or neither bubble's target is
    ``two_bubbles.target_distance_min_over_lambda`` (0.02 λ0) from its start, so that some sequence of actions
    reaches them (two amplitudes cannot place two bubbles anywhere). ``reset(options={"x0": (x_a, x_b),
    "x_target": (x_a, x_b)})`` fixes them (the start is always drawn, so fixing it keeps the stream).

    **Episode end**: *terminated* on success (both within tolerance), on a failed simulation or touching
    bubbles, or (``two_bubbles.window_exit: terminate``) on leaving the window; *truncated* after
    ``env.max_episode_steps`` (12) steps by the TimeLimit of ``gymnasium.make`` /
    :func:`bubblerep.envs.make_env` (``two_bubbles=True``).

    **info**: ``x`` and ``x_target`` ((2,) λ0); after a step also ``pa_bar``, ``phase1_rad`` (the phase
    applied, rad; 0 without ``phase_control``), ``x_mean_cycles`` ((cycles, 2), the per-cycle mean positions),
    ``r_min``, ``r_max`` ((2,), R/R0 over the step), ``separation`` (λ0), ``solver_steps``, ``status`` (the
    integrator's), ``success``, ``failed``, ``touching``, ``left_window``.

    **Arguments**: ``gymnasium.make("bubblerep/TwoBubblePosition-v0", config=...)`` with a config mapping or
    the path of a YAML file; the sections read are the physics (``liquid``, ``bubble`` but its radius,
    ``drive``, ``model``), ``solver``, ``env`` (its ``observe_radius`` must be off) and ``two_bubbles``. The
    class takes the validated objects: ``TwoBubblePositionEnv(system, solver, settings, task)``; its batched
    twin is :class:`TwoBubblePositionVectorEnv` (``gymnasium.make_vec``). No domain randomisation.

    **Version history**

    * v0: the amplitudes as the action, and with ``two_bubbles.phase_control`` the 50 kHz wave's phase; the
      pair's reward the mean or (``two_bubbles.pair_reward: worst``) the worse of its bubbles'.
    """

    metadata = {"render_modes": []}

    def __init__(self, system: System | None = None, solver: Solver | None = None,
                 settings: EnvSettings | None = None, task: TwoBubbleTask | None = None):
        """One environment: a batch of one that holds when its episode ends.

        Args:
            system, solver, settings, task: as :class:`TwoBubblePositionVectorEnv`'s.
        """
        self._batch = TwoBubblePositionVectorEnv(1, system, solver, settings, task,
                                                 autoreset_mode=AutoresetMode.DISABLED)
        self.observation_space = self._batch.single_observation_space
        self.action_space = self._batch.single_action_space
        self._started = False

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        """Start an episode: both bubbles at rest, two targets.

        Args:
            seed: seeds the environment's generator (Gymnasium's contract).
            options: ``x0`` and/or ``x_target``, each (x_a, x_b) in λ0, to fix instead of drawing.

        Returns:
            (observation (6,) float32, info).
        """
        super().reset(seed=seed)
        self._batch._rngs = [self.np_random]  # the batch of one draws from this env's generator
        obs, info = self._batch.reset(options=options)
        self._started = True
        return obs[0], {key: value[0] for key, value in info.items()}

    def step(self, action):
        """Hold the two amplitudes for ``env.step_cycles`` acoustic cycles, from the carried state.

        Args:
            action: (PA0, PA1) in bar; clipped to the action space.

        Returns:
            (observation, reward, terminated, truncated, info): truncated is always False here (the TimeLimit
            wrapper truncates).

        Raises:
            RuntimeError: ``step`` before ``reset``.
        """
        if not self._started:
            raise RuntimeError("call reset() before step()")
        obs, reward, terminated, _, info = self._batch.step(np.asarray(action, dtype=float).reshape(1, -1))
        self._batch._elapsed[0] = 0  # the TimeLimit wrapper truncates the single env, not the batch
        info = {key: value[0] for key, value in info.items() if key != "reset"}
        info["status"] = Status(int(info["status"])).name
        return obs[0], float(reward[0]), bool(terminated[0]), False, info
