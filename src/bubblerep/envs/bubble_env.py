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
    """The observation and action spaces of one environment.

    Args:
        settings: the ``env`` section.

    Returns:
        (observation space: positions times ``observation_scale``, plus (R0 - centre) / ``radius_observation_um`` with
        ``observe_radius``; action space: the two amplitudes in bar, ``[pa_min_bar, pa_max_bar]``).
    """
    s = settings
    low, high = [s.observation_scale * s.x_min_over_lambda] * 3, [s.observation_scale * s.x_max_over_lambda] * 3
    if s.observe_radius:  # (R0 - centre) / scale: from R0 = 0 up to a bound of the model's validity, say 10
        low, high = [*low, min(0.0, -s.radius_observation_center_um / s.radius_observation_um)], \
            [*high, RADIUS_OBSERVATION_MAX]
    obs = gym.spaces.Box(np.array(low, np.float32), np.array(high, np.float32), dtype=np.float32)
    act = gym.spaces.Box(s.pa_min_bar, s.pa_max_bar, shape=(2,), dtype=np.float32)
    return obs, act


RADIUS_OBSERVATION_MAX = 10.0  # the observed (R0 - centre) / radius_observation_um lies below this


def checked_amplitudes(action, settings: EnvSettings, envs: int | None = None) -> np.ndarray:
    """An action as amplitudes in bar, clipped to the action space, or a one-line ``ValueError`` naming what is
    wrong with it (a wrong shape, a NaN or infinity) and what the env takes.

    Args:
        action: (PA0, PA1) in bar, or one such row per environment.
        settings: the ``env`` section (the amplitudes' range).
        envs: the number of environments of a batched env (None: a single env).

    Returns:
        the clipped amplitudes: shape (2,), or (envs, 2).
    """
    shape = (2,) if envs is None else (envs, 2)
    where = f"[{settings.pa_min_bar:g}, {settings.pa_max_bar:g}] bar"
    try:
        pa = np.asarray(action, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"action {action!r} is not numbers: the env takes (PA0, PA1) in {where}") from None
    if pa.size != int(np.prod(shape)):
        raise ValueError(f"action of shape {pa.shape}: the env takes shape {shape}, (PA0, PA1) in {where}")
    if not np.isfinite(pa).all():
        raise ValueError(f"action {pa.tolist()} is not finite: the env takes (PA0, PA1) in {where}")
    return np.clip(pa.reshape(shape), settings.pa_min_bar, settings.pa_max_bar)


