"""Fig. 6: the case study, x0 = 0.05 to x_T = 0.25: position per cycle (top), amplitudes per step (middle), every
controller (bottom); the agent's and the direct search's ensembles (starts 1e-9 λ0 apart) faint behind their
unperturbed runs: one trajectory's time is one draw of a distribution."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from ..experiments.evaluate.ensemble import summarise
from ..experiments.evaluate.evaluation import case_episode
from .fig5 import TITLES
from .style import COMPONENT_COLORS, new_figure, styled

STYLES = {"policy": ("k", "-"), "constant_push": ("#8e44ad", "--"), "linear_feedback": ("#e67e22", "-."),
          "direct_search": ("#16a085", ":")}


ENSEMBLE_SHOWN = ("policy", "direct_search")  # the controllers whose ensemble members are drawn


def _members(ax, ds, name, color):
    """Every ensemble member's trajectory, faint."""
    x = ds.ensemble_x_mean.sel(controller=name).values
    for member in x:
        n = int(np.isfinite(member).sum())
        ax.plot(ds.ensemble_cycle.values[:n], member[:n], color=color, lw=0.5, alpha=0.18, zorder=1)


def _label(ds, name):
    e = summarise(ds.ensemble_cycles.sel(controller=name).values)
    median = f"median {e.median:.0f} ({e.q1:.0f}–{e.q3:.0f})" if np.isfinite(e.q3) else (
        f"median {e.median:.0f}" if np.isfinite(e.median) else "median: not reached")
    return f"{TITLES.get(str(name), name)}: {median}, {e.reached:.0%} of {e.members} reach"


def _position(ax, ds, names, target, tol):
    ax.axhspan(target - tol, target + tol, color="0.85", lw=0, label=f"target ± {tol:g}")
    for name in names:
        run = ds.sel(controller=name)
        color, ls = STYLES.get(str(name), ("0.3", "-"))
        if str(name) in ENSEMBLE_SHOWN:
            _members(ax, ds, name, color)
        n = int(np.isfinite(run.x_mean.values).sum())
        unperturbed = f"{int(run.cycles_needed)} cycles" if run.cycles_needed > 0 else "not reached"
        ax.plot(ds.cycle.values[:n], run.x_mean.values[:n], color=color, ls=ls, lw=1.6, zorder=3,
                label=f"{_label(ds, name)}; unperturbed (bold) {unperturbed}")
    ax.set_ylabel("$x/\\lambda_0$ (cycle mean)")
    # the window and the target, with room above for the legend (a member that misses may drift far beyond)
    ax.set_ylim(0.0, target + 0.2)
    ax.grid(alpha=0.3, lw=0.5)


@styled
def plot(datasets: Sequence[xr.Dataset]) -> Figure:
    """``datasets``: one case-study Dataset (``case_study``); its first controller is the trained policy.

    Top: the policy's and the direct search's trajectories with their ensembles, on the policy's time scale,
    points 1-4 (Fig. 7's states); middle: the policy's amplitudes per step; bottom: every controller, log time.
    """
    ds = datasets[0]
    fig = new_figure(7.0, 8.0)
    top, middle, bottom = fig.subplots(3, 1, height_ratios=[3, 2, 3])
    episode = case_episode(ds)
    target, tol, cycles = episode.x_target, episode.tolerance, episode.step_cycles
    first = str(ds.controller.values[0])
    run = ds.sel(controller=first)
    steps = int(np.isfinite(run.pa.values[:, 0]).sum())
    shown = [name for name in ds.controller.values if str(name) in ENSEMBLE_SHOWN]
    _position(top, ds, shown, target, tol)
    for k, (step, state) in enumerate(zip(ds.point_step.values, ds.point_state.values), start=1):
        cycle, x = (step - 1) * cycles, state[2]
        top.axvline(cycle, color="#c0392b", ls="--", lw=0.8)
        top.annotate(str(k), (cycle, x), xytext=(3, 6), textcoords="offset points", color="#c0392b", fontsize=9)
    spread = summarise(ds.ensemble_cycles.sel(controller=first).values).q3
    top.set_xlim(0, max(steps * cycles, spread if np.isfinite(spread) else 0) * 1.05)
    top.legend(loc="upper left", fontsize=6.5, title="points 1-4: Fig. 7's states; faint: every ensemble member",
               title_fontsize=7, alignment="left")
    edges = np.arange(steps + 1) * cycles
    for j, (label, color) in enumerate((("$P_{A0}$ (25 kHz)", COMPONENT_COLORS["f0"]),
                                         ("$P_{A1}$ (50 kHz)", COMPONENT_COLORS["f1"]))):
        middle.stairs(run.pa.values[:steps, j], edges, color=color, lw=1.5, label=label)
    middle.set_xlim(top.get_xlim())
    # the amplitudes end at 1 bar: the band above holds the legend, over no data
    middle.set_ylim(-0.03, 1.32)
    middle.set_yticks(np.arange(0.0, 1.01, 0.2))
    middle.set_ylabel(f"{TITLES.get(first, first)}\namplitude, bar")
    middle.set_xlabel("acoustic cycle")
    middle.legend(loc="upper right", fontsize=7, ncol=2, borderaxespad=0.2)
    middle.grid(alpha=0.3, lw=0.5)
    _position(bottom, ds, ds.controller.values, target, tol)
    bottom.set_xscale("log")
    bottom.set_xlabel("acoustic cycle (log scale)")
    # above the target band: every controller starts low at the left and ends in the band
    bottom.legend(loc="upper left", fontsize=6.5, title="every controller", title_fontsize=7, alignment="left")
    return fig
