"""The traps a new user hit in the first hour (issue: a house a newcomer can walk into), each mended."""

import subprocess
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import bubblerep  # noqa: F401  (registers the env)
from bubblerep.agents.policy import load_policy
from bubblerep.config import read_config, validate_config
from bubblerep.params import ParameterError

ROOT = Path(__file__).resolve().parents[1]
ENV_ID = "bubblerep/BubblePosition-v0"


def cli(*args):
    """``bubblerep ARGS`` in this process (as a CompletedProcess): exit status, stdout, stderr."""
    import contextlib
    import io
    import os

    from bubblerep.cli import main

    out, err, cwd = io.StringIO(), io.StringIO(), os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(args))
            except SystemExit as exit_:
                code = exit_.code
    finally:
        os.chdir(cwd)
    return subprocess.CompletedProcess(args, code, out.getvalue(), err.getvalue())


def test_a_shipped_policy_gives_the_env_it_was_trained_on():
    policy = load_policy(ROOT / "models" / "case_study_policy.pt")
    env = policy.make_env()
    paper = validate_config(read_config(ROOT / "config" / "config.yaml"))
    assert env.unwrapped.solver == paper.solver and env.unwrapped.settings == paper.env
    assert env.spec.max_episode_steps == paper.env.max_episode_steps
    obs, _ = env.reset(seed=0, options={"x0": 0.06, "x_target": 0.22})
    for _ in range(12):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        if terminated or truncated:
            break
    assert info["success"] and reward > 100  # the paper config's terminal reward, not the package default's


