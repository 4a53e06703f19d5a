"""DDPG: networks, soft update, buffer, terminal handling, determinism, resume, export."""

import gymnasium as gym
import numpy as np
import pytest
import torch

from bubblerep.agents.ddpg import DDPG, ReplayBuffer, soft_update
from bubblerep.agents.networks import Actor
from bubblerep.agents.policy import export_policy, load_policy
from bubblerep.agents.settings import DDPGSettings, TrainingSettings
from bubblerep.agents.train import train
from bubblerep.envs import vector_from_config

SMALL_AGENT = DDPGSettings(hidden_layers=(16, 16), batch_size=8, buffer_size=64)
ENV_CONFIG = {"env": {"max_episode_steps": 3}}


def small_training(total, **kw):
    return TrainingSettings(total_env_steps=total, num_envs=2, seed=3, device="cpu", learning_starts=10, **kw)


def test_actor_output_is_rescaled_into_the_bounds():
    torch.manual_seed(0)
    actor = Actor(3, 2, (8,), "tanh", low=[0.0, 0.0], high=[1.0, 1.0])
    with torch.no_grad():
        actor.net[-1].weight.zero_()
        actor.net[-1].bias.copy_(torch.tensor([0.0, 100.0]))
    out = actor(torch.rand(5, 3)).detach()
    np.testing.assert_allclose(out[:, 0], 0.5)  # tanh(0) = 0 -> the middle of [0, 1] bar
    np.testing.assert_allclose(out[:, 1], 1.0)  # saturated -> the upper bound
    wide = Actor(3, 1, (8,), "relu", low=[-2.0], high=[2.0])
    assert torch.all(wide(100 * torch.randn(50, 3)).detach().abs() <= 2.0)


def test_soft_update_formula():
    torch.manual_seed(0)
    source, target = torch.nn.Linear(3, 2), torch.nn.Linear(3, 2)
    expected = [0.1 * s.detach() + 0.9 * t.detach() for s, t in zip(source.parameters(), target.parameters())]
    soft_update(target, source, 0.1)
    for e, t in zip(expected, target.parameters()):
        torch.testing.assert_close(t, e)


def test_replay_buffer_wraps_around():
    buf = ReplayBuffer(5, 3, 2)
    for rewards in (np.arange(4.0), np.array([10.0, 11.0, 12.0])):
        n = rewards.size
        obs = np.repeat(rewards[:, None], 3, axis=1)
        buf.add(obs, np.zeros((n, 2)), rewards, obs, np.zeros(n))
    assert buf.size == 5 and buf.pos == 2
    # 10 filled the last slot, 11 and 12 overwrote the two oldest (0 and 1)
    np.testing.assert_array_equal(buf.rewards, [11, 12, 2, 3, 10])
    np.testing.assert_array_equal(buf.obs[:, 0], buf.rewards)


def test_no_bootstrapping_through_terminated():
    torch.manual_seed(0)
    agent = DDPG(DDPGSettings(hidden_layers=(8,)), 3, 2, [0, 0], [1, 1], torch.device("cpu"))
    obs, next_obs = torch.rand(4, 3), torch.rand(4, 3)
    actions, rewards = torch.rand(4, 2), torch.rand(4)
    terminated = torch.tensor([1.0, 1.0, 0.0, 0.0])
    with torch.no_grad():
        q = agent.critic(obs, actions)
        bootstrap = agent.critics_target[0](next_obs, agent.actor_target(next_obs))
        target = rewards + 0.99 * (1 - terminated) * bootstrap
    loss = agent.update((obs, actions, rewards, next_obs, terminated))["critic_loss"]
    assert loss == pytest.approx(float(((q - target) ** 2).mean()), rel=1e-6)
    assert target[0] == rewards[0] and target[2] != rewards[2]


def test_policy_delay_updates_the_actor_every_second_step():
    agent = DDPG(DDPGSettings(hidden_layers=(8,), policy_delay=2), 3, 2, [0, 0], [1, 1], torch.device("cpu"))
    batch = (torch.rand(4, 3), torch.rand(4, 2), torch.rand(4), torch.rand(4, 3), torch.zeros(4))
    assert ["actor_loss" not in agent.update(batch) for _ in range(4)] == [True, False, True, False]


def test_fused_adam_is_adam_up_to_rounding():
    """agent.fused_adam swaps torch's kernel, not the update rule: ten updates agree to float rounding."""
    batch = (torch.rand(16, 3), torch.rand(16, 2), torch.rand(16), torch.rand(16, 3), torch.zeros(16))
    agents = {}
    for fused in (False, True):
        torch.manual_seed(0)
        agents[fused] = DDPG(DDPGSettings(hidden_layers=(8, 8), fused_adam=fused), 3, 2, [0, 0], [1, 1],
                             torch.device("cpu"))
        for _ in range(10):
            agents[fused].update(batch)
    assert [g.get("fused") for g in agents[True].critic_opt.param_groups] == [True]
    assert not agents[False].critic_opt.param_groups[0].get("fused")
    for a, b in zip(agents[False].actor.parameters(), agents[True].actor.parameters()):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=1e-6)
    moved = [(a - b).abs().max() for a, b in zip(agents[True].actor.parameters(),
                                                  agents[True].actor_target.parameters())]
    assert max(moved) > 1e-4  # the updates did move the actor (away from its slowly following target)


