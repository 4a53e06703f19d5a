"""The direct search's demonstrations (bubblerep.experiments.training.demonstrations) and the replay buffer that
starts with them (training.demonstrations: direct_search)."""

import numpy as np
import pytest

from bubblerep.agents.settings import DDPGSettings, TrainingSettings
from bubblerep.agents.train import train
from bubblerep.envs import config_objects, vector_from_config
from bubblerep.experiments.training.demonstrations import demonstrations, transitions
from bubblerep.params import ParameterError

CONFIG = {"env": {"max_episode_steps": 2, "success_reward": 100.0, "failure_penalty": -100.0}}


@pytest.fixture(scope="module")
def demos():
    system, solver, env_settings, _ = config_objects(CONFIG)
    return demonstrations(system, solver, env_settings, episodes=4, candidates=3, seed=0)


def test_every_step_of_the_search_is_a_transition_on_its_candidate_grid(demos):
    n = demos.sizes["transition"]
    assert 4 <= n <= 8 and demos.attrs["episodes"] == 4 and demos.attrs["seconds"] > 0
    assert set(np.unique(demos.action.values)) <= {0.0, 0.5, 1.0}
    success, terminated = demos.success.values.astype(bool), demos.terminated.values.astype(bool)
    assert (terminated[success]).all() and demos.attrs["successes"] == success.sum()
    np.testing.assert_allclose(demos.reward.values[success], demos.reward.values[success].clip(100, None))
    obs, next_obs = demos.obs.values, demos.next_obs.values
    assert np.isfinite(obs).all() and np.isfinite(next_obs).all() and obs.shape[1] == 3


def test_the_buffer_starts_with_the_demonstrations_and_the_run_counts_only_its_own_steps(demos):
    agent = DDPGSettings(hidden_layers=(8,), batch_size=4)
    settings = TrainingSettings(total_env_steps=8, num_envs=2, learning_starts=4, demonstrations="direct_search")
    result = train(vector_from_config(2, CONFIG), agent, settings, progress=False, demonstrations=transitions(demos))
    n = demos.sizes["transition"]
    # its own 8 steps, less the autoresetting environments' (NEXT_STEP: their action is ignored, not stored)
    assert n < result.buffer.size <= n + 8 and int(result.log.step.values[-1]) == 8
    np.testing.assert_array_equal(result.buffer.actions[:n], demos.action.values)
    with pytest.raises(ParameterError, match="demonstrations"):
        train(vector_from_config(2, CONFIG), agent, settings, progress=False)
