"""Direct search (beyond the paper): simulate candidate amplitude pairs one step ahead, take the closest."""

from __future__ import annotations

import time

import numpy as np

from ..params import Solver, System
from ..solvers.batch import solve_batch


class DirectSearch:
    """Each step, every pair of a ``candidates`` x ``candidates`` grid over [pa_min, pa_max]^2 is
    integrated for one environment step from each environment's true state (one batch of
    n x candidates^2 trajectories); the pair whose end position is closest to the target wins
    (failed candidates never). ``seconds_per_decision`` accumulates the cost per environment.
    """

    name = "direct_search"

    def __init__(self, system: System, solver: Solver, candidates: int, pa_range_bar: tuple[float, float],
                 step_cycles: int, threads: int | None = None):
        axis = np.linspace(*pa_range_bar, int(candidates))
        pa0, pa1 = np.meshgrid(axis, axis, indexing="ij")
        self.grid = np.stack([pa0.ravel(), pa1.ravel()], axis=1)  # (m, 2)
        self.system, self.solver, self.step_cycles, self.threads = system, solver, int(step_cycles), threads
        self.decisions, self.seconds = 0, 0.0

    @property
    def seconds_per_decision(self) -> float:
        return self.seconds / self.decisions if self.decisions else float("nan")

    def __call__(self, obs, state):
        start = time.perf_counter()
        n, m = state["y"].shape[0], self.grid.shape[0]
        result = solve_batch(self.system, self.solver, np.tile(self.grid[:, 0], n), np.tile(self.grid[:, 1], n),
                             np.repeat(state["y"], m, axis=0), self.step_cycles, 0,
                             tau0=np.repeat(state["tau"], m), h0_cycles=np.repeat(state["h"], m),
                             threads=self.threads)
        miss = np.abs(result.state[:, 2] - np.repeat(state["x_target"], m)).reshape(n, m)
        miss[(result.status != 0).reshape(n, m)] = np.inf
        choice = self.grid[np.argmin(miss, axis=1)]
        self.decisions += n
        self.seconds += time.perf_counter() - start
        return choice
