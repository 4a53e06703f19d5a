"""The position-control environment: Gymnasium contract, reward, episode ends, failures, batching."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import bubblerep  # noqa: F401  (registers the environment)
from bubblerep.envs import ENV_ID, single_from_config, vector_from_config
from bubblerep.envs.bubble_env import BubblePositionEnv
from bubblerep.envs.settings import EnvSettings
from bubblerep.envs.vector_env import BubblePositionVectorEnv
from bubblerep.params import ParameterError


def test_passes_check_env_with_warnings_as_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(BubblePositionEnv(), skip_render_check=True)


def test_reward_at_hand_computed_points():
    s = EnvSettings()
    assert s.reward(0.15, 0.15) == 1.0
    assert s.reward(0.25, 0.15) == pytest.approx(0.0)  # d = d_max = 0.1
    # x_T = 0.1: d_max = max(0.25 - 0.1, 0.1 - 0.05) = 0.15; d = 0.025
    assert s.reward(0.125, 0.1) == pytest.approx(1.0 - (0.025 / 0.15) ** 0.2)
    np.testing.assert_allclose(s.reward([0.05, 0.25], [0.25, 0.05]), [0.0, 0.0], atol=1e-15)


def test_observation_layout_and_reset_options():
    env = BubblePositionEnv()
    obs, info = env.reset(seed=1, options={"x0": 0.1, "x_target": 0.2})
    assert obs.dtype == np.float32
    np.testing.assert_allclose(obs, [0.8, 0.4, 0.4], rtol=1e-6)
    with pytest.raises(ParameterError, match="x0"):
        env.reset(options={"x0": 0.3})
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    np.testing.assert_array_equal(a, b)


def test_success_terminates():
    env = gym.make(ENV_ID)
    env.reset(seed=0, options={"x0": 0.15, "x_target": 0.155})
    obs, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))  # no sound: no motion
    assert terminated and not truncated and info["success"] and not info["failed"]
    assert info["x_mean_cycles"].shape == (50,) and info["status"] == "OK"
    # d_max = max(0.25 - 0.155, 0.155 - 0.05) = 0.105
    assert reward == pytest.approx(1.0 - (0.005 / 0.105) ** 0.2, rel=1e-6)


def test_success_reward_and_failure_penalty_reach_the_reward():
    """The authors' terminal reward: +success_reward on arrival, failure_penalty on a failed simulation."""
    env = single_from_config({"env": {"success_reward": 100.0, "failure_penalty": -100.0}})
    env.reset(seed=0, options={"x0": 0.15, "x_target": 0.155})
    _, reward, terminated, _, info = env.step(np.zeros(2, np.float32))
    assert terminated and info["success"] and reward == pytest.approx(100.0 + 1.0 - (0.005 / 0.105) ** 0.2, rel=1e-6)
    env.reset(seed=0, options={"x0": 0.1, "x_target": 0.2})
    _, reward, terminated, _, info = env.step(np.zeros(2, np.float32))  # not there: the shaped reward alone
    assert not terminated and reward == pytest.approx(1.0 - (0.1 / 0.15) ** 0.2, rel=1e-6)
    failing = single_from_config({"solver": {"max_steps": 10}, "env": {"success_reward": 100.0,
                                                                        "failure_penalty": -100.0}})
    failing.reset(seed=0)
    _, reward, terminated, _, info = failing.step(np.array([0.5, 0.5], np.float32))
    assert terminated and info["failed"] and reward == -100.0
    vector = vector_from_config(2, {"env": {"success_reward": 100.0}})
    vector.reset(seed=0, options={"x0": [0.15, 0.1], "x_target": [0.155, 0.2]})
    _, rewards, *_ = vector.step(np.zeros((2, 2), np.float32))
    np.testing.assert_allclose(rewards, [100.0 + 1.0 - (0.005 / 0.105) ** 0.2, 1.0 - (0.1 / 0.15) ** 0.2], rtol=1e-6)


