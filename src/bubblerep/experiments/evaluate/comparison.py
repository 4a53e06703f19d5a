"""The controllers side by side: map success, steps and cycles, failures, decision cost, case-study cycles (the
median of the case study's ensemble of starts, with its quartiles and the share of members that reach).

The decision cost is the case study's (one environment, what a controller costs online). The speed
of control is each controller's steps over the direct search's on the direct search's own (smaller)
map's cells (:func:`steps_over_reference`): the direct search takes, each step, the amplitudes that
land closest to the target, so a ratio near 1 is control about as fast as one-step lookahead gets.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from ... import markdown
from .ensemble import summarise
from .evaluation import case_episode
from .evaluation_map import map_summary


def steps_over_reference(ds: xr.Dataset, reference: xr.Dataset) -> xr.DataArray:
    """Per cell of ``reference``'s map: ``ds``'s steps to the target over ``reference``'s.

    Args:
        ds: an evaluation map holding ``reference``'s cells (the 11 x 11 direct-search map is every tenth
            cell of the 101 x 101 map).
        reference: the reference's evaluation map (the direct search's).

    Returns:
        the ratio on the reference's (x0, x_target) cells; NaN where either does not arrive.
    """
    try:
        steps = ds.steps.sel(x0=reference.x0, x_target=reference.x_target, method="nearest", tolerance=1e-9)
    except KeyError:
        raise ValueError(f"the {ds.attrs.get('controller')} map does not hold the reference map's cells") from None
    steps = steps.assign_coords(x0=reference.x0, x_target=reference.x_target)
    ratio = steps.astype(float) / reference.steps.astype(float)
    return ratio.where((steps > 0) & (reference.steps > 0)).rename("steps_over_reference")


def mean_steps_over_reference(ds: xr.Dataset, reference: xr.Dataset) -> tuple[float, int]:
    """The mean of :func:`steps_over_reference` over the cells both reach.

    Args:
        ds: an evaluation map holding ``reference``'s cells.
        reference: the reference's evaluation map.

    Returns:
        (the mean ratio, how many cells both reach).
    """
    ratio = steps_over_reference(ds, reference).values
    both = np.isfinite(ratio)
    return (float(ratio[both].mean()) if both.any() else np.nan), int(both.sum())


def comparison_table(maps: Sequence[xr.Dataset], case: xr.Dataset):
    """The evaluation stage's table: one row per map (its ``controller`` attribute), with the controller's
    case-study cycles beside.

    Args:
        maps: the controllers' evaluation maps (the direct search's, if present, is the speed reference).
        case: the case-study dataset.

    Returns:
        a pandas DataFrame: success, within 15 steps, steps to target, failures, ms per decision, case-study
        cycles and their ratio to the policy's, steps over the direct search's.
    """
    import pandas as pd

    search = next((ds for ds in maps if map_summary(ds).controller == "direct_search"), None)
    step_cycles = case_episode(case).step_cycles

    # the case study's time is an ensemble's (one trajectory is one draw): its median, quartiles, share reached
    ensembles = {name: summarise(case.ensemble_cycles.sel(controller=name).values) for name in case.controller.values}
    case_cycles = {name: e.median if np.isfinite(e.median) else -1 for name, e in ensembles.items()}
    # the online cost: one environment (a map shares the simulations its cells have in common)
    case_seconds = dict(zip(case.controller.values.tolist(), case.seconds_per_decision.values.tolist()))
    policy_cycles = case_cycles.get("policy", -1)
    rows = []
    for ds in maps:
        summary = map_summary(ds)
        name = summary.controller
        reached = ds.steps.values[ds.success.values == 1]
        cycles = case_cycles.get(name, -1)
        speed, cells = mean_steps_over_reference(ds, search) if search is not None else (np.nan, 0)
        rows.append({
            "controller": name, "map_points": int(ds.sizes["x0"]), "max_steps": summary.max_steps,
            "success": summary.success_rate, "success_within_15_steps": summary.success_within_15_steps,
            "mean_steps_to_target": float(reached.mean()) if reached.size else np.nan,
            "median_steps_to_target": float(np.median(reached)) if reached.size else np.nan,
            "mean_cycles_to_target": float(reached.mean() * step_cycles) if reached.size else np.nan,
            "failed_simulations": summary.failed_simulations,
            "ms_per_decision": 1e3 * case_seconds.get(name, np.nan),
            "case_cycles": int(cycles),
            "case_cycles_q1": ensembles[name].q1 if name in ensembles else np.nan,
            "case_cycles_q3": ensembles[name].q3 if name in ensembles else np.nan,
            "case_reached": ensembles[name].reached if name in ensembles else np.nan,
            "case_cycles_unperturbed": ensembles[name].unperturbed if name in ensembles else np.nan,
            "case_ratio_to_policy": cycles / policy_cycles if cycles > 0 and policy_cycles > 0 else np.nan,
            "steps_over_direct_search": speed, "cells_both_reach": cells,
        })
    return pd.DataFrame(rows)


def markdown_table(table) -> str:
    """The evaluation page's comparison table (docs/results/evaluation.md).

    Args:
        table: :func:`comparison_table`'s DataFrame.

    Returns:
        the Markdown table.
    """
    header = ["controller", "map", "success", "within 15 steps", "mean (median) steps to target", "mean cycles",
              "failed sims", "ms per decision, mean over the case study (one env., first call included)",
              "case study 0.05 → 0.25, ensemble: median cycles (quartiles; reached; × policy)",
              "steps / direct search's (cells both reach)"]
    lines = []
    for r in table.itertuples():
        def show(value):
            return f"{value:.0f}" if np.isfinite(value) else "∞"

        reached = f"{show(r.case_cycles_q1)}–{show(r.case_cycles_q3)}; {r.case_reached:.0%}"
        case = (f"{r.case_cycles} ({reached}; {r.case_ratio_to_policy:.1f}×)" if r.case_cycles > 0
                else f"not reached ({reached})")
        lines.append((r.controller, f"{r.map_points}²", f"{r.success:.1%}", f"{r.success_within_15_steps:.1%}",
                      f"{r.mean_steps_to_target:.2f} ({r.median_steps_to_target:.0f})",
                      f"{r.mean_cycles_to_target:.0f}", r.failed_simulations, f"{r.ms_per_decision:.3g}", case,
                      f"{r.steps_over_direct_search:.2f} ({r.cells_both_reach})"))
    return markdown.table(header, lines)