def test_exploration_noise_scale():
    agent = DDPG(DDPGSettings(hidden_layers=(8,)), 3, 2, [0, 0], [1, 1], torch.device("cpu"))
    np.testing.assert_allclose(agent.noise_std(0), 0.05)  # 0.1 of the half range of [0, 1] bar
    bar = DDPG(DDPGSettings(hidden_layers=(8,), noise_space="action"), 3, 2, [0, 0], [1, 1], torch.device("cpu"))
    np.testing.assert_allclose(bar.noise_std(0), 0.1)


def weights(agent):
    return torch.cat([p.detach().flatten() for p in agent.actor.parameters()])


def test_training_is_deterministic_and_keeps_autoreset_transitions_out():
    runs = [train(vector_from_config(2, ENV_CONFIG), SMALL_AGENT, small_training(24), progress=False)
            for _ in range(2)]
    torch.testing.assert_close(weights(runs[0].agent), weights(runs[1].agent), rtol=0, atol=0)
    log = runs[0].log
    assert log.sizes["episode"] >= 6 and (log.episode_length <= 3).all()
    # every episode that ended before the last step cost its environment one ignored (autoreset) step
    ignored = int((log.episode_end_step < 24).sum())
    assert ignored >= 4 and runs[0].buffer.size == 24 - ignored
    assert np.isfinite(log.critic_loss[-1]) and log.attrs["seconds_simulation"] > 0


def test_resume_equals_training_straight_through(tmp_path):
    ckpt = tmp_path / "ckpt.pt"
    train(vector_from_config(2, ENV_CONFIG), SMALL_AGENT, small_training(16), checkpoint=ckpt, progress=False)
    resumed = train(vector_from_config(2, ENV_CONFIG), SMALL_AGENT, small_training(30), resume=ckpt,
                    progress=False)
    straight = train(vector_from_config(2, ENV_CONFIG), SMALL_AGENT, small_training(30), progress=False)
    torch.testing.assert_close(weights(resumed.agent), weights(straight.agent), rtol=0, atol=0)
    for name in ("episode_return", "episode_length", "critic_loss"):
        np.testing.assert_array_equal(resumed.log[name], straight.log[name])


def test_the_log_names_the_machines_that_trained_it_a_resume_elsewhere_both(tmp_path, monkeypatch):
    from bubblerep.agents import train as train_module

    ckpt = tmp_path / "ckpt.pt"
    monkeypatch.setattr(train_module, "machine_label", lambda: "CPU A; torch CPU capability AVX2")
    first = train(vector_from_config(2, ENV_CONFIG), SMALL_AGENT, small_training(16), checkpoint=ckpt, progress=False)
    assert first.log.attrs["trained_on"] == "CPU A; torch CPU capability AVX2"
    monkeypatch.setattr(train_module, "machine_label", lambda: "CPU B; torch CPU capability AVX512")
    resumed = train(vector_from_config(2, ENV_CONFIG), SMALL_AGENT, small_training(30), resume=ckpt, progress=False)
    assert resumed.log.attrs["trained_on"] == "CPU A; torch CPU capability AVX2 then CPU B; torch CPU capability AVX512"


def test_exported_policy_acts_like_the_agent(tmp_path):
    result = train(vector_from_config(2, ENV_CONFIG), SMALL_AGENT, small_training(16), progress=False)
    path = export_policy(result.agent, tmp_path / "policy.pt")
    policy = load_policy(path)
    obs = np.random.default_rng(0).uniform(0.2, 1.0, (5, 3)).astype(np.float32)
    np.testing.assert_allclose(policy(obs), result.agent.act(obs), rtol=1e-6)
    assert np.all((policy(obs) >= 0) & (policy(obs) <= 1))
    with pytest.raises(ValueError, match="takes 3"):
        policy(obs[:, :2])


def test_a_short_training_run_on_the_bubble_env_end_to_end(tmp_path, capsys):
    from bubblerep.cli import main
    from bubblerep.io import load_netcdf

    log_path, policy_path = tmp_path / "log.nc", tmp_path / "policy.pt"
    rc = main(["train", "--total-env-steps", "200", "--no-progress", "--log-out", str(log_path),
               "--policy-out", str(policy_path), "--config-json",
               '{"training": {"num_envs": 4, "learning_starts": 40}, "agent": {"hidden_layers": [32, 32], '
               '"batch_size": 32}}'])
    assert rc == 0
    log = load_netcdf(log_path)
    assert log.sizes["step"] == 50 and log.sizes["episode"] > 5 and int(log.failures[-1]) == 0
    assert log.attrs["seed"] == 1 and "config_hash" in log.attrs
    assert main(["policy", "act", "--policy", str(policy_path), "--obs", "0.8", "0.4", "0.4"]) == 0
    action = __import__("json").loads(capsys.readouterr().out.strip().splitlines()[-1])["action"]
    assert len(action) == 2 and all(0 <= a <= 1 for a in action)


def test_trains_on_any_gymnasium_vector_env():
    env = gym.make_vec("Pendulum-v1", num_envs=1, vectorization_mode="sync")
    settings = TrainingSettings(total_env_steps=300, num_envs=1, device="cpu", learning_starts=100)
    result = train(env, DDPGSettings(hidden_layers=(16,), batch_size=16), settings, progress=False)
    assert result.log.sizes["episode"] == 1 and result.log.episode_length[0] == 200
