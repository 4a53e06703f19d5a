"""The learning study's mechanisms: each new key reaches the code, evaluation and the run sets."""

import numpy as np
import pytest
import torch
from gymnasium.vector import AutoresetMode

from bubblerep.agents.ddpg import DDPG
from bubblerep.agents.evaluate import evaluate_pairs, grid_pairs
from bubblerep.agents.settings import DDPGSettings, TrainingSettings
from bubblerep.agents.train import train
from bubblerep.envs import vector_from_config
from bubblerep.experiments.training.runs import RunSet
from bubblerep.params import ParameterError

CPU = torch.device("cpu")


def agent(**kw):
    return DDPG(DDPGSettings(hidden_layers=(8,), **kw), 3, 2, [0, 0], [1, 1], CPU)


def test_noise_decays_linearly_after_learning_starts_then_holds():
    a = agent(exploration_noise=1.0, exploration_noise_final=0.2, noise_decay_env_steps=100)
    # normalized space: std = noise * half range (0.5 bar)
    for steps, expected in ((-50, 0.5), (0, 0.5), (50, 0.3), (100, 0.1), (1000, 0.1)):
        np.testing.assert_allclose(a.noise_std(steps), expected)
    constant = agent(exploration_noise=0.4, noise_space="action")
    np.testing.assert_allclose(constant.noise_std(10**6), 0.4)


def test_noise_std_is_what_the_actions_get():
    a = agent(exploration_noise=0.2, noise_space="action")
    obs = np.full((20000, 3), 0.6, np.float32)
    with torch.no_grad():
        torch.nn.init.zeros_(a.actor.net[-1].weight)
        torch.nn.init.zeros_(a.actor.net[-1].bias)  # deterministic action 0.5 bar: no clipping at 2.5 std
    noisy = a.act(obs, np.random.default_rng(0), np.array([0.2, 0.05]))
    np.testing.assert_allclose(noisy.std(axis=0), [0.2, 0.05], rtol=0.03)


def test_gradient_clipping_bounds_the_gradient_and_reports_the_raw_norm():
    a = agent(grad_clip_norm=1e-3)
    obs = torch.rand(16, 3)
    loss = -1e3 * a.critic(obs, a.actor(obs)).mean()
    raw = a._step(a.actor_opt, loss, a.actor.parameters())
    clipped = torch.norm(torch.stack([p.grad.norm() for p in a.actor.parameters()]))
    assert raw > 1e-2 and float(clipped) == pytest.approx(1e-3, rel=1e-4)


def test_td3_targets_take_the_smaller_critic(monkeypatch):
    monkeypatch.setattr(DDPG, "TD3_TARGET_NOISE", 0.0)
    torch.manual_seed(0)
    a = agent(algorithm="td3")
    assert len(a.critics) == 2 and len(agent().critics) == 1
    obs, next_obs, actions, rewards = torch.rand(6, 3), torch.rand(6, 3), torch.rand(6, 2), torch.rand(6)
    done = torch.zeros(6)
    with torch.no_grad():
        next_q = [c(next_obs, a.actor_target(next_obs)) for c in a.critics_target]
        target = rewards + 0.99 * torch.minimum(*next_q)
        expected = sum(((c(obs, actions) - target) ** 2).mean() for c in a.critics) / 2
    assert a.update((obs, actions, rewards, next_obs, done))["critic_loss"] == pytest.approx(float(expected), rel=1e-5)


def test_actor_step_reports_gradient_norm_and_saturation():
    out = [agent(policy_delay=1).update((torch.rand(8, 3), torch.rand(8, 2), torch.rand(8), torch.rand(8, 3),
                                         torch.zeros(8)))][0]
    assert out["actor_grad_norm"] > 0 and 0.0 <= out["actor_saturation"] <= 1.0


@pytest.mark.parametrize("end", ["absorbing", "bootstrap", "hold"])
def test_what_a_reached_target_stores(end):
    # a tolerance as wide as the window: every first step reaches the target
    env = vector_from_config(2, {"env": {"success_tolerance_over_lambda": 0.5}})
    settings = TrainingSettings(total_env_steps=8, num_envs=2, device="cpu", learning_starts=100)
    result = train(env, DDPGSettings(hidden_layers=(8,), batch_size=4, success_end=end, gamma=0.9), settings,
                   progress=False)
    buf, log = result.buffer, result.log
    assert buf.size == 4 and (log.episode_success == 1).all()
    np.testing.assert_array_equal(buf.terminated[:buf.size], 0.0 if end == "bootstrap" else 1.0)
    # the log keeps the environment's reward; the buffer holds r / (1 - gamma) for "hold"
    stored = np.sort(buf.rewards[:buf.size])
    expected = np.sort(log.episode_return.values) * (10.0 if end == "hold" else 1.0)
    np.testing.assert_allclose(stored, expected, rtol=1e-6)


