"""The two-bubble task's fixed sample of configurations, and a controller played on it episode by episode."""

from __future__ import annotations

import time

import numpy as np
import xarray as xr
from gymnasium.vector import AutoresetMode

from ...envs.two_bubble_env import TwoBubblePositionVectorEnv
from ...io import cf_attrs
from ...progress import progress_bar
from ...solvers.pair import solve_pair_batch
from ...solvers.status import Status

COUPLING_MATTERS = 0.1  # the coupling's share of a step's displacement above which it is said to matter


def fixed_sample(objects, size: int, seed: int) -> xr.Dataset:
    """``size`` (start, target) configurations, as the environment draws them: row i of a batch seeded ``seed``.

    Args:
        objects: (system, solver, env settings, task) (:func:`bubblerep.envs.two_bubble_config_objects`).
        size: how many configurations.
        seed: the batch's seed.

    Returns:
        ``x0`` and ``x_target`` on (config, bubble), lambda0.
    """
    _, info = TwoBubblePositionVectorEnv(size, *objects).reset(seed=seed)
    dims = ("config", "bubble")
    return xr.Dataset({"x0": (dims, info["x"], cf_attrs("1", "start position x/lambda0")),
                       "x_target": (dims, info["x_target"], cf_attrs("1", "target position x/lambda0"))},
                      coords={"bubble": ("bubble", ["a", "b"]), "config": np.arange(size)})


def play(objects, controller, sample: xr.Dataset, max_steps: int, progress: bool = False) -> xr.Dataset:
    """Each configuration of ``sample`` as one episode of at most ``max_steps`` steps, the controller deciding for
    the episodes still running (all in one batched environment).

    Args:
        objects: (system, solver, env settings, task).
        controller: ``controller(obs, state) -> (n, 2)`` amplitudes in bar (:mod:`bubblerep.controllers`).
        sample: :func:`fixed_sample`'s configurations.
        max_steps: the episode's limit.
        progress: show a bar over the steps.

    Returns:
        per configuration ``success``, ``touching``, ``failed``, ``steps`` (the steps taken), ``steps_to_target``
        (NaN where not reached), and per step the positions ``x`` (after the step; step 0 the start), the
        controller's ``action`` and ``coupling_share``: per bubble |dx - dx_uncoupled| / |dx_uncoupled|, the step's
        displacement with the coupling against the same step without it (the secondary force's effect over the
        primary's); as attributes the controller's ``decision_seconds`` per decision and the share of steps in
        which the coupling matters (above :data:`COUPLING_MATTERS` for either bubble).
    """
    n = sample.sizes["config"]
    env = TwoBubblePositionVectorEnv(n, *objects, max_episode_steps=max_steps, autoreset_mode=AutoresetMode.DISABLED)
    obs, info = env.reset(options={"x0": sample.x0.values, "x_target": sample.x_target.values})
    width = env.single_action_space.shape[0]  # PA0, PA1 (and with phase_control the phase)
    x = np.full((n, max_steps + 1, 2), np.nan)
    pa = np.full((n, max_steps, width), np.nan)
    x[:, 0] = info["x"]
    share = np.full((n, max_steps, 2), np.nan)
    system, solver, settings, task = objects
    running = np.ones(n, bool)
    steps = np.zeros(n, np.int64)
    success, touching, failed = (np.zeros(n, bool) for _ in range(3))
    seconds, decisions = 0.0, 0
    with progress_bar(total=max_steps, unit="step", desc="two bubbles", disable=not progress) as bar:
        for k in range(max_steps):
            rows = np.flatnonzero(running)
            if rows.size == 0:
                break
            state = {key: value[rows] for key, value in env.simulation_state().items()}
            start = time.perf_counter()
            actions = np.zeros((n, width))
            actions[rows] = controller(obs[rows], state)
            seconds += time.perf_counter() - start
            decisions += rows.size
            obs, _, terminated, truncated, info = env.step(actions)
            pa[rows, k], x[rows, k + 1] = actions[rows], info["x"][rows]
            alone = solve_pair_batch(system, solver, info["pa_bar"][rows, 0], info["pa_bar"][rows, 1], state["y"],
                                     settings.step_cycles, 0, tau0=state["tau"], h0_cycles=state["h"],
                                     radii_um=task.radii_um, coupled=False, phase1_rad=info["phase1_rad"][rows])
            ok = (alone.status == Status.OK) & (info["status"][rows] == Status.OK)
            moved_alone = alone.state[:, 2::4] - x[rows, k]
            with np.errstate(divide="ignore", invalid="ignore"):
                share[rows[ok], k] = np.abs(x[rows, k + 1] - x[rows, k] - moved_alone)[ok] / np.abs(moved_alone)[ok]
            steps[rows] += 1
            success |= info["success"]
            touching |= info["touching"]
            failed |= info["failed"]
            running &= ~(terminated | truncated)
            bar.update(1)
            bar.set_postfix(running=int(running.sum()), reached=int(success.sum()))
    dims = ("config",)
    return xr.Dataset(
        {"x0": sample.x0, "x_target": sample.x_target,
         "success": (dims, success, {"long_name": "both bubbles reached their targets"}),
         "touching": (dims, touching, {"long_name": "the bubbles touched (coalescence: a failure)"}),
         "failed": (dims, failed, {"long_name": "the episode ended in a failed step (touching included)"}),
         "steps": (dims, steps, cf_attrs("1", "environment steps taken")),
         "steps_to_target": (dims, np.where(success, steps, np.nan).astype(float),
                             cf_attrs("1", "environment steps to both targets (NaN: not reached)")),
         "x": (("config", "step", "bubble"), x, cf_attrs("1", "position x/lambda0 after each step (0: the start)")),
         "action": (("config", "action_step", "component"), pa,
                    {"long_name": "the action: PA0, PA1 (bar) and with phase_control the 50 kHz phase (cycles)"}),
         "coupling_share": (("config", "action_step", "bubble"), share,
                            cf_attrs("1", "|displacement - uncoupled displacement| / |uncoupled displacement|"))},
        coords={"step": np.arange(max_steps + 1), "action_step": np.arange(max_steps),
                "component": ["pa0_bar", "pa1_bar", "phase1_cycles"][:width]},
        attrs={"decision_seconds": seconds / max(decisions, 1), "decisions": decisions,
               "coupling_matters_share": _matters_share(share),
               "success_rate": float(success.mean()), "max_steps": max_steps})


def _matters_share(share: np.ndarray) -> float:
    """The share of the measured steps in which the coupling's share of either bubble's displacement is above
    :data:`COUPLING_MATTERS` (0 without a measured step)."""
    measured = np.isfinite(share).any(axis=2)
    if not measured.any():
        return 0.0
    return float(np.mean((np.nan_to_num(share, nan=0.0) > COUPLING_MATTERS).any(axis=2)[measured]))
