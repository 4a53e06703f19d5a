"""Training with Stable-Baselines3 (bubblerep.agents.sb3_train): logged, evaluated, exported and resumed as the
in-house trainer's runs are, and its policy file played by the portable inference as SB3 plays the model."""

import numpy as np
import pytest
import torch
from gymnasium.vector import AutoresetMode

pytest.importorskip("stable_baselines3")

from bubblerep.agents.policy import load_policy, write_policy  # noqa: E402
from bubblerep.agents.sb3_train import policy_output, train_sb3  # noqa: E402
from bubblerep.agents.settings import DDPGSettings, TrainingSettings  # noqa: E402
from bubblerep.envs import vector_from_config  # noqa: E402

CONFIG = {"env": {"max_episode_steps": 4, "success_reward": 100.0, "failure_penalty": -100.0}}


def _settings(algorithm, steps=192, **training):
    agent = DDPGSettings(algorithm=algorithm, hidden_layers=(16, 16), batch_size=32, rollout_steps=16, epochs=2)
    return agent, TrainingSettings(**{"total_env_steps": steps, "num_envs": 4, "learning_starts": 64,
                                      "eval_every_env_steps": 96, "eval_grid_points": 2, "eval_max_steps": 3,
                                      "policy_selection": "best", **training})


def _env():
    return vector_from_config(4, CONFIG, autoreset_mode=AutoresetMode.SAME_STEP)


@pytest.mark.parametrize("algorithm", ["ppo", "sac", "sb3_td3"])
def test_a_run_logs_as_the_in_house_trainer_and_its_policy_file_acts_as_the_model(algorithm, tmp_path):
    agent, training = _settings(algorithm)
    result = train_sb3(_env(), agent, training, progress=False)
    log = result.log
    assert list(log.eval_step.values) == [96, 192] and log.sizes["episode"] > 0
    assert set(np.unique(log.episode_length.values)) <= {1, 2, 3, 4}
    assert log.attrs["best_step"] in (96, 192) and log.attrs["seconds_simulation"] > 0
    assert result.model.num_timesteps == 192
    path = write_policy(tmp_path / "p.pt", obs_dim=3, act_dim=2, hidden_layers=agent.hidden_layers,
                        activation=agent.activation, action_low=[0, 0], action_high=[1, 1],
                        state_dict=result.actor.state_dict(), output=policy_output(agent))
    policy = load_policy(path)
    obs = np.random.default_rng(0).uniform([0.2, 0.2, -1], [1, 1, 1], (64, 3)).astype(np.float32)
    expected = result.model.predict(obs, deterministic=True)[0]
    np.testing.assert_allclose(policy(obs), expected, atol=2e-6)  # SB3's float32 forward, ours float64
    np.testing.assert_allclose(policy.torch_actions(obs), expected, atol=2e-6)


def test_ppos_mean_is_clipped_to_the_bounds_not_squashed():
    agent, _ = _settings("ppo")
    assert policy_output(agent) == "clip" and policy_output(_settings("sac")[0]) == "tanh"
    state = {"net.0.weight": torch.zeros(2, 3), "net.0.bias": torch.tensor([3.0, -0.25])}
    from bubblerep.agents.networks import Actor

    actor = Actor(3, 2, (), "tanh", [0, 0], [1, 1], "clip")
    actor.net.load_state_dict({k.removeprefix("net."): v for k, v in state.items()})
    assert actor(torch.zeros(1, 3)).tolist() == [[1.0, 0.0]]


def test_a_resumed_run_goes_on_from_its_checkpoint(tmp_path):
    agent, training = _settings("sac")
    checkpoint = tmp_path / "ck.pt"
    first = train_sb3(_env(), agent, training, checkpoint=checkpoint, progress=False)
    longer = TrainingSettings(**{**training.to_dict(), "total_env_steps": 288})
    resumed = train_sb3(_env(), agent, longer, resume=checkpoint, progress=False)
    assert list(resumed.log.eval_step.values) == [96, 192, 288]
    assert resumed.model.num_timesteps == 288 and resumed.model.replay_buffer.size() == 288 // 4
    np.testing.assert_array_equal(resumed.log.episode_return.values[:first.log.sizes["episode"]],
                                  first.log.episode_return.values)


def test_a_checkpoint_written_mid_run_carries_the_clock_to_the_resumed_run(tmp_path, monkeypatch):
    """A run stopped after its first checkpoint (here: its second evaluation raises) resumes with the simulation and
    update time it had spent, not only its evaluations'."""
    import bubblerep.agents.sb3_train as sb3_train

    agent, training = _settings("sac", checkpoint_every_env_steps=96)
    evaluate, calls = sb3_train._evaluate, []

    def stopped_on_the_second(*args):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt("the session's end")
        return evaluate(*args)

    monkeypatch.setattr(sb3_train, "_evaluate", stopped_on_the_second)
    with pytest.raises(KeyboardInterrupt):
        train_sb3(_env(), agent, training, checkpoint=tmp_path / "ck.pt", progress=False)
    saved = torch.load(tmp_path / "ck.pt", weights_only=False)
    assert saved["steps"] == 96
    assert saved["state"]["log"].seconds["simulation"] > 0 and saved["state"]["log"].seconds["updates"] > 0


def test_a_recurrent_policy_trains_is_scored_by_its_log_and_is_refused_by_the_portable_inference(tmp_path):
    from bubblerep.agents.policy import PolicyFileError, write_recurrent_model

    agent, training = _settings("recurrent_ppo", steps=128, eval_every_env_steps=64)
    result = train_sb3(_env(), agent, training, progress=False)
    assert list(result.log.eval_step.values) == [64, 128] and result.actor is None
    assert 0.0 <= result.log.attrs["best_success"] <= 1.0
    path = write_recurrent_model(tmp_path / "policy.pt", result.model, {"best": result.best})
    with pytest.raises(PolicyFileError, match="recurrent SB3 model"):
        load_policy(path)
    # shipped: its log and a card that says why the model stays with the run
    import json

    from bubblerep.experiments.training.jobs import ship_job
    from bubblerep.io import write_netcdf

    result.log.attrs.update({"config": json.dumps(CONFIG), "git_commit": "0" * 40})
    write_netcdf(result.log, tmp_path / "log.nc")
    ship_job(tmp_path, tmp_path / "shipped")
    card = json.loads((tmp_path / "shipped" / "policy.json").read_text())
    assert (tmp_path / "shipped" / "episodes.nc").is_file() and not (tmp_path / "shipped" / "policy.pt").exists()
    assert card["policy"] is None and "portable inference" in card["not_shipped"]
    assert card["best_evaluation"] == result.best
