"""Universal control: the radius study (the direct search and the policies per R0), its dataset and figure,
the universal policy in the robustness stage, and the choice among its seeds."""

import json

import numpy as np
import pytest
import torch
import xarray as xr

from bubblerep.agents.ddpg import DDPG
from bubblerep.agents.policy import export_policy, load_policy
from bubblerep.agents.settings import DDPGSettings
from bubblerep.envs.settings import EnvSettings
from bubblerep.experiments.evaluate.settings import EvaluationSettings
from bubblerep.experiments.robustness.perturbed import robustness
from bubblerep.experiments.robustness.radius_study import (
    radius_maps,
    radius_table,
    universal_dataset,
    universal_markdown,
)
from bubblerep.experiments.robustness.settings import Robustness
from bubblerep.params import ParameterError, Solver, System

SEARCH = EvaluationSettings(search_candidates=2, search_map_points=3)
SMALL = {"eval_grid_points": 2, "eval_max_steps": 2, "radius_levels": [-0.05, 0.05], "amplitude_error_levels": [0.2],
         "position_noise_levels": [0.004], "noise_seeds": [1]}


def _policy(tmp_path, name, observe_radius):
    """An untrained policy file with the config of its env (what the pipeline's policies record)."""
    agent = DDPG(DDPGSettings(hidden_layers=(4,)), 4 if observe_radius else 3, 2, [0.0, 0.0], [1.0, 1.0],
                 torch.device("cpu"))
    return load_policy(export_policy(agent, tmp_path / f"{name}.pt", {"config": {"env": {
        "observe_radius": observe_radius}}}))


def test_the_universal_policy_sees_r0_where_the_nominal_one_sees_positions_only(tmp_path):
    nominal, universal = _policy(tmp_path, "nominal", False), _policy(tmp_path, "universal", True)
    paper = EnvSettings()
    assert not nominal.observation_settings(paper).observe_radius
    assert universal.observation_settings(paper).observe_radius
    assert universal.observation_settings(paper).x_max_over_lambda == paper.x_max_over_lambda  # the window kept
    ds = robustness({"nominal": nominal, "universal": universal}, System(), Solver(), EnvSettings(),
                    Robustness.from_config(SMALL, {}), Robustness.from_config(SMALL, {}).training_ranges({}),
                    threads=1)
    assert list(ds.policy.values) == ["nominal", "universal"] and np.isfinite(ds.success.values).all()


def test_each_radius_map_holds_the_direct_search_first_and_the_policies_on_its_cells(tmp_path):
    policies = {"universal": _policy(tmp_path, "universal", True)}
    maps = [radius_maps(policies, System(), Solver(), EnvSettings(), SEARCH, r, 2, threads=1) for r in (66.0, 54.0)]
    assert list(maps[0].controller.values) == ["direct_search", "universal"]
    assert maps[0].steps.shape == (2, 3, 3) and maps[0].attrs == {"radius_um": 66.0, "max_steps": 2}
    # the diagonal starts on its target: the direct search holds it there in one step
    assert (maps[0].success.sel(controller="direct_search").values[[0, 1, 2], [0, 1, 2]] == 1).all()
    table = radius_table(maps)
    assert list(table.radius_um) == [54.0, 54.0, 66.0, 66.0]  # sorted by R0, the direct search first
    search = table[table.controller == "direct_search"]
    assert (search.steps_over_direct_search == 1.0).all()
    assert table.success.between(0, 1).all()


def test_the_universal_dataset_and_its_figure(tmp_path):
    from bubblerep.plots import universal

    nominal, universal_policy = _policy(tmp_path, "nominal", False), _policy(tmp_path, "universal", True)
    settings = Robustness.from_config(SMALL, {})
    rob = robustness({"nominal": nominal, "universal": universal_policy}, System(), Solver(), EnvSettings(), settings,
                     settings.training_ranges({}), threads=1)
    maps = [radius_maps({"universal": universal_policy, **({"nominal": nominal} if r == 60.0 else {})}, System(),
                        Solver(), EnvSettings(), SEARCH, r, 2, threads=1) for r in (57.0, 60.0, 80.0)]
    ds = universal_dataset(rob, maps)
    np.testing.assert_allclose(ds.grid_radius_um.values, [57.0, 60.0, 63.0])  # 60 (1 -/+ 0.05)
    assert list(ds.controller.values) == ["direct_search", "universal", "nominal"]
    assert np.isnan(ds.map_success.sel(controller="nominal", map_radius_um=80.0))  # it did not play there
    fig = universal.plot(ds)
    assert len(fig.axes) == 2 and fig.axes[1].get_xlim()[1] >= 80.0
    # the page's tables: one column per R0, a dash where a controller did not play
    lines = universal_markdown(ds).splitlines()
    assert lines[2] == "| R0 (µm) | 57 | 60 | 63 |"
    grid_row = next(line for line in lines if line.startswith("| universal policy |"))
    assert grid_row == "| universal policy | " + " | ".join(
        f"{100 * v:.1f} %" for v in ds.grid_success.sel(policy="universal").values) + " |"
    nominal_row = [line for line in lines if line.startswith("| nominal policy |")][-1]
    assert nominal_row.endswith(" | – |") and nominal_row.count(" – ") == 2  # at 60 um only


