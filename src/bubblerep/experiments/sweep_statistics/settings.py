"""The settings of the sweep-statistics stage (config section ``sweep_statistics``: the sweep's findings on
many seeds).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ...params import ParameterError, Section, bounded, choice


@dataclass(frozen=True)
class SweepStatisticsSettings(Section):
    """The ``sweep_statistics`` config section: the sweep's findings judged on many seeds (Figs. 3-4 with bands)."""

    SECTION: ClassVar[str] = "sweep_statistics"
    seeds: tuple[int, ...] = bounded((1, 2, 3, 4, 5), 0, doc="every sweep network is trained on each of these seeds; "
                                                            "a seed the sweep also trains is the same job")
    confidence: float = bounded(0.95, 0.5, 1.0, hi_open=True, doc="level of every bootstrap interval")
    bootstrap_resamples: int = bounded(10000, 100, doc="resamples of every bootstrap interval")
    bootstrap_seed: int = bounded(0, 0, doc="seeds every resampling (with the name of what it resamples)")
    curve_points: int = bounded(241, 2, doc="global steps at which the banded curves are evaluated")
    runs_from: str = choice("trained", ("trained", "committed"),
                            doc="trained: the training jobs' logs (all of them run where missing); committed: "
                                "the shipped runs under docs/sweep/seeds (their configs checked against this one)")

    def __post_init__(self) -> None:
        super().__post_init__()
        if len(set(self.seeds)) != len(self.seeds):
            raise ParameterError(f"sweep_statistics.seeds = {list(self.seeds)} must be distinct")
