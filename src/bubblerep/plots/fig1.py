"""Fig. 1: the acoustic field and the direction of the linear drift (from ``results/linear_theory.nc``)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from .style import COMPONENT_COLORS, new_figure, styled


def _region_edges(ds: xr.Dataset, window) -> np.ndarray:
    antinodes = ds.antinode.values[np.isfinite(ds.antinode.values)]
    x_max = float(ds.x[-1])
    edges = np.unique(np.round(np.concatenate([[window[0]], antinodes, [x_max]]), 12))
    return edges[(edges >= window[0]) & (edges <= x_max)]


@styled
def plot(ds: xr.Dataset) -> Figure:
    observation_window = tuple(np.atleast_1d(ds.attrs["observation_window_over_lambda"]))
    fig = new_figure(6.0, 5.0)
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    x = ds.x.values
    components = list(ds.component.values)

    for i, comp in enumerate(components):
        color = COMPONENT_COLORS[comp]
        amp = ds.pressure_amplitude.values[i] / ds.pa.values[i]
        label = f"{comp} = {float(ds.frequency[i]):g} kHz"
        top.plot(x, amp, color=color, lw=1.6, label=label)
        for a in ds.antinode.values[i][np.isfinite(ds.antinode.values[i])]:
            top.plot(a, 1.0, "o", color=color, ms=7, zorder=3)
            top.axvline(a, color=color, ls="--", lw=0.8)
    top.axvline(observation_window[0], color="k", ls="--", lw=0.8)
    top.axvspan(*observation_window, color="0.92", zorder=0, label="control window")

    # arrows: direction of each component's linear drift between consecutive dashed lines
    edges = _region_edges(ds, observation_window)
    for lo, hi in zip(edges[:-1], edges[1:]):
        mid = 0.5 * (lo + hi)
        half = 0.3 * (hi - lo)
        for i, comp in enumerate(components):
            u = float(ds.drift_velocity.isel(component=i).interp(x=mid))
            if abs(u) < 1e-12:
                continue
            y = 1.12 + 0.1 * i
            start, end = (mid - half, mid + half) if u > 0 else (mid + half, mid - half)
            top.annotate("", xy=(end, y), xytext=(start, y),
                         arrowprops={"arrowstyle": "-|>", "color": COMPONENT_COLORS[comp], "lw": 1.6})
    top.set_ylim(0, 1.32)
    top.set_ylabel(r"amplitude / $P_{A,i}$ = $|\sin(k_i x)|$")
    fig.suptitle(f"Linear theory, $R_0$ = {ds.attrs['equilibrium_radius_um']:g} µm "
                  f"($R_{{res}}$ = {float(ds.resonance_radius[0]):.0f} µm at {float(ds.frequency[0]):g} kHz, "
                  f"{float(ds.resonance_radius[1]):.0f} µm at {float(ds.frequency[1]):g} kHz)", fontsize=9)
    # one legend below the axes, clear of the curves, the antinode lines and the window; the window's
    # swatch framed, since its grey alone vanishes on the legend's white
    window = Patch(facecolor="0.92", edgecolor="0.45", lw=0.8, label="control window")

    scale = 1e3  # mm/s
    for i, comp in enumerate(components):
        bottom.plot(x, scale * ds.drift_velocity.values[i], color=COMPONENT_COLORS[comp], lw=1.3,
                    label=f"{comp}, $P_A$ = {float(ds.pa[i]):g} bar")
    total = scale * ds.drift_velocity.sum("component").values
    bottom.plot(x, total, color="k", lw=1.0, label="sum")
    bottom.axhline(0.0, color="0.5", lw=0.6)
    stable = ds.stable_equilibrium.values
    bottom.plot(stable, np.zeros_like(stable), "ko", ms=5, mfc="white", label="stable equilibrium")
    bottom.set_xlabel(r"$x/\lambda_0$")
    bottom.set_ylabel("linear drift velocity (mm/s)")
    bottom.set_xlim(0, float(x[-1]))
    handles, labels = top.get_legend_handles_labels()
    top.legend(handles=[h for h, lab in zip(handles, labels) if lab != "control window"] + [window],
               loc="lower center", bbox_to_anchor=(0.5, 1.0), ncols=3, fontsize=7)
    fig.legend(*bottom.get_legend_handles_labels(), loc="outside lower center", ncols=4, fontsize=7)
    return fig
