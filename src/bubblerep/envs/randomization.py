"""Domain randomisation: what of a real experiment the environment draws at random (config ``randomization``).

Everything is drawn from the environment's own generator (``np_random``, one per environment of
a vector env), in a fixed order: at reset, after the start and the target, the radius, the
camera's offset and the sizing error of the observed radius; at each step, the two amplitude
errors before the simulation and the position's measurement noise after it. A level of 0 draws
nothing, so with every level at 0 (the default) the random streams, and every episode, are bit for
bit those of an environment without randomisation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..params import Section, bounded, choice


@dataclass(frozen=True)
class Randomization(Section):
    """The ``randomization`` config section (default: off). Levels are half-widths (uniform) or stds (Gaussian)."""

    SECTION: ClassVar[str] = "randomization"
    radius_relative_spread: float = bounded(
        0.0, 0.0, 0.5, hi_open=True,
        doc="the bubble's equilibrium radius per episode: R0 (1 + u), u uniform in [-spread, spread] (the "
            "bubble section's R0 is the centre)")
    amplitude_error: float = bounded(
        0.0, 0.0, 1.0, doc="per step and component, the applied amplitude is the asked one times (1 + e)")
    amplitude_error_distribution: str = choice(
        "uniform", ("uniform", "gaussian"),
        doc="e uniform in [-amplitude_error, amplitude_error], or Gaussian with std amplitude_error")
    position_noise_over_lambda: float = bounded(
        0.0, 0.0, 0.1, unit="lambda0", doc="std of Gaussian noise on each observed position (the camera's "
                                           "per-frame error)")
    position_offset_over_lambda: float = bounded(
        0.0, 0.0, 0.1, unit="lambda0", doc="per episode, a constant offset of the observed positions, uniform in "
                                           "[-offset, offset] (the camera's calibration against the standing "
                                           "wave's node)")

    radius_measurement_error: float = bounded(
        0.0, 0.0, 0.5, hi_open=True,
        doc="per episode, the observed R0 (env.observe_radius) is the true one times (1 + e), e Gaussian with "
            "this std (an optical sizing's relative error)")

    @property
    def enabled(self) -> bool:
        return any(getattr(self, name) > 0 for name in ("radius_relative_spread", "amplitude_error",
                                                        "position_noise_over_lambda", "position_offset_over_lambda",
                                                        "radius_measurement_error"))

    def draw_episode(self, rng: np.random.Generator, radius_um: float) -> tuple[float, float, float]:
        """The per-episode draws: the bubble's size, the camera offset and the measured size.

        Args:
            rng: the environment's generator (drawn from only for the levels that are on, in this order).
            radius_um: the nominal equilibrium radius, µm.

        Returns:
            (the episode's R0 in µm, its camera offset in λ0, its measured R0 in µm).
        """
        spread, offset = self.radius_relative_spread, self.position_offset_over_lambda
        sizing = self.radius_measurement_error
        radius = radius_um * (1.0 + rng.uniform(-spread, spread)) if spread > 0 else radius_um
        shift = rng.uniform(-offset, offset) if offset > 0 else 0.0
        return radius, shift, radius * (1.0 + rng.normal(0.0, sizing)) if sizing > 0 else radius

    def amplitude_factors(self, rng: np.random.Generator) -> np.ndarray:
        """The factors 1 + e of one step's applied amplitudes.

        Args:
            rng: the environment's generator (not drawn from when ``amplitude_error`` is 0).

        Returns:
            (2,) factors for (PA0, PA1); ones when off.
        """
        e = self.amplitude_error
        if e == 0:
            return np.ones(2)
        draw = rng.uniform(-e, e, 2) if self.amplitude_error_distribution == "uniform" else rng.normal(0.0, e, 2)
        return 1.0 + draw

    def observed(self, rng: np.random.Generator, x_over_lambda: float, offset: float) -> float:
        """What the camera reports for a true position.

        Args:
            rng: the environment's generator (not drawn from without position noise).
            x_over_lambda: the true position, λ0.
            offset: the episode's camera offset, λ0.

        Returns:
            the observed position, λ0 (not clipped: :meth:`EnvSettings.observe` clips).
        """
        sigma = self.position_noise_over_lambda
        return x_over_lambda + offset + (rng.normal(0.0, sigma) if sigma > 0 else 0.0)
