"""Fig. 7: velocity maps over PA0 x PA1 at the case study's points 1-4; black: the optimum, green: the agent."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure

from ..experiments.maps.velocity_map import velocity_summary
from .style import new_figure, styled

AGENT_COLOUR = "#2ecc71"


@styled
def plot(maps: Sequence[xr.Dataset]) -> Figure:
    """``maps``: the velocity maps of points 1, 2, ... (``velocity_map`` Datasets), in order."""
    titles = []
    for k, ds in enumerate(maps, start=1):
        summary = velocity_summary(ds)
        titles.append(f"point {k}: $x/\\lambda_0$ = {summary.x_over_lambda:.3f} → {summary.x_target:g}")
    return velocity_maps_figure(maps, titles, agent="agent")


def velocity_maps_figure(maps: Sequence[xr.Dataset], titles: Sequence[str], agent: str) -> Figure:
    """Velocity maps side by side, two to a row: the optimum in black, the policy's action in green.

    Args:
        maps: ``velocity_map`` Datasets.
        titles: one per map.
        agent: the policy's name in the legends.

    Returns:
        the figure.
    """
    cols = min(2, len(maps))
    rows = -(-len(maps) // cols)
    fig = new_figure(3.6 * cols + 0.6, 3.3 * rows)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    for ax, ds, title in zip(axes, maps, titles):
        summary = velocity_summary(ds)
        draw_velocity_map(ax, ds, title, [(agent, summary.agent_pa_bar, summary.agent_velocity, AGENT_COLOUR)])
    for ax in axes[len(maps):]:
        ax.set_visible(False)
    return fig


def draw_velocity_map(ax, ds: xr.Dataset, title: str, actions) -> None:
    """One velocity map on ``ax``: the velocity's colour (red toward larger x), its optimum in black, and actions.

    Args:
        ax: the axes (a colour bar is added beside it).
        ds: a ``velocity_map`` Dataset.
        title: the axes' title.
        actions: (name, (PA0, PA1) in bar, velocity in lambda0 per cycle, colour) of each action to mark.
    """
    v = 1e3 * ds.velocity.values.T  # rows: pa1; in 1e-3 lambda0 per cycle
    finite = v[np.isfinite(v)]
    lo, hi = (finite.min(), finite.max()) if finite.size else (-1.0, 1.0)
    norm = TwoSlopeNorm(0.0, min(lo, -1e-9), max(hi, 1e-9))
    image = ax.pcolormesh(ds.pa0.values, ds.pa1.values, v, cmap="RdBu_r", norm=norm, shading="nearest",
                          rasterized=True)
    bar = ax.figure.colorbar(image, ax=ax, shrink=0.85)
    bar.set_label("velocity, $10^{-3}\\,\\lambda_0$/cycle")
    summary = velocity_summary(ds)
    unit = "$10^{-3}\\,\\lambda_0$/cycle"
    # the optimum often lies on the square's edge (1 bar, 0 bar): drawn over the axes, not clipped by them
    ax.plot(*summary.optimum_pa_bar, "o", color="k", ms=6, clip_on=False, zorder=5,
            label=f"optimum: {1e3 * summary.optimum_velocity:.2f} {unit}")
    for name, pa_bar, velocity, colour in actions:
        ax.plot(*pa_bar, "o", color=colour, mec="k", mew=0.5, ms=6, clip_on=False, zorder=5,
                label=f"{name}: {1e3 * velocity:.2f} {unit}")
    ax.set_title(title, loc="left")
    ax.set_xlabel("$P_{A0}$, bar")
    ax.set_ylabel("$P_{A1}$, bar")
    ax.legend(loc="upper left", fontsize=6, framealpha=0.7, frameon=True)
    ax.set_aspect("equal")
