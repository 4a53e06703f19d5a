"""Fig. 3: EMA of the episodic return against the global step, ReLU networks (top) and Tanh (bottom)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import Figure

from ..experiments.sweep.summary import by_network, ema, network, network_label
from .curves import band
from .style import new_figure, styled

PANELS = (("relu", "ReLU"), ("tanh", "Tanh"))


@styled
def plot(logs: Mapping[str, Sequence[xr.Dataset]], ema_alpha: float) -> Figure:
    """``logs``: run name -> its seeds' training logs (the network is read from each log)."""
    fig = new_figure(7.5, 6.0)
    axes = fig.subplots(2, 1, sharex=True, sharey=True)
    palette = colormaps["tab10"]
    for ax, (activation, title) in zip(axes, PANELS):
        runs = [seeds for seeds in by_network(logs).values() if network(seeds[0])[0] == activation]
        for i, seeds in enumerate(runs):
            band(ax, [(d.episode_end_step.values, ema(d.episode_return.values, ema_alpha)) for d in seeds],
                 palette(i % palette.N), network_label(seeds[0]).split()[0])
        ax.set_title(f"{title} hidden layers", loc="left")
        ax.set_ylabel(f"episodic return (EMA, $\\alpha$ = {ema_alpha:g})")
        ax.grid(alpha=0.3, lw=0.5)
        if runs:
            ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), title="hidden layers")
        else:
            ax.text(0.5, 0.5, f"no {title} run in the sweep", transform=ax.transAxes, ha="center", color="0.4")
    axes[-1].set_xlabel("global environment step")
    axes[0].xaxis.set_tick_params(labelbottom=True)
    return fig
