"""What the batched environments share of their bookkeeping: a generator per row, the rows' clocks, and what a
checkpoint holds (the simulation arrays and the generators' states)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from ..params import ParameterError


class BatchState:
    """Per-row generators (``_rngs``), clocks (``_tau``, ``_h``, ``_elapsed``, ``_autoreset``) and the saved state
    over the arrays named in ``STATE_KEYS`` (attributes ``_<key>``): a resumed run continues exactly."""

    STATE_KEYS: ClassVar[tuple[str, ...]] = ()

    def _seed_rows(self, seed: int | list[int] | None) -> None:
        """Seed row i with ``seed + i`` (as Gymnasium's SyncVectorEnv), or with the i-th of a list; None keeps."""
        if seed is None:
            return
        seeds = [seed + i for i in range(self.num_envs)] if np.isscalar(seed) else list(seed)
        if len(seeds) != self.num_envs:
            raise ParameterError(f"{len(seeds)} seeds for {self.num_envs} environments")
        self._rngs = [gym.utils.seeding.np_random(int(s))[0] for s in seeds]

    def _restart_clocks(self, rows) -> None:
        """The rows start over: time 0, the first step proposal, no steps taken, not ended."""
        self._tau[rows] = 0.0
        self._h[rows] = self.solver.h_init_cycles
        self._elapsed[rows] = 0
        self._autoreset[rows] = False

    def get_state(self) -> dict[str, Any]:
        """The whole simulation state.

        Returns:
            a copy of every ``STATE_KEYS`` array and the generators' states (``rngs``).
        """
        return {**{key: getattr(self, f"_{key}").copy() for key in self.STATE_KEYS},
                "rngs": [rng.bit_generator.state for rng in self._rngs]}

    def set_state(self, state: Mapping[str, Any]) -> None:
        """Restore a state written by :meth:`get_state` (the same number of environments).

        Args:
            state: the mapping :meth:`get_state` returned.
        """
        for key in self.STATE_KEYS:
            getattr(self, f"_{key}")[...] = state[key]
        for rng, rng_state in zip(self._rngs, state["rngs"]):
            rng.bit_generator.state = rng_state
