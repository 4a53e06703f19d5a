"""A tiny end-to-end run of the Snakemake DAG in a temporary folder, and its rerun behaviour (the slow tier)."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from bubblerep.agents.settings import DDPGSettings
from bubblerep.io import load_netcdf
from bubblerep.params import Solver

ROOT = Path(__file__).resolve().parents[1]
PAPER = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
TINY = {  # the paper config's solver and optimizer (run in its own folder, the run reads no config/config.yaml)
    "run_name": "tiny",
    "solver": {"method": PAPER["solver"]["method"]},
    "bifurcation": {"pa1_bar": [0.1], "pa0_steps": 3, "x0_over_lambda": [0.1, 0.15], "transient_cycles": 6,
                    "recorded_cycles": 3},
    "linear_theory": {"points": 41},
    "figures": {"dpi": 50},
    "agent": {"hidden_layers": [16, 16], "batch_size": 16, "fused_adam": PAPER["agent"]["fused_adam"]},
    "training": {"total_env_steps": 64, "num_envs": 4, "learning_starts": 32, "eval_every_env_steps": 32,
                 "eval_grid_points": 2, "eval_max_steps": 2, "checkpoint_every_env_steps": 32,
                 "policy_selection": "best"},
    "ablation": {"seeds": [1], "eval_grid_points": 2, "eval_max_steps": 2,
                 "runs": {"a": {}, "b": {"agent": {"success_end": "bootstrap"}}}},
    "sweep": {"runs": {"relu_8": {"agent": {"hidden_layers": [8], "activation": "relu"}},
                       "relu_16_16": {"agent": {"activation": "relu"}},
                       "tanh_16_16": {"agent": {"activation": "tanh"}, "seeds": [1, 2]}},
              "case_study": "tanh_16_16", "eval_grid_points": 2, "eval_max_steps": 2},
    "evaluation": {"map_points": 2, "max_steps": 2, "push_pa_start_bar": 0.14, "push_pa_stop_bar": 0.2,
                   "push_pa_steps": 2, "push_max_steps": 2, "search_candidates": 2, "search_map_points": 2,
                   "case_max_steps": 3, "case_ensemble_members": 3},
    "velocity_map": {"pa0_points": 3, "pa1_points": 2, "backend": "cpu", "ensemble_members": 2, "ensemble_points": 2},
    "chaos": {"pa_points": 2, "grid_points": 2, "grid_max_steps": 2},  # the 21 x 21 grid alone took 3 minutes
    "sweep_statistics": {"seeds": [1, 2], "bootstrap_resamples": 200, "curve_points": 11},
    "robustness": {"eval_grid_points": 2, "eval_max_steps": 2, "radius_levels": [0.05], "amplitude_error_levels": [0.1],
                   "position_noise_levels": [0.002], "noise_seeds": [1], "search_radii_um": [57.0],
                   "wide_radii_um": [70.0], "search_max_steps": 2},
    "agents": {"seeds": [1], "cross_check": "sb3_ddpg", "chosen": "sac", "eval_grid_points": 2, "eval_max_steps": 2,
               "runs": {"ppo": {"agent": {"algorithm": "ppo", "rollout_steps": 8}},
                        "sac": {"agent": {"algorithm": "sac"}},
                        "rppo": {"agent": {"algorithm": "recurrent_ppo", "rollout_steps": 8}},
                        "sb3_ddpg": {"agent": {"algorithm": "sb3_td3"}},
                        "demos": {"env": {"max_episode_steps": 2},  # the search's episodes: 2 steps, 121 sims each
                                  "training": {"demonstrations": "direct_search", "demonstration_episodes": 2}}}},
    "two_bubbles": {"phase_control": True},
    "two_bubbles_study": {"seeds": [1], "sample_size": 2, "search_chunk": 1, "search_max_steps": 2,
                          "search_candidates": 2, "search_phases": 2, "ladder_candidates": [2],
                          "ladder_phases": [1], "map_target_points": 2,
                          "map_separation_points": 2, "drift_separations_over_lambda": [0.024],
                          "drift_pa0_bar": [0.0], "drift_pa1_bar": [0.01]},
}
TARGETS = ("all", "learning_ablation", "sweep_statistics", "universal", "agents", "agents_goals", "agents_beside",
           "two_bubbles")
pytestmark = pytest.mark.slow  # every test here runs Snakemake; most need the tiny run (about 3 minutes)


def snakemake(workdir: Path, config: dict, *args: str, package: Path | None = None) -> subprocess.CompletedProcess:
    """Run Snakemake on ``config`` in ``workdir``; ``package``: a folder holding another copy of bubblerep."""
    configfile = workdir / "config.yaml"
    configfile.write_text(yaml.safe_dump(config))
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir),
           "--configfile", str(configfile), "--cores", "2", *args]
    env = {**os.environ, "PYTHONPATH": str(package)} if package else None
    return subprocess.run(cmd, capture_output=True, text=True, timeout=900, env=env)


def planned(workdir: Path, config: dict, *targets: str, package: Path | None = None) -> list[tuple[str, str, str]]:
    """(output file, rule, status) of every output Snakemake would make (``--summary``: the dry run's job
    listing shows the rules' messages, not their names and outputs)."""
    proc = snakemake(workdir, config, "--summary", *targets, package=package)
    assert proc.returncode == 0, proc.stderr[-2000:]
    rows = [line.split("\t") for line in proc.stdout.splitlines()[1:] if line.count("\t") >= 3]
    return [(row[0], row[2], row[-2]) for row in rows if row[-1] != "no update"]


def jobs_to_run(proc: subprocess.CompletedProcess) -> set[str]:
    """Rule names of the dry run's job-stats table."""
    table = proc.stdout.split("Job stats:", 1)[1].split("total", 1)[0]
    return set(re.findall(r"^(\w+)\s+\d+\s*$", table, flags=re.M))


@pytest.fixture(scope="module")
def workdir(tiny_run):
    return tiny_run  # conftest.py: the tiny run, once per session (the SLURM test compares against it too)


def test_tiny_run_renders_both_figures(workdir):
    for stem in ("fig1_linear_theory", "fig2_bifurcation"):
        for ext in ("png", "pdf"):
            assert (workdir / "figures" / "tiny" / f"{stem}.{ext}").stat().st_size > 1000
    ds = load_netcdf(workdir / "results" / "tiny" / "bifurcation" / "pa1_0.100bar.nc")
    assert dict(ds.x_mean.sizes) == {"pa0": 3, "x0": 2, "cycle": 3}
    assert list(ds.cycle.values) == [6, 7, 8]
    assert (ds.status == 0).all() and ds.x_mean.notnull().all()
    assert ds.pa0.attrs["units"] == "bar" and "config_hash" in ds.attrs
    assert (workdir / "logs" / "tiny" / "bifurcation" / "pa1_0.100bar.log").exists()


def test_the_paper_configs_solver_and_optimizer_reach_every_stage(workdir):
    """The tiny run is given config/config.yaml's solver.method and agent.fused_adam (non-defaults):
    every result that integrated the model or trained a network says so in its provenance."""
    method, fused = PAPER["solver"]["method"], PAPER["agent"]["fused_adam"]
    assert (method, fused) != (Solver().method, DDPGSettings().fused_adam)  # else this test proves nothing
    solved, trained = set(), set()
    for path in (workdir / "results" / "tiny").rglob("*.nc"):
        config = json.loads(load_netcdf(path).attrs["config"])
        stage = path.relative_to(workdir / "results" / "tiny").parts[0]
        if "solver" in config:
            assert config["solver"]["method"] == method, path
            solved.add(stage)
        if "hidden_layers" in config.get("agent", {}):
            assert config["agent"]["fused_adam"] == fused, path
            trained.add(stage)
    assert solved >= {"bifurcation", "train", "ablation", "evaluate", "velocity_maps", "robustness"}, solved
    assert trained >= {"train", "ablation", "robustness"}, trained


def test_second_dry_run_has_nothing_to_do(workdir):
    proc = snakemake(workdir, TINY, "-n", *TARGETS)
    assert proc.returncode == 0
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_changed_bifurcation_key_reruns_only_bifurcation_and_fig2(workdir):
    changed = {**TINY, "bifurcation": {**TINY["bifurcation"], "transient_cycles": 7}}
    proc = snakemake(workdir, changed, "-n", "fig1", "fig2")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert jobs_to_run(proc) == {"bifurcation", "fig2"}


@pytest.mark.parametrize("cores, threads", [(2, "1"), (4, "2")])
def test_parallel_stages_run_on_one_thread_on_two_cores(tmp_path, cores, threads):
    configfile = tmp_path / "config.yaml"
    configfile.write_text(yaml.safe_dump(TINY))
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory",
                           str(tmp_path), "--configfile", str(configfile), "--cores", str(cores), "-n", "-p", "fig7"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    velocity = [line for line in proc.stdout.splitlines() if " velocity-map " in line]
    assert velocity and all(line.split("--threads ")[1].split()[0] == threads for line in velocity)


def test_execution_keys_rerun_nothing(workdir):
    changed = {**TINY, "env": {"threads": 2}, "training": {**TINY["training"], "checkpoint_every_env_steps": 8},
               "velocity_map": {**TINY["velocity_map"], "backend": "auto"}}
    proc = snakemake(workdir, changed, "-n", *TARGETS)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Nothing to be done" in proc.stdout + proc.stderr


@pytest.mark.parametrize("command, stages, untouched", [
    # (the learning study's speed reruns too: it is measured against the direct search's map)
    ("evaluate", {"push_scan", "evaluation_map", "case_study", "controllers_table", "linear_comparison",
                  "policy_grid", "policy_speed"},
     {"train", "case_study_seeds", "sweep_summary", "sweep_figure", "bifurcation", "linear_theory", "linear_drift"}),
    ("physics", {"linear_theory", "linear_drift", "bifurcation"},
     {"train", "policy_grid", "evaluation_map", "case_study", "push_scan", "velocity_map", "robustness_stage"}),
])
def test_an_edit_of_one_command_module_reruns_only_its_stages(workdir, tmp_path, command, stages, untouched):
    """The rules hash their own command module (bubblerep/cli/COMMAND.py), not the others'."""
    package = tmp_path / "bubblerep"
    shutil.copytree(ROOT / "src" / "bubblerep", package, ignore=shutil.ignore_patterns("__pycache__"))
    with open(package / "cli" / f"{command}.py", "a") as f:
        f.write("\n# an edit\n")
    proc = snakemake(workdir, TINY, "-n", *TARGETS, package=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    # the rules whose own params (the code hash) changed; their consumers rerun for their new inputs
    changed = {rule for _, rule, status in planned(workdir, TINY, *TARGETS, package=tmp_path)
               if status == "params changed"}
    assert changed and changed <= stages
    assert not jobs_to_run(proc) & untouched


def test_changed_figure_key_reruns_only_figures(workdir):
    changed = {**TINY, "figures": {"dpi": 60}}
    proc = snakemake(workdir, changed, "-n", "fig1", "fig2")
    assert jobs_to_run(proc) == {"fig1", "fig2"}


def test_tiny_ablation_trains_every_run_and_summarises(workdir):
    import pandas as pd

    summary = pd.read_csv(workdir / "results" / "tiny" / "ablation" / "summary.csv")
    assert summary["run"].tolist() == ["a", "b"] and (summary["seeds"] == 1).all()
    assert summary["grid_success_mean"].between(0, 1).all()
    table = (workdir / "results" / "tiny" / "ablation" / "summary.md").read_text().splitlines()
    assert len(table) == 4 and table[3].startswith("| b | success_end=bootstrap |")
    for run in ("a", "b"):
        grid = load_netcdf(workdir / "results" / "tiny" / "ablation" / run / "seed1" / "grid.nc")
        assert dict(grid.sizes) == {"x0": 2, "x_target": 2}
        log = load_netcdf(workdir / "results" / "tiny" / "ablation" / run / "seed1" / "log.nc")
        assert log.eval_step.values.tolist() == [32, 64]
        end = "bootstrap" if run == "b" else "absorbing"
        assert f'"success_end":"{end}"' in log.attrs["config"]
    assert (workdir / "figures" / "tiny" / "learning_ablation.png").stat().st_size > 1000


def test_the_agents_study_trains_each_sb3_algorithm_and_the_demonstrations_and_scores_them(workdir):
    import pandas as pd

    from bubblerep.agents.policy import PolicyFileError, load_policy

    root = workdir / "results" / "tiny" / "agents"
    table = pd.read_csv(root / "screening.csv")
    assert table["variant"].tolist() == ["recipe", "demos", "ppo", "rppo", "sac", "sb3_ddpg"]  # as written (sorted)
    assert (table["seeds"] == [5, 1, 1, 1, 1, 1]).all() and table["p_above_recipe"][1:].between(0, 1).all()
    demos = load_netcdf(root / "demos" / "demonstrations.nc")
    assert demos.attrs["episodes"] == 2 and demos.sizes["transition"] >= 2
    assert '"demonstrations":"direct_search"' in load_netcdf(root / "demos" / "seed1" / "log.nc").attrs["config"]
    for run in ("ppo", "sac", "rppo", "sb3_ddpg", "demos"):
        log = load_netcdf(root / run / "seed1" / "log.nc")
        assert log.eval_step.values.tolist() == [32, 64] and log.sizes["episode"] > 0
    assert load_policy(root / "ppo" / "seed1" / "policy.pt").spec["output"] == "clip"
    assert load_policy(root / "sb3_ddpg" / "seed1" / "policy.pt")(np.array([0.2, 0.8, 0.0]) + 0.4).shape == (2,)
    with pytest.raises(PolicyFileError, match="recurrent"):
        load_policy(root / "rppo" / "seed1" / "policy.pt")


def test_the_chosen_variants_seeds_meet_the_goals_and_one_is_shipped(workdir):
    import pandas as pd

    root = workdir / "results" / "tiny" / "agents"
    header, *rows = [line for line in (root / "goals.md").read_text().splitlines() if line.startswith("| ")]
    assert "| 2 × 2 grid, 2 steps |" in header
    assert [row.split("|")[1].strip() for row in rows] == ["recipe", "sac_seed1 (shipped)"]
    selection = json.loads((root / "policy.json").read_text())
    assert selection["seed"] == 1 and load_netcdf(root / "chosen_seeds.nc").sizes["seed"] == 1
    goals = pd.read_csv(root / "goals.csv")
    assert goals.policy.tolist() == ["recipe", "sac_seed1"] and goals.shipped.tolist() == [False, True]


def test_the_two_bubble_stage_trains_on_the_pair_and_judges_the_policy_against_the_search(workdir):
    import pandas as pd

    root = workdir / "results" / "tiny" / "two_bubbles"
    log = load_netcdf(root / "recipe" / "seed1" / "log.nc")
    assert log.eval_step.values.tolist() == [32, 64] and list(log.component.values) == ["pa0", "pa1", "phase1"]
    search = load_netcdf(root / "sample_search.nc")  # two parts of one configuration, merged
    assert search.sizes["config"] == 2 and search.attrs["simulations_per_decision"] == 8
    table = pd.read_csv(root / "comparison.csv")
    assert table["configurations_set"].tolist() == ["sample", "slice"] and table["configurations"].tolist() == [2, 4]
    coarser = load_netcdf(root / "ladder" / "sample_search_2x2x1.nc")  # the ladder's one rung: 4 simulations
    assert coarser.sizes["config"] == 2 and coarser.attrs["simulations_per_decision"] == 4
    sample = table.iloc[0]
    assert sample.costed_search in ("2x2x1", "2x2x2") and sample.matching_search in ("none", sample.costed_search)
    assert sample.benchmark_search_over_policy_cost > 1  # one simulated step against one forward pass
    assert json.loads((root / "policy.json").read_text())["seed"] == 1
    assert (workdir / "figures" / "tiny" / "two_bubble_control.png").stat().st_size > 1000


def test_adding_an_ablation_run_trains_only_that_run(workdir):
    runs = {**TINY["ablation"]["runs"], "c": {"agent": {"exploration_noise": 0.5}}}
    proc = snakemake(workdir, {**TINY, "ablation": {**TINY["ablation"], "runs": runs}}, "-n", "learning_ablation")
    assert proc.returncode == 0, proc.stderr[-2000:]
    trained = [re.match(r"results/tiny/ablation/(\w+)/seed1/log.nc", out)[1] for out, rule, _ in
               planned(workdir, {**TINY, "ablation": {**TINY["ablation"], "runs": runs}}, "learning_ablation")
               if rule == "train" and out.endswith("log.nc")]
    assert trained == ["c"] and jobs_to_run(proc) == {"train", "policy_grid", "policy_speed", "learning_ablation"}


def test_each_run_name_has_its_own_outputs(workdir):
    other = {**TINY, "run_name": "other"}
    proc = snakemake(workdir, other, "-n", "fig1")
    assert proc.returncode == 0 and jobs_to_run(proc) == {"linear_theory", "fig1"}
    assert "results/other/linear_theory.nc" in proc.stdout and (workdir / "results" / "tiny").is_dir()


def test_bad_config_is_rejected_before_any_job(tmp_path):
    bad = {**TINY, "bifurcation": {**TINY["bifurcation"], "x0_over_lambda": [0.1, 0.9]}}
    proc = snakemake(tmp_path, bad, "-n", "fig2")
    assert proc.returncode != 0
    assert "x0_over_lambda" in proc.stdout + proc.stderr
    assert not (tmp_path / "results").exists()


def test_tiny_sweep_trains_every_run_renders_figs_3_4_and_picks_the_case_study(workdir):
    import json

    import pandas as pd

    root = workdir / "results" / "tiny" / "train"
    summary = pd.read_csv(root / "summary.csv")
    assert summary["run"].tolist() == ["relu_8", "relu_16_16", "tanh_16_16"]
    assert summary["seeds"].tolist() == [1, 1, 2] and (summary["env_steps"] == 64).all()
    # the tiny sweep trains none of the paper's networks: no run is a finding's (as on many seeds, below)
    assert summary["paper_finding"].isna().all()
    for stem in ("fig3_episodic_return", "fig4_episode_length"):
        for ext in ("png", "pdf"):
            assert (workdir / "figures" / "tiny" / f"{stem}.{ext}").stat().st_size > 1000
    assert (workdir / "logs" / "tiny" / "train" / "tanh_16_16" / "seed2.benchmark.tsv").is_file()
    selection = json.loads((workdir / "results" / "tiny" / "case_study" / "policy.json").read_text())
    assert selection["run"] == "tanh_16_16" and selection["seed"] in (1, 2)
    chosen = root / "tanh_16_16" / f"seed{selection['seed']}" / "policy.pt"
    assert (workdir / "results" / "tiny" / "case_study" / "policy.pt").read_bytes() == chosen.read_bytes()


def test_tiny_sweep_statistics_and_the_same_numbers_from_the_shipped_runs(workdir, tmp_path):
    """Every run on both seeds (the sweep's seed-1 jobs reused), the tables and figures; then the jobs shipped
    as a committed folder give the same dataset (the committed path reads what the trained one read)."""
    import xarray as xr

    from bubblerep.experiments.sweep_statistics.findings import NOT_COMPUTED
    from bubblerep.experiments.sweep_statistics.summary import tables

    root = workdir / "results" / "tiny"
    ds = load_netcdf(root / "sweep_statistics" / "statistics.nc")
    assert list(ds.seed.values) == [1, 2] and ds.final_ema_return.notnull().all()
    frames = tables(ds)
    assert (frames["finding"].verdict == NOT_COMPUTED).all()  # the tiny sweep trains none of the paper's networks
    assert frames["headline"].seeds.tolist() == [2, 2]
    for stem in ("fig3_seeds", "fig4_seeds", "improvement"):
        assert (workdir / "figures" / "tiny" / f"{stem}.png").stat().st_size > 1000
    config = tmp_path / "tiny.yaml"
    config.write_text(yaml.safe_dump(TINY))
    cli = [sys.executable, "-m", "bubblerep", "sweep-statistics"]
    shipped = subprocess.run([*cli, "ship", "--config", str(config), "--runs", str(root / "train"),
                              "--out", str(tmp_path / "seeds")], capture_output=True, text=True)
    assert shipped.returncode == 0 and "6 finished jobs newly shipped" in shipped.stdout, shipped.stderr
    assert (tmp_path / "seeds" / "tanh_16_16" / "seed2" / "policy.json").is_file()
    again = subprocess.run([*cli, "summary", "--config", str(config), "--runs", str(tmp_path / "seeds"),
                            "--log-name", "episodes.nc", "--scores", str(root / "train" / "tanh_16_16"),
                            "--selection", str(root / "case_study" / "policy.json"),
                            "--out", str(tmp_path / "statistics.nc")], capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    committed = load_netcdf(tmp_path / "statistics.nc")
    xr.testing.assert_identical(committed.drop_attrs(), ds.drop_attrs())


def test_adding_a_sweep_run_trains_only_that_run(workdir):
    runs = {**TINY["sweep"]["runs"], "relu_4_4": {"agent": {"hidden_layers": [4, 4], "activation": "relu"}}}
    proc = snakemake(workdir, {**TINY, "sweep": {**TINY["sweep"], "runs": runs}}, "-n", "fig3", "fig4")
    assert proc.returncode == 0, proc.stderr[-2000:]
    trained = [re.match(r"results/tiny/train/(\w+)/seed1/log.nc", out)[1] for out, rule, _ in
               planned(workdir, {**TINY, "sweep": {**TINY["sweep"], "runs": runs}}, "fig3", "fig4")
               if rule == "train" and out.endswith("log.nc")]
    assert trained == ["relu_4_4"] and jobs_to_run(proc) == {"train", "sweep_figure", "fig3", "fig4"}


def test_committed_case_study_policy_needs_no_training(tmp_path):
    sweep = {**TINY["sweep"], "case_study_policy": "committed"}
    proc = snakemake(tmp_path, {**TINY, "sweep": sweep}, "case_study_policy")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    shipped = (ROOT / "models" / "case_study_policy.pt").read_bytes()
    assert (tmp_path / "results" / "tiny" / "case_study" / "policy.pt").read_bytes() == shipped
    assert not (tmp_path / "results" / "tiny" / "train").exists()


def test_the_committed_two_bubble_search_is_read_not_replayed(tmp_path):
    """two_bubbles_study.search: committed: the paper config's search reference (docs/two_bubbles/) feeds the
    comparison; no search job is planned."""
    study = {**TINY["two_bubbles_study"], "search": "committed", "ladder_candidates": [], "ladder_phases": []}
    rows = planned(tmp_path, {**TINY, "two_bubbles_study": study}, "two_bubbles")
    rules = {rule for _, rule, _ in rows}
    assert "two_bubbles_compare" in rules and not rules & {"two_bubbles_search_part", "two_bubbles_search",
                                                           "two_bubbles_ladder"}


def test_committed_randomised_policies_need_no_training(tmp_path):
    """robust_policy / universal_policy: committed: the shipped policies, and the universal budget figure from
    the shipped per-episode logs, with no training job."""
    robustness = {**TINY["robustness"], "robust_policy": "committed", "universal_policy": "committed"}
    proc = snakemake(tmp_path, {**TINY, "robustness": robustness}, "results/tiny/robust/policy.pt",
                     "results/tiny/universal/policy.pt", "figures/tiny/universal_budget.png")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    for name in ("robust", "universal"):
        shipped = (ROOT / "models" / f"{name}_policy.pt").read_bytes()
        assert (tmp_path / "results" / "tiny" / name / "policy.pt").read_bytes() == shipped
        card = json.loads((ROOT / "models" / f"{name}_policy.json").read_text())
        selection = json.loads((tmp_path / "results" / "tiny" / name / "policy.json").read_text())
        assert selection["source"] == "committed" and selection["seed"] == card["config"]["training"]["seed"]
    assert (tmp_path / "figures" / "tiny" / "universal_budget.png").stat().st_size > 1000
    assert not (tmp_path / "results" / "tiny" / "robustness").exists()


def test_tiny_evaluation_maps_every_controller_and_renders_figs_5_6(workdir):
    import pandas as pd

    root = workdir / "results" / "tiny" / "evaluate"
    for name in ("policy", "constant_push", "linear_feedback", "direct_search"):
        ds = load_netcdf(root / f"map_{name}.nc")
        assert ds.attrs["controller"] == name and dict(ds.sizes) == {"x0": 2, "x_target": 2}
    table = pd.read_csv(root / "controllers.csv")
    assert table["controller"].tolist() == ["policy", "constant_push", "linear_feedback", "direct_search"]
    case = load_netcdf(root / "case_study.nc")
    assert case.point_state.shape == (4, 6) and list(case.controller.values)[0] == "policy"
    # every controller as an ensemble of 3 starts 1e-9 apart; member 0 is the unperturbed run, bit for bit
    assert case.ensemble_cycles.shape == (4, 3) and np.array_equal(case.ensemble_cycles[:, 0], case.cycles_needed)
    assert np.allclose(np.diff(case.member_start.values), 1e-9, rtol=1e-6)
    seeds = load_netcdf(root / "case_study_seeds.nc")
    assert seeds.seed.values.tolist() == [1, 2] and seeds.selection_cycles.shape == (2, 3)
    ensemble = load_netcdf(workdir / "results" / "tiny" / "velocity_maps" / "ensemble.nc")
    assert ensemble.point.values.tolist() == [2, 3, 4] and ensemble.sizes["member"] == 2
    chaos = load_netcdf(workdir / "results" / "tiny" / "chaos" / "chaos.nc")
    assert dict(chaos.growth.sizes) == {"x0": 3, "pa0": 2, "pa1": 2}
    assert dict(chaos.grid_growth.sizes) == {"pair": 4, "grid_step": 2}  # the policy on the 2 x 2 grid
    assert (workdir / "figures" / "tiny" / "chaos.png").stat().st_size > 1000
    lin = load_netcdf(root / "linear_vs_simulated.nc")
    assert lin.rule.values.tolist() == ["faster_component", "single_component"]
    assert dict(lin.map_linear_cycles.sizes) == {"x0": 2, "x_target": 2} and (lin.map_linear_cycles.values >= 0).all()
    for stem in ("fig5_evaluation_map", "fig6_case_study", "push_scan", "fig7_velocity_maps", "linear_vs_simulated"):
        assert (workdir / "figures" / "tiny" / f"{stem}.png").stat().st_size > 1000
    vmap = load_netcdf(workdir / "results" / "tiny" / "velocity_maps" / "point4.nc")
    assert dict(vmap.sizes) == {"pa0": 3, "pa1": 2} and vmap.attrs["backend"] == "cpu"
    assert (workdir / "results" / "tiny" / "velocity_maps" / "summary.csv").is_file()


def test_the_robustness_stage_compares_the_three_policies_under_every_perturbation(workdir):
    import pandas as pd

    ds = load_netcdf(workdir / "results" / "tiny" / "robustness" / "robustness.nc")
    assert ds.policy.values.tolist() == ["nominal", "robust", "universal"]
    assert ds.perturbation.values.tolist() == ["nominal", "radius", "amplitude_error", "position_noise", "combined",
                                              "combined_universal"]
    assert ds.success.notnull().all() and float(ds.radius_um[1]) == 63.0
    summary = pd.read_csv(workdir / "results" / "tiny" / "robustness" / "summary.csv")
    assert len(summary) == 3 * 6 and summary["success_mean"].between(0, 1).all()  # 3 policies, 6 conditions
    assert (workdir / "figures" / "tiny" / "robustness.png").stat().st_size > 1000
    robust = load_netcdf(workdir / "results" / "tiny" / "robustness" / "robust" / "seed1" / "log.nc")
    assert '"amplitude_error":0.1' in robust.attrs["config"]


def test_universal_control_trains_its_seeds_picks_one_and_maps_every_radius(workdir):
    import pandas as pd

    results = workdir / "results" / "tiny"
    log = load_netcdf(results / "robustness" / "universal" / "seed2" / "log.nc")
    assert list(log.eval_radius_um.values) == [54.0, 60.0, 66.0] and '"observe_radius":true' in log.attrs["config"]
    assert json.loads((results / "universal" / "policy.json").read_text())["seed"] in (1, 2)
    table = pd.read_csv(results / "universal" / "radius_study.csv")
    assert table.groupby("radius_um").controller.apply(list).to_dict() == {
        57.0: ["direct_search", "nominal", "robust", "universal"],
        70.0: ["direct_search", "universal"]}  # beyond the training range: the universal policy only
    ds = load_netcdf(results / "universal" / "universal.nc")
    assert ds.grid_success.dims == ("policy", "grid_radius_um") and ds.sizes["map_radius_um"] == 2
    assert (workdir / "figures" / "tiny" / "universal.png").stat().st_size > 1000
    rest = load_netcdf(results / "universal" / "velocity_57um.nc")
    assert rest.attrs["radius_um"] == 57.0 and rest.velocity.shape == (3, 2)
    assert (workdir / "figures" / "tiny" / "universal_velocity.png").stat().st_size > 1000
    assert (workdir / "figures" / "tiny" / "universal_budget.png").stat().st_size > 1000


def test_retraining_another_sweep_run_reruns_no_evaluation(workdir):
    runs = {**TINY["sweep"]["runs"], "relu_16_16": {"agent": {"activation": "relu", "gamma": 0.9}}}
    proc = snakemake(workdir, {**TINY, "sweep": {**TINY["sweep"], "runs": runs}}, "-n", "all")
    assert proc.returncode == 0, proc.stderr[-2000:]
    # the claims read the training findings from the committed sweep on many seeds, not from this sweep
    assert jobs_to_run(proc) == {"train", "sweep_figure", "sweep_summary", "all"}


def test_a_killed_training_job_resumes_and_equals_an_uninterrupted_run(tmp_path):
    """Kill Snakemake (and its job) after the first checkpoint, run again: the job resumes there,
    and its log and policy equal those of a run that was never interrupted."""
    import os
    import signal
    import time

    import torch

    # long enough that the stop lands well before the end however fast the machine (600 steps: 9 s unloaded)
    config = {**TINY, "training": {**TINY["training"], "total_env_steps": 1500, "checkpoint_every_env_steps": 100,
                                   "eval_every_env_steps": 200},
              "sweep": {"runs": {"relu_16_16": {"agent": {"activation": "relu"}}}, "case_study": "relu_16_16"}}
    target = "results/tiny/train/relu_16_16/seed1/log.nc"
    killed, straight = tmp_path / "killed", tmp_path / "straight"
    for folder in (killed, straight):
        folder.mkdir()
        (folder / "config.yaml").write_text(yaml.safe_dump(config))
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--configfile", "config.yaml",
           "--cores", "1", target]
    proc = subprocess.Popen(cmd, cwd=killed, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    checkpoint = killed / "results/tiny/train/relu_16_16/seed1/checkpoint.pt"
    deadline = time.time() + 300
    while not checkpoint.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
    assert checkpoint.exists() and proc.poll() is None, "the job ended before its first checkpoint"
    # SIGTERM, as a scheduler or run-record stops a run: Snakemake and its job both get it. Not SIGINT: a test
    # run started in the background (`bash .ci/run &`, nohup) inherits SIGINT as ignored, and the job ran on
    os.killpg(proc.pid, signal.SIGTERM)
    proc.wait(timeout=120)
    job_log = killed / "logs/tiny/train/relu_16_16/seed1.log"
    assert not (killed / target).exists(), "the job was not stopped:\n" + job_log.read_text()[-2000:]
    # the resumed and the uninterrupted run side by side, one core each
    runs = [subprocess.Popen(cmd, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            for folder in (killed, straight)]
    for run in runs:
        output = run.communicate(timeout=600)[0]
        assert run.returncode == 0, output[-4000:]
    assert "resum" in job_log.read_text().lower()
    a, b = load_netcdf(killed / target), load_netcdf(straight / target)
    for name in ("episode_return", "episode_length", "critic_loss", "actor_loss", "eval_success"):
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    pa = torch.load(killed / "results/tiny/train/relu_16_16/seed1/policy.pt", weights_only=True)
    pb = torch.load(straight / "results/tiny/train/relu_16_16/seed1/policy.pt", weights_only=True)
    for key, value in pa["state_dict"].items():
        assert torch.equal(value, pb["state_dict"][key]), key


def test_the_slurm_profile_resolves_the_whole_dag(tmp_path):
    configfile = tmp_path / "config.yaml"
    configfile.write_text(yaml.safe_dump(TINY))
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
           "--configfile", str(configfile), "--profile", str(ROOT / "profiles" / "slurm"), "-n", "all"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert {"train", "evaluation_map", "velocity_map", "bifurcation"} <= jobs_to_run(proc)


def test_the_report_holds_every_figure_and_the_claims(workdir):
    proc = snakemake(workdir, TINY, "--report", "report.html", "all")
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    html = (workdir / "report.html").read_text(errors="replace")
    for name in ("fig1_linear_theory.png", "fig2_bifurcation.png", "fig3_episodic_return.png",
                 "fig5_evaluation_map.png", "fig6_case_study.png", "fig7_velocity_maps.png", "claims.csv"):
        assert name in html, name
    claims = (workdir / "results" / "tiny" / "claims.md").read_text()
    assert "| resonance radius at f0 = 25 kHz | 131 µm | 131.1 µm |" in claims
