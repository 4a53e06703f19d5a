"""The sweep on many seeds: Figs. 3-4 with the seeds as bands, and the probability of improvement per finding.

Read from the dataset of ``bubblerep sweep-statistics summary``: a curve is the mean over seeds of
the jobs' EMA curves, its band the pointwise percentile bootstrap interval of that mean; a row of the
improvement figure is P(X > Y) with its stratified bootstrap interval (the style of Agarwal et al. 2021).
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import Figure

from ..experiments.sweep_statistics.bootstrap import generator, pointwise_band
from ..experiments.sweep_statistics.findings import CHANCE, CONTRADICTED, NOT_COMPUTED, REPRODUCED, UNRESOLVED
from ..experiments.sweep_statistics.summary import tables
from .style import new_figure, styled

PANELS = (("relu", "ReLU"), ("tanh", "Tanh"))
VERDICT_COLORS = {REPRODUCED: "#1b7837", CONTRADICTED: "#b2182b", UNRESOLVED: "0.45", NOT_COMPUTED: "0.75"}


def _banded(ds: xr.Dataset, variable: str, ylabel: str, confidence: float, resamples: int, seed: int) -> Figure:
    fig = new_figure(7.5, 6.0)
    axes = fig.subplots(2, 1, sharex=True, sharey=True)
    palette = colormaps["tab10"]
    steps = ds.global_step.values
    for ax, (activation, title) in zip(axes, PANELS):
        runs = [str(r) for r in ds.run.values if ds.activation.sel(run=r) == activation]
        for i, run in enumerate(runs):
            values = ds[variable].sel(run=run).values
            values = values[np.isfinite(values).any(axis=1)]
            mean, low, high = pointwise_band(values, confidence, resamples, generator(seed, f"band/{variable}/{run}"))
            color = palette(i % palette.N)
            ax.plot(steps, mean, color=color, lw=1.4,
                    label=f"{ds.hidden_layers.sel(run=run).values} ({len(values)} seeds)")
            ax.fill_between(steps, low, high, color=color, alpha=0.18, lw=0)
        ax.set_title(f"{title} hidden layers: mean over seeds, {confidence:.0%} bootstrap interval", loc="left")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3, lw=0.5)
        if runs:
            ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), title="hidden layers")
    axes[-1].set_xlabel("global environment step")
    axes[0].xaxis.set_tick_params(labelbottom=True)
    return fig


@styled
def fig3_seeds(ds: xr.Dataset, *, confidence: float, resamples: int, seed: int) -> Figure:
    """Fig. 3 on every seed: EMA episodic return, mean and interval per network"""
    return _banded(ds, "ema_return", f"episodic return (EMA, $\\alpha$ = {ds.attrs['ema_alpha']:g})",
                   confidence, resamples, seed)


@styled
def fig4_seeds(ds: xr.Dataset, *, confidence: float, resamples: int, seed: int) -> Figure:
    """Fig. 4 on every seed: EMA episode length, mean and interval per network"""
    return _banded(ds, "ema_length", f"episode length, steps (EMA, $\\alpha$ = {ds.attrs['ema_alpha']:g})",
                   confidence, resamples, seed)


METRIC_WORDS = {"final_ema_return": "return", "final_ema_length": "episode length (shorter better)",
                "late_success_rate": "late success"}


def _row_label(r) -> str:
    if r.quantity.startswith("P("):
        return f"{r.quantity.replace(' ReLU', '')}, {METRIC_WORDS[r.metric]}"
    return f"{METRIC_WORDS[r.metric]} of {r.quantity.split(' of ')[-1]} (mean; finding: below {r.threshold:g})"


@styled
def improvement(ds: xr.Dataset, *, confidence: float, resamples: int, seed: int) -> Figure:
    """The findings' comparisons: P(X > Y) with its interval, one row each, coloured by verdict"""
    rows = tables(ds)["comparison"]
    groups = list(dict.fromkeys(rows.finding))
    fig = new_figure(7.5, 1.0 + 0.22 * (len(rows) + len(groups)))
    ax = fig.subplots()
    y, ticks, labels = 0.0, [], []
    for name in groups:
        ax.text(0.5, y, name, ha="center", va="center", fontsize=8, style="italic", color="0.2")
        y -= 1
        for r in rows[rows.finding == name].itertuples():
            color = VERDICT_COLORS[r.verdict]
            ax.plot([r.low, r.high], [y, y], color=color, lw=2.4, solid_capstyle="butt")
            ax.plot(r.estimate, y, "o", color=color, ms=4)
            ticks.append(y)
            labels.append(_row_label(r))
            y -= 1
    ax.axvline(CHANCE, color="0.3", lw=0.8, ls="--")
    ax.set_yticks(ticks, labels)
    ax.set_ylim(y + 0.5, 0.7)
    ax.set_xlim(-0.02, 1.02)
    ax.set_xlabel("P(X > Y), or the late success (its mean over seeds), with the interval over seeds")
    ax.grid(axis="x", alpha=0.3, lw=0.5)
    handles = [ax.plot([], [], color=c, lw=2.4, label=v)[0] for v, c in VERDICT_COLORS.items()
               if v in set(rows.verdict)]
    ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncols=3,
              title=f"{confidence:.0%} bootstrap interval; dashed: the threshold {CHANCE:g}")
    return fig


FIGURES = {"fig3_seeds": fig3_seeds, "fig4_seeds": fig4_seeds, "improvement": improvement}
