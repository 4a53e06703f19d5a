"""Fig. 4: EMA of the episode length against the global step for the sweep's best runs."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import Figure

from ..experiments.sweep.summary import ema, network_label
from .curves import band
from .style import new_figure, styled


@styled
def plot(logs: Mapping[str, Sequence[xr.Dataset]], ema_alpha: float, max_episode_steps: int,
         best_by: str = "success") -> Figure:
    """``logs``: the chosen runs (best first) -> their seeds' training logs; ``best_by``: how they were chosen."""
    fig = new_figure(6.5, 3.6)
    ax = fig.subplots()
    palette = colormaps["tab10"]
    for i, seeds in enumerate(logs.values()):
        band(ax, [(d.episode_end_step.values, ema(d.episode_length.values, ema_alpha)) for d in seeds],
             palette(i % palette.N), network_label(seeds[0]))
    ax.axhline(max_episode_steps, color="0.5", lw=0.8, ls="--")
    ax.text(0.99, max_episode_steps, "episode limit", transform=ax.get_yaxis_transform(), ha="right",
            va="bottom", color="0.4", fontsize=7)
    ax.set_ylim(0, max_episode_steps * 1.08)
    ax.set_xlabel("global environment step")
    ax.set_ylabel(f"episode length, steps (EMA, $\\alpha$ = {ema_alpha:g})")
    title = {"success": "late training success", "return": "final EMA return"}[best_by]
    ax.legend(loc="lower left", title=f"best runs by {title}")
    ax.grid(alpha=0.3, lw=0.5)
    return fig
