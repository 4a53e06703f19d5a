"""The settings of the figures (config section ``figures``): what every plot command reads."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..params import Section, bounded, choice


@dataclass(frozen=True)
class FigureSettings(Section):
    """The ``figures`` config section; every figure is written as PNG and PDF."""

    SECTION: ClassVar[str] = "figures"
    dpi: int = bounded(200, 50, 1200, unit="dots per inch (PNG)")
    ema_alpha: float = bounded(0.02, 0.0, 1.0, lo_open=True,
                               doc="smoothing factor of the learning curves' exponential moving average "
                                   "y_i = alpha x_i + (1 - alpha) y_(i-1), per episode (Figs. 3-4)")
    # The paper plots "the three best models" without a rule; its return grows with episode
    # length under this reward (a run that never arrives outscores one that arrives in 3 steps)
    fig4_best_by: str = choice("success", ("success", "return"),
                               doc="Fig. 4's three best runs: highest late training success (then shorter "
                                   "episodes), or highest final EMA return (then shorter episodes)")
