"""Robustness: success against the level of each perturbation, per policy (nominal, robust, universal)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .style import new_figure, styled

PANELS = (("radius", "bubble radius R0: relative change"), ("amplitude_error", "amplitude error (half-width)"),
          ("position_noise", "position noise, std ($\\lambda_0$)"), ("combined", "all at once, at a run's ranges"))
# the combined panel's conditions, in order: the exact model, then all perturbations at each training run's ranges
COMBINED = {"nominal": "exact\nmodel", "combined": "robust\nrun's", "combined_universal": "universal\nrun's"}
POLICY_STYLES = {"nominal": ("0.35", "o", "nominal policy (exact model)"),
                 "robust": ("#c0392b", "s", "robust policy (randomised training)"),
                 "universal": ("#2471a3", "D", "universal policy (observes R0)")}


def _spread(groups):
    """(mean, min, max) of each group of success values."""
    return (np.array([np.mean(g) for g in groups]), np.array([np.min(g) for g in groups]),
            np.array([np.max(g) for g in groups]))


def _combined(ds, policy):
    """(condition labels, mean, min, max) of the success in the combined panel's conditions present."""
    run = ds.sel(policy=policy)
    names = [name for name in COMBINED if (run.perturbation == name).any()]
    values = [run.success.values[(run.perturbation == name).values] for name in names]
    return (np.array([COMBINED[name] for name in names]), *_spread(values))


def _levels(ds, policy, perturbation):
    """(levels, mean, min, max) of the success, the nominal condition as level 0."""
    run = ds.sel(policy=policy)
    rows = [(0.0, float(run.success.values[(run.perturbation == "nominal").values][0]))]
    mask = (run.perturbation == perturbation).values
    rows += list(zip(run.level.values[mask], run.success.values[mask]))
    levels = np.array(sorted({lvl for lvl, _ in rows}))
    values = [[s for lvl, s in rows if lvl == level] for level in levels]
    return (levels, *_spread(values))


@styled
def plot(ds: xr.Dataset) -> Figure:
    """``ds``: the ``bubblerep robustness`` Dataset."""
    fig = new_figure(11.0, 3.4)
    axes = fig.subplots(1, len(PANELS), sharey=True)
    for ax, (perturbation, label) in zip(axes, PANELS):
        for policy in ds.policy.values:
            color, marker, name = POLICY_STYLES.get(str(policy), ("0.5", "^", str(policy)))
            levels, mean, lo, hi = (_combined(ds, policy) if perturbation == "combined"
                                    else _levels(ds, policy, perturbation))
            ax.errorbar(levels, mean, yerr=[mean - lo, hi - mean], color=color, marker=marker, ms=4, lw=1.2,
                        capsize=2, label=name)
        ax.axhline(0.9, color="0.6", ls="--", lw=0.8)
        ax.set(xlabel=label, ylim=(0.0, 1.02))
        ax.grid(alpha=0.3, lw=0.5)
    axes[0].set_ylabel(f"success on the {ds.attrs['grid_points']}$^2$ grid ({ds.attrs['max_steps']} steps)")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.suptitle("bars: the range over noise seeds; dashed: 90 %", fontsize=8, x=0.99, ha="right")
    return fig
