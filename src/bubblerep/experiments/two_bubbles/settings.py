"""The settings of the two_bubbles stage (config section ``two_bubbles_study``): the fixed sample the controllers
are judged on, the direct search, the drift figure, and the learned controllers' training runs. The task itself
(sizes, coupling, separations, targets) is the environment's section, ``two_bubbles``."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from ...envs.two_bubble_settings import TwoBubbleTask
from ...params import ParameterError, bounded, choice, free_field
from ..training.runs import RunSet


@dataclass(frozen=True)
class TwoBubbleStudy(RunSet):
    """The ``two_bubbles_study`` section: the sample, the direct search and its cost, the drift figure, and the
    runs trained on the two-bubble environment (each the config's ``agent`` / ``training`` plus overrides)."""

    SECTION: ClassVar[str] = "two_bubbles_study"
    runs: Mapping[str, Mapping[str, Any]] = free_field(
        default_factory=lambda: TwoBubbleStudy.default_runs(), checked_by="RunSet.from_config",
        doc="run name -> overrides (and its own seeds); default: the recipe, unchanged")
    seeds: tuple[int, ...] = bounded((1, 2, 3), 0, doc="the seeds of every run without its own")
    chosen: str = free_field("recipe", checked_by="TwoBubbleStudy.__post_init__",
                             doc="the run whose best-evaluated seed is played on the sample against the search")
    policy: str = choice("trained", ("trained", "committed"),
                         doc="trained: the chosen run's best-evaluated seed; committed: models/two_bubble_policy.pt "
                             "(no training)")

    search: str = choice("played", ("played", "committed"),
                         doc="played: the direct search replayed on the sample and the slice (core-hours); committed: "
                             "its reference plays, docs/two_bubbles/{sample,slice}_search.nc, refused where their "
                             "task differs from the config's")
    sample_size: int = bounded(200, 1, unit="configurations", doc="the fixed sample of (start, target) pairs")
    sample_seed: int = bounded(2026, 0, doc="the sample's seed (environment row i: sample_seed + i)")
    search_max_steps: int = bounded(20, 1, unit="environment steps", doc="the direct search's steps per episode")
    search_candidates: int = bounded(11, 2, doc="the direct search's grid points per amplitude")
    search_phases: int = bounded(4, 1, doc="with two_bubbles.phase_control, the direct search's phases "
                                           "(k / search_phases cycles)")
    ladder_candidates: tuple[int, ...] = bounded(
        (), 2, may_be_empty=True,
        doc="coarser searches played on the whole sample, each one job: grid points per amplitude of each...")
    ladder_phases: tuple[int, ...] = bounded(
        (), 1, may_be_empty=True,
        doc="...and its phases; the cheapest of them and the reference that reaches as many configurations as the "
            "policy is the one whose decision cost the claims row sets against the policy's")
    search_chunk: int = bounded(25, 1, unit="configurations",
                                doc="the search's job size: the sample in parts of this many, one resumable job each")

    map_start_over_lambda: tuple[float, ...] = bounded(
        (0.12, 0.15), 0.0, 0.5, unit="lambda0",
        doc="the success map's one start pair (x_a, x_b); its targets span a grid of bubble a's target and the "
            "pair's separation, in the start's order")
    map_target_points: int = bounded(8, 2, doc="the map's targets of bubble a, from the window's left end to its "
                                               "right end less the largest separation")
    map_separation_points: int = bounded(5, 2, doc="the map's separations, from separation_min to separation_max")

    drift_centre_over_lambda: float = bounded(
        0.125, 0.0, 0.5, unit="lambda0", doc="the drift figure: the pair's midpoint (the 50 kHz pressure antinode)")
    drift_separations_over_lambda: tuple[float, ...] = bounded(
        (0.006, 0.008, 0.012, 0.016, 0.024, 0.032, 0.048), 0.0, 0.5, lo_open=True, unit="lambda0",
        doc="the drift figure's separations (k1 D <= 0.3 up to 0.024 lambda0)")
    drift_pa0_bar: tuple[float, ...] = bounded((0.0, 0.0, 0.02), 0.0, unit="bar",
                                              doc="the drift figure's weak drivings: PA0 of each...")
    drift_pa1_bar: tuple[float, ...] = bounded((0.01, 0.02, 0.0), 0.0, unit="bar", doc="...and its PA1")

    @classmethod
    def default_runs(cls) -> dict[str, dict[str, Any]]:
        """The section's runs when the config names none.

        Returns:
            ``{"recipe": {}}``: the config's agent and training as they are.
        """
        return {"recipe": {}}

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.chosen not in self.runs:
            raise ParameterError(f"two_bubbles_study.chosen = {self.chosen!r} is not one of its runs: "
                                 f"{', '.join(self.runs) or '(none)'}")
        if len(self.map_start_over_lambda) != 2:
            raise ParameterError(f"two_bubbles_study.map_start_over_lambda = {list(self.map_start_over_lambda)} "
                                 f"must be one pair (x_a, x_b)")
        if len(self.ladder_candidates) != len(self.ladder_phases):
            raise ParameterError(f"two_bubbles_study.ladder_candidates and ladder_phases must be as long (got "
                                 f"{len(self.ladder_candidates)} and {len(self.ladder_phases)})")
        if len(self.drift_pa0_bar) != len(self.drift_pa1_bar):
            raise ParameterError(f"two_bubbles_study.drift_pa0_bar and drift_pa1_bar must be as long (got "
                                 f"{len(self.drift_pa0_bar)} and {len(self.drift_pa1_bar)})")

    def sizes(self) -> dict[str, int]:
        """How many configurations each set holds: the fixed ``sample`` and the success map's ``slice``."""
        return {"sample": self.sample_size, "slice": self.map_target_points * self.map_separation_points}

    def parts(self, configurations: str) -> int:
        """How many parts of ``search_chunk`` configurations a set makes (the last may be shorter).

        Args:
            configurations: ``sample`` or ``slice``.

        Returns:
            the number of parts.
        """
        return -(-self.sizes()[configurations] // self.search_chunk)

    def run_config(self, config: Mapping[str, Any], name: str, seed: int) -> dict[str, Any]:
        """One training job's resolved config: :meth:`RunSet.run_config`'s, plus the task it trains on.

        Args:
            config: the whole config mapping.
            name: the run.
            seed: its ``training.seed``.

        Returns:
            the job's config, as ``bubblerep train --two-bubbles --config-json`` takes it.
        """
        return {**super().run_config(config, name, seed),
                "two_bubbles": TwoBubbleTask.from_dict(config.get("two_bubbles")).to_dict()}

    def ladder(self) -> list[tuple[int, int]]:
        """The coarser searches, (candidates, phases) each, in the config's order."""
        return list(zip(self.ladder_candidates, self.ladder_phases))