def draw_start(rng: np.random.Generator, settings: EnvSettings, options: Mapping[str, Any] | None):
    """Initial and target position: uniform in the window, or fixed by ``options`` x0 / x_target.

    Both are always drawn, so fixing one does not shift the random stream.

    Args:
        rng: the environment's generator.
        settings: the ``env`` section (its window).
        options: ``reset``'s options: at most ``x0`` and ``x_target``, each in the window (λ0).

    Returns:
        (x0, x_target), both in λ0.

    Raises:
        ParameterError: an unknown option, or a position outside the window.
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
    """The reward and end flags of a step (the env's docstring states the reward), for arrays of environments.

    Args:
        settings: the ``env`` section.
        x_new: the true position(s) at the end of the step, λ0.
        x_target: the target(s), λ0.
        status: the solver's :class:`~bubblerep.solvers.status.Status` (per environment).

    Returns:
        (reward, terminated, success, failed, left_window): the reward as float64, the rest boolean arrays.
    """
    failed = np.asarray(status) != Status.OK
    success = ~failed & (np.abs(np.asarray(x_new) - x_target) < settings.success_tolerance_over_lambda)
    left = ~failed & ~settings.in_window(x_new) if settings.window_exit == "terminate" else np.zeros_like(failed)
    shaped = settings.reward(x_new, x_target) + np.where(success, settings.success_reward, 0.0)
    reward = np.where(failed | left, settings.failure_penalty, shaped)
    return reward, success | failed | left, success, failed, left


def reset_info(*, x, x_target, radius_um) -> dict[str, Any]:
    """The ``info`` of a reset, single or batched alike.

    Args:
        x: the true start position(s), λ0.
        x_target: the target(s), λ0.
        radius_um: the episode's equilibrium radius R0, µm.

    Returns:
        ``{"x", "x_target", "radius_um"}``.
    """
    return {"x": x, "x_target": x_target, "radius_um": radius_um}


def step_info(*, x, x_target, pa_bar, pa_applied_bar, radius_um, x_mean_cycles, r_min, r_max, solver_steps, status,
              success, failed, left_window) -> dict[str, Any]:
    """The ``info`` of a step, single or batched alike (the env's docstring says what each key holds).

    Args:
        x, x_target: true position and target, λ0.
        pa_bar, pa_applied_bar: the clipped action and the amplitudes applied (with the amplitude error), bar.
        radius_um: the episode's R0, µm.
        x_mean_cycles: the per-cycle mean positions of the step, λ0.
        r_min, r_max: the smallest and largest R/R0 over the step.
        solver_steps: accepted plus rejected integrator steps.
        status: the solver's status name(s).
        success, failed, left_window: the step's outcome flags.

    Returns:
        the ``info`` mapping, one key per argument.
    """
    return {"x": x, "x_target": x_target, "pa_bar": pa_bar, "pa_applied_bar": pa_applied_bar, "radius_um": radius_um,
            "x_mean_cycles": x_mean_cycles, "r_min": r_min, "r_max": r_max, "solver_steps": solver_steps,
            "status": status, "success": success, "failed": failed, "left_window": left_window}


class BubblePositionEnv(gym.Env):
    """Move one acoustic cavitation bubble to a target position with two standing waves.

    A gas bubble of equilibrium radius R0 (``bubble.equilibrium_radius_um``, 60 µm) in water sits in
    a dual-frequency standing wave, f0 = 25 kHz and f1 = 2 f0, both with a pressure node at x = 0. Every
    step the agent sets the two pressure amplitudes, held for ``env.step_cycles`` (50) acoustic cycles
    of f0, and the coupled radial (Keller-Miksis) and translational (primary Bjerknes force, Levich
    drag) dynamics are integrated from the carried state, so the steps of an episode are one continuous
    trajectory (docs/model.md). The paper's Section 3 and Table 2 are the defaults.

    **Action space**: ``Box(pa_min_bar, pa_max_bar, (2,), float32)``, default [0, 1] bar; values
    outside are clipped.

    | index | action | unit |
    |---|---|---|
    | 0 | PA0, the amplitude of the f0 component | bar |
    | 1 | PA1, the amplitude of the f1 component | bar |

    **Observation space**: ``Box(s x_min, s x_max, (3,), float32)`` with s = ``env.observation_scale``
    (4 = 1 / x_max: [0.2, 1]); every position in λ0 and clipped to the window [x_min, x_max] =
    [``env.x_min_over_lambda``, ``env.x_max_over_lambda``] = [0.05, 0.25].

    | index | observation |
    |---|---|
    | 0 | s x_T, the target |
    | 1 | s x_t, the position now (at the end of the step) |
    | 2 | s x_{t-1}, the position one step before (at reset: x_0) |
    | 3 | only with ``env.observe_radius``: R0 / ``env.radius_observation_um`` (60 µm), in [0, 10] |

    With ``randomization.position_noise_over_lambda`` / ``position_offset_over_lambda`` the observed
    positions carry Gaussian noise and a per-episode offset; the reward uses the true ones. The
    observed radius is the episode's drawn R0 (``randomization.radius_relative_spread``), times a
    sizing error 1 + e per episode with ``randomization.radius_measurement_error`` (e Gaussian).

    **Reward**, with d = |x_T - x_t| and d_max = max(x_max - x_T, x_T - x_min):

    * a step that simulated: r = 1 - (d / d_max)^k (k = ``env.reward_exponent``, 0.2), plus
      ``env.success_reward`` on the step that reaches the target (package default 0: the paper's shaped
      reward alone; the paper config: +100, the authors' code's terminal reward);
    * a step whose simulation failed (a non-finite state, a step-size underflow, the step budget
      spent): r = ``env.failure_penalty`` (package default -1; the paper config: -100);
    * with ``env.window_exit: terminate``, a step that leaves the window: r = ``env.failure_penalty``.

    **Starting state**: the bubble at rest (R = R0, dR/dt = 0, dx/dt = 0) at x_0, acoustic phase 0;
    x_0 and x_T uniform in the window from the env's ``np_random`` (both always drawn, so fixing one
    keeps the stream), or fixed by ``reset(options={"x0": ..., "x_target": ...})``. Under
    randomisation R0 is drawn per episode (``randomization.radius_relative_spread``).

    **Episode end**: *terminated* when |x_T - x_t| < ``env.success_tolerance_over_lambda`` (0.01 λ0),
    when the simulation failed, or (``window_exit: terminate``) when the bubble left the window;
    *truncated* after ``env.max_episode_steps`` (12) steps by the TimeLimit of ``gymnasium.make`` /
    :func:`bubblerep.envs.make_env`.

    **info**: ``x`` (true position, λ0), ``x_target``, ``radius_um`` (the episode's R0); after a step
    also ``pa_bar`` (the clipped action), ``pa_applied_bar`` (with the amplitude error),
    ``x_mean_cycles`` (the per-cycle mean positions of the step), ``r_min``, ``r_max`` (R/R0 over the
    step), ``solver_steps``, ``status`` (the solver's), ``success``, ``failed``, ``left_window``.

    **Arguments**: ``gymnasium.make("bubblerep/BubblePosition-v0", config=...)`` with a config mapping
    or the path of a YAML file; the sections read are ``liquid``, ``bubble``, ``drive``, ``model``
    (the physics), ``solver`` (``method``: rkck45 or dop853, tolerances), ``env`` (every key above) and
    ``randomization``; missing keys take the package defaults (docs/reference/configuration.md).
    ``Policy.make_env()`` builds the env a shipped policy was trained on. The class itself takes the
    validated objects: ``BubblePositionEnv(system, solver, settings, randomization)``. The batched
    twin is :class:`~bubblerep.envs.vector_env.BubblePositionVectorEnv` (``gymnasium.make_vec``).

    **Version history**

    * v0: the paper's problem (Table 2), the shaped reward with the optional terminal reward,
      domain randomisation off by default; ``env.observe_radius`` (default off, so the default env
      is unchanged) appends the bubble's size for a policy that serves every R0.
    """

    metadata = {"render_modes": []}

    def __init__(self, system: System | None = None, solver: Solver | None = None,
                 settings: EnvSettings | None = None, randomization: Randomization | None = None):
        """One environment of one physics, solver and env settings.

        Args:
            system: the physics (default: the paper's, :class:`~bubblerep.params.System`).
            solver: the integrator and its tolerances (default: :class:`~bubblerep.params.Solver`).
            settings: the ``env`` section (default: the package defaults).
            randomization: domain randomisation (default: off).
        """
        self.system, self.solver, self.settings = system or System(), solver or Solver(), settings or EnvSettings()
        self.randomization = randomization or Randomization()
        self.observation_space, self.action_space = spaces(self.settings)
        self._y = self._tau = self._h = self._x_target = None
        self._radius_um, self._offset, self._x_seen = self.system.bubble.equilibrium_radius_um, 0.0, None
        self._radius_seen_um = self._radius_um

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        """Start an episode: the bubble at rest at x0, a target, and the episode's draws of the randomisation.

        Args:
            seed: seeds the environment's generator (Gymnasium's contract).
            options: ``x0`` and/or ``x_target`` (λ0) to fix instead of drawing.

        Returns:
            (observation, info): the observation (float32, see the class docstring) and :func:`reset_info`.
        """
        super().reset(seed=seed)
        x0, self._x_target = draw_start(self.np_random, self.settings, options)
        self._radius_um, self._offset, self._radius_seen_um = self.randomization.draw_episode(
            self.np_random, self.system.bubble.equilibrium_radius_um)
        self._y = np.array([1.0, 0.0, x0, 0.0])  # at rest, R = R0
        self._tau = 0.0
        self._h = self.solver.h_init_cycles
        self._x_seen = self.randomization.observed(self.np_random, x0, self._offset)
        return self.settings.observe(self._x_target, self._x_seen, self._x_seen, self._radius_seen_um), reset_info(
            x=x0, x_target=self._x_target, radius_um=self._radius_um)

    def step(self, action):
        """Hold the two amplitudes for ``env.step_cycles`` acoustic cycles, from the carried state.

        Args:
            action: (PA0, PA1) in bar; clipped to the action space.

        Returns:
            (observation, reward, terminated, truncated, info): truncated is always False here (the TimeLimit
            wrapper truncates); info as :func:`step_info`.

        Raises:
            RuntimeError: ``step`` before ``reset``.
        """
        if self._y is None:
            raise RuntimeError("call reset() before step()")
        s, dr = self.settings, self.randomization
        pa = checked_amplitudes(action, s)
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
        obs = s.observe(self._x_target, self._x_seen, seen_before, self._radius_seen_um)
        info = step_info(
            x=x_new, x_target=self._x_target, pa_bar=pa, pa_applied_bar=applied, radius_um=self._radius_um,
            x_mean_cycles=traj.x_mean, r_min=float(np.nanmin(traj.r_min)) if traj.ok else np.nan,
            r_max=float(np.nanmax(traj.r_max)) if traj.ok else np.nan,
            solver_steps=traj.accepted_steps + traj.rejected_steps, status=traj.status.name,
            success=bool(success), failed=bool(failed), left_window=bool(left))
        return obs, float(reward), bool(terminated), False, info
