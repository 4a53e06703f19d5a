"""The configuration: the shipped files validate, bad keys are named, the schema is generated."""

from pathlib import Path

import pytest
import yaml

from bubblerep.config import json_schema, read_config, sections_json, validate_config
from bubblerep.params import ParameterError

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", ["config.yaml", "quick.yaml"])
def test_shipped_configs_validate(name):
    cfg = validate_config(read_config(ROOT / "config" / name))
    assert cfg.system.bubble.equilibrium_radius_um == 60.0
    assert cfg.bifurcation.pa0_start_bar == 0.1 and cfg.bifurcation.pa0_stop_bar == 0.6


def test_paper_config_holds_the_papers_values():
    cfg = validate_config(read_config(ROOT / "config" / "config.yaml"))
    b = cfg.bifurcation
    assert (b.pa0_steps, b.transient_cycles, b.recorded_cycles, len(b.x0_over_lambda)) == (151, 8192, 256, 5)
    assert all(0.05 < x < 0.2 for x in b.x0_over_lambda) and b.pa1_bar == (0.1,)
    assert cfg.solver.atol == cfg.solver.rtol == 1e-10


@pytest.mark.parametrize("config, key", [
    ({"bifurkation": {}}, "bifurkation"),
    ({"bifurcation": {"pa0_step": 10}}, "bifurcation.pa0_step"),
    ({"bifurcation": {"pa0_steps": 0}}, "bifurcation.pa0_steps"),
    ({"bifurcation": {"pa1_bar": [0.1, -0.2]}}, "bifurcation.pa1_bar"),
    ({"bifurcation": {"pa1_bar": []}}, "bifurcation.pa1_bar"),
    ({"bifurcation": {"x0_over_lambda": [0.1, 0.7]}}, "bifurcation.x0_over_lambda"),
    ({"bifurcation": {"pa0_stop_bar": 0.05}}, "bifurcation.pa0_stop_bar"),
    ({"bifurcation": {"transient_cycles": 10.5}}, "bifurcation.transient_cycles"),
    ({"linear_theory": {"x_max_over_lambda": 0.0}}, "linear_theory.x_max_over_lambda"),
    ({"figures": {"dpi": 5}}, "figures.dpi"),
    ({"solver": {"atol": "1e-10"}}, "solver.atol"),
    ({"drive": {"f1_khz": -50}}, "drive.f1_khz"),
    ({"bubble": 3}, "bubble"),
])
def test_bad_key_is_named(config, key):
    with pytest.raises(ParameterError, match=key.replace(".", r"\.")):
        validate_config(config)


def test_committed_schema_is_the_generated_one():
    committed = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert committed == json_schema(), "run: bubblerep schema --out workflow/schemas/config.schema.yaml"


def test_sections_json_is_canonical():
    assert sections_json({"b": {"y": 1, "x": 2}}, "b", "a") == '{"a":{},"b":{"x":2,"y":1}}'


def test_json_text_keeps_floats():
    assert read_config(text='{"solver": {"atol": 1e-10}}')["solver"]["atol"] == 1e-10


def test_paper_config_holds_tables_1_and_2_and_the_recipe():
    cfg = validate_config(read_config(ROOT / "config" / "config.yaml"))
    env, agent = cfg.env, cfg.agent
    assert (env.step_cycles, env.max_episode_steps, env.reward_exponent) == (50, 12, 0.2)
    assert (env.x_min_over_lambda, env.x_max_over_lambda, env.pa_min_bar, env.pa_max_bar) == (0.05, 0.25, 0.0, 1.0)
    assert env.success_tolerance_over_lambda == 0.01 and env.observation_scale == 4.0
    # Table 1, with the authors' terminal reward (README "Making the agent learn"), absorbing
    assert (agent.learning_rate, agent.gamma, agent.batch_size, agent.buffer_size, agent.tau,
            agent.exploration_noise) == (2.5e-4, 0.99, 256, 10_000, 5e-3, 0.1)
    assert (env.success_reward, env.failure_penalty, agent.success_end) == (100.0, -100.0, "absorbing")
    assert not cfg.randomization.enabled  # the paper's environment is the exact model
    assert agent.hidden_layers == (256, 256) and agent.activation == "tanh" and agent.algorithm == "ddpg"


@pytest.mark.parametrize("name", ["config.yaml", "quick.yaml"])
def test_shipped_ablations_resolve_every_job(name):
    raw = read_config(ROOT / "config" / name)
    ablation = validate_config(raw).ablation
    jobs = ablation.jobs()
    assert jobs and ("table1", 1) in jobs
    table1 = ablation.run_config(raw, "table1", 1)
    # the paper's Table 1, on the shaped reward alone
    assert (table1["agent"]["exploration_noise"], table1["agent"]["success_end"]) == (0.1, "absorbing")
    assert (table1["env"]["success_reward"], table1["env"]["failure_penalty"]) == (0.0, -1.0)
