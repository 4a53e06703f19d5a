"""Universal control (the paper's outlook): the direct search and the policies at each bubble size.

At each R0 of ``robustness.search_radii_um`` the direct search plays its own map (``evaluation.search_map_points``
squared cells, ``robustness.search_max_steps`` actions): it simulates the true bubble, so it is the reference at
every size. Every policy plays the same cells with the same step limit, so the comparison is cell by cell. At
the radii of ``robustness.wide_radii_um`` only the universal policy and the direct search play: whether one
frequency pair serves every size (the paper: "the size of the bubble R0 determines the proper choice of the f0
and f1 frequency components").
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from ... import markdown
from ...controllers import PolicyController
from ...io import cf_attrs
from ..evaluate.comparison import mean_steps_over_reference
from ..evaluate.evaluation import make_controller
from ..evaluate.evaluation_map import evaluation_map, map_summary
from ..evaluate.settings import EvaluationSettings
from .perturbed import observed_by

REFERENCE = "direct_search"


def radius_maps(policies: Mapping[str, Any], system, solver, env_settings, evaluation: EvaluationSettings,
                radius_um: float, max_steps: int, threads: int | None = None) -> xr.Dataset:
    """The direct search and each policy on the direct search's map at one bubble size.

    Args:
        policies: name -> policy (observation -> action in bar), each played in the env of its own observation.
        system, solver, env_settings: the physics (its R0 replaced), the integrator, the ``env`` section.
        evaluation: the ``evaluation`` section (the direct search's candidates and map points).
        radius_um: the bubble's equilibrium radius R0, µm.
        max_steps: the step limit of every episode.
        threads: numba threads.

    Returns:
        dims (controller, x0, x_target), the direct search first: steps to the target (-1: not reached) and
        success; per controller its success rate and mean steps; R0 as an attribute.
    """
    at = system.with_radius(radius_um)
    points = evaluation.search_map_points
    search = make_controller(REFERENCE, at, solver, env_settings, evaluation, threads=threads)
    maps = {REFERENCE: evaluation_map(search, at, solver, env_settings, points, max_steps)}
    for name, policy in policies.items():
        maps[name] = evaluation_map(PolicyController(policy), at, solver, observed_by(policy, env_settings), points,
                                    max_steps)
    first = maps[REFERENCE]
    summaries = [map_summary(ds) for ds in maps.values()]
    dims = ("controller", "x0", "x_target")
    return xr.Dataset(
        {"steps": (dims, np.stack([ds.steps.values for ds in maps.values()]),
                   cf_attrs("1", "actions to the target; -1: not reached")),
         "success": (dims, np.stack([ds.success.values for ds in maps.values()]),
                     cf_attrs("1", "the target was reached")),
         "success_rate": ("controller", [s.success_rate for s in summaries],
                          cf_attrs("1", "share of the cells reached")),
         "mean_steps": ("controller", [s.mean_steps_to_target for s in summaries],
                        cf_attrs("1", "mean actions over the cells reached"))},
        coords={"controller": ("controller", list(maps)), "x0": first.x0, "x_target": first.x_target},
        attrs={"radius_um": float(radius_um), "max_steps": int(max_steps)},
    )


def radius_table(datasets: Sequence[xr.Dataset]):
    """Per bubble size and controller: success, mean steps and steps over the direct search's.

    Args:
        datasets: :func:`radius_maps` at each R0.

    Returns:
        a pandas DataFrame, rows by R0 then controller (the direct search first): ``radius_um``, ``controller``,
        ``success``, ``mean_steps``, ``steps_over_direct_search`` (mean over the cells both reach) and
        ``cells_both_reach``.
    """
    import pandas as pd

    rows = []
    for ds in sorted(datasets, key=lambda d: d.attrs["radius_um"]):
        reference = ds.sel(controller=REFERENCE)
        for name in ds.controller.values:
            one = ds.sel(controller=name)
            ratio, cells = mean_steps_over_reference(one, reference)
            rows.append({"radius_um": float(ds.attrs["radius_um"]), "controller": str(name),
                         "success": float(one.success_rate), "mean_steps": float(one.mean_steps),
                         "steps_over_direct_search": ratio, "cells_both_reach": cells})
    return pd.DataFrame(rows)


def universal_dataset(robustness: xr.Dataset, maps: Sequence[xr.Dataset]) -> xr.Dataset:
    """The universal study in one dataset: the policies on the grid at each R0, and every map at each R0.

    Args:
        robustness: the robustness stage's dataset (its nominal and radius conditions are read).
        maps: :func:`radius_maps` at each R0.

    Returns:
        ``grid_success`` and ``grid_mean_steps`` (policy, grid_radius_um) from the robustness stage's grid,
        ``map_success``, ``map_mean_steps`` and ``steps_over_direct_search`` (controller, map_radius_um) from
        the direct search's maps (NaN where a controller did not play at that R0).
    """
    exact = robustness.perturbation.isin(["nominal", "radius"]).values
    rows = robustness.isel(condition=np.flatnonzero(exact)).sortby("radius_um")
    table = radius_table(maps)
    radii = sorted(set(table.radius_um))
    controllers = list(dict.fromkeys(table.controller))
    by = table.set_index(["controller", "radius_um"])

    def grid(column):
        return np.array([[by[column].get((c, r), np.nan) for r in radii] for c in controllers], float)

    map_dims = ("controller", "map_radius_um")
    return xr.Dataset(
        {"grid_success": (("policy", "grid_radius_um"), rows.success.values,
                          cf_attrs("1", f"share of the {robustness.attrs['grid_points']}^2 grid reaching the target")),
         "grid_mean_steps": (("policy", "grid_radius_um"), rows.mean_steps.values, cf_attrs("1", "mean steps")),
         "map_success": (map_dims, grid("success"),
                         cf_attrs("1", "share of the direct search's map reaching the target")),
         "map_mean_steps": (map_dims, grid("mean_steps"), cf_attrs("1", "mean steps over the cells reached")),
         "steps_over_direct_search": (map_dims, grid("steps_over_direct_search"),
                                      cf_attrs("1", "mean steps over the direct search's, on the cells both reach"))},
        coords={"policy": rows.policy.values,
                "grid_radius_um": ("grid_radius_um", rows.radius_um.values, cf_attrs("um", "R0")),
                "controller": controllers, "map_radius_um": ("map_radius_um", radii, cf_attrs("um", "R0"))},
        attrs={"grid_points": int(robustness.attrs["grid_points"]),
               "grid_max_steps": int(robustness.attrs["max_steps"]), "map_points": int(maps[0].sizes["x0"]),
               "map_max_steps": int(maps[0].attrs["max_steps"])},
    )


def universal_markdown(ds: xr.Dataset) -> str:
    """The universal-control page's two tables: success on the grid at each R0 (the policies, from the
    robustness stage), then on the direct search's own map at each R0 (every controller that played there,
    the mean steps over the direct search's beside the universal policy's success).

    Args:
        ds: :func:`universal_dataset`'s dataset (or ``universal.nc`` read back).

    Returns:
        the Markdown, each table under a line naming its grid.
    """
    def row(name, values, fmt="{:.1f} %", scale=100.0):
        return markdown.table_line([name, *("–" if np.isnan(v) else fmt.format(scale * v) for v in values)])

    def header(radii):
        return markdown.table(["R0 (µm)", *(f"{r:g}" for r in radii)], []).rstrip("\n").split("\n")

    grid_radii, map_radii = ds.grid_radius_um.values, ds.map_radius_um.values
    lines = [f"On the {ds.attrs['grid_points']} × {ds.attrs['grid_points']} grid ({ds.attrs['grid_max_steps']} "
             "steps), success:", "", *header(grid_radii)]
    lines += [row(f"{p} policy", ds.grid_success.sel(policy=p).values) for p in ds.policy.values]
    lines += ["", f"On the direct search's {ds.attrs['map_points']} × {ds.attrs['map_points']} map at each R0 "
              f"({ds.attrs['map_max_steps']} steps), success, and the mean steps over the direct search's on the "
              "cells both reach:", "", *header(map_radii)]
    for c in ds.controller.values:
        lines.append(row("direct search" if c == REFERENCE else f"{c} policy", ds.map_success.sel(controller=c).values))
        if c != REFERENCE:
            ratio = ds.steps_over_direct_search.sel(controller=c).values
            lines.append(row("… its steps over the direct search's", ratio, "{:.2f}", 1.0))
    return "\n".join(lines) + "\n"
