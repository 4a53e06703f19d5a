"""The settings of the physics stages (config sections ``linear_theory`` and ``bifurcation``).

Plain data: importing them loads no solver, so validating a config stays light.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..params import ParameterError, Section, bounded, choice


@dataclass(frozen=True)
class LinearTheorySettings(Section):
    """The ``linear_theory`` config section (Fig. 1)."""

    SECTION: ClassVar[str] = "linear_theory"
    x_max_over_lambda: float = bounded(0.3, 0.0, 0.5, lo_open=True, unit="lambda0")
    points: int = bounded(601, 11)
    pa0_bar: float = bounded(0.2, 0.0, lo_open=True, unit="bar")
    pa1_bar: float = bounded(0.2, 0.0, lo_open=True, unit="bar")
    observation_window_over_lambda: tuple[float, ...] = bounded((0.05, 0.25), 0.0, 0.5, unit="lambda0")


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


@dataclass(frozen=True)
class VelocityMapSettings(Section):
    """The ``velocity_map`` config section (Fig. 7): one-step velocity over a PA0 x PA1 grid from a state."""

    SECTION: ClassVar[str] = "velocity_map"
    pa0_points: int = bounded(256, 2, doc="grid points in PA0 (paper 256)")
    pa1_points: int = bounded(256, 2, doc="grid points in PA1 (paper 256)")
    pa_max_bar: float = bounded(1.0, 0.0, lo_open=True, unit="bar", doc="both axes span [0, pa_max_bar]")
    backend: str = choice("auto", ("auto", "cpu", "cuda"), doc="auto: cuda where a CUDA GPU is present, else cpu")
    neighbourhood_bar: float = bounded(0.05, 0.0, unit="bar",
                                       doc="robustness: velocities averaged over the cells within this distance "
                                           "(in each amplitude) of the agent's action and of the optimum")
    ensemble_members: int = bounded(16, 1, doc="points 2-4 on the case-study ensemble: at the states of its first "
                                               "this many members (at most evaluation.case_ensemble_members)")
    ensemble_points: int = bounded(64, 2, doc="... a map of this many points per axis at each")


@dataclass(frozen=True)
class ChaosSettings(Section):
    """The ``chaos`` config section: the predictability horizon (docs: Chaos and reproducibility)."""

    SECTION: ClassVar[str] = "chaos"
    x0_over_lambda: tuple[float, ...] = bounded((0.05, 0.125, 0.2), 0.0, 0.5, unit="lambda0",
                                                doc="the growth map from rest at each of these positions")
    pa_points: int = bounded(64, 2, doc="the map's points per amplitude axis, over [0, pa_max_bar]")
    pa_max_bar: float = bounded(1.0, 0.0, lo_open=True, unit="bar")
    shift_over_lambda: float = bounded(1e-9, 0.0, 1e-3, lo_open=True, unit="lambda0",
                                       doc="the position shift whose growth over one step is measured")
    chaotic_growth: float = bounded(1e3, 1.0, doc="a cell is chaotic where one step grows the shift by this "
                                                 "factor or more (1e-9 to 1e-6 lambda0: ten thousand times the "
                                                 "solver's tolerance)")
    disagreement_over_lambda: float = bounded(1e-6, 0.0, lo_open=True, unit="lambda0",
                                              doc="the two integrators' maps disagree in a cell where their "
                                                  "end positions differ by more than this")
    grid_points: int = bounded(21, 2, doc="how often the agent plays where it is chaotic: the growth at every step "
                                          "of the case-study policy on this many x0 times x_T")
    grid_max_steps: int = bounded(15, 1, unit="actions", doc="... within this many steps")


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
