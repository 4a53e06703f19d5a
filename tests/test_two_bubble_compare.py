"""The two_bubbles stage's sets and judgement: the success map's slice of targets, the sets' parts, the policy's
measures against the search's, the case study's configuration, and the control figure."""

import json

import numpy as np
import pytest
import xarray as xr

from bubblerep.envs import two_bubble_config_objects
from bubblerep.experiments.two_bubbles.compare import (
    case_configuration,
    cheapest_matching,
    comparison,
    cost_and_success,
    directions_markdown,
    matching_search_row,
    search_name,
)
from bubblerep.experiments.two_bubbles.sample import configurations, play, target_slice
from bubblerep.experiments.two_bubbles.settings import TwoBubbleStudy
from bubblerep.params import ParameterError

CONFIG = {"env": {"step_cycles": 5}}
OBJECTS = two_bubble_config_objects(CONFIG)
STUDY = TwoBubbleStudy.from_config({"sample_size": 3, "search_chunk": 2, "search_max_steps": 2,
                                    "map_target_points": 3, "map_separation_points": 2}, {})


def test_the_slice_spans_bubble_as_targets_and_the_separations_in_the_starts_order():
    grid = target_slice(OBJECTS, STUDY)
    assert grid.sizes["config"] == 6 and (grid.x0.values == [0.12, 0.15]).all()
    np.testing.assert_allclose(np.unique(grid.target_a), [0.05, 0.125, 0.20])
    np.testing.assert_allclose(grid.x_target.values[:, 1] - grid.x_target.values[:, 0], grid.separation.values)
    assert set(np.round(grid.separation.values, 9)) == {0.01, 0.05}
    task, settings = OBJECTS[3], OBJECTS[2]
    paper = target_slice(OBJECTS, TwoBubbleStudy.from_config({}, {}))  # its grid rounds below 0.01 at one end
    for x_target in paper.x_target.values:  # every configuration's targets a valid reset option
        task.check_pair("x_target", x_target, settings.x_min_over_lambda, settings.x_max_over_lambda)
    flipped = TwoBubbleStudy.from_config({"map_start_over_lambda": [0.15, 0.12], "map_target_points": 2,
                                          "map_separation_points": 2}, {})
    other = target_slice(OBJECTS, flipped)
    assert (other.x_target.values[:, 1] < other.x_target.values[:, 0]).all()
    assert (other.x_target.values >= 0.05).all() and (other.x_target.values <= 0.25).all()


def test_a_set_splits_into_parts_of_search_chunk_and_a_part_beyond_the_last_is_refused():
    whole = configurations(OBJECTS, STUDY, "sample")
    parts = [configurations(OBJECTS, STUDY, "sample", k) for k in range(STUDY.parts("sample"))]
    assert [p.sizes["config"] for p in parts] == [2, 1]
    np.testing.assert_array_equal(np.concatenate([p.x0.values for p in parts]), whole.x0.values)
    with pytest.raises(ParameterError, match="make 2 parts"):
        configurations(OBJECTS, STUDY, "sample", 2)
    with pytest.raises(ParameterError, match="sample or slice"):
        configurations(OBJECTS, STUDY, "grid")


def _played(success, steps, seconds, touching=None):
    n = len(success)
    return xr.Dataset({"x0": (("config", "bubble"), np.zeros((n, 2))),
                       "x_target": (("config", "bubble"), np.tile([0.1, 0.2], (n, 1))),
                       "success": ("config", np.array(success)), "steps": ("config", np.array(steps)),
                       "touching": ("config", np.array(touching or [False] * n))},
                      attrs={"decision_seconds": seconds, "coupling_matters_share": 0.5})


def test_the_policy_is_measured_on_the_configurations_the_search_reaches():
    search = _played([True, True, True, False], [2, 4, 1, 10], 2.0)
    policy = _played([True, False, True, True], [3, 10, 1, 2], 1e-4, touching=[False, True, False, False])
    c = comparison(search, policy)
    assert (c["search_reached"], c["policy_reached"], c["policy_touching"]) == (3, 3, 1)
    assert c["policy_share_of_search"] == pytest.approx(2 / 3)
    assert c["steps_ratio"] == pytest.approx((3 / 2 + 1 / 1) / 2)
    assert c["search_over_policy_cost"] == pytest.approx(2e4)
    assert case_configuration(search, policy) == 0  # of those both reach, the search's longest
    with pytest.raises(ValueError, match="different configurations"):
        comparison(search, policy.assign(x0=policy.x0 + 0.01))


