"""The constant-push scan: cycles from the case study's start to its target against the amplitude."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .style import new_figure, styled


@styled
def plot(datasets: Sequence[xr.Dataset]) -> Figure:
    ds = datasets[0]
    fig = new_figure(5.0, 3.2)
    ax = fig.subplots()
    reached = ds.cycles.values > 0
    ax.plot(ds.amplitude.values[reached], ds.cycles.values[reached], "o-", color="#8e44ad", ms=3)
    if (~reached).any():
        ax.plot(ds.amplitude.values[~reached], np.full((~reached).sum(), ax.get_ylim()[1]), "x", color="0.4",
                label=f"not reached in {ds.attrs['max_steps']} steps")
        ax.legend(loc="upper right")
    fast = ds.attrs["fastest_amplitude_bar"]
    if np.isfinite(fast):
        ax.axvline(fast, color="0.6", lw=0.8, ls="--")
        ax.set_title(f"fastest: {fast:g} bar, {ds.attrs['fastest_cycles']} cycles", loc="left")
    ax.set_xlabel("amplitude of the pushing component, bar")
    ax.set_ylabel(f"cycles, {ds.attrs['x0']:g} → {ds.attrs['x_target']:g} $\\lambda_0$")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, lw=0.5, which="both")
    return fig
