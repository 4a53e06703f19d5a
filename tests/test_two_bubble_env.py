"""bubblerep/TwoBubblePosition-v0: Gymnasium's checker, the single env as a batch of one, the autoreset modes on the
same episodes, the reset options, success, touching, and clear errors."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

from bubblerep.envs import TWO_BUBBLE_ENV_ID, make_env, two_bubble_config_objects
from bubblerep.envs.two_bubble_env import TwoBubblePositionEnv, TwoBubblePositionVectorEnv, pair_outcome
from bubblerep.params import ParameterError

SHORT = {"env": {"step_cycles": 10, "max_episode_steps": 3, "success_reward": 100.0, "failure_penalty": -100.0}}
ACTIONS = [(0.2, 0.1), (0.0, 0.3), (0.3, 0.0), (0.1, 0.1)]


def _vector(n, mode=AutoresetMode.NEXT_STEP, config=SHORT):
    return TwoBubblePositionVectorEnv(n, *two_bubble_config_objects(config), autoreset_mode=mode)


def test_gymnasium_checks_the_env_and_make_registers_it():
    env = make_env(SHORT, two_bubbles=True)
    assert env.spec.id == TWO_BUBBLE_ENV_ID and env.spec.max_episode_steps == 3
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=1)
    assert obs.shape == (6,) and obs.dtype == np.float32 and env.observation_space.contains(obs)
    assert info["x"].shape == (2,) and 0.01 <= abs(info["x"][1] - info["x"][0]) <= 0.05
    vec = gym.make_vec(TWO_BUBBLE_ENV_ID, num_envs=2, config=SHORT)
    assert vec.reset(seed=1)[0].shape == (2, 6)


def test_the_single_env_is_row_i_of_the_batch_seeded_seed_plus_i():
    batch = _vector(2)
    obs_b, _ = batch.reset(seed=5)
    single = TwoBubblePositionEnv(*two_bubble_config_objects(SHORT))
    obs_s, _ = single.reset(seed=6)
    assert np.array_equal(obs_b[1], obs_s)
    for action in ACTIONS[:2]:
        obs_b, reward_b, term_b, _, info_b = batch.step(np.array([action, action]))
        obs_s, reward_s, term_s, _, info_s = single.step(action)
        assert np.array_equal(obs_b[1], obs_s) and reward_b[1] == reward_s and term_b[1] == term_s
        assert np.array_equal(info_b["x"][1], info_s["x"]) and info_s["status"] == "OK"


def _episodes(mode, steps):
    """Per ended episode, its last step's (reward, terminated, truncated) and last observation, row by row; each
    episode's k-th step takes ACTIONS[k] (NEXT_STEP's reset steps take a zero action, ignored)."""
    env = _vector(2, mode)
    env.reset(seed=11)
    ended = {0: [], 1: []}
    in_episode = np.zeros(2, int)
    resetting = np.zeros(2, bool)
    for _ in range(steps):
        actions = np.array([(0.0, 0.0) if resetting[i] else ACTIONS[in_episode[i]] for i in range(2)])
        obs, reward, terminated, truncated, info = env.step(actions)
        in_episode = np.where(resetting, 0, in_episode + 1)
        for i in np.flatnonzero(terminated | truncated):
            last = info["final_obs"][i] if mode == AutoresetMode.SAME_STEP else obs[i]
            ended[i].append((reward[i], terminated[i], truncated[i], last.tobytes()))
            in_episode[i] = 0
        resetting = (terminated | truncated) & (mode == AutoresetMode.NEXT_STEP)
    return ended


def test_same_step_autoreset_plays_the_episodes_next_step_plays():
    """NEXT_STEP spends one step per episode on the reset, so 8 of its steps hold the episodes 6 SAME_STEP steps
    hold (3 steps each): the same ends, the same last observations."""
    next_step, same_step = _episodes(AutoresetMode.NEXT_STEP, 8), _episodes(AutoresetMode.SAME_STEP, 6)
    assert all(len(same_step[i]) == 2 for i in range(2))
    assert next_step == same_step


def test_an_ended_row_holds_when_autoreset_is_disabled():
    env = _vector(1, AutoresetMode.DISABLED)
    env.reset(seed=2)
    for action in ACTIONS[:3]:
        obs, *_ = env.step(np.array([action]))
    held, reward, terminated, truncated, info = env.step(np.array([ACTIONS[3]]))
    assert np.array_equal(held, obs) and reward[0] == 0.0 and not (terminated[0] or truncated[0])
    assert info["solver_steps"][0] == 0


def test_both_at_their_targets_is_a_success_and_fixed_options_are_used():
    env = TwoBubblePositionEnv(*two_bubble_config_objects(SHORT))
    _, info = env.reset(seed=0, options={"x0": (0.12, 0.15), "x_target": (0.121, 0.149)})
    assert np.array_equal(info["x"], [0.12, 0.15]) and np.array_equal(info["x_target"], [0.121, 0.149])
    _, reward, terminated, _, info = env.step((0.0, 0.0))
    assert info["success"] and terminated and 100.0 < reward <= 101.0


def test_touching_bubbles_end_the_episode_as_a_failure():
    config = {"env": {**SHORT["env"], "step_cycles": 50}, "two_bubbles": {"radii_um": [60.0, 60.0],
                                                                          "separation_min_over_lambda": 0.004}}
    env = TwoBubblePositionEnv(*two_bubble_config_objects(config))
    env.reset(seed=0, options={"x0": (0.150, 0.154), "x_target": (0.10, 0.12)})
    _, reward, terminated, _, info = env.step((0.3, 0.0))
    assert info["touching"] and info["failed"] and terminated and reward == -100.0 and info["status"] == "TOUCHING"


@pytest.mark.parametrize("window_exit", ["clip", "terminate"])
def test_leaving_the_window_ends_the_episode_as_a_failure_only_with_the_tasks_terminate(window_exit):
    # the 50 kHz wave at 0.6 bar takes both bubbles below x_min = 0.05 in one step
    config = {"env": {**SHORT["env"], "step_cycles": 50, "window_exit": "clip"},
              "two_bubbles": {"window_exit": window_exit}}
    env = TwoBubblePositionEnv(*two_bubble_config_objects(config))
    env.reset(seed=0, options={"x0": (0.052, 0.07), "x_target": (0.10, 0.12)})
    _, reward, terminated, _, info = env.step((0.0, 0.6))
    assert info["status"] == "OK" and (info["x"] < 0.05).any()
    stops = window_exit == "terminate"
    assert info["left_window"] == terminated == stops and (reward == -100.0) == stops


@pytest.mark.parametrize("pair_reward", ["mean", "worst"])
def test_the_pairs_reward_is_the_mean_or_the_worse_of_its_bubbles_shaped_rewards(pair_reward):
    settings, task = two_bubble_config_objects({"two_bubbles": {"pair_reward": pair_reward}})[2:]
    x_target = np.array([[0.10, 0.14], [0.10, 0.14], [0.10, 0.14]])
    # one bubble on its target, the other far; both half way; both within tolerance
    x_new = np.array([[0.10, 0.24], [0.13, 0.17], [0.105, 0.135]])
    reward, terminated, success = pair_outcome(settings, task, x_new, x_target, np.zeros(3, int))[:3]
    each = settings.reward(x_new, x_target)
    combined = each.min(axis=1) if pair_reward == "worst" else each.mean(axis=1)
    assert np.array_equal(reward, combined + np.array([0.0, 0.0, settings.success_reward]))
    assert success.tolist() == terminated.tolist() == [False, False, True]
    # the concave shaped reward: the mean prefers one bubble home to both half way, the worse bubble does not
    assert (reward[0] > reward[1]) == (pair_reward == "mean")


def test_the_pairs_success_tolerance_is_the_tasks_not_one_bubbles():
    x_target = np.array([[0.10, 0.14]])
    x_new = x_target + [[0.011, -0.011]]
    for env_tol, pair_tol, arrived in ((0.01, 0.01, False), (0.02, 0.01, False), (0.01, 0.0125, True)):
        settings, task = two_bubble_config_objects({"env": {"success_tolerance_over_lambda": env_tol},
                                                    "two_bubbles": {"success_tolerance_over_lambda": pair_tol}})[2:]
        assert pair_outcome(settings, task, x_new, x_target, np.zeros(1, int))[2].tolist() == [arrived]


@pytest.mark.parametrize("options, message", [
    ({"x0": (0.12, 0.125)}, "apart"),
    ({"x_target": (0.02, 0.05)}, "must lie in"),
    ({"x0": (0.1,)}, "two positions"),
    ({"start": (0.1, 0.12)}, "unknown reset option"),
])
def test_bad_reset_options_are_refused(options, message):
    env = TwoBubblePositionEnv(*two_bubble_config_objects(SHORT))
    with pytest.raises(ParameterError, match=message):
        env.reset(seed=0, options=options)


@pytest.mark.parametrize("config, message", [
    ({"two_bubbles": {"radii_um": [60.0]}}, "two radii"),
    ({"two_bubbles": {"separation_min_over_lambda": 0.06}}, "must be below"),
    ({"env": {"observe_radius": True}}, "observe_radius"),
])
def test_a_bad_task_is_refused_at_construction(config, message):
    with pytest.raises(ParameterError, match=message):
        TwoBubblePositionEnv(*two_bubble_config_objects(config))


def test_a_typo_in_the_keyword_is_named():
    with pytest.raises(TypeError, match="did you mean 'config'"):
        gym.make(TWO_BUBBLE_ENV_ID, confg={})


def test_a_restored_state_continues_exactly():
    env = _vector(2)
    env.reset(seed=4)
    env.step(np.array(ACTIONS[:2]))
    saved = env.get_state()
    ahead = [env.step(np.array(ACTIONS[2:4]))[0] for _ in range(2)]
    env.step(np.array(ACTIONS[:2]))  # wander off, then come back
    env.set_state(saved)
    again = [env.step(np.array(ACTIONS[2:4]))[0] for _ in range(2)]
    assert all(np.array_equal(a, b) for a, b in zip(ahead, again))


def test_uniform_targets_keep_the_starts_order_as_the_bubbles_cannot_pass_each_other():
    _, info = _vector(64).reset(seed=3)
    start_order = info["x"][:, 1] > info["x"][:, 0]
    assert np.array_equal(info["x_target"][:, 1] > info["x_target"][:, 0], start_order)
    assert 0 < start_order.sum() < 64  # either bubble may be the left one
    gap = np.abs(info["x_target"][:, 1] - info["x_target"][:, 0])
    assert ((gap >= 0.01) & (gap <= 0.05)).all()


def test_reachable_targets_are_where_random_steps_take_the_pair_within_the_task():
    config = {"env": {"step_cycles": 10}, "two_bubbles": {"targets": "reachable", "target_steps": 2,
                                                          "target_distance_min_over_lambda": 0.002}}
    env, again = _vector(3, config=config), _vector(3, config=config)
    _, info = env.reset(seed=8)
    assert np.array_equal(info["x_target"], again.reset(seed=8)[1]["x_target"])  # from the rows' own streams
    gap = np.abs(info["x_target"][:, 1] - info["x_target"][:, 0])
    assert ((gap >= 0.01) & (gap <= 0.05)).all() and ((info["x_target"] >= 0.05) & (info["x_target"] <= 0.25)).all()
    assert (np.abs(info["x_target"] - info["x"]).max(axis=1) >= 0.002).all()


def test_the_phase_is_a_third_action_with_phase_control():
    config = {**SHORT, "two_bubbles": {"phase_control": True}}
    env = TwoBubblePositionEnv(*two_bubble_config_objects(config))
    assert env.action_space.shape == (3,) and env.action_space.high[2] == 1.0
    check_env(env, skip_render_check=True)
    results = []
    for phase in (0.0, 0.3, 1.3):  # cycles of the 50 kHz wave, taken modulo 1
        env.reset(seed=3, options={"x0": (0.12, 0.15), "x_target": (0.2, 0.22)})
        _, _, _, _, info = env.step((0.3, 0.6, phase))
        results.append(info["x"])
    assert not np.array_equal(results[0], results[1]) and np.allclose(results[1], results[2], rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match=r"shape \(1, 3\)"):
        env.step((0.3, 0.6))
