"""The settings of the maps stage (config sections ``velocity_map``: Fig. 7, and ``chaos``: the predictability
horizon).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ...params import Section, bounded, choice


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
