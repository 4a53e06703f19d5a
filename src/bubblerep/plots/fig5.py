"""Fig. 5: steps needed to reach the target over (x0, x_T), one panel per controller, one colour scale."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.colors import BoundaryNorm
from matplotlib.figure import Figure

from ..experiments.evaluate.evaluation_map import map_summary
from .style import new_figure, styled

TITLES = {"policy": "trained policy (RL)", "constant_push": "constant push", "linear_feedback": "linear feedback",
          "direct_search": "direct search"}


@styled
def plot(maps: Sequence[xr.Dataset]) -> Figure:
    """``maps``: one evaluation map per controller (``evaluation_map`` Datasets)."""
    max_steps = max(map_summary(ds).max_steps for ds in maps)
    cols = min(2, len(maps))
    rows = -(-len(maps) // cols)
    fig = new_figure(3.4 * cols + 0.8, 3.2 * rows)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    cmap = colormaps["viridis"].resampled(max_steps).with_extremes(bad="0.85")
    norm = BoundaryNorm(np.arange(0.5, max_steps + 1.5), cmap.N)
    # every panel on the window itself: a coarse map's edge cells extend half a cell beyond it
    lo = min(float(ds.x0.min()) for ds in maps)
    hi = max(float(ds.x0.max()) for ds in maps)
    for ax, ds in zip(axes, maps):
        steps = np.where(ds.steps.values > 0, ds.steps.values, np.nan).T  # rows: x_T
        x0, xt = ds.x0.values, ds.x_target.values
        image = ax.pcolormesh(x0, xt, steps, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
        summary = map_summary(ds)
        name = summary.controller
        ax.set_title(f"{TITLES.get(name, name)}: {summary.success_rate:.0%} reached", loc="left")
        ax.set_xlabel("$x_0/\\lambda_0$")
        ax.set_ylabel("$x_T/\\lambda_0$")
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_aspect("equal")
    for ax in axes[len(maps):]:
        ax.set_visible(False)
    every = -(-max_steps // 8)  # evenly spaced ticks, at most about eight
    bar = fig.colorbar(image, ax=axes[:len(maps)].tolist(), shrink=0.8, ticks=np.arange(1, max_steps + 1, every))
    bar.set_label(f"steps to the target (grey: not within {max_steps})")
    return fig