def test_a_reached_target_with_the_bonus_is_absorbing_in_the_learner():
    """success_reward 100 with success_end absorbing: the +100 is stored, and nothing is bootstrapped after it."""
    env = vector_from_config(2, {"env": {"success_tolerance_over_lambda": 0.5, "success_reward": 100.0}})
    settings = TrainingSettings(total_env_steps=8, num_envs=2, device="cpu", learning_starts=100)
    result = train(env, DDPGSettings(hidden_layers=(8,), batch_size=4, success_end="absorbing"), settings,
                   progress=False)
    buf = result.buffer
    assert buf.size == 4 and (buf.rewards[:4] > 100.0).all() and (buf.terminated[:4] == 1.0).all()
    # the critic's target for such a transition is its reward alone
    agent = result.agent
    batch = [torch.as_tensor(a[:4]) for a in (buf.obs, buf.actions, buf.rewards, buf.next_obs, buf.terminated)]
    with torch.no_grad():
        q = agent.critic(batch[0], batch[1])
    loss = agent.update(batch)["critic_loss"]
    assert loss == pytest.approx(float(((q - batch[2]) ** 2).mean()), rel=1e-5)


def test_disabled_autoreset_holds_a_finished_episode():
    env = vector_from_config(2, {}, max_episode_steps=5, autoreset_mode=AutoresetMode.DISABLED)
    env.reset(seed=0, options={"x0": [0.1, 0.1], "x_target": [0.105, 0.2]})
    zero = np.zeros((2, 2), np.float32)
    _, reward, terminated, _, info = env.step(zero)  # env 0 starts within tolerance: success at once
    assert terminated.tolist() == [True, False] and info["success"][0]
    obs, reward, terminated, truncated, info = env.step(np.full((2, 2), 0.5, np.float32))
    assert reward[0] == 0.0 and not terminated[0] and not truncated[0] and info["solver_steps"][0] == 0
    assert info["x"][0] == 0.1 and info["solver_steps"][1] > 0


def test_evaluate_pairs_on_a_controller_with_a_known_result():
    env = vector_from_config(1, {})
    x0, x_target = grid_pairs(0.05, 0.25, 3)
    res = evaluate_pairs(lambda obs, state: np.zeros((len(obs), 2), np.float32), env, x0, x_target, max_steps=4)
    # no drive, no motion: only the pairs that start on their target succeed, in one step
    np.testing.assert_array_equal(res.success, x0 == x_target)
    np.testing.assert_array_equal(res.steps, np.where(x0 == x_target, 1, 4))
    np.testing.assert_allclose(res.final_distance, np.abs(x0 - x_target), atol=1e-12)
    assert res.success_rate == pytest.approx(1 / 3) and res.mean_steps_to_target == 1.0
    assert np.isnan(res.actions[x0 == x_target, 1:]).all() and not np.isnan(res.actions[x0 != x_target]).any()
    # reward 1 - (d/d_max)^k held forever after an absorbing success is not added; a truncation gets the tail
    reward = env.settings.reward(x0, x_target)
    held = np.where(x0 == x_target, reward, sum(0.99 ** k * reward for k in range(4)) + 0.99 ** 4 * reward / 0.01)
    np.testing.assert_allclose(res.discounted_return, held, rtol=1e-9)


def test_training_logs_the_evaluations_and_keeps_the_best_policy():
    env = vector_from_config(2, {"env": {"max_episode_steps": 3}})
    settings = TrainingSettings(total_env_steps=24, num_envs=2, device="cpu", learning_starts=8, seed=2,
                                eval_every_env_steps=10, eval_grid_points=2, eval_max_steps=2)
    result = train(env, DDPGSettings(hidden_layers=(8,), batch_size=4), settings, progress=False)
    log = result.log
    assert log.eval_step.values.tolist() == [10, 20, 24]  # every 10 steps, and at the end
    for name in ("eval_success", "eval_final_distance", "eval_q_initial", "eval_mc_return", "eval_action_at_bound"):
        assert np.isfinite(log[name]).all(), name
    assert log.eval_action_mean.shape == (3, 2)
    best = int(np.argmax(log.eval_success.values))  # first of the highest (all ties at 0 steps count equal)
    assert result.best["success"] == log.eval_success.values.max() and result.best["step"] >= log.eval_step[best]
    assert result.export_state("best") is result.best_actor
    assert np.isfinite(log.actor_grad_norm).any() and log.noise_std_bar[0] == pytest.approx(0.05)


