"""The paper's naive approach: push with the primary Bjerknes force of one component at a constant amplitude.

Two readings of "pushing the bubble with the primary Bjerknes force" (config ``constant_push.rule``):

- ``single_component`` (the paper's, by its abstract's "the solution expected from the linear theory"):
  one fixed component (``constant_push.component``; f0 = 25 kHz, whose antinode 0.25 lambda0 is the
  case study's target) at the amplitude, the other at zero; nothing when its linear drift at the
  bubble points away from the target.
- ``faster_component``: each step, whichever component's linear drift at the bubble points toward
  the target, the faster one when both do, nothing when neither does.
"""

from __future__ import annotations

import numpy as np

from ..params import System
from ..physics.linear import drift_velocity_m_s

RULES = ("faster_component", "single_component")
COMPONENTS = ("f0", "f1")


class ConstantPush:
    """The push of ``rule`` at ``amplitude_bar`` (a scalar, or one amplitude per environment: a scan in one batch)."""

    name = "constant_push"

    def __init__(self, system: System, amplitude_bar, rule: str = "faster_component", component: str = "f0"):
        self.amplitude_bar = np.asarray(amplitude_bar, float)
        if not (self.amplitude_bar >= 0.0).all():
            raise ValueError(f"amplitude_bar = {amplitude_bar} must be >= 0")
        if rule not in RULES:
            raise ValueError(f"rule = {rule!r} must be one of {', '.join(RULES)}")
        if component not in COMPONENTS:
            raise ValueError(f"component = {component!r} must be one of {', '.join(COMPONENTS)}")
        self.system, self.rule, self.component = system, rule, component

    def amplitudes(self, x_over_lambda, x_target, amplitude_bar=None) -> np.ndarray:
        """(n, 2) amplitudes [PA0, PA1] (bar) the rule applies at positions ``x_over_lambda`` for ``x_target``."""
        x = np.atleast_1d(np.asarray(x_over_lambda, float))
        direction = np.sign(np.asarray(x_target, float) - x)
        # (2, n): > 0 where a component's drift points toward the target (at 1 bar: the ratio is the same at any)
        toward = drift_velocity_m_s(self.system, x, 1.0, 1.0) * direction
        pick = (np.argmax(toward, axis=0) if self.rule == "faster_component"
                else np.full(x.size, COMPONENTS.index(self.component)))
        useful = toward[pick, np.arange(x.size)] > 0.0
        amplitude = self.amplitude_bar if amplitude_bar is None else np.asarray(amplitude_bar, float)
        out = np.zeros((x.size, 2))
        out[np.arange(x.size), pick] = np.where(useful, np.broadcast_to(amplitude, x.shape), 0.0)
        return out

    def __call__(self, obs, state):
        amplitude = self.amplitude_bar
        if amplitude.ndim and "rows" in state:  # one amplitude per environment: those of the rows asked
            amplitude = amplitude[state["rows"]]
        return self.amplitudes(state["y"][:, 2], state["x_target"], amplitude)
