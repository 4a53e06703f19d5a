"""The constant push's time by linear theory against the simulated one and the agent's (case study and map)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure

from ..experiments.evaluate.linear_comparison import linear_summary
from .style import new_figure, styled

RULE_STYLES = {"single_component": ("#c0392b", "25 kHz alone (the paper's)"),
               "faster_component": ("#8e44ad", "the faster component")}


def _legend_below(ax, **kwargs):
    """Under the axes, where it hides no data."""
    ax.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, **kwargs)


def _case(ax, ds):
    summary = linear_summary(ds)
    for rule in ds.rule.values:
        color, label = RULE_STYLES.get(str(rule), ("0.3", str(rule)))
        run = ds.sel(rule=rule)
        ax.plot(ds.amplitude, run.case_linear_cycles, color=color, lw=1.2, label=f"{label}: linear theory")
        ax.plot(ds.amplitude, run.case_simulated_cycles, "o", color=color, ms=2.5, mfc="none",
                label=f"{label}: simulated")
    if np.isfinite(summary.case_policy_cycles):
        ax.axhline(summary.case_policy_cycles, color="k", lw=1.0, label="trained agent")
    ax.axhline(2150, color="0.5", ls="--", lw=0.8, label="paper's naive push (2150)")
    ax.axhline(summary.case_max_cycles, color="0.75", ls=":", lw=0.8, label="scan's limit")
    ax.set(yscale="log", xlabel="push amplitude, bar",
           ylabel=f"cycles, {summary.x0:g} → {summary.x_target:g} $\\lambda_0$", title="case study")
    _legend_below(ax)
    ax.grid(alpha=0.3, lw=0.5, which="both")


def _cells(ax, ds):
    summary = linear_summary(ds)
    linear, push, policy = (ds[name].values.ravel() for name in ("map_linear_cycles", "map_push_cycles",
                                                                   "map_policy_cycles"))
    both = np.isfinite(linear) & np.isfinite(push) & (linear > 0)
    ax.scatter(linear[both], push[both], s=3, color="#8e44ad", alpha=0.5, lw=0,
               label=f"constant push ({both.sum()} cells)")
    agent = np.isfinite(linear) & np.isfinite(policy) & (linear > 0)
    ax.scatter(linear[agent], policy[agent], s=2, color="k", alpha=0.25, lw=0, label="trained agent")
    span = [np.nanmin(linear[linear > 0]), np.nanmax(linear[np.isfinite(linear)])]
    ax.plot(span, span, color="0.4", lw=0.8, ls="--", label="simulated = linear theory")
    ax.axhline(summary.map_max_cycles, color="0.75", ls=":", lw=0.8, label="map's step limit")
    ax.set(xscale="log", yscale="log", xlabel="linear-theory cycles of the push", ylabel="simulated cycles",
           title=f"map cells ({summary.map_rule.replace('_', ' ')}, {summary.map_amplitude_bar:g} bar)")
    _legend_below(ax, markerscale=3)
    ax.grid(alpha=0.3, lw=0.5, which="both")


def _ratio(fig, ax, ds):
    ratio = np.log10(ds.map_push_cycles / ds.map_linear_cycles.where(ds.map_linear_cycles > 0))
    finite = ratio.values[np.isfinite(ratio.values)]
    limit = max(float(np.abs(finite).max()), 0.1) if finite.size else 1.0
    extent = [float(ds.x_target[0]), float(ds.x_target[-1]), float(ds.x0[0]), float(ds.x0[-1])]
    image = ax.imshow(ratio.values, origin="lower", extent=extent, cmap="RdBu_r",
                      norm=TwoSlopeNorm(0.0, -limit, limit), aspect="auto", interpolation="nearest")
    fig.colorbar(image, ax=ax, label="log$_{10}$(simulated / linear)")
    ax.set(xlabel="target $x_T/\\lambda_0$", ylabel="start $x_0/\\lambda_0$", title="push: simulated / linear")
    ax.text(0.02, 0.98, "white: not compared\n(no arrival)", transform=ax.transAxes, va="top", fontsize=6.5)


@styled
def plot(ds: xr.Dataset) -> Figure:
    """``ds``: the ``evaluate linear-comparison`` Dataset."""
    fig = new_figure(12.0, 4.8)
    case, cells, ratio = fig.subplots(1, 3, width_ratios=[1.1, 1.0, 1.0])
    _case(case, ds)
    _cells(cells, ds)
    _ratio(fig, ratio, ds)
    return fig
