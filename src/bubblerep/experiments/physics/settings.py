"""The settings of the physics stage (config sections ``linear_theory``: Fig. 1, and ``bifurcation``: Fig. 2).

Plain data: importing them loads no solver, so validating a config stays light.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ...params import ParameterError, Section, bounded


@dataclass(frozen=True)
class LinearTheorySettings(Section):
    """The ``linear_theory`` config section (Fig. 1)."""

    SECTION: ClassVar[str] = "linear_theory"
    x_max_over_lambda: float = bounded(0.3, 0.0, 0.5, lo_open=True, unit="lambda0")
    points: int = bounded(601, 11)
    pa0_bar: float = bounded(0.2, 0.0, lo_open=True, unit="bar")
    pa1_bar: float = bounded(0.2, 0.0, lo_open=True, unit="bar")
    observation_window_over_lambda: tuple[float, ...] = bounded((0.05, 0.25), 0.0, 0.5, unit="lambda0")
    # the drift check (how far linear theory carries; rule linear_drift): each component alone at each of its
    # amplitudes, from rest at each start; the drift over the measured cycles after the settling ones
    drift_x0_over_lambda: tuple[float, ...] = bounded((0.07, 0.1, 0.15, 0.2, 0.23), 0.0, 0.5, lo_open=True,
                                                      hi_open=True, unit="lambda0")
    drift_pa0_bar: tuple[float, ...] = bounded((0.1, 0.2, 0.3), 0.0, lo_open=True, unit="bar")
    drift_pa1_bar: tuple[float, ...] = bounded((0.05, 0.1, 0.15), 0.0, lo_open=True, unit="bar")
    drift_settle_cycles: int = bounded(50, 0, unit="cycles")
    drift_measure_cycles: int = bounded(50, 1, unit="cycles")


@dataclass(frozen=True)
class BifurcationSettings(Section):
    """The ``bifurcation`` config section."""

    SECTION: ClassVar[str] = "bifurcation"
    pa1_bar: tuple[float, ...] = bounded((0.1,), 0.0, unit="bar")
    pa0_start_bar: float = bounded(0.1, 0.0, unit="bar")
    pa0_stop_bar: float = bounded(0.6, 0.0, unit="bar")
    pa0_steps: int = bounded(151, 1)
    x0_over_lambda: tuple[float, ...] = bounded((0.075, 0.1, 0.125, 0.15, 0.175), 0.0, 0.5, unit="lambda0")
    transient_cycles: int = bounded(8192, 0, unit="cycles")
    recorded_cycles: int = bounded(256, 1, unit="cycles")

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.pa0_stop_bar < self.pa0_start_bar:
            raise ParameterError(f"bifurcation.pa0_stop_bar = {self.pa0_stop_bar} must be >= "
                                 f"bifurcation.pa0_start_bar = {self.pa0_start_bar}")

    @property
    def pa0_grid_bar(self) -> np.ndarray:
        return np.linspace(self.pa0_start_bar, self.pa0_stop_bar, self.pa0_steps)
