"""Universal control: one-step velocity maps from rest at each bubble size, the universal policy's action on each."""

from __future__ import annotations

from collections.abc import Sequence

import xarray as xr
from matplotlib.figure import Figure

from ..experiments.maps.velocity_map import velocity_summary
from .fig7 import velocity_maps_figure
from .style import styled


@styled
def plot(maps: Sequence[xr.Dataset]) -> Figure:
    """``maps``: ``bubblerep velocity-map --from-rest`` Datasets, one per R0 (smallest first)."""
    maps = sorted(maps, key=lambda ds: float(ds.attrs["radius_um"]))
    titles = []
    for ds in maps:
        s = velocity_summary(ds)
        titles.append(f"$R_0$ = {float(ds.attrs['radius_um']):g} µm: from rest at {s.x_over_lambda:g} → "
                      f"{s.x_target:g}")
    return velocity_maps_figure(maps, titles, agent="universal policy")