def test_policy_select_takes_the_best_evaluated_seed_or_the_committed_one(tmp_path, capsys):
    import xarray as xr

    from bubblerep.cli import main

    logs = []
    for seed, success in ((1, 0.8), (2, 0.9)):
        folder = tmp_path / f"seed{seed}"
        folder.mkdir()
        export_policy(DDPG(DDPGSettings(hidden_layers=(4,)), 3, 2, [0, 0], [1, 1], torch.device("cpu")),
                      folder / "policy.pt", {"seed": seed})
        xr.Dataset(attrs={"config": json.dumps({"training": {"seed": seed}}), "best_success": success,
                          "best_mean_steps": 5.0}).to_netcdf(folder / "log.nc")
        logs.append(str(folder / "log.nc"))
    assert main(["policy", "select", "--run", "universal", "--log", *logs, "--out", str(tmp_path / "u.pt")]) == 0
    selection = json.loads((tmp_path / "u.json").read_text())
    assert selection["seed"] == 2 and load_policy(tmp_path / "u.pt").spec["metadata"] == {"seed": 2}
    assert main(["policy", "select", "--committed", str(tmp_path / "seed1" / "policy.pt"), "--out",
                 str(tmp_path / "c.pt")]) == 0
    assert json.loads((tmp_path / "c.json").read_text())["source"] == "committed"


def test_the_universal_run_must_be_a_run_of_the_section():
    with pytest.raises(ParameterError, match="universal_run"):
        Robustness.from_config({"universal_run": "other"}, {})
    assert Robustness.from_config({}, {}).runs["universal"]["env"] == {"observe_radius": True}


def test_a_velocity_map_from_rest_at_another_radius_and_its_figure(tmp_path):
    from bubblerep.cli import main
    from bubblerep.io import load_netcdf
    from bubblerep.plots import universal_velocity

    _policy(tmp_path, "universal", True)
    config = '{"velocity_map": {"pa0_points": 2, "pa1_points": 2, "backend": "cpu"}}'
    outs = []
    for radius in (66.0, 54.0):
        outs.append(tmp_path / f"v{radius:g}.nc")
        assert main(["velocity-map", "--from-rest", "0.05", "--policy", str(tmp_path / "universal.pt"), "--radius",
                     str(radius), "--config-json", config, "--threads", "1", "--no-progress", "--out",
                     str(outs[-1])]) == 0
    maps = [load_netcdf(p) for p in outs]
    assert [ds.attrs["radius_um"] for ds in maps] == [66.0, 54.0]
    np.testing.assert_array_equal(maps[0].attrs["state"], [1.0, 0.0, 0.05, 0.0, 0.0, Solver().h_init_cycles])
    assert not np.array_equal(maps[0].velocity.values, maps[1].velocity.values)  # another bubble, other physics
    titles = [ax.get_title(loc="left") for ax in universal_velocity.plot(maps).axes if ax.get_title(loc="left")]
    assert titles[0].startswith("$R_0$ = 54 µm") and titles[1].startswith("$R_0$ = 66 µm")


def test_from_rest_needs_the_policy_whose_action_is_drawn(tmp_path):
    from bubblerep.cli import main

    assert main(["velocity-map", "--from-rest", "0.05", "--out", str(tmp_path / "v.nc")]) == 2


def test_the_budget_figure_draws_each_radius_of_each_seed(tmp_path):
    from bubblerep.agents.settings import TrainingSettings
    from bubblerep.agents.train import train
    from bubblerep.envs import vector_from_config
    from bubblerep.plots import universal_budget

    logs = []
    for seed in (1, 2):
        env = vector_from_config(1, {"env": {"observe_radius": True}, "randomization": {"radius_relative_spread": 0.1}})
        settings = TrainingSettings(total_env_steps=16, learning_starts=8, eval_every_env_steps=8, eval_grid_points=2,
                                    eval_max_steps=1, eval_radii_um=(54.0, 66.0), seed=seed)
        log = train(env, DDPGSettings(hidden_layers=(4,), batch_size=4), settings, progress=False).log
        log.attrs["config"] = json.dumps({"training": {"seed": seed}})  # what the train command records
        logs.append(log)
    ax = universal_budget.plot(logs).axes[0]
    means = {line.get_label(): line.get_ydata() for line in ax.lines if line.get_label().startswith("$R_0$")}
    assert list(means) == ["$R_0$ = 54 µm", "$R_0$ = 66 µm"]  # one curve per size: the seeds' mean
    for radius, curve in zip((54.0, 66.0), means.values()):
        np.testing.assert_allclose(curve, np.mean([log.eval_success_by_radius.sel(eval_radius_um=radius).values
                                                   for log in logs], axis=0))
    assert len(ax.lines) == 2 * (2 + 1) + 1  # and each seed's own, thin, per size; the 95 % line
    # what ships beside the committed policy (policy episodes) draws the same figure: no per-step series
    from bubblerep.cli import main
    from bubblerep.io import load_netcdf, write_netcdf

    write_netcdf(logs[0], tmp_path / "log.nc")
    assert main(["policy", "episodes", "--log", str(tmp_path / "log.nc"), "--out", str(tmp_path / "seed1.nc")]) == 0
    shipped = load_netcdf(tmp_path / "seed1.nc")
    assert "step" not in shipped.dims
    xr.testing.assert_equal(shipped.eval_success_by_radius, logs[0].eval_success_by_radius)


def test_policy_grid_plays_a_universal_policy_in_the_env_of_its_own_observation(tmp_path, capsys):
    """`bubblerep evaluate policy-grid` on the paper config (R0 not observed) builds the observation the policy
    takes."""
    from bubblerep.cli import main
    from bubblerep.io import load_netcdf

    _policy(tmp_path, "universal", True)
    out = tmp_path / "grid.nc"
    assert main(["evaluate", "policy-grid", "--policy", str(tmp_path / "universal.pt"), "--points", "2",
                 "--max-steps", "1", "--threads", "1", "--out", str(out)]) == 0
    assert dict(load_netcdf(out).sizes) == {"x0": 2, "x_target": 2}
