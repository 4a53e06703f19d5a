"""The direct search for two bubbles: every candidate amplitude pair simulated one step ahead (or two), the best
step by the environment's own reward."""

from __future__ import annotations

import time

import numpy as np

from ..envs.settings import EnvSettings
from ..envs.two_bubble_env import pair_outcome
from ..envs.two_bubble_settings import TwoBubbleTask
from ..params import Solver, System
from ..solvers.pair import solve_pair_batch


class TwoBubbleDirectSearch:
    """Each decision integrates the pair for one environment step under every pair of a ``candidates`` x
    ``candidates`` grid over [pa_min, pa_max]^2, from each environment's true state (one batch of n x m pairs,
    m = candidates^2), and takes the candidate of the highest step reward (:func:`pair_outcome`: the two
    bubbles' shaped reward as ``two_bubbles.pair_reward`` pairs it, the success bonus, the failure penalty for
    a failed or touching pair, and with ``two_bubbles.window_exit: terminate`` for a pair that leaves the
    window); with ``lookahead=2`` every candidate is followed by each of the m again and a first step is
    scored by the best two-step sum (m^2 simulations of a step per decision). With the task's
    ``phase_control`` the 50 kHz wave's phase is a third control: the grid holds every amplitude pair at each
    of ``phases`` phases (k / phases cycles), so m = candidates^2 x phases. ``seconds`` and ``simulations`` add
    up the cost.
    """

    name = "direct_search"

    def __init__(self, system: System, solver: Solver, settings: EnvSettings, task: TwoBubbleTask,
                 candidates: int = 11, lookahead: int = 1, phases: int = 4, threads: int | None = None):
        """A search over a ``candidates`` x ``candidates`` amplitude grid.

        Args:
            system, solver: the physics and the integrator (as the environment's).
            settings, task: the ``env`` and ``two_bubbles`` sections (the step, the reward, the radii).
            candidates: grid points per amplitude (the paper's search: 11).
            lookahead: 1 (one step ahead) or 2.
            phases: with ``task.phase_control``, the phases of the 50 kHz wave tried (``two_bubbles_study.
                search_phases``); without it the phase stays 0.
            threads: numba threads of the batched integration.
        """
        if lookahead not in (1, 2):
            raise ValueError(f"lookahead = {lookahead}: the search looks one or two steps ahead")
        axis = np.linspace(settings.pa_min_bar, settings.pa_max_bar, int(candidates))
        tried = np.arange(phases) / phases if task.phase_control else [0.0]
        pa0, pa1, phase = np.meshgrid(axis, axis, tried, indexing="ij")
        # (m, 3): PA0, PA1 (bar) and the phase (cycles of f1); the env takes the phase only with phase_control
        self.grid = np.stack([pa0.ravel(), pa1.ravel(), phase.ravel()], axis=1)
        self.actions = self.grid if task.phase_control else self.grid[:, :2]
        self.system, self.solver, self.settings, self.task = system, solver, settings, task
        self.lookahead, self.threads = lookahead, threads
        self.candidates, self.phases = int(candidates), len(tried)
        self.decisions, self.simulations, self.seconds = 0, 0, 0.0

    def _step_all(self, y, tau, h, x_target):
        """Every candidate from every state: the states after the step and the step's reward, (n, m) each."""
        n, m = y.shape[0], self.grid.shape[0]
        batch = solve_pair_batch(self.system, self.solver, np.tile(self.grid[:, 0], n), np.tile(self.grid[:, 1], n),
                                 np.repeat(y, m, axis=0), self.settings.step_cycles, 0, tau0=np.repeat(tau, m),
                                 h0_cycles=np.repeat(h, m), radii_um=self.task.radii_um,
                                 coupled=self.task.coupled, phase1_rad=2.0 * np.pi * np.tile(self.grid[:, 2], n),
                                 threads=self.threads)
        self.simulations += n * m
        reward, terminated = pair_outcome(self.settings, self.task, batch.state[:, 2::4],
                                          np.repeat(x_target, m, axis=0), batch.status)[:2]
        return batch, reward.reshape(n, m), terminated.reshape(n, m)

    def __call__(self, obs, state):
        """The amplitudes for each environment.

        Args:
            obs: the observations (not read: the search reads the true state).
            state: the environments' simulation state (``y`` (n, 8), ``tau``, ``h``, ``x_target`` (n, 2)).

        Returns:
            (n, 2) amplitudes, bar (with ``phase_control`` (n, 3), the phase in cycles of f1).
        """
        start = time.perf_counter()
        n, m = state["y"].shape[0], self.grid.shape[0]
        batch, score, terminated = self._step_all(state["y"], state["tau"], state["h"], state["x_target"])
        if self.lookahead == 2:
            going = ~terminated.ravel()  # an ended episode has no second step
            if going.any():
                _, second, _ = self._step_all(batch.state[going], batch.tau[going], batch.h_next_cycles[going],
                                              np.repeat(state["x_target"], m, axis=0)[going])
                flat = score.reshape(-1)
                flat[going] += second.max(axis=1)
                score = flat.reshape(n, m)
        self.decisions += n
        self.seconds += time.perf_counter() - start
        return self.actions[np.argmax(score, axis=1)]
