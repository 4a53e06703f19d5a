"""The agents study's figure: each variant's measure M at every evaluation during training, against the
environment steps (left: the mean over its seeds, their range as a band) and against the run's own clock
(right: each seed alone, since the seeds' clocks differ; a dot at the evaluation its policy was exported from).

M = s * (mean actions over the reached pairs) + (1 - s) * (eval_max_steps + 1) on the 7 x 7 evaluation grid
(:func:`bubblerep.experiments.agents.screening.seed_measure` at the best evaluation); lower is better. The
shipped logs keep no per-step clock, so a run's minutes are spread evenly over its steps.
"""

from __future__ import annotations

import json
from collections.abc import Mapping

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import Figure

from ..experiments.training.jobs import run_minutes
from .curves import band
from .style import new_figure, styled


def measure_curve(log: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """M at each evaluation of a training log.

    Args:
        log: a training log (or its shipped per-episode part).

    Returns:
        (env steps, M) at each evaluation.
    """
    unreached = json.loads(log.attrs["config"])["training"]["eval_max_steps"] + 1
    success = log.eval_success.values
    steps = np.nan_to_num(log.eval_mean_steps.values, nan=0.0)
    return log.eval_step.values, success * steps + (1 - success) * unreached


@styled
def plot(logs: Mapping[str, Mapping[int, xr.Dataset]]) -> Figure:
    """``logs``: variant -> seed -> its training log (the recipe first)."""
    fig = new_figure(9.0, 4.2)
    by_steps, by_clock = fig.subplots(1, 2, sharey=True)
    palette = colormaps["tab10" if len(logs) <= 10 else "tab20"]
    for color, (variant, seeds) in zip(palette(np.arange(len(logs)) % palette.N), logs.items()):
        curves = [measure_curve(log) for log in seeds.values()]
        band(by_steps, curves, color, variant)
        for (steps, m), log in zip(curves, seeds.values()):
            total = json.loads(log.attrs["config"])["training"]["total_env_steps"]  # a job's log.nc or its shipped part
            minutes = steps * run_minutes(log) / total
            by_clock.plot(minutes, m, color=color, lw=0.9, alpha=0.8)
            best = np.flatnonzero(steps == int(log.attrs["best_step"]))[:1]
            by_clock.plot(minutes[best], m[best], "o", color=color, ms=4)
    by_steps.set_xlabel("environment steps")
    by_clock.set_xlabel("the run's own clock, min (one thread)")
    by_steps.set_ylabel("M: expected actions to the target\n(7 × 7 grid, unreached = 16)")
    for ax in (by_steps, by_clock):
        ax.grid(alpha=0.3, lw=0.5)
        ax.set_ylim(0, 16.5)
    fig.legend(*by_steps.get_legend_handles_labels(), loc="outside lower center", ncols=4, fontsize=7,
               title="variant: mean over seeds, band = range (left); each seed, its exported policy's M (right)")
    return fig
