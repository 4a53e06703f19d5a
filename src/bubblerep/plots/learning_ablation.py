"""Learning curves of the ablation: deterministic success on the eval grid, and training success (EMA).

One colour per run; the line is the mean over its seeds, the band the range.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import Figure

from .style import new_figure, styled


def ema(values: np.ndarray, alpha: float) -> np.ndarray:
    """Exponential moving average y_i = alpha x_i + (1 - alpha) y_{i-1}, y_0 = x_0."""
    out = np.empty(len(values))
    acc = np.nan
    for i, x in enumerate(np.asarray(values, float)):
        acc = x if i == 0 else alpha * x + (1.0 - alpha) * acc
        out[i] = acc
    return out


def _band(ax, curves: Sequence[tuple[np.ndarray, np.ndarray]], color, label) -> None:
    grid = np.unique(np.concatenate([x for x, _ in curves]))
    ys = np.array([np.interp(grid, x, y, right=np.nan) for x, y in curves])
    ax.plot(grid, np.nanmean(ys, axis=0), color=color, lw=1.4, label=f"{label} ({len(curves)})")
    if len(curves) > 1:
        ax.fill_between(grid, np.nanmin(ys, axis=0), np.nanmax(ys, axis=0), color=color, alpha=0.2, lw=0)


@styled
def plot(logs: Mapping[str, Sequence[xr.Dataset]], ema_alpha: float = 0.02) -> Figure:
    """``logs``: run name -> its seeds' training logs."""
    fig = new_figure(7.5, 6.5)
    top, bottom = fig.subplots(2, 1, sharex=True)
    palette = colormaps["tab10" if len(logs) <= 10 else "tab20"]
    colors = palette(np.arange(len(logs)) % palette.N)
    for color, (run, seeds) in zip(colors, logs.items()):
        _band(top, [(d.eval_step.values, d.eval_success.values) for d in seeds if d.sizes.get("eval", 0)],
              color, run)
        _band(bottom, [(d.episode_end_step.values, ema(d.episode_success.values, ema_alpha)) for d in seeds],
              color, run)
    top.set_ylabel("deterministic success\non the eval grid")
    top.set_ylim(-0.02, 1.02)
    bottom.set_ylabel(f"training-episode success\n(EMA, $\\alpha$ = {ema_alpha:g})")
    bottom.set_ylim(-0.02, 1.02)
    bottom.set_xlabel("global environment step")
    fig.legend(*top.get_legend_handles_labels(), loc="outside lower center", ncols=3, fontsize=7,
               title="run (seeds): mean, band = range")
    for ax in (top, bottom):
        ax.grid(alpha=0.3, lw=0.5)
    return fig