def test_time_limit_truncates_after_max_episode_steps():
    env = gym.make(ENV_ID)
    assert env.spec.max_episode_steps == 12
    env.reset(seed=0, options={"x0": 0.1, "x_target": 0.24})
    for k in range(12):
        _, _, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        assert not terminated
        assert truncated == (k == 11)


def test_steps_continue_one_trajectory():
    """Two steps of 50 cycles equal one run of 100 cycles (state, phase and step size carried)."""
    from bubblerep.params import Solver, System
    from bubblerep.solvers.batch import solve_trajectory

    env = BubblePositionEnv()
    env.reset(seed=0, options={"x0": 0.12, "x_target": 0.2})
    env.step(np.array([0.4, 0.2], np.float32))
    _, _, _, _, info = env.step(np.array([0.4, 0.2], np.float32))
    straight = solve_trajectory(System(), Solver(), np.array([1.0, 0.0, 0.12, 0.0]), 100,
                                float(np.float32(0.4)), float(np.float32(0.2)))
    assert info["x"] == straight.x_final
    np.testing.assert_array_equal(info["x_mean_cycles"], straight.x_mean[50:])


def test_simulation_failure_ends_the_episode_with_a_flag():
    env = single_from_config({"solver": {"max_steps": 10}, "env": {"failure_penalty": -3.0}})
    env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(np.array([0.5, 0.5], np.float32))
    assert terminated and info["failed"] and info["status"] == "MAX_STEPS" and reward == -3.0
    assert env.observation_space.contains(obs)


def test_leaving_the_window_clip_or_terminate():
    action = np.array([0.5, 0.3], np.float32)  # from x0 = 0.05 this drives the bubble towards the node
    clip = BubblePositionEnv()
    clip.reset(seed=0, options={"x0": 0.05, "x_target": 0.2})
    obs, _, terminated, _, info = clip.step(action)
    assert info["x"] < 0.05 and not terminated and obs[1] == np.float32(0.2)
    stop = single_from_config({"env": {"window_exit": "terminate"}})
    stop.reset(seed=0, options={"x0": 0.05, "x_target": 0.2})
    _, reward, terminated, _, info = stop.step(action)
    assert terminated and info["left_window"] and reward == EnvSettings().failure_penalty


def test_vector_env_equals_single_envs_with_the_same_seeds_and_actions():
    n, seed = 3, 11
    config = {"env": {"max_episode_steps": 3}}
    venv = vector_from_config(n, config)
    singles = [gym.make(ENV_ID, config=config, max_episode_steps=3) for _ in range(n)]
    obs_v, _ = venv.reset(seed=seed)
    obs_s = [env.reset(seed=seed + i)[0] for i, env in enumerate(singles)]
    np.testing.assert_array_equal(obs_v, np.stack(obs_s))
    rng = np.random.default_rng(0)
    done = np.zeros(n, bool)
    for _ in range(9):  # crosses two autoresets
        actions = rng.uniform(0, 1, (n, 2)).astype(np.float32)
        obs_v, rew_v, term_v, trunc_v, info_v = venv.step(actions)
        for i, env in enumerate(singles):
            if done[i]:  # NEXT_STEP: this step resets and ignores the action
                obs, _ = env.reset()
                rew, term, trunc = 0.0, False, False
                assert info_v["reset"][i]
            else:
                obs, rew, term, trunc, info = env.step(actions[i])
                assert info_v["x"][i] == info["x"]
            np.testing.assert_array_equal(obs_v[i], obs)
            assert (rew_v[i], term_v[i], trunc_v[i]) == (rew, term, trunc)
        done = term_v | trunc_v