def test_the_readme_policy_example_prints_what_its_comment_says(capsys):
    """The README's example plays the shipped policy through the portable inference: the same steps, success and
    x to 4 digits on every CPU the digests name, so its comment is checked here, not trusted."""
    import re

    readme = (ROOT / "README.md").read_text()
    block = next(b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "load_policy" in b)
    expected = re.search(r"# steps, reached, x \(lambda0\): (.+)$", block, re.M).group(1).strip()
    cwd = Path.cwd()
    try:
        import os

        os.chdir(ROOT)
        exec(compile(block, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert capsys.readouterr().out.strip() == expected


def test_gym_make_takes_a_config_path():
    env = gym.make(ENV_ID, config=str(ROOT / "config" / "config.yaml"))
    assert env.unwrapped.solver.method == "dop853" and env.unwrapped.settings.success_reward == 100.0


def test_the_config_help_says_what_missing_keys_take():
    text = cli("simulate", "--help").stdout
    assert "package defaults" in " ".join(text.split()) and "paper's values" not in text


@pytest.mark.parametrize("section", [{"bubble": {"equilibrium_radiu_um": 60}},
                                     {"bubble": {"equilibrium_radius_um": -1}}])
def test_an_error_in_a_base_section_is_reported_there(section):
    with pytest.raises(ParameterError) as err:
        validate_config(section)
    assert str(err.value).startswith("unknown key(s) bubble.") or str(err.value).startswith("bubble.")
    assert "sweep" not in str(err.value) and "runs" not in str(err.value)
    with pytest.raises(ParameterError, match=r"^(unknown key\(s\) )?bubble\."):
        gym.make(ENV_ID, config=section)


def test_policy_act_refuses_an_observation_outside_the_space():
    proc = cli("policy", "act", "--policy", "models/case_study_policy.pt", "--obs", "8.8", "2.4", "-2.4")
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith("bubblerep policy act: error: observation") and len(proc.stderr.splitlines()) == 1


def test_plot_on_the_wrong_netcdf_is_one_line_naming_what_is_missing_and_who_writes_it(tmp_path):
    linear = tmp_path / "linear_theory.nc"
    assert cli("linear-theory", "--config", "config/quick.yaml", "--out", str(linear)).returncode == 0
    for figure in ("fig2", "fig5", "fig6", "fig7", "push_scan", "robustness", "linear_vs_simulated"):
        proc = cli("plot", figure, "--input", str(linear), "--out", str(tmp_path / figure))
        assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1, (figure, proc.stderr)
        assert f"bubblerep plot {figure}: error:" in proc.stderr and "lacks" in proc.stderr and "rule" in proc.stderr
    text = tmp_path / "text.nc"
    text.write_text("not NetCDF\n")
    proc = cli("plot", "fig1", "--input", str(text), "--out", str(tmp_path / "x"))
    assert proc.returncode == 2 and "is not a NetCDF file" in proc.stderr and len(proc.stderr.splitlines()) == 1


def test_each_figure_has_its_own_help_and_the_figure_goes_first():
    help_text = cli("plot", "fig2", "--help").stdout
    assert "bifurcation" in help_text and "usage: bubblerep plot fig2" in help_text
    proc = cli("plot", "--input", "f.nc", "fig1", "--out", "x")
    assert proc.returncode == 2 and "the figure comes first" in proc.stderr


def test_every_option_of_the_policy_commands_has_help():
    import argparse

    from bubblerep.cli.app import build_parser

    def actions(parser):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    yield from ((f"{name} {n}", a) for n, a in actions(sub))
            elif action.option_strings and action.dest != "help":
                yield "", action

    missing = [f"{where} {a.option_strings[0]}" for where, a in actions(build_parser())
               if where.startswith("policy") and not a.help]
    assert not missing, missing


def test_the_solver_is_named_alike_everywhere():
    texts = [cli("simulate", "--help").stdout, (ROOT / "config" / "config.yaml").read_text(),
             (ROOT / "docs" / "reference" / "configuration.md").read_text()]
    for text in texts:
        flat = " ".join(text.split())
        assert "GPU direct search" in flat and "Cash-Karp 4(5), the paper's method" not in flat


def test_license_and_citation_are_there():
    import yaml

    assert "MIT License" in (ROOT / "LICENSE").read_text()
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert citation["cff-version"] and citation["preferred-citation"]["journal"] == "Ultrasonics Sonochemistry"
    assert citation["version"] == bubblerep.__version__


def test_the_quick_config_changes_only_sizes():
    quick = validate_config(read_config(ROOT / "config" / "quick.yaml"))
    paper = validate_config(read_config(ROOT / "config" / "config.yaml"))
    for section in ("system", "solver", "env", "agent", "randomization"):
        assert getattr(quick, section) == getattr(paper, section), section
    assert np.isclose(quick.training.total_env_steps, 2000)


def test_the_pipeline_page_has_a_row_for_every_target():
    import re

    rows = set(re.findall(r"^\| `(\w+)`", (ROOT / "docs" / "pipeline.md").read_text(), flags=re.M))
    targets = {"all", "fig1", "fig2", "fig5", "fig6", "fig7", "sweep_summary", "case_study_policy", "controllers_table",
               "velocity_summary", "claims", "robustness", "universal", "sweep_statistics", "learning_ablation"}
    assert targets <= rows, sorted(targets - rows)


@pytest.mark.parametrize("make", ["make", "make_vec"])
def test_a_mistyped_keyword_of_gym_make_is_named_with_the_accepted_ones(make):
    from bubblerep.envs import ENV_ID

    kwargs = {"num_envs": 2} if make == "make_vec" else {}
    with pytest.raises(TypeError, match=r"no keyword 'confg'; did you mean 'config'.*accepted: config"):
        getattr(gym, make)(ENV_ID, confg={}, **kwargs)


@pytest.mark.parametrize("typo, key", [("solvr:\n  atol: 1.0e-9\n", "solvr"),
                                       ("solver:\n  metod: rkck\n", "solver.metod")])
def test_a_config_typo_through_snakemake_is_a_few_lines_naming_the_key_and_the_allowed_ones(tmp_path, typo, key):
    import sys

    bad = tmp_path / "bad.yaml"
    bad.write_text(typo)
    snakemake = Path(sys.executable).with_name("snakemake")
    proc = subprocess.run([str(snakemake), "-n", "--configfile", str(bad)], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)
    out = (proc.stdout + proc.stderr).strip().splitlines()
    assert proc.returncode != 0
    assert len(out) <= 12, "\n".join(out)
    assert any(key in line and "allowed:" in line for line in out), "\n".join(out)


def test_every_target_under_the_quick_config_trains_at_the_quick_size():
    """`--configfile config/quick.yaml` is merged into the paper config; its run sets replace the paper's, so no
    target schedules a training job above quick's 2000 env steps (the learning ablation scheduled 29 paper-sized
    ones before)."""
    import json
    import re
    import sys

    snakemake = Path(sys.executable).with_name("snakemake")
    listed = subprocess.run([str(snakemake), "--list-target-rules"], cwd=ROOT, capture_output=True, text=True,
                            timeout=120).stdout.split()
    targets = [t for t in listed if t != "publish"]
    assert {"all", "learning_ablation", "sweep_statistics", "universal", "robustness"} <= set(targets)
    proc = subprocess.run([str(snakemake), "-n", "-p", "--configfile", "config/quick.yaml", "--forceall", *targets],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    trains = [line for line in proc.stdout.splitlines() if " -m bubblerep train " in line]
    assert len(trains) > 20, len(trains)  # the sweep, the ablation, the statistics' seeds, the randomised runs
    steps = [json.loads(re.search(r"--config-json '([^']*)'", line).group(1))["training"]["total_env_steps"]
             for line in trains]
    assert max(steps) <= 2000, sorted(steps)[-5:]


@pytest.mark.parametrize("action, says", [([np.nan, 0.5], "not finite"), ([0.5, 0.5, 0.5], "shape (3,)"),
                                          ([[0.5]], "shape (1, 1)"), ("loud", "not numbers")])
def test_a_bad_action_is_one_line_naming_its_shape_and_the_range(action, says):
    env = gym.make(ENV_ID)
    env.reset(seed=0)
    with pytest.raises(ValueError) as err:
        env.unwrapped.step(action)
    message = str(err.value)
    assert says in message and "[0, 1] bar" in message and "\n" not in message


def test_a_bad_action_to_the_batched_env_names_the_shape_it_takes():
    env = gym.make_vec(ENV_ID, num_envs=3)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2,\): the env takes shape \(3, 2\)"):
        env.step(np.array([0.5, 0.5]))


def test_load_policy_on_a_directory_says_it_is_one(tmp_path):
    from bubblerep.agents.policy import PolicyFileError

    with pytest.raises(PolicyFileError, match="is a directory"):
        load_policy(tmp_path)


@pytest.mark.parametrize("args, says", [(["fig8"], "unknown target 'fig8'; the targets: agents, agents_beside, "
                                                   "agents_goals, agents_policy, all, "),
                                        (["--cores", "0", "fig1"], "--cores must be at least 1")])
def test_a_command_line_mistake_is_a_few_lines_before_snakemake_starts(args, says):
    """An unknown target (Snakemake: 23 lines without the targets) and --cores 0 (Snakemake: waits forever)."""
    import sys

    snakemake = Path(sys.executable).with_name("snakemake")
    proc = subprocess.run([str(snakemake), "-n", *args], cwd=ROOT, capture_output=True, text=True, timeout=120)
    out = (proc.stdout + proc.stderr).strip().splitlines()
    assert proc.returncode != 0 and len(out) <= 6, "\n".join(out)
    assert any(says in line for line in out), "\n".join(out)
    if args == ["fig8"]:
        assert "fig7" in next(line for line in out if says in line)
