"""Fig. 2: mean bubble position over PA0 at fixed PA1 (from ``results/bifurcation/*.nc``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import Figure

from .style import COMPONENT_COLORS, new_figure, styled

#: (x/lambda0, label, colour) of the pressure antinodes and nodes for f1 = 2 f0
LINES = [(0.0, "node", "0.4"), (0.125, "antinode f1", COMPONENT_COLORS["f1"]),
         (0.25, "antinode f0, node f1", COMPONENT_COLORS["f0"]), (0.375, "antinode f1", COMPONENT_COLORS["f1"]),
         (0.5, "node", "0.4")]
ARROW_COLUMNS = 6


def _panel(ax, ds: xr.Dataset) -> None:
    pa0 = ds.pa0.values
    x0 = ds.x0.values
    colors = colormaps["viridis"](np.linspace(0.0, 0.9, x0.size))
    # where the starts share an end state their points coincide: the first start draws the largest
    # marker, each later one a smaller one on top, so every start stays visible as a ring
    sizes = 2.0 + 3.0 * np.arange(x0.size)[::-1]
    for j, color in enumerate(colors):
        values = ds.x_mean.isel(x0=j).values  # (pa0, cycle)
        ax.scatter(np.repeat(pa0, values.shape[1]), values.ravel(), s=sizes[j], color=color, lw=0,
                   rasterized=True, label=f"$x_0/\\lambda_0$ = {x0[j]:g}")
    finite = ds.x_mean.values[np.isfinite(ds.x_mean.values)]
    y_top = 0.3 if finite.size == 0 or finite.max() < 0.28 else 0.51
    for y, label, color in LINES:
        if y <= y_top:
            ax.axhline(y, color=color, ls="--", lw=0.8)
            ax.annotate(label, (1.0, y), xycoords=("axes fraction", "data"), xytext=(3, 0),
                        textcoords="offset points", va="center", fontsize=7, color=color)
    # arrows from each start to where it ended, beside a few PA0 columns: the direction of motion
    final = ds.x_mean.isel(cycle=-1)
    spacing = (pa0[-1] - pa0[0]) / max(pa0.size - 1, 1)
    for i in np.linspace(0, pa0.size - 1, min(ARROW_COLUMNS, pa0.size)).astype(int):
        for j in range(x0.size):
            end = float(final.isel(pa0=i, x0=j))
            if np.isfinite(end) and abs(end - x0[j]) > 0.01:
                x_arrow = pa0[i] - 0.5 * spacing
                ax.annotate("", xy=(x_arrow, end), xytext=(x_arrow, x0[j]), annotation_clip=False,
                            arrowprops={"arrowstyle": "-|>,head_width=0.15", "color": "k", "lw": 0.5,
                                        "alpha": 0.6, "shrinkA": 0, "shrinkB": 0})
    failed = int(np.count_nonzero(ds.status.values))
    title = f"$P_{{A1}}$ = {float(ds.pa1):g} bar"
    if failed:
        title += f"  ({failed} failed runs, not shown)"
    ax.set_title(title)
    ax.set_ylim(-0.005, y_top)
    ax.set_xlim(pa0[0] - spacing, pa0[-1] + 0.5 * spacing)
    ax.set_ylabel(r"mean position $\bar{x}/\lambda_0$")


@styled
def plot(datasets: Sequence[xr.Dataset]) -> Figure:
    """One panel per PA1 value, sorted by PA1."""
    datasets = sorted(datasets, key=lambda d: float(d.pa1))
    fig = new_figure(6.5, 0.6 + 3.4 * len(datasets))
    axes = np.atleast_1d(fig.subplots(len(datasets), 1, squeeze=False)[:, 0])
    for ax, ds in zip(axes, datasets):
        _panel(ax, ds)
    first = datasets[0]
    axes[-1].set_xlabel(r"$P_{A0}$ (bar)")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", markerscale=1, fontsize=7,
               ncols=min(5, first.x0.size))
    fig.suptitle(f"Mean position over the last {first.sizes['cycle']} of "
                 f"{first.attrs['transient_cycles'] + first.sizes['cycle']} cycles from rest "
                 "(arrows: start to end)", fontsize=9)
    return fig