def _episodes(mode, steps=14):
    """Per row, its episodes as (observations, rewards, terminated, truncated), under an autoreset mode; the
    actions are a fixed function of the observation, so both modes choose alike."""
    from gymnasium.vector import AutoresetMode

    n = 3
    venv = vector_from_config(n, {"env": {"max_episode_steps": 3}, "randomization": {"position_noise_over_lambda":
                                                                                        0.001}},
                              autoreset_mode=getattr(AutoresetMode, mode))
    obs, _ = venv.reset(seed=5)
    rows = [[[obs[i]], [], [], []] for i in range(n)]
    episodes = [[] for _ in range(n)]
    for _ in range(steps):
        actions = np.stack([np.clip(o[:2] / 4, 0, 1) for o in obs]).astype(np.float32)
        obs, rew, term, trunc, info = venv.step(actions)
        for i in range(n):
            if mode == "NEXT_STEP" and info["reset"][i]:  # the reset step: the new episode's first observation
                rows[i] = [[obs[i]], [], [], []]
                continue
            last = info["final_obs"][i] if mode == "SAME_STEP" and info.get("_final_obs", np.zeros(n))[i] else obs[i]
            rows[i][0].append(last)
            rows[i][1].append(rew[i]), rows[i][2].append(term[i]), rows[i][3].append(trunc[i])
            if term[i] or trunc[i]:
                episodes[i].append([np.array(v) for v in rows[i]])
                rows[i] = [[obs[i]], [], [], []]  # SAME_STEP: obs is already the new episode's first
    return episodes


def test_same_step_autoreset_plays_the_episodes_next_step_plays():
    """SAME_STEP (Stable-Baselines3's convention) resets an ended row in the step that ended it, the ended
    episode's last observation in info["final_obs"]: each row's episodes are those of NEXT_STEP, bit for bit."""
    same, next_ = _episodes("SAME_STEP"), _episodes("NEXT_STEP", steps=20)
    for row_same, row_next in zip(same, next_):
        assert len(row_same) >= 3  # crosses several resets
        for a, b in zip(row_same, row_next):
            for x, y in zip(a, b):
                np.testing.assert_array_equal(x, y)


def test_make_vec_uses_the_vector_entry_point():
    venv = gym.make_vec(ENV_ID, num_envs=4, config={"env": {"threads": 2}})
    assert isinstance(venv.unwrapped, BubblePositionVectorEnv)
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (4, 3) and venv.observation_space.contains(obs)
    obs, reward, terminated, truncated, info = venv.step(np.full((4, 2), 0.3, np.float32))
    assert reward.shape == (4,) and terminated.dtype == bool and info["x_mean_cycles"].shape == (4, 50)


def test_vector_failure_leaves_neighbours_alone():
    config = {"env": {"pa_max_bar": 1.0e5}}
    venv = vector_from_config(2, config)
    venv.reset(seed=0, options={"x0": 0.1, "x_target": 0.2})
    _, reward, terminated, _, info = venv.step(np.array([[0.3, 0.1], [1.0e5, 0.1]], np.float32))
    assert list(info["failed"]) == [False, True] and terminated[1] and not terminated[0]
    single = single_from_config(config)
    single.reset(seed=0, options={"x0": 0.1, "x_target": 0.2})
    _, r0, _, _, info0 = single.step(np.array([0.3, 0.1], np.float32))
    assert info["x"][0] == info0["x"] and reward[0] == r0


def test_make_env_takes_the_time_limit_from_the_config():
    from bubblerep.envs import make_env

    env = make_env({"env": {"max_episode_steps": 2}})
    env.reset(seed=0, options={"x0": 0.1, "x_target": 0.24})
    flags = [env.step(np.zeros(2, np.float32))[3] for _ in range(2)]
    assert flags == [False, True]


def test_thread_counts_stay_as_set_after_a_batched_step():
    import numba
    import torch

    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        env = vector_from_config(4, {"env": {"threads": 2}})
        env.reset(seed=0)
        env.step(np.full((4, 2), 0.3, np.float32))
        assert torch.get_num_threads() == 1
        assert numba.threading_layer() == "workqueue"  # not OpenMP, which shares torch's libgomp
    finally:
        torch.set_num_threads(previous)