def test_a_search_of_another_task_is_refused_as_the_reference():
    search = _played([True], [2], 2.0)
    policy = _played([True], [3], 1e-4)
    task = {"env": {"step_cycles": 50}, "two_bubbles": {"pair_reward": "worst"}}
    other = {**task, "two_bubbles": {"pair_reward": "mean"}}
    search.attrs["config"], policy.attrs["config"] = json.dumps(task), json.dumps({**task, "figures": {"dpi": 9}})
    assert comparison(search, policy)["search_reached"] == 1  # a section outside the task may differ
    policy.attrs["config"] = json.dumps(other)
    with pytest.raises(ValueError, match="different tasks.*two_bubbles: search .*worst.* vs policy .*mean"):
        comparison(search, policy)


def _grid(success, candidates, phases):
    played = _played(success, [1] * len(success), 1.0)
    played.attrs.update(search_candidates=candidates, search_phases=phases,
                        simulations_per_decision=candidates ** 2 * phases)
    return played


BENCHMARK = {"decision": {"two_bubbles_with_phase": {"simulations_per_decision": 484, "ms": 968.0}},
             "policy_forward": {"two_bubbles_ms": 0.02}, "search_over_policy": {"one_bubble": 3e4}}


def test_the_costed_search_is_the_cheapest_that_reaches_as_many_as_the_policy():
    reference, coarse, coarsest = _grid([1, 1, 1, 0], 11, 4), _grid([1, 1, 0, 0], 5, 2), _grid([1, 0, 0, 0], 3, 2)
    searches = [reference, coarse, coarsest]
    assert cheapest_matching(searches, _played([1, 0, 1, 0], [1] * 4, 1e-4)) is coarse
    assert cheapest_matching(searches, _played([0, 0, 0, 1], [1] * 4, 1e-4)) is coarsest
    assert cheapest_matching(searches, _played([1, 1, 1, 1], [1] * 4, 1e-4)) is None
    row = matching_search_row(searches, _played([1, 0, 1, 0], [1] * 4, 1e-4), BENCHMARK)
    assert (row["matching_search"], row["costed_search"], row["costed_search_reached"]) == ("5x5x2", "5x5x2", 2)
    assert row["benchmark_search_ms_per_decision"] == pytest.approx(50 * 2.0)  # 2 ms a simulated step
    assert row["benchmark_search_over_policy_cost"] == pytest.approx(100.0 / 0.02)
    unmatched = matching_search_row(searches, _played([1, 1, 1, 1], [1] * 4, 1e-4), BENCHMARK)
    assert (unmatched["matching_search"], unmatched["costed_search"]) == ("none", "11x11x4")


def test_each_controllers_cost_is_the_benchmarks_and_its_success_its_play():
    reference, coarse = _grid([1, 1, 1, 0], 11, 4), _grid([1, 0, 0, 0], 3, 2)
    points = cost_and_success([reference, coarse], _played([1, 1, 0, 0], [1] * 4, 1e-4), BENCHMARK)
    assert points == [("3x3x2", pytest.approx(18 * 2.0), 1), ("11x11x4", pytest.approx(968.0), 3),
                      ("policy", 0.02, 2)]


def test_the_directions_table_counts_each_controllers_successes_by_where_the_targets_lie():
    search = _played([True, True, True, False], [1] * 4, 1.0)
    policy = _played([False, True, True, False], [1] * 4, 1e-4)
    shifted = {"x_target": (("config", "bubble"), search.x0.values + np.array([[-.01, -.02], [.01, .02],
                                                                               [.01, -.01], [-.01, -.01]]))}
    path = {"x": (("config", "step", "bubble"), np.stack([search.x0.values, search.x0.values + 0.01], axis=1)),
            "action": (("config", "action_step", "component"), np.tile([0.5, 0.25, 0.0], (4, 1, 1)))}
    moved = {**shifted, **path}
    text = directions_markdown({"search": search.assign(moved), "policy": policy.assign(moved)})
    assert "| both to the left | 2 | 1 | 0.50, 0.25 | +0.0100 | 0 | 0.50, 0.25 | +0.0100 |" in text
    assert "| both to the right | 1 | 1 |" in text and "| one each way | 1 | 1 |" in text


def test_a_search_without_its_grid_recorded_is_named_from_its_config():
    old = _played([True], [1], 1.0)
    old.attrs["config"] = json.dumps({"two_bubbles": {"phase_control": False},
                                      "two_bubbles_study": {"search_candidates": 11, "search_phases": 4}})
    assert search_name(old) == "11x11x1" and search_name(_grid([True], 7, 2)) == "7x7x2"


