"""Universal control's budget: the training evaluations' success at each exact R0 against the training steps."""

from __future__ import annotations

import json
from collections.abc import Sequence

import xarray as xr
from matplotlib.figure import Figure

from .style import new_figure, styled

SEED_STYLES = ("-", "--", ":", "-.")


@styled
def plot(logs: Sequence[xr.Dataset]) -> Figure:
    """``logs``: the universal run's training logs (``training.eval_radii_um`` set), one per seed."""
    fig = new_figure(5.6, 3.6)
    ax = fig.subplots()
    colors = {}
    for k, log in enumerate(logs):
        seed = json.loads(log.attrs["config"])["training"]["seed"]
        for radius in log.eval_radius_um.values:
            color = colors.setdefault(float(radius), f"C{len(colors)}")
            ax.plot(log.eval_step / 1e3, log.eval_success_by_radius.sel(eval_radius_um=radius), color=color,
                    ls=SEED_STYLES[k % len(SEED_STYLES)], lw=1.1, label=f"$R_0$ = {radius:g} µm, seed {seed}")
    ax.axhline(0.95, color="0.6", ls="--", lw=0.8)
    ax.set(xlabel="training steps (thousands)", ylabel="success on the eval grid", ylim=(0.0, 1.02))
    ax.grid(alpha=0.3, lw=0.5)
    ax.legend(fontsize=6.5, loc="lower right", ncol=2)
    ax.set_title("the universal policy's budget: success at each exact size", loc="left", fontsize=9)
    return fig
