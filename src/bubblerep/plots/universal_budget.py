"""Universal control's budget: the training evaluations' success at each exact R0 against the training steps,
the seeds' mean with their range as a band (each seed a thin line), so that several seeds read as one curve
per size."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .style import new_figure, styled


@styled
def plot(logs: Sequence[xr.Dataset]) -> Figure:
    """``logs``: the universal run's training logs (``training.eval_radii_um`` set), one per seed."""
    fig = new_figure(5.6, 3.6)
    ax = fig.subplots()
    steps = sorted(set.intersection(*(set(log.eval_step.values.tolist()) for log in logs)))
    for k, radius in enumerate(logs[0].eval_radius_um.values):
        color = f"C{k}"
        curves = np.array([log.eval_success_by_radius.sel(eval_radius_um=radius).set_index(eval="eval_step")
                           .sel(eval=steps).values for log in logs])
        x = np.asarray(steps) / 1e3
        for curve in curves:
            ax.plot(x, curve, color=color, lw=0.5, alpha=0.35)
        ax.fill_between(x, curves.min(0), curves.max(0), color=color, alpha=0.15, lw=0)
        ax.plot(x, curves.mean(0), color=color, lw=1.8, label=f"$R_0$ = {radius:g} µm")
    ax.axhline(0.95, color="0.6", ls="--", lw=0.8)
    ax.set(xlabel="training steps (thousands)", ylabel="success on the eval grid", ylim=(0.0, 1.02))
    ax.grid(alpha=0.3, lw=0.5)
    ax.legend(fontsize=7, loc="lower right", title=f"mean of {len(logs)} seeds (band: their range)",
              title_fontsize=7)
    ax.set_title("the universal policy's budget: success at each exact size", loc="left", fontsize=9)
    return fig
