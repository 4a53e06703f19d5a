"""The bubble's size in the observation (env.observe_radius): layout, the drawn R0, the sizing error, refusal."""

import json

import gymnasium as gym
import numpy as np
import pytest
import torch

import bubblerep  # noqa: F401  (registers the env)
from bubblerep.agents.policy import load_policy
from bubblerep.envs import vector_from_config
from bubblerep.envs.settings import EnvSettings

ENV_ID = "bubblerep/BubblePosition-v0"
ON = {"env": {"observe_radius": True}}


def test_off_by_default_the_paper_observation():
    env = gym.make(ENV_ID)
    assert env.observation_space.shape == (3,) and env.reset(seed=0)[0].shape == (3,)
    assert EnvSettings().observation_layout == ("4 x_T/lambda0", "4 x_t/lambda0", "4 x_(t-1)/lambda0")


def test_the_radius_is_the_last_value_scaled_to_order_one():
    env = gym.make(ENV_ID, config={**ON, "bubble": {"equilibrium_radius_um": 63.0}})
    obs, _ = env.reset(seed=0)
    assert env.observation_space.shape == (4,) and env.observation_space.contains(obs)
    assert obs[-1] == pytest.approx(63.0 / 60.0)
    obs, *_ = env.step(np.array([0.3, 0.1], np.float32))
    assert obs[-1] == pytest.approx(63.0 / 60.0)
    assert EnvSettings(observe_radius=True).observation_layout[-1] == "R0/60um"


def test_under_randomisation_it_is_the_episodes_drawn_radius_in_both_envs():
    config = {**ON, "randomization": {"radius_relative_spread": 0.1}}
    single = gym.make(ENV_ID, config=config)
    venv = vector_from_config(3, config)
    obs, info = venv.reset(seed=5)
    np.testing.assert_allclose(obs[:, -1], info["radius_um"] / 60.0, rtol=1e-6)
    assert len(set(np.round(info["radius_um"], 6))) == 3  # one R0 per environment
    for i in range(3):  # env i of the vector env equals a single env seeded seed + i
        o, inf = single.reset(seed=5 + i)
        assert o[-1] == obs[i, -1] and inf["radius_um"] == info["radius_um"][i]


def test_a_sizing_error_makes_the_observed_radius_differ_from_the_true_one():
    config = {**ON, "randomization": {"radius_relative_spread": 0.1, "radius_measurement_error": 0.02}}
    obs, info = vector_from_config(64, config).reset(seed=1)
    ratio = obs[:, -1] * 60.0 / info["radius_um"]
    assert not np.allclose(ratio, 1.0) and abs(np.std(ratio) - 0.02) < 0.01


def test_a_universal_policy_refuses_an_observation_of_the_wrong_length(tmp_path):
    from bubblerep.agents.ddpg import DDPG
    from bubblerep.agents.policy import export_policy
    from bubblerep.agents.settings import DDPGSettings

    agent = DDPG(DDPGSettings(hidden_layers=(8,)), 4, 2, [0.0, 0.0], [1.0, 1.0], torch.device("cpu"))
    path = export_policy(agent, tmp_path / "universal.pt", {"config": ON})
    policy = load_policy(path)
    assert policy.observation_layout[-1] == "R0/60um" and policy(np.array([0.8, 0.4, 0.4, 1.0])).shape == (2,)
    with pytest.raises(ValueError, match=r"observation has 3 values; the policy takes 4 \(.*R0/60um\)$"):
        policy(np.array([0.8, 0.4, 0.4]))
    assert json.dumps(policy.config) == json.dumps(ON)


def test_training_can_evaluate_at_several_exact_radii_and_select_on_their_pooled_pairs():
    from bubblerep.agents.settings import DDPGSettings, TrainingSettings
    from bubblerep.agents.train import train

    env = vector_from_config(1, {**ON, "randomization": {"radius_relative_spread": 0.1}})
    settings = TrainingSettings(total_env_steps=24, learning_starts=8, eval_every_env_steps=12, eval_grid_points=2,
                                eval_max_steps=2, eval_radii_um=(54.0, 66.0), policy_selection="best")
    log = train(env, DDPGSettings(hidden_layers=(8,), batch_size=4), settings, progress=False).log
    by_radius = log.eval_success_by_radius
    assert by_radius.dims == ("eval", "eval_radius_um") and list(log.eval_radius_um.values) == [54.0, 66.0]
    np.testing.assert_allclose(log.eval_success.values, by_radius.mean("eval_radius_um").values)  # equal grids
    assert log.sizes["eval"] == 2 and log.attrs["best_success"] in log.eval_success.values


def test_without_eval_radii_the_log_has_no_per_radius_variable():
    from bubblerep.agents.settings import DDPGSettings, TrainingSettings
    from bubblerep.agents.train import train

    settings = TrainingSettings(total_env_steps=12, learning_starts=8, eval_every_env_steps=12, eval_grid_points=2,
                                eval_max_steps=2)
    log = train(vector_from_config(1), DDPGSettings(hidden_layers=(8,), batch_size=4), settings, progress=False).log
    assert "eval_success_by_radius" not in log and "eval_radius_um" not in log.coords
