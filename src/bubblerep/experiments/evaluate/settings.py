"""The settings of the evaluate stage (config sections ``evaluation``: the controllers, the map and the case
study, Figs. 5-6; ``constant_push``: the paper's naive approach).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ...params import ParameterError, Section, bounded, choice


@dataclass(frozen=True)
class EvaluationSettings(Section):
    """The ``evaluation`` config section: the controllers, the map (Fig. 5) and the case study (Fig. 6)."""

    SECTION: ClassVar[str] = "evaluation"
    map_points: int = bounded(101, 2, doc="the map: this many x0 times this many x_T over the env window")
    max_steps: int = bounded(20, 1, unit="actions per evaluation episode",
                             doc="training used 12; 20 leaves room to count the paper's 'under 15 steps'")
    # constant push on the case study, cycles to target against amplitude: it reaches the target
    # only in a narrow window (about 0.135-0.145 bar), hence the fine grid
    push_pa_start_bar: float = bounded(0.05, 0.0, unit="bar", doc="constant-push scan: first amplitude")
    push_pa_stop_bar: float = bounded(1.0, 0.0, unit="bar", doc="constant-push scan: last amplitude")
    push_pa_steps: int = bounded(96, 1, doc="constant-push scan: amplitudes (evenly spaced)")
    push_max_steps: int = bounded(400, 1, unit="actions", doc="constant-push scan: give up after this many steps")
    linear_pa_max_bar: tuple[float, ...] = bounded(
        (0.2, 0.1), 0.0, lo_open=True, unit="bar",
        doc="linear feedback: [PA0, PA1] limits where linear theory holds for this bubble (docs/results/evaluation.md)")
    search_candidates: int = bounded(11, 2, doc="direct search: candidates^2 amplitude pairs per decision")
    search_map_points: int = bounded(11, 2, doc="direct search: its own (smaller) map")
    case_x0_over_lambda: float = bounded(0.05, 0.0, 0.5, unit="lambda0", doc="case study start (paper 0.05)")
    case_x_target_over_lambda: float = bounded(0.25, 0.0, 0.5, unit="lambda0", doc="case study target (paper 0.25)")
    case_max_steps: int = bounded(100, 1, unit="actions", doc="case study: steps allowed to every controller")
    case_points_at_steps: tuple[int, ...] = bounded(
        (1, 2, 3, -1), unit="step", doc="Fig. 7's points 1-4: the starts of these steps of the RL trajectory "
                                        "(1 = the first; -1 = the last)")
    case_ensemble_members: int = bounded(
        40, 1, doc="the case study as an ensemble: every controller from this many starts x0 + k spacing, k = 0 "
                   "(the unperturbed start) ... members - 1 (docs: Chaos and reproducibility)")
    case_ensemble_spacing_over_lambda: float = bounded(
        1e-9, 0.0, 1e-3, lo_open=True, unit="lambda0",
        doc="the ensemble's spacing of starts: below what the solver resolves (atol = rtol = 1e-10)")
    selection_x0_over_lambda: float = bounded(
        0.06, 0.0, 0.5, unit="lambda0", doc="the case-study policy's choice among its run's seeds: an ensemble from "
                                            "here (not the case study it is judged by; the README's example)")
    selection_x_target_over_lambda: float = bounded(0.22, 0.0, 0.5, unit="lambda0",
                                                    doc="... to here, within max_steps")

    def __post_init__(self) -> None:
        super().__post_init__()
        if len(self.linear_pa_max_bar) != 2:
            raise ParameterError(f"evaluation.linear_pa_max_bar = {list(self.linear_pa_max_bar)} must be [PA0, PA1]")
        if self.push_pa_stop_bar < self.push_pa_start_bar:
            raise ParameterError("evaluation.push_pa_stop_bar must be >= evaluation.push_pa_start_bar")
        if (self.map_points - 1) % (self.search_map_points - 1):
            raise ParameterError(f"evaluation.search_map_points = {self.search_map_points} must lay its cells on the "
                                 f"map's (map_points = {self.map_points}): map_points - 1 a multiple of "
                                 f"search_map_points - 1 (the speed of control compares the two on those cells)")
        if any(s == 0 for s in self.case_points_at_steps):
            raise ParameterError("evaluation.case_points_at_steps counts from 1 (or from the end with -1, -2, ...)")

    @property
    def push_grid_bar(self) -> np.ndarray:
        return np.linspace(self.push_pa_start_bar, self.push_pa_stop_bar, self.push_pa_steps)


@dataclass(frozen=True)
class ConstantPushSettings(Section):
    """The ``constant_push`` config section: the paper's naive approach, in two readings (docs/results/evaluation.md).
    """

    SECTION: ClassVar[str] = "constant_push"
    rule: str = choice("faster_component", ("faster_component", "single_component"),
                       doc="the constant-push controller on the map and the case study: each step the component "
                           "whose linear drift points toward the target, the faster when both do "
                           "(faster_component), or one fixed component alone (single_component); the push scan "
                           "runs both")
    component: str = choice("f0", ("f0", "f1"), doc="single_component: the pushing component (f0: 25 kHz, whose "
                                                     "antinode is the case study's target 0.25)")
