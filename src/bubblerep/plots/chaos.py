"""The predictability horizon: how one 50-cycle step grows a 1e-9 λ0 shift of the position, over the action box
from rest at each position (top), and at each step of the case study (bottom)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from .fig5 import TITLES
from .fig6 import STYLES
from .style import new_figure, styled


@styled
def plot(ds: xr.Dataset) -> Figure:
    """``ds``: what ``bubblerep chaos`` wrote (``growth`` per x0, ``trajectory_growth`` per controller)."""
    threshold = float(ds.attrs["chaotic_growth"])
    n_maps = ds.sizes["x0"]
    fig = new_figure(2.6 * n_maps + 0.8, 6.2)
    grid = fig.add_gridspec(2, n_maps, height_ratios=[3, 2])
    norm = LogNorm(1e-2, 1e8)
    extent = (float(ds.pa1[0]), float(ds.pa1[-1]), float(ds.pa0[0]), float(ds.pa0[-1]))
    image = None
    for i, x0 in enumerate(ds.x0.values):
        ax = fig.add_subplot(grid[0, i])
        growth = np.clip(ds.growth.sel(x0=x0).values, norm.vmin, norm.vmax)
        image = ax.imshow(growth, origin="lower", extent=extent, aspect="auto", norm=norm, cmap="magma",
                          interpolation="nearest")
        ax.contour(ds.pa1.values, ds.pa0.values, ds.growth.sel(x0=x0).values, levels=[threshold], colors="#2ecc71",
                   linewidths=0.8)
        share = float(ds.chaotic.sel(x0=x0).mean())
        ax.set_title(f"from rest at {x0:g} $\\lambda_0$: {share:.0%} chaotic", fontsize=9)
        ax.set_xlabel("$P_{A1}$ (50 kHz), bar")
        if i == 0:
            ax.set_ylabel("$P_{A0}$ (25 kHz), bar")
    bar = fig.colorbar(image, ax=fig.axes, shrink=0.9, pad=0.01)
    bar.set_label(f"growth of a {ds.attrs['shift_over_lambda']:g} $\\lambda_0$ shift over one step "
                  f"(green: {threshold:g})")
    along = fig.add_subplot(grid[1, :])
    for name in ds.controller.values:
        growth = ds.trajectory_growth.sel(controller=name).values
        steps = np.flatnonzero(np.isfinite(growth)) + 1
        color, ls = STYLES.get(str(name), ("0.3", "-"))
        chaotic = np.mean(growth[steps - 1] >= threshold) if steps.size else np.nan
        along.plot(steps, growth[steps - 1], color=color, ls=ls, marker="o", ms=3, lw=1.0,
                   label=f"{TITLES.get(str(name), name)}: {chaotic:.0%} of {steps.size} steps chaotic")
    along.axhline(threshold, color="#2ecc71", lw=0.8)
    along.set_yscale("log")
    along.set_xscale("log")
    along.set_xlabel("step of the case study 0.05 → 0.25 (unperturbed run)")
    along.set_ylabel("growth over the step")
    along.grid(alpha=0.3, lw=0.5)
    along.legend(loc="upper right", fontsize=7)
    if "grid_growth" in ds:
        taken = ds.grid_growth.values[np.isfinite(ds.grid_growth.values)]
        along.set_title(f"the trained policy from every pair of a {round(np.sqrt(ds.sizes['pair']))}² grid: "
                        f"{np.mean(taken >= threshold):.1%} of its {taken.size} steps chaotic", fontsize=9)
    return fig
