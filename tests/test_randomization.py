"""Domain randomisation: every draw from the environment's generator, nothing drawn when off."""

import gymnasium as gym
import numpy as np
import pytest

import bubblerep  # noqa: F401  (registers the environment)
from bubblerep.envs import ENV_ID, single_from_config, vector_from_config
from bubblerep.envs.randomization import Randomization
from bubblerep.params import ParameterError

ALL = {"radius_relative_spread": 0.05, "amplitude_error": 0.1, "position_noise_over_lambda": 0.002,
       "position_offset_over_lambda": 0.003}
ACTIONS = np.array([[0.6, 0.2], [0.3, 0.5], [0.9, 0.0]], np.float32)


def episode(env, seed):
    """Observations, applied amplitudes, true positions and the radius of a three-step episode."""
    obs, info = env.reset(seed=seed, options={"x0": 0.1, "x_target": 0.2})
    out = {"obs": [obs], "applied": [], "x": [], "radius": info["radius_um"]}
    for action in ACTIONS:
        obs, _, _, _, info = env.step(action)
        out["obs"].append(obs)
        out["applied"].append(info["pa_applied_bar"])
        out["x"].append(info["x"])
    return {k: np.asarray(v) for k, v in out.items()}


def test_off_draws_nothing_and_observes_the_true_positions():
    env = single_from_config({})
    assert not env.randomization.enabled
    run = episode(env, 3)
    np.testing.assert_array_equal(run["applied"], ACTIONS.astype(float))
    np.testing.assert_array_equal(run["obs"][1:, 1], np.float32(4 * np.clip(run["x"], 0.05, 0.25)))
    assert run["radius"] == 60.0
    # the generator gave the two draws of the start and target only: its next number is the 3rd
    expected = np.random.default_rng(3)
    expected.uniform(size=2)
    assert env.np_random.uniform() == expected.uniform()


@pytest.mark.parametrize("level", list(ALL))
def test_each_perturbation_follows_the_seed(level):
    env = single_from_config({"randomization": {level: ALL[level]}})
    a, b, c = episode(env, 1), episode(env, 1), episode(env, 2)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)  # the same seed: the same episode
    differs = {key: not np.array_equal(a[key], c[key]) for key in a}
    assert differs["obs"] and (differs["x"] or level.startswith("position"))  # another seed: another one
    if level == "radius_relative_spread":
        assert 57.0 <= a["radius"] <= 63.0 and a["radius"] != 60.0 and differs["radius"]
    if level == "amplitude_error":
        ratio = a["applied"][ACTIONS > 0] / ACTIONS[ACTIONS > 0]
        assert np.all(np.abs(ratio - 1) <= 0.1) and not np.allclose(ratio, 1)
        assert (a["applied"][ACTIONS == 0] == 0).all()
    if level.startswith("position"):
        # the bubble itself is not disturbed: the true trajectory is the unperturbed one
        np.testing.assert_array_equal(a["x"], episode(single_from_config({}), 1)["x"])
        seen = a["obs"][1:, 1] / 4 - a["x"]
        assert np.abs(seen).max() > 1e-4


def test_the_vector_env_equals_single_envs_under_randomisation():
    config = {"randomization": ALL}
    venv = vector_from_config(3, config)
    singles = [gym.make(ENV_ID, config=config) for _ in range(3)]
    start = {"x0": 0.1, "x_target": 0.2}  # no episode ends within the three steps
    obs_v, info_v = venv.reset(seed=5, options=start)
    for i, env in enumerate(singles):
        obs, info = env.reset(seed=5 + i, options=start)
        np.testing.assert_array_equal(obs_v[i], obs)
        assert info_v["radius_um"][i] == info["radius_um"]
    for action in ACTIONS:
        obs_v, rew_v, *_, info_v = venv.step(np.tile(action, (3, 1)))
        for i, env in enumerate(singles):
            obs, rew, *_, info = env.step(action)
            np.testing.assert_array_equal(obs_v[i], obs)
            np.testing.assert_array_equal(info_v["pa_applied_bar"][i], info["pa_applied_bar"])
            assert rew_v[i] == rew and info_v["x"][i] == info["x"] and not info["success"]


def test_a_resumed_vector_env_continues_the_same_perturbations():
    venv = vector_from_config(2, {"randomization": ALL})
    venv.reset(seed=0)
    venv.step(ACTIONS[:2])
    state = venv.get_state()
    straight = venv.step(ACTIONS[1:3])[0]
    again = vector_from_config(2, {"randomization": ALL})
    again.reset(seed=9)
    again.set_state(state)
    np.testing.assert_array_equal(again.step(ACTIONS[1:3])[0], straight)


def test_bad_levels_are_errors():
    for bad in ({"amplitude_error": -0.1}, {"radius_relative_spread": 0.5}, {"amplitude_error_distribution": "cauchy"},
                {"position_noise": 0.1}):
        with pytest.raises(ParameterError):
            Randomization.from_dict(bad)
