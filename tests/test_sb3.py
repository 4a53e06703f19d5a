"""The batched env as Stable-Baselines3's VecEnv (bubblerep.envs.sb3): SB3's conventions, and SB3 learning on it."""

import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from bubblerep.envs import vector_from_config

pytest.importorskip("stable_baselines3")

from bubblerep.envs.sb3 import BubbleSB3VecEnv  # noqa: E402

CONFIG = {"env": {"max_episode_steps": 3}}


def make(n=3):
    return BubbleSB3VecEnv(vector_from_config(n, CONFIG, autoreset_mode=AutoresetMode.SAME_STEP))


def test_the_adapter_refuses_an_env_that_resets_on_the_next_step():
    with pytest.raises(ValueError, match="SAME_STEP"):
        BubbleSB3VecEnv(vector_from_config(2, CONFIG))


def test_seeds_and_options_pass_through_as_sb3_gives_them():
    sb3 = make()
    sb3.seed(7)
    sb3.set_options({"x0": 0.1, "x_target": 0.2})
    obs = sb3.reset()
    plain = vector_from_config(3, CONFIG)
    expected, _ = plain.reset(seed=7, options={"x0": 0.1, "x_target": 0.2})
    np.testing.assert_array_equal(obs, expected)
    assert np.allclose(obs[:, 0], 4 * 0.2) and np.allclose(obs[:, 1], 4 * 0.1)


def test_an_ended_episode_is_reset_with_its_last_observation_and_the_time_limit_marked():
    sb3 = make()
    sb3.seed(3)
    obs = sb3.reset()
    for _ in range(3):
        sb3.step_async(np.full((3, 2), 0.3, np.float32))
        obs, rewards, dones, infos = sb3.step_wait()
        assert rewards.dtype == np.float32 and obs.shape == (3, 3)
    # three steps: every episode ended, by the time limit unless it reached the target
    assert dones.all()
    for i, info in enumerate(infos):
        assert info["TimeLimit.truncated"] == (not info["success"])
        assert info["terminal_observation"].shape == (3,)
        assert not np.array_equal(info["terminal_observation"], obs[i])  # obs is the new episode's first
        assert obs[i][1] == obs[i][2]  # a first observation: x now = x before


def test_ppo_learns_on_it_and_acts_in_the_box():
    from stable_baselines3 import PPO

    sb3 = make(2)
    model = PPO("MlpPolicy", sb3, n_steps=8, batch_size=8, n_epochs=1, seed=1, device="cpu",
                policy_kwargs={"net_arch": [8]})
    model.learn(total_timesteps=16)
    action, _ = model.predict(sb3.reset(), deterministic=True)
    assert action.shape == (2, 2) and np.isfinite(action).all()
