"""How fast a policy controls: its steps over the direct search's on the direct search's map, and the case study.

The learning study scores every trained policy this way (``bubblerep evaluate policy-speed``), beside its
success on the grid; the evaluation stage's table does the same for the case-study policy
(:mod:`bubblerep.experiments.evaluate.comparison`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ...controllers import PolicyController
from ...io import cf_attrs
from .comparison import mean_steps_over_reference, steps_over_reference
from .evaluation import run_episode
from .evaluation_map import evaluation_map, map_summary
from .settings import EvaluationSettings


def control_speed(policy, system, solver, env_settings, evaluation: EvaluationSettings,
                  reference: xr.Dataset) -> xr.Dataset:
    """The policy on ``reference``'s map (its cells and step limit) and on the case study.

    Args:
        policy: the policy (observation -> action in bar).
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        evaluation: the ``evaluation`` section (the case study's start, target and step limit).
        reference: the direct search's evaluation map.

    Returns:
        the policy's steps and their ratio to the reference's per cell; as attributes (read by
        :func:`speed_summary`) the mean ratio over the cells both reach, the case study's cycles (-1: not
        reached within ``evaluation.case_max_steps``) and the grid success.
    """
    controller = PolicyController(policy)
    points, max_steps = int(reference.sizes["x0"]), map_summary(reference).max_steps
    grid = evaluation_map(controller, system, solver, env_settings, points, max_steps)
    if not (np.allclose(grid.x0, reference.x0) and np.allclose(grid.x_target, reference.x_target)):
        raise ValueError("the reference map's cells are not the env window's grid: another env section?")
    ratio = steps_over_reference(grid, reference)
    mean, cells = mean_steps_over_reference(grid, reference)
    case = run_episode(controller, system, solver, env_settings, evaluation.case_x0_over_lambda,
                       evaluation.case_x_target_over_lambda, evaluation.case_max_steps)
    case_cycles = case["steps"] * env_settings.step_cycles if case["success"] else -1
    dims = ("x0", "x_target")
    return xr.Dataset(
        {"steps": (dims, grid.steps.values, cf_attrs("1", "the policy's steps to the target; -1: not reached")),
         "reference_steps": (dims, reference.steps.values, cf_attrs("1", "the reference's steps; -1: not reached")),
         "steps_over_reference": (dims, ratio.values, cf_attrs("1", "policy steps / reference steps; NaN: one of "
                                                              "them does not arrive"))},
        coords={"x0": reference.x0, "x_target": reference.x_target},
        attrs={"reference": map_summary(reference).controller, "max_steps": max_steps,
               "grid_success": map_summary(grid).success_rate, "mean_steps_over_reference": mean,
               "cells_both_reach": cells, "case_cycles": int(case_cycles), "case_steps": int(case["steps"]),
               "case_max_steps": evaluation.case_max_steps, "x0": evaluation.case_x0_over_lambda,
               "x_target": evaluation.case_x_target_over_lambda},
    )


@dataclass(frozen=True)
class SpeedSummary:
    """What a speed-of-control dataset's attributes say (written by :func:`control_speed`)."""

    mean_steps_over_reference: float  # mean over the cells both reach of the policy's steps / the reference's
    cells_both_reach: int
    case_cycles: float                # the case study's acoustic cycles; NaN: not reached
    grid_success: float               # the policy's success on the reference's cells
    reference: str                    # the reference map's controller
    x0: float                         # the case study's start, lambda0
    x_target: float                   # its target, lambda0


def speed_summary(ds: xr.Dataset) -> SpeedSummary:
    """The summary of a :func:`control_speed` (``evaluate policy-speed``) dataset.

    Args:
        ds: what :func:`control_speed` returned (or its NetCDF file, opened).

    Returns:
        the mean steps over the reference's, the cells both reach, the case-study cycles (NaN: not
        reached) and the grid success.
    """
    a = ds.attrs
    cycles = float(a["case_cycles"])
    return SpeedSummary(mean_steps_over_reference=float(a["mean_steps_over_reference"]),
                        cells_both_reach=int(a["cells_both_reach"]), case_cycles=cycles if cycles > 0 else np.nan,
                        grid_success=float(a["grid_success"]), reference=str(a["reference"]), x0=float(a["x0"]),
                        x_target=float(a["x_target"]))
