"""The speed of control: a controller's steps over the direct search's on the direct search's cells."""

import numpy as np
import pytest
import xarray as xr

from bubblerep.experiments.evaluate.comparison import (
    comparison_table,
    mean_steps_over_reference,
    steps_over_reference,
)


def constructed_map(name, points, steps):
    axis = np.linspace(0.05, 0.25, points)
    steps = np.asarray(steps)
    return xr.Dataset({"steps": (("x0", "x_target"), steps), "success": (("x0", "x_target"), (steps > 0).astype(int))},
                      coords={"x0": axis, "x_target": axis},
                      attrs={"controller": name, "max_steps": 20, "success_rate": float((steps > 0).mean()),
                             "success_within_15_steps": float(((steps > 0) & (steps <= 15)).mean()),
                             "mean_steps_to_target": float(steps[steps > 0].mean()), "failed_simulations": 0,
                             "seconds": 1.0, "seconds_per_decision": 1e-3})


def test_the_ratio_is_taken_on_the_reference_cells_that_both_reach():
    # the reference is every second cell of a 5 x 5 map (as 11 x 11 of 101 x 101)
    fine = np.arange(1, 26).reshape(5, 5)
    fine[0, 2] = -1  # the controller does not reach this one
    policy = constructed_map("policy", 5, fine)
    search = constructed_map("direct_search", 3, [[1, 2, 3], [4, -1, 2], [1, 1, 1]])
    ratio = steps_over_reference(policy, search)
    expected = np.array([[1 / 1, np.nan, 5 / 3], [11 / 4, np.nan, 15 / 2], [21, 23, 25]])
    np.testing.assert_allclose(ratio.values, expected)
    mean, cells = mean_steps_over_reference(policy, search)
    assert cells == 7 and mean == pytest.approx(np.nanmean(expected))
    with pytest.raises(ValueError, match="does not hold"):
        steps_over_reference(constructed_map("policy", 4, np.ones((4, 4), int)), search)


def test_the_controllers_table_has_the_speed_column():
    search = constructed_map("direct_search", 3, [[1, 2, 3], [4, 2, 2], [1, 1, 1]])
    policy = constructed_map("policy", 5, np.full((5, 5), 2))
    # the case study's ensembles: the policy 300 x 2, 350 x 2 (median 300), the direct search 200 x 3, not reached
    case = xr.Dataset({"cycles_needed": ("controller", [300, 200]),
                       "seconds_per_decision": ("controller", [1e-4, 0.5]),
                       "ensemble_cycles": (("controller", "member"), [[300, 350, 300, 350], [200, 200, -1, 200]])},
                      coords={"controller": ["policy", "direct_search"], "member": np.arange(4)},
                      attrs={"x0": 0.05, "x_target": 0.25, "tolerance": 0.01, "step_cycles": 50, "max_steps": 60})
    table = comparison_table([policy, search], case).set_index("controller")
    assert table.loc["direct_search", "steps_over_direct_search"] == 1.0
    assert table.loc["policy", "steps_over_direct_search"] == pytest.approx(np.mean(2 / np.array([1, 2, 3, 4, 2, 2,
                                                                                                   1, 1, 1])))
    assert table.loc["policy", "cells_both_reach"] == 9
    # the case-study columns are the ensembles' medians, with the spread and the share reached
    assert table.loc["policy", "case_cycles"] == 300 and table.loc["policy", "case_cycles_q3"] == 350
    assert table.loc["direct_search", "case_cycles"] == 200 and table.loc["direct_search", "case_reached"] == 0.75
    assert table.loc["direct_search", "case_cycles_q3"] == 200  # the third quartile still a member that arrived
    assert table.loc["direct_search", "case_ratio_to_policy"] == pytest.approx(200 / 300)
