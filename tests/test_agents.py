"""The agents study's screening (docs/results/agents.md): the plan's measure M, P(variant > recipe) and the pick."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from bubblerep.experiments.agents.screening import RECIPE, pick_variant, screening_table, seed_measure

ROOT = Path(__file__).resolve().parents[1]
SEEDS = ROOT / "docs" / "sweep" / "seeds"


def _log(success: float, mean_steps: float, minutes: float = 20.0, eval_max_steps: int = 15) -> xr.Dataset:
    return xr.Dataset(attrs={"best_success": success, "best_mean_steps": mean_steps, "seconds_updates": 60 * minutes,
                             "config": json.dumps({"training": {"eval_max_steps": eval_max_steps}})})


def test_m_counts_an_unreached_pair_as_one_action_over_the_limit():
    assert seed_measure(_log(1.0, 4.0)) == 4.0
    assert seed_measure(_log(0.5, 4.0)) == pytest.approx(0.5 * 4 + 0.5 * 16)
    assert seed_measure(_log(0.0, np.nan, eval_max_steps=11)) == 12.0
    with pytest.raises(ValueError, match="never evaluated"):
        seed_measure(xr.Dataset())


def test_fewer_actions_than_every_recipe_seed_is_p_one_and_the_pick():
    logs = {RECIPE: {s: _log(1.0, 5.0 + s) for s in (1, 2, 3)},
            "fast": {1: _log(1.0, 4.0), 2: _log(1.0, 4.5)},
            "slow": {1: _log(0.8, 7.0), 2: _log(0.7, 7.0)}}
    table = screening_table(logs, resamples=200).set_index("variant")
    assert table.loc["fast", "p_above_recipe"] == 1.0 and table.loc["slow", "p_above_recipe"] == 0.0
    assert table.loc["slow", "worst"] == pytest.approx(0.7 * 7 + 0.3 * 16)
    assert table.loc["fast", "minutes"] == pytest.approx(20.0)
    assert pick_variant(table.reset_index()) == "fast"


def test_a_tie_goes_to_the_cheaper_variant_and_none_above_half_picks_none():
    logs = {RECIPE: {1: _log(1.0, 6.0), 2: _log(1.0, 7.0)},
            "dear": {1: _log(1.0, 4.0), 2: _log(1.0, 4.0)},
            "cheap": {1: _log(1.0, 5.0, minutes=10.0), 2: _log(1.0, 5.0, minutes=10.0)}}
    assert pick_variant(screening_table(logs, resamples=200)) == "cheap"
    worse = {RECIPE: logs[RECIPE], "worse": {1: _log(1.0, 8.0)}}
    assert pick_variant(screening_table(worse, resamples=200)) is None
    with pytest.raises(ValueError, match="no 'recipe'"):
        screening_table({"worse": worse["worse"]})


def test_the_command_scores_shipped_seeds_and_keeps_only_the_screenings():
    proc = subprocess.run([sys.executable, "-m", "bubblerep", "agents", "screening", "--study", str(SEEDS),
                           "--recipe", str(SEEDS / "tanh_256_256"), "--variants", "relu_256_256_256",
                           f"relu3={SEEDS / 'relu_256_256_256'}", "--seeds", "1", "2"],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    import re

    first, runs = [part for part in re.split(r"\n\s*\n", proc.stdout) if part.strip()][1:3]  # variants', runs'
    runs = runs.strip()
    rows = [line for line in first.splitlines() if line.startswith("| `")]
    assert len(rows) == 3 and len(runs.splitlines()) == 2 + 5 + 2 + 2  # header, the recipe's 5, 2 + 2
    assert "| 5 |" in rows[0] and all("| 2 |" in row for row in rows[1:])
    same = [rows[k].replace("**", "").split("|")[3:6] for k in (1, 2)]
    assert same[0] == same[1]  # the same seeds' M, mean and worst under either name
    cross = subprocess.run([sys.executable, "-m", "bubblerep", "agents", "screening", "--study", str(SEEDS),
                            "--recipe", str(SEEDS / "tanh_256_256"), "--variants", "relu_256_256_256",
                            f"relu3={SEEDS / 'relu_256_256_256'}", "--seeds", "1", "2", "--not-candidates", "relu3"],
                           capture_output=True, text=True, cwd=ROOT)
    rows = [line for line in cross.stdout.splitlines() if line.startswith("| `relu")]
    assert "| 2 |" in rows[0] and "| 5 |" in rows[1]  # a cross-check keeps every seed it has
    missing = subprocess.run([sys.executable, "-m", "bubblerep", "agents", "screening", "--study", str(SEEDS),
                              "--recipe", str(SEEDS / "tanh_256_256"), "--variants", "nothing_here"],
                             capture_output=True, text=True, cwd=ROOT)
    assert missing.returncode == 2 and "no finished seed of nothing_here" in missing.stderr


@pytest.mark.parametrize("block, nth", [("agents-screening", 0), ("agents-chosen", 1)])
def test_the_agents_page_shows_the_screening_of_the_shipped_runs(block, nth):
    """The tables of docs/results/agents.md are the output of the commands the page names (the screening, then the
    chosen variant's every seed), on the shipped runs."""
    import re
    import shlex

    page = (ROOT / "docs" / "results" / "agents.md").read_text()
    table = page.split(f"<!-- {block}: begin -->\n", 1)[1].split(f"<!-- {block}: end -->", 1)[0]
    command = re.findall(r"`(bubblerep agents screening [^`]*)`", page)[nth]
    proc = subprocess.run([sys.executable, "-m", "bubblerep", *shlex.split(command)[1:], "--config",
                           "config/config.yaml"], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert table.strip() == proc.stdout[proc.stdout.index("| variant"):].strip()


def test_relu3s_screening_seeds_are_the_five_seed_studys_jobs():
    """The page scores relu3 by the five-seed study's relu_256_256_256 seeds 1-2: the same resolved job config."""
    from bubblerep.config import read_config, validate_config
    from bubblerep.experiments.training.runs import resolved_job_config
    from bubblerep.io import load_netcdf

    raw = read_config(ROOT / "config" / "config.yaml")
    study = validate_config(raw).agents
    for seed in (1, 2):
        shipped = json.loads(load_netcdf(SEEDS / "relu_256_256_256" / f"seed{seed}" / "episodes.nc").attrs["config"])
        assert resolved_job_config(shipped) == resolved_job_config(study.run_config(raw, "relu3", seed))


def test_the_figure_draws_every_variant_over_steps_and_clock():
    from bubblerep.experiments.training.jobs import shipped_logs
    from bubblerep.plots.agents import measure_curve, plot

    logs = {RECIPE: shipped_logs(SEEDS, ["tanh_256_256"])["tanh_256_256"]}
    steps, m = measure_curve(logs[RECIPE][1])
    assert m[-1] == pytest.approx(seed_measure(logs[RECIPE][1])) and steps[-1] == 60_000  # seed 1's best: the last
    fig = plot(logs)
    by_steps, by_clock = fig.axes[:2]
    assert len(by_clock.lines) == 2 * 5 and by_steps.get_xlabel() == "environment steps"


def test_point_1_of_the_shipped_policy_is_the_velocity_maps():
    """Fig. 7's point 1 through the goals' path equals the maps stage's committed summary (the paper run): the shipped
    case-study policy's action from rest at 0.05 and its velocity, to the solver's tolerance."""
    import csv

    from bubblerep.agents.policy import load_policy
    from bubblerep.config import read_config, validate_config
    from bubblerep.experiments.agents.goals import point1_velocity

    cfg = validate_config(read_config(ROOT / "config" / "config.yaml"))
    with (ROOT / "docs" / "velocity_maps" / "summary.csv").open() as f:
        row = next(r for r in csv.DictReader(f) if r["point"] == "1")
    policy = load_policy(ROOT / "models" / "case_study_policy.pt")
    action, velocity = point1_velocity(policy, cfg.system, cfg.solver, cfg.env, 0.05, 0.25)
    np.testing.assert_allclose(action, [float(row["agent_pa0_bar"]), float(row["agent_pa1_bar"])], rtol=1e-4,
                               atol=1e-8)
    assert velocity == pytest.approx(float(row["agent_velocity"]), rel=1e-4)


def test_the_goals_of_a_policy_on_a_tiny_map(tmp_path):
    import pandas as pd

    from bubblerep.agents.policy import load_policy
    from bubblerep.config import read_config, validate_config
    from bubblerep.experiments.agents.goals import goals_from_table, goals_markdown, goals_table, measure_goals
    from bubblerep.experiments.evaluate.evaluation import make_controller
    from bubblerep.experiments.evaluate.evaluation_map import evaluation_map
    from bubblerep.experiments.evaluate.settings import EvaluationSettings

    raw = read_config(ROOT / "config" / "config.yaml")
    cfg = validate_config(raw)
    evaluation = EvaluationSettings.from_dict({**cfg.evaluation.to_dict(), "search_candidates": 2,
                                               "case_ensemble_members": 2, "case_max_steps": 8})
    search = make_controller("direct_search", cfg.system, cfg.solver, cfg.env, evaluation)
    search_map = evaluation_map(search, cfg.system, cfg.solver, cfg.env, 2, 3)
    policy = load_policy(ROOT / "models" / "case_study_policy.pt")
    goals = measure_goals(policy, cfg.system, cfg.solver, cfg.env, evaluation, search_map, 0.0006365,
                          grid_points=2, grid_steps=3)
    assert 0 <= goals.grid_success <= 1 and goals.case_members == 2 and 0 <= goals.case_reached <= 2
    assert goals.cells_both_reach + goals.cells_search_only <= 4
    assert goals.point1_over_optimum == pytest.approx(0.00033918 / 0.0006365, rel=1e-3)
    rows = {"recipe": goals, "sac_seed1": goals}
    assert "| sac_seed1 (shipped) |" in goals_markdown(rows, "sac_seed1") and "| recipe |" in goals_markdown(rows)
    table = goals_table(rows, "sac_seed1")
    assert table.shipped.tolist() == [False, True] and table.point1_pa0_bar[1] == goals.point1_action_bar[0]
    assert table.grid_success[0] == goals.grid_success and table.case_members[1] == 2
    table.to_csv(tmp_path / "goals.csv", index=False)
    again, shipped = goals_from_table(pd.read_csv(tmp_path / "goals.csv"))
    assert shipped == "sac_seed1" and goals_markdown(again, shipped) == goals_markdown(rows, "sac_seed1")


def test_the_chosen_and_the_cross_check_must_be_runs_of_the_study():
    from bubblerep.experiments.agents.settings import AgentsStudy
    from bubblerep.params import ParameterError

    runs = {"td3": {"agent": {"algorithm": "td3"}}}
    assert AgentsStudy.from_config({"runs": runs, "chosen": "td3"}, {}).chosen == "td3"
    for key in ("chosen", "cross_check"):
        with pytest.raises(ParameterError, match=f"agents.{key} = 'ppo' is not one of its runs: td3"):
            AgentsStudy.from_config({"runs": runs, key: "ppo"}, {})


def test_the_agents_page_shows_the_committed_goals_and_they_are_the_csvs():
    """The goals block of docs/results/agents.md is agents_goals's table (docs/agents/goals.md), which is the
    committed CSV's (the claims' source) written again."""
    import pandas as pd

    from bubblerep.experiments.agents.goals import goals_from_table, goals_markdown

    page = (ROOT / "docs" / "results" / "agents.md").read_text()
    block = page.split("<!-- agents-goals: begin -->\n", 1)[1].split("<!-- agents-goals: end -->", 1)[0]
    committed = (ROOT / "docs" / "agents" / "goals.md").read_text()
    assert block == committed
    assert committed == goals_markdown(*goals_from_table(pd.read_csv(ROOT / "docs" / "agents" / "goals.csv"))) + "\n"