def test_the_control_figure_renders_the_case_study_and_both_maps():
    from bubblerep.plots.two_bubble_control import plot

    def push(obs, state):
        return np.column_stack([np.full(len(obs), 0.5), np.full(len(obs), 0.3), np.full(len(obs), 0.25)])

    phased = two_bubble_config_objects({**CONFIG, "two_bubbles": {"phase_control": True}})
    sample = play(phased, push, configurations(phased, STUDY, "sample"), 2)
    grid = play(phased, push, configurations(phased, STUDY, "slice"), 2)
    assert sample.x_cycles.shape == (3, 10, 2) and "target_a" in grid
    costs = [("3x3x2", 20.0, 1), ("11x11x4", 900.0, 2), ("policy", 0.02, 1)]
    fig = plot({"search": sample, "policy": sample}, {"search": grid, "policy": grid}, 0, 5, 0.01, costs)
    assert len(fig.axes) >= 5
    cost_axis = next(ax for ax in fig.axes if ax.get_xscale() == "log")
    assert [t.get_text() for t in cost_axis.texts] == ["3x3x2", "11x11x4"]


# the page's blocks: block -> (the set, `two-bubbles table` options, its plays by the names the page gives them)
_LADDER = [(f"search {c}x{c}x{p}", f"ladder/sample_search_{c}x{c}x{p}.nc") for c, p in ((7, 4), (5, 2), (3, 2))]
PAGE_BLOCKS = {
    "sample": ("sample", [], [("search 11x11x4", "sample_search.nc")]),
    "slice": ("slice", [], [("search 11x11x4", "slice_search.nc")]),
    "policy": ("sample", [], [("search 11x11x4", "sample_search.nc"), *_LADDER, ("policy (seed 2)", "sample_play.nc"),
                              ("seed 1", "seeds/sample_play_seed1.nc"), ("seed 3", "seeds/sample_play_seed3.nc"),
                              ("seed 2 at 120 000 steps", "seeds/sample_play_sac_120k_seed2.nc")]),
    "directions": ("sample", ["--by-direction"], [("search", "sample_search.nc"), ("policy", "sample_play.nc")]),
    "slice-policy": ("slice", [], [("search 11x11x4", "slice_search.nc"), ("policy", "slice_play.nc")]),
}


@pytest.mark.parametrize("block", list(PAGE_BLOCKS))
def test_the_pages_blocks_are_the_tables_of_the_committed_plays(block, capsys):
    """docs/results/two-bubbles.md's blocks are `bubblerep two-bubbles table` on the committed plays (the
    search's references, the ladder's, the shipped policy's and its seeds'), and each was played on the paper
    config's task and configurations."""
    from pathlib import Path

    from bubblerep.cli import main
    from bubblerep.config import read_config
    from bubblerep.envs.settings import EnvSettings
    from bubblerep.envs.two_bubble_settings import TwoBubbleTask
    from bubblerep.io import load_netcdf
    from bubblerep.params import Solver

    root = Path(__file__).resolve().parents[1]
    page = (root / "docs" / "results" / "two-bubbles.md").read_text()
    which, options, named = PAGE_BLOCKS[block]
    text = page.split(f"<!-- two-bubbles-{block}: begin -->\n", 1)[1].split(f"<!-- two-bubbles-{block}: end -->")[0]
    plays = {name: root / "docs" / "two_bubbles" / file for name, file in named}
    arguments = [a for name, path in plays.items() for a in ("--play", f"{name}={path}")]
    assert main(["two-bubbles", "table", *options, *arguments]) == 0
    assert capsys.readouterr().out == text
    paper = read_config(root / "config" / "config.yaml")
    study = TwoBubbleStudy.from_config(paper["two_bubbles_study"], paper)
    drawn = configurations(two_bubble_config_objects(paper), study, which)
    for name, path in plays.items():
        recorded = json.loads(load_netcdf(path).attrs["config"])
        for section in (EnvSettings, TwoBubbleTask, Solver):  # the task as the paper config resolves it
            resolved = section.from_dict(paper[section.SECTION]).to_dict()
            assert recorded[section.SECTION] == {key: resolved[key] for key in recorded[section.SECTION]}, name
        np.testing.assert_array_equal(load_netcdf(path).x_target.values, drawn.x_target.values)
