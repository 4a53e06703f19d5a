"""The constant-push scan: cycles from the case study's start to its target against the amplitude, both rules."""

from __future__ import annotations

from collections.abc import Sequence

import xarray as xr
from matplotlib.figure import Figure

from ..experiments.evaluate.evaluation import case_episode
from .linear_vs_simulated import RULE_STYLES
from .style import new_figure, styled


@styled
def plot(datasets: Sequence[xr.Dataset]) -> Figure:
    ds = datasets[0]
    fig = new_figure(5.5, 3.4)
    ax = fig.subplots()
    for rule in ds.rule.values:
        color, label = RULE_STYLES.get(str(rule), ("0.3", str(rule)))
        run = ds.sel(rule=rule)
        reached = run.cycles.values > 0
        fast, cycles = float(run.fastest_amplitude_bar), int(run.fastest_cycles)
        best = f"fastest {fast:g} bar, {cycles} cycles" if cycles > 0 else "never arrives"
        ax.plot(ds.amplitude.values[reached], run.cycles.values[reached], "o-", color=color, ms=3, lw=1,
                label=f"{label}: {best}")
        if cycles > 0:
            ax.axvline(fast, color=color, lw=0.7, ls="--")
    ax.axhline(2150, color="0.5", lw=0.8, ls=":", label="paper: 2150 cycles")
    ax.set_xlabel("amplitude of the pushing component, bar")
    episode = case_episode(ds)
    ax.set_ylabel(f"cycles, {episode.x0:g} → {episode.x_target:g} $\\lambda_0$")
    ax.set_yscale("log")
    ax.set_title(f"amplitudes not plotted: not reached in {episode.max_steps} steps", loc="left", fontsize=8)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3, lw=0.5, which="both")
    return fig
