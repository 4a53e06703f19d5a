"""Universal control: success against the bubble's size, the policies and the direct search (the paper's outlook)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .robustness import POLICY_STYLES
from .style import new_figure, styled

SEARCH_STYLE = ("k", "*", "direct search (simulates the true bubble)")


@styled
def plot(ds: xr.Dataset) -> Figure:
    """``ds``: the ``bubblerep radius-study summary`` Dataset.

    Left: the training range, every policy on the robustness stage's grid and the direct search on its own
    map. Right: the wide sweep, the universal policy and the direct search on the direct search's maps.
    """
    fig = new_figure(9.6, 3.6)
    near, wide = fig.subplots(1, 2, sharey=True)
    for policy in ds.policy.values:
        color, marker, name = POLICY_STYLES.get(str(policy), ("0.5", "^", str(policy)))
        near.plot(ds.grid_radius_um, ds.grid_success.sel(policy=policy), color=color, marker=marker, ms=4, lw=1.2,
                  label=f"{name}, {ds.attrs['grid_points']}$^2$ grid")
    lo, hi = float(ds.grid_radius_um.min()), float(ds.grid_radius_um.max())
    for ax, radii in ((near, ds.map_radius_um.where((ds.map_radius_um >= lo) & (ds.map_radius_um <= hi), drop=True)),
                      (wide, ds.map_radius_um)):
        for name in ds.controller.values:
            if ax is near and name != "direct_search":
                continue
            success = ds.map_success.sel(controller=name, map_radius_um=radii)
            played = np.isfinite(success.values)
            if not played.any():
                continue
            color, marker, label = (SEARCH_STYLE if name == "direct_search"
                                    else POLICY_STYLES.get(str(name), ("0.5", "^", str(name))))
            ax.plot(radii.values[played], success.values[played], color=color, marker=marker, ms=6 if marker == "*"
                    else 4, lw=0.8 if ax is near else 1.2, ls=":" if ax is near else "-",
                    label=f"{label}, {ds.attrs['map_points']}$^2$ map")
        ax.axhline(0.95, color="0.6", ls="--", lw=0.8)
        ax.set(xlabel="bubble radius $R_0$, µm", ylim=(0.0, 1.02))
        ax.grid(alpha=0.3, lw=0.5)
    wide.axvspan(lo, hi, color="0.9", zorder=0, label="the universal policy's training range")
    near.set_title("the training range", loc="left", fontsize=9)
    wide.set_title("wider: beyond the training range, does one frequency pair still serve?", loc="left", fontsize=9)
    near.set_ylabel(f"success ({ds.attrs['grid_max_steps']} / {ds.attrs['map_max_steps']} steps)")
    near.legend(fontsize=6.5, loc="lower left")
    wide.legend(fontsize=6.5, loc="lower left")
    fig.suptitle("dashed: 95 %", fontsize=8, x=0.99, ha="right")
    return fig
