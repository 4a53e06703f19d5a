"""Figs. 6-7 redrawn for the agents study's pick beside the paper's agent: left, each policy's case-study ensemble
(every member thin, member 0 bold) and member 0's amplitudes; right, Fig. 7's point-1 velocity map with each
policy's first action."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .fig7 import draw_velocity_map
from .style import new_figure, styled

COLOURS = ("#2ecc71", "tab:purple", "tab:orange", "tab:brown")


@styled
def plot(case: xr.Dataset, point1: xr.Dataset) -> Figure:
    """The figure.

    Args:
        case: :func:`bubblerep.experiments.agents.beside.case_studies`'s dataset.
        point1: Fig. 7's point-1 velocity map (the case study's start).

    Returns:
        the figure.
    """
    fig = new_figure(11.0, 6.0)
    grid = fig.add_gridspec(2, 2, width_ratios=(1.5, 1.0), height_ratios=(3, 2))
    track, acts, field = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[:, 1])
    cycles = case.cycle.values
    target, tol = case.attrs["x_target"], case.attrs["tolerance"]
    track.axhspan(target - tol, target + tol, color="0.85", lw=0)
    edges = np.arange(case.sizes["step"] + 1) * case.attrs["step_cycles"]
    marks = []
    for name, colour in zip(case.policy.values, COLOURS):
        one = case.sel(policy=name)
        reached = one.cycles_to_target.values
        arrived = reached[reached >= 0]
        median = f"median {np.median(arrived):.0f} cycles" if arrived.size > reached.size / 2 else "median: none"
        label = f"{name}: {arrived.size} of {reached.size} arrive, {median}"
        track.plot(cycles, one.x_cycles.values.T, color=colour, lw=0.4, alpha=0.35)
        track.plot(cycles, one.x_cycles.values[0], color=colour, lw=1.6, label=label)
        for component, style in (("pa0", "-"), ("pa1", "--")):
            acts.stairs(np.nan_to_num(one.action.sel(component=component).values, nan=0.0), edges, color=colour,
                        ls=style, label=f"{name}: {component.upper()}")
        marks.append((name, tuple(one.point1_action_bar.values), float(one.point1_velocity), colour))
    track.set(ylabel="x / λ0", xscale="log", xlim=(1, cycles[-1]),
              title=f"the case study {case.attrs['x0']:g} → {target:g} λ0, ensembles of {case.sizes['member']} "
                    f"starts {case.attrs['ensemble_spacing_over_lambda']:g} λ0 apart")
    track.legend(fontsize=7, loc="lower right")
    acts.set(xlabel="acoustic cycles (f0), log", ylabel="amplitude, bar (member 0)", xscale="log",
             xlim=(1, cycles[-1]), ylim=(-0.05, 1.05))
    acts.legend(fontsize=7, ncol=2, loc="upper right")
    draw_velocity_map(field, point1, f"Fig. 7, point 1: x/λ0 = {case.attrs['x0']:g} at rest", marks)
    return fig
