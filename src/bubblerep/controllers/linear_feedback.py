"""Linear-theory feedback: each step, the amplitudes linear theory says reach the target fastest."""

from __future__ import annotations

import numpy as np

from ..params import System
from ..physics.linear import drift_velocity_m_s


class LinearFeedback:
    """Linear drift is ``u(x) = PA0^2 g0(x) + PA1^2 g1(x)``; within ``pa_max_bar`` the fastest
    approach sets a component to its limit where its ``g`` points toward the target and to zero
    where it points away. If that would carry the bubble past the target within one step
    (``step_cycles``), both squares are scaled down so that it lands on it. Within
    ``tolerance_over_lambda`` of the target it holds: zero amplitudes, no force.
    """

    name = "linear_feedback"

    def __init__(self, system: System, pa_max_bar: tuple[float, float], step_cycles: int,
                 tolerance_over_lambda: float):
        self.system = system
        self.pa_max_bar = np.asarray(pa_max_bar, float)
        self.step_cycles, self.tolerance = int(step_cycles), float(tolerance_over_lambda)

    def __call__(self, obs, state):
        x, target = state["y"][:, 2], state["x_target"]
        distance = target - x
        g = drift_velocity_m_s(self.system, x, 1.0, 1.0) / self.system.liquid.sound_speed_m_s  # lambda0/cycle/bar^2
        squares = np.where(g * np.sign(distance) > 0.0, self.pa_max_bar[:, None] ** 2, 0.0)  # (2, n)
        travel = np.abs((squares * g).sum(axis=0)) * self.step_cycles  # lambda0 in one step
        scale = np.where(travel > np.abs(distance), np.abs(distance) / np.maximum(travel, 1e-300), 1.0)
        pa = np.sqrt(squares * scale).T
        pa[np.abs(distance) < self.tolerance] = 0.0
        return pa