def test_run_sets_resolve_and_name_bad_keys():
    config = {"agent": {"exploration_noise": 0.3}, "training": {"total_env_steps": 50}, "env": {"threads": 1}}
    runs = RunSet.from_config({"seeds": [1, 2], "runs": {
        "base": {}, "quiet": {"agent": {"exploration_noise": 0.1}, "seeds": [5]}}}, config)
    assert runs.jobs() == [("base", 1), ("base", 2), ("quiet", 5)]
    resolved = runs.run_config(config, "quiet", 5)
    assert resolved["agent"]["exploration_noise"] == 0.1 and resolved["training"]["seed"] == 5
    assert resolved["training"]["total_env_steps"] == 50 and resolved["env"]["threads"] == 1
    assert resolved["solver"]["atol"] == 1e-10 and resolved["liquid"]["density_kg_m3"] == 998.0
    assert runs.run_config(config, "base", 1)["agent"]["exploration_noise"] == 0.3
    for bad, key in (({"runs": {"a": {"agent": {"noize": 1}}}}, "ablation.runs.a: unknown key.*agent.noize"),
                     ({"runs": {"a b": {}}}, "ablation.runs.a b"),
                     ({"runs": {"a": {"critic": {}}}}, "ablation.runs.a may hold"),
                     ({"seeds": [1, 1]}, "ablation.seeds"),
                     ({"runs": {"a": {"agent": {"gamma": 2.0}}}}, "agent.gamma"),
                     ({"eval_grid_points": 0}, "ablation.eval_grid_points")):
        with pytest.raises(ParameterError, match=key):
            RunSet.from_config(bad, config)


def test_a_policy_card_describes_the_shipped_policy(tmp_path):
    import json

    from bubblerep.agents.policy import export_policy
    from bubblerep.cli import main
    from bubblerep.experiments.evaluate.evaluation_map import evaluation_map
    from bubblerep.io import provenance, write_netcdf

    env = vector_from_config(2, {"env": {"max_episode_steps": 3}})
    settings = TrainingSettings(total_env_steps=12, num_envs=2, device="cpu", learning_starts=4, eval_every_env_steps=6,
                                eval_grid_points=2, eval_max_steps=2)
    result = train(env, DDPGSettings(hidden_layers=(8,), batch_size=4), settings, progress=False)
    result.log.attrs.update(provenance("log", {"training": settings.to_dict()}))
    write_netcdf(result.log, tmp_path / "log.nc")
    export_policy(result.agent, tmp_path / "p.pt", {"selection": "best", "best": result.best},
                  result.export_state("best"))
    grid = evaluation_map(lambda obs, state: result.agent.act(obs), env.system, env.solver, env.settings, 2, 2)
    write_netcdf(grid, tmp_path / "grid.nc")
    out = tmp_path / "models" / "case.json"
    assert main(["policy", "card", "--policy", str(tmp_path / "p.pt"), "--log", str(tmp_path / "log.nc"),
                 "--grid", str(tmp_path / "grid.nc"), "--out", str(out)]) == 0
    card = json.loads(out.read_text())
    assert card["training"]["env_steps"] == 12 and card["grid_evaluation"]["points"] == 2
    assert card["grid_evaluation"]["success_rate"] == grid.attrs["success_rate"]
    assert card["best_evaluation"]["step"] == result.best["step"] and (tmp_path / "models" / "case.pt").is_file()
    import hashlib
    assert card["policy_sha256"] == hashlib.sha256((tmp_path / "models" / "case.pt").read_bytes()).hexdigest()
    # with the robustness stage's summary, the policy's own rows (a universal policy's scores per R0)
    (tmp_path / "summary.csv").write_text("policy,perturbation,level,success_mean,success_min,success_max,mean_steps,"
                                          "noise_seeds\nnominal,radius,0.1,0.5,0.5,0.5,4,1\n"
                                          "universal,radius,0.1,0.97,0.97,0.97,3.5,1\n")
    args = ["policy", "card", "--policy", str(tmp_path / "p.pt"), "--log", str(tmp_path / "log.nc"), "--grid",
            str(tmp_path / "grid.nc"), "--out", str(out), "--robustness", str(tmp_path / "summary.csv")]
    assert main(args) == 0
    assert json.loads(out.read_text())["robustness_evaluation"] == [
        {"perturbation": "radius", "level": 0.1, "success_mean": 0.97, "success_min": 0.97, "success_max": 0.97,
         "mean_steps": 3.5}]
    assert main([*args, "--robustness-policy", "robust"]) == 2



def test_no_update_before_the_warm_up_ends():
    env = vector_from_config(2, {"env": {"max_episode_steps": 3}})
    settings = TrainingSettings(total_env_steps=24, num_envs=2, device="cpu", learning_starts=16, seed=4)
    log = train(env, DDPGSettings(hidden_layers=(8,), batch_size=4), settings, progress=False).log
    warm = log.step.values <= 16
    assert np.isnan(log.critic_loss.values[warm]).all() and np.isfinite(log.critic_loss.values[~warm]).all()
    np.testing.assert_allclose(log.noise_std_bar, 0.05)  # no decay configured: constant 0.1 x half range
