"""The ``two_bubbles`` config section: the two-bubble task's sizes, coupling and separations, as data.

The window, the step, the reward's shape and the episode's length are the ``env`` section's, shared with one
bubble; the success tolerance, how the two bubbles' rewards make the pair's and what a pair does on leaving the
window are the task's own.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..params import ParameterError, Section, bounded, choice


@dataclass(frozen=True)
class TwoBubbleTask(Section):
    """Two coupled bubbles' position control: their sizes, their coupling, how far apart they start and end."""

    SECTION: ClassVar[str] = "two_bubbles"
    radii_um: tuple[float, ...] = bounded(
        (60.0, 80.0), 0.0, lo_open=True, unit="um",
        doc="R0 of bubble a and of bubble b: either side of the 50 kHz resonance (about 66 um), so the 50 kHz "
            "wave pushes them apart (a to its antinode, b to its node) and they do not share their attractors")
    coupled: bool = field(default=True, metadata={
        "doc": "the bubbles feel each other (radiated pressure, secondary Bjerknes force); false: side by side, "
               "each as one bubble alone"})
    separation_min_over_lambda: float = bounded(
        0.01, 0.0, 0.5, lo_open=True, unit="lambda0",
        doc="the two start positions, and the two targets, at least this far apart (0.01 lambda0 = 0.6 mm, "
            "about 4 times the two radii)")
    separation_max_over_lambda: float = bounded(
        0.05, 0.0, 0.5, lo_open=True, unit="lambda0",
        doc="...and at most this far: inside the coupling's range (incompressible and instantaneous, D well below "
            "lambda1 / 2 pi = 0.08 lambda0)")

    targets: str = choice(
        "uniform", ("uniform", "reachable"),
        doc="uniform: drawn as the starts, in the start's order (on one axis the bubbles cannot pass each other); "
            "reachable: where target_steps steps of random amplitudes (uniform in the action space) take the pair "
            "from its start, redrawn while the pair touches, leaves the window, "
            "ends outside the separations or moves less than target_distance_min_over_lambda, so that some action "
            "sequence reaches them (slow: most random walks of close bubbles end in a collision)")
    target_steps: int = bounded(3, 1, unit="environment steps", doc="the random steps that place reachable targets")
    target_distance_min_over_lambda: float = bounded(
        0.02, 0.0, 0.5, unit="lambda0", doc="a reachable target pair is redrawn until one bubble's target lies at "
                                            "least this far from its start (no episode is won by standing still)")

    window_exit: str = choice(
        "clip", ("clip", "terminate"),
        doc="either bubble outside [env.x_min, env.x_max]: clip the observation and go on (as one bubble's "
            "default), or terminate with env.failure_penalty, so that a step that leaves scores as a failure "
            "(the pair's own: env.window_exit is one bubble's)")
    success_tolerance_over_lambda: float = bounded(
        0.01, 0.0, 0.5, lo_open=True, unit="lambda0",
        doc="both bubbles within this of their targets is a success (the pair's own: "
            "env.success_tolerance_over_lambda is one bubble's)")
    pair_reward: str = choice(
        "mean", ("mean", "worst"),
        doc="the pair's shaped reward from its bubbles' r_a, r_b: mean, (r_a + r_b) / 2; worst, min(r_a, r_b), so "
            "that only bringing both in pays (r = 1 - (d / d_max)^0.2 is concave in d: the mean pays most for "
            "one bubble at its target and the other anywhere, a trap for a greedy search)")
    phase_control: bool = field(default=False, metadata={
        "doc": "a third action: the phase of the 50 kHz wave in cycles of that wave, [0, 1] (MPDRL's extra "
               "control), held with the amplitudes for the step"})
    validation_seed: int = bounded(
        7, 0, doc="a training run's evaluations: training.eval_grid_points^2 configurations drawn from this seed "
                  "(rows validation_seed + i, apart from two_bubbles_study.sample_seed's)")

    def __post_init__(self) -> None:
        super().__post_init__()
        if len(self.radii_um) != 2:
            raise ParameterError(f"two_bubbles.radii_um = {list(self.radii_um)} must hold two radii (a, b)")
        if not self.separation_min_over_lambda < self.separation_max_over_lambda:
            raise ParameterError(f"two_bubbles.separation_min_over_lambda = {self.separation_min_over_lambda} must "
                                 f"be below separation_max_over_lambda = {self.separation_max_over_lambda}")

    def draw_pair(self, rng: np.random.Generator, lo: float, hi: float) -> tuple[float, float]:
        """Two positions uniform in [lo, hi], their distance in [separation_min, separation_max] (by rejection).

        Args:
            rng: the environment's generator.
            lo, hi: the window, lambda0.

        Returns:
            (x_a, x_b), lambda0.

        Raises:
            ParameterError: the window is narrower than the smallest separation.
        """
        if hi - lo <= self.separation_min_over_lambda:
            raise ParameterError(f"the window [{lo}, {hi}] lambda0 is narrower than "
                                 f"two_bubbles.separation_min_over_lambda = {self.separation_min_over_lambda}")
        while True:
            x_a, x_b = rng.uniform(lo, hi, size=2)
            if self.separation_min_over_lambda <= abs(x_b - x_a) <= self.separation_max_over_lambda:
                return float(x_a), float(x_b)

    def check_pair(self, name: str, pair, lo: float, hi: float) -> tuple[float, float]:
        """A pair of positions given as a reset option, checked against the window and the separations.

        Args:
            name: the option's name (for the message).
            pair: (x_a, x_b), lambda0.
            lo, hi: the window, lambda0.

        Returns:
            (x_a, x_b) as floats.

        Raises:
            ParameterError: not two numbers, outside the window, or too close / too far apart.
        """
        values = np.asarray(pair, float).ravel()
        if values.shape != (2,) or not np.isfinite(values).all():
            raise ParameterError(f"reset option {name} = {pair!r} must be two positions (x_a, x_b) in lambda0")
        if not ((lo <= values) & (values <= hi)).all():
            raise ParameterError(f"reset option {name} = {values.tolist()} must lie in [{lo}, {hi}] lambda0")
        gap = abs(values[1] - values[0])
        # a grid on the bounds (the success map's slice) lands a rounding off them
        if not self.separation_min_over_lambda - 1e-12 <= gap <= self.separation_max_over_lambda + 1e-12:
            raise ParameterError(f"reset option {name} = {values.tolist()}: the bubbles {gap:.4g} lambda0 apart, "
                                 f"must be [{self.separation_min_over_lambda}, {self.separation_max_over_lambda}]")
        return float(values[0]), float(values[1])
