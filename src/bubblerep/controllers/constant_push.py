"""The paper's naive approach: push with the primary Bjerknes force of one component at a constant amplitude."""

from __future__ import annotations

import numpy as np

from ..params import System
from ..physics.linear import drift_velocity_m_s


class ConstantPush:
    """Each step, the one component whose linear drift at the bubble points toward the target, at ``amplitude_bar``
    (a scalar, or one amplitude per environment: a scan in one batch).

    When both point toward the target, the one with the faster linear drift; when neither
    does (the bubble sits between an antinode and the target), nothing can push it: zero.
    """

    name = "constant_push"

    def __init__(self, system: System, amplitude_bar):
        self.amplitude_bar = np.asarray(amplitude_bar, float)
        if not (self.amplitude_bar >= 0.0).all():
            raise ValueError(f"amplitude_bar = {amplitude_bar} must be >= 0")
        self.system = system

    def __call__(self, obs, state):
        x, target = state["y"][:, 2], state["x_target"]
        direction = np.sign(target - x)
        toward = drift_velocity_m_s(self.system, x, 1.0, 1.0) * direction  # (2, n): > 0 pushes toward
        best = np.argmax(toward, axis=0)
        useful = toward[best, np.arange(x.size)] > 0.0
        out = np.zeros((x.size, 2))
        amplitude = self.amplitude_bar
        if amplitude.ndim and "rows" in state:  # one amplitude per environment: those of the rows asked
            amplitude = amplitude[state["rows"]]
        out[np.arange(x.size), best] = np.where(useful, np.broadcast_to(amplitude, x.shape), 0.0)
        return out
