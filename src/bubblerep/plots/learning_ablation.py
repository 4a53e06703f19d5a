"""Learning curves of the ablation: deterministic success on the eval grid, and training success (EMA).

One colour per run; the line is the mean over its seeds, the band the range.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import Figure

from ..experiments.sweep.summary import ema
from .curves import band
from .style import new_figure, styled


@styled
def plot(logs: Mapping[str, Sequence[xr.Dataset]], ema_alpha: float = 0.02) -> Figure:
    """``logs``: run name -> its seeds' training logs."""
    fig = new_figure(7.5, 6.5)
    top, bottom = fig.subplots(2, 1, sharex=True)
    palette = colormaps["tab10" if len(logs) <= 10 else "tab20"]
    colors = palette(np.arange(len(logs)) % palette.N)
    for color, (run, seeds) in zip(colors, logs.items()):
        band(top, [(d.eval_step.values, d.eval_success.values) for d in seeds if d.sizes.get("eval", 0)],
              color, run)
        band(bottom, [(d.episode_end_step.values, ema(d.episode_success.values, ema_alpha)) for d in seeds],
              color, run)
    top.set_ylabel("deterministic success\non the eval grid")
    top.set_ylim(-0.02, 1.02)
    bottom.set_ylabel(f"training-episode success\n(EMA, $\\alpha$ = {ema_alpha:g})")
    bottom.set_ylim(-0.02, 1.02)
    bottom.set_xlabel("global environment step")
    fig.legend(*top.get_legend_handles_labels(), loc="outside lower center", ncols=3, fontsize=7,
               title="run: mean over seeds, band = range")
    for ax in (top, bottom):
        ax.grid(alpha=0.3, lw=0.5)
    return fig
