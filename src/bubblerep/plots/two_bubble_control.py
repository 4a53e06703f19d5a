"""Two bubbles under control, the learned policy beside the direct search: the case study as Fig. 6 (both
bubbles' positions over the cycles, the actions), the success map over the slice of targets, and each
controller's success on the sample against its decision cost (the paper's scaling sentence, drawn)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .style import new_figure, styled

CONTROLLERS = (("search", "direct search", "--"), ("policy", "policy", "-"))
BUBBLE_COLOURS = ("tab:blue", "tab:orange")
ACTION_LIMITS, ACTION_TICKS = (-0.05, 1.4), np.linspace(0.0, 1.0, 6)  # the actions' legend above their range


@styled
def plot(plays: dict[str, xr.Dataset], slices: dict[str, xr.Dataset], case: int, step_cycles: int,
         tolerance_over_lambda: float, costs: list[tuple[str, float, int]]) -> Figure:
    """The figure.

    Args:
        plays: ``search`` and ``policy``: their plays of the fixed sample.
        slices: ``search`` and ``policy``: their plays of the success map's slice.
        case: the case study's configuration in the sample
            (:func:`~bubblerep.experiments.two_bubbles.compare.case_configuration`).
        step_cycles: acoustic cycles per step.
        tolerance_over_lambda: the success tolerance, lambda0 (the targets' bands).
        costs: (name, ms a decision, configurations reached) of each search and of the policy, ``policy`` last
            (:func:`~bubblerep.experiments.two_bubbles.compare.cost_and_success`).

    Returns:
        the figure.
    """
    fig = new_figure(12.0, 7.0)
    grid = fig.add_gridspec(2, 3, width_ratios=(1.6, 1.0, 1.0))
    track, acts = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0])
    maps = [fig.add_subplot(grid[0, 1]), fig.add_subplot(grid[0, 2])]
    _case_study(track, acts, plays, case, step_cycles, tolerance_over_lambda)
    for ax, (key, name, _) in zip(maps, CONTROLLERS):
        _success_map(ax, slices[key], name, fig)
    _cost_panel(fig.add_subplot(grid[1, 1:]), costs, plays)
    return fig


def _case_study(track, acts, plays, case, step_cycles, tolerance) -> None:
    first = plays["search"].isel(config=case)
    for b, colour in enumerate(BUBBLE_COLOURS):
        target = float(first.x_target[b])
        track.axhspan(target - tolerance, target + tolerance, color=colour, alpha=0.12, lw=0)
        track.axhline(target, color=colour, lw=0.8, ls=":")
    phase_axis = acts.twinx() if first.sizes["component"] == 3 else None  # the 50 kHz phase, a third action
    for key, name, style in CONTROLLERS:
        one = plays[key].isel(config=case)
        cycles = one.cycle.values
        for b, colour in enumerate(BUBBLE_COLOURS):
            track.plot(cycles, one.x_cycles.values[:, b], style, color=colour, label=f"{name}, bubble {'ab'[b]}")
        taken = np.isfinite(one.action.values[:, 0])
        edges = np.arange(taken.sum() + 1) * step_cycles
        for c, (component, colour) in enumerate((("PA0", "k"), ("PA1", "tab:red"))):
            acts.stairs(one.action.values[taken, c], edges, color=colour, ls=style, label=f"{name}: {component}")
        if phase_axis is not None:
            phase_axis.plot(edges[:-1] + step_cycles / 2, one.action.values[taken, 2],
                            "o" if key == "search" else "s", mfc="none", color="tab:green", label=f"{name}: phase")
    handles, labels = acts.get_legend_handles_labels()
    if phase_axis is not None:
        phase_axis.set(ylim=ACTION_LIMITS, yticks=ACTION_TICKS, ylabel="50 kHz phase (cycles, markers)")
        more = phase_axis.get_legend_handles_labels()  # one legend for both axes
        handles, labels = handles + more[0], labels + more[1]
    track.set(ylabel="x / λ0", title=f"configuration {case}: both bubbles to their targets (bands: tolerance)")
    track.legend(fontsize=7, ncol=2)
    acts.set(xlabel="acoustic cycles (f0)", ylabel="amplitude (bar)", ylim=ACTION_LIMITS, yticks=ACTION_TICKS)
    acts.legend(handles, labels, fontsize=7, ncol=3, loc="upper right")


def _success_map(ax, played: xr.Dataset, name: str, fig) -> None:
    targets, gaps = np.unique(played.target_a.values), np.unique(played.separation.values)
    steps = played.steps_to_target.values.reshape(targets.size, gaps.size).T
    image = ax.pcolormesh(_edges(targets), _edges(gaps), steps, cmap="viridis", shading="flat", vmin=1,
                          vmax=int(played.attrs["max_steps"]))  # one scale for both maps
    touched = played.touching.values.reshape(targets.size, gaps.size).T
    missed = ~played.success.values.reshape(targets.size, gaps.size).T
    ga, gg = np.meshgrid(targets, gaps)
    ax.plot(ga[missed & ~touched], gg[missed & ~touched], "x", color="0.4", ms=5)
    ax.plot(ga[touched], gg[touched], "*", color="tab:red", ms=6)
    start = played.x0.values[0]
    reached = int(played.success.sum())
    ax.set(xlabel="target of bubble a / λ0", ylabel="target separation / λ0",
           title=f"{name}: {reached} of {played.sizes['config']} (start {start[0]:g}, {start[1]:g} λ0)")
    fig.colorbar(image, ax=ax, label="steps to both targets (x: missed, *: touched)")


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centres (half a spacing beyond each end)."""
    if centres.size == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = (centres[1:] + centres[:-1]) / 2
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


def _cost_panel(ax, costs: list[tuple[str, float, int]], plays: dict[str, xr.Dataset]) -> None:
    """Configurations reached on the sample against the milliseconds of one decision, log scale: the searches
    as a line from the coarsest grid to the reference, the policy as one point, and its steps beside the
    search's."""
    from ..experiments.two_bubbles.compare import comparison

    *searches, (_, policy_ms, policy_reached) = costs
    ax.plot([c[1] for c in searches], [c[2] for c in searches], "o--", color="0.3", label="direct search (grid)")
    for name, ms, reached in searches:
        ax.annotate(name, (ms, reached), textcoords="offset points", xytext=(6, -10), fontsize=7)
    ax.plot([policy_ms], [policy_reached], "s", color="tab:green", ms=8, label="policy (forward pass)")
    ax.axhline(policy_reached, color="tab:green", lw=0.8, ls=":")
    c = comparison(plays["search"], plays["policy"])
    ax.set(xscale="log", xlabel="ms a decision (benchmark, one CPU thread; the env step excluded)",
           ylabel=f"configurations reached of {c['configurations']}", ylim=(0, c["configurations"]),
           title=f"the sample: the policy reaches {100 * c['policy_share_of_search']:.0f} % of the reference's "
                 f"count, in {c['steps_ratio']:.2f} x its steps")
    ax.legend(fontsize=7, loc="lower right")
