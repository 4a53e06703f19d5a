"""Training with Stable-Baselines3 (the ``sb3`` extra): PPO, SAC, TD3 and sb3-contrib's RecurrentPPO on the batched
env, logged, evaluated, selected and exported as the in-house trainer does (:mod:`bubblerep.agents.train`).

The run is the in-house run's in all that the two share: the env and its seeds, ``learning_starts`` uniform random
actions, the 7 x 7 evaluation every ``eval_every_env_steps`` with the best kept (success, then fewer actions),
the training log's variables (the per-update series, which SB3 keeps to itself, are NaN) and the policy file.
What differs is the library's: its replay sampling, its initialisation, its update order. ``sb3_td3`` is SB3's TD3
set up as the recipe's DDPG (one critic, no target smoothing, the recipe's ``policy_delay``; SB3's own DDPG
fixes the delay at 1), the cross-check of the in-house trainer.

A checkpoint holds the model, its replay buffer (off-policy algorithms) and the log; a resumed run goes on from
there, but not bit for bit as the in-house trainer's does: SB3 does not save its generators' states or the
environments' simulation state, so a resumed run is another sample of the same training.
"""

from __future__ import annotations

import io
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import xarray as xr

from ..bookkeeping.machine import machine_label
from ..io import atomic_path
from ..params import ParameterError
from ..progress import progress_bar
from .evaluate import PairEvaluation, evaluate_pairs, training_configurations
from .networks import Actor
from .settings import SB3_ALGORITHMS, DDPGSettings, TrainingSettings
from .train import TrainingLog, TrainResult, log_dataset, resolve_device

ACTIVATION_MODULES = {"relu": torch.nn.ReLU, "tanh": torch.nn.Tanh}
# the per-update series SB3 does not hand out (NaN in the log)
_UNLOGGED = ("critic_loss", "actor_loss", "actor_grad_norm", "actor_saturation")


@dataclass
class SB3Result:
    """What :func:`train_sb3` returns: the model, the training log, the best evaluation's actor and its record."""

    model: object
    log: xr.Dataset
    actor: Actor                   # the deterministic policy as bubblerep's network (the last weights)
    best_actor: dict | None = None  # its state_dict at the best evaluation (None without evaluation)
    best: dict | None = None        # that evaluation: step, success, mean steps

    export_state = TrainResult.export_state  # the best evaluation's weights, or the last: the same rule


def build_model(env, agent: DDPGSettings, settings: TrainingSettings, device: torch.device):
    """The SB3 model of ``agent.algorithm`` on an SB3 ``VecEnv``, with the recipe's hyperparameters.

    Args:
        env: a :class:`~bubblerep.envs.sb3.BubbleSB3VecEnv`.
        agent, settings: the ``agent`` and ``training`` sections.
        device: the torch device.

    Returns:
        the model (not trained).
    """
    from stable_baselines3 import PPO, SAC, TD3
    from stable_baselines3.common.noise import NormalActionNoise

    net = list(agent.hidden_layers)
    activation = ACTIVATION_MODULES[agent.activation]
    shared = {"learning_rate": agent.learning_rate, "gamma": agent.gamma, "seed": settings.seed, "device": device,
              "verbose": 0}
    if agent.algorithm in ("ppo", "recurrent_ppo"):
        kwargs = {**shared, "n_steps": agent.rollout_steps, "batch_size": agent.batch_size, "n_epochs": agent.epochs,
                  "policy_kwargs": {"net_arch": {"pi": net, "vf": net}, "activation_fn": activation}}
        if agent.algorithm == "ppo":
            return PPO("MlpPolicy", env, **kwargs)
        from sb3_contrib import RecurrentPPO
        return RecurrentPPO("MlpLstmPolicy", env, **kwargs)
    off_policy = {**shared, "buffer_size": agent.buffer_size, "learning_starts": settings.learning_starts,
                  "batch_size": agent.batch_size, "tau": agent.tau, "train_freq": 1,
                  "gradient_steps": settings.updates_per_env_step * env.num_envs}
    if agent.algorithm == "sac":
        return SAC("MlpPolicy", env, **off_policy, policy_kwargs={"net_arch": net, "activation_fn": activation})
    # SB3 adds the noise in its [-1, 1] action space: the recipe's normalized noise
    if agent.noise_space != "normalized":
        raise ParameterError("agent.algorithm = sb3_td3 takes agent.noise_space = normalized (SB3's action space)")
    act_dim = env.action_space.shape[0]
    noise = NormalActionNoise(np.zeros(act_dim), np.full(act_dim, agent.exploration_noise))
    return TD3("MlpPolicy", env, **off_policy, action_noise=noise, policy_delay=agent.policy_delay,
               target_policy_noise=0.0, target_noise_clip=0.0,
               policy_kwargs={"net_arch": net, "activation_fn": activation, "n_critics": 1})


def actor_weights(model, agent: DDPGSettings) -> dict[str, torch.Tensor]:
    """The deterministic policy's weights of an SB3 model, as :class:`~bubblerep.agents.networks.Actor`'s ``net``
    names them (``net.0``, ``net.2``, ...; the activations between are the same).

    Args:
        model: a PPO, SAC or TD3 model (not recurrent: its LSTM has no such network).
        agent: the ``agent`` section (the algorithm).

    Returns:
        the linear layers' weights and biases, in order.
    """
    policy = model.policy
    if agent.algorithm == "ppo":  # the Gaussian's mean: the policy branch, then the action layer
        layers = [*policy.mlp_extractor.policy_net, policy.action_net]
    elif agent.algorithm == "sac":  # tanh(mu(latent)), rescaled: the tanh is the squashed Gaussian's
        layers = [*policy.actor.latent_pi, policy.actor.mu]
    else:  # TD3: the actor's mu ends in a tanh, rescaled by SB3 as here
        layers = list(policy.actor.mu)
    linear = [layer for layer in layers if isinstance(layer, torch.nn.Linear)]
    return {f"net.{2 * k}.{name}": getattr(layer, name).detach().cpu().clone()
            for k, layer in enumerate(linear) for name in ("weight", "bias")}


def policy_output(agent: DDPGSettings) -> str:
    """How the exported network's last layer becomes an action.

    Args:
        agent: the ``agent`` section (the algorithm).

    Returns:
        ``clip`` for PPO (its Gaussian's mean, clipped as SB3 clips it), else ``tanh`` (rescaled to the bounds).
    """
    return "clip" if agent.algorithm == "ppo" else "tanh"


class _Recurrent:
    """A recurrent model's deterministic policy over one evaluation: each pair's LSTM state carried from its step to
    its next (the evaluation asks only the pairs still running: ``rows``)."""

    def __init__(self, model):
        self.model, self.states = model, None

    def __call__(self, obs, sim_state):
        rows = sim_state["rows"]
        if self.states is None:  # the first step: every pair starts, from the zero state
            actions, state = self.model.predict(obs, state=None, episode_start=np.ones(rows.size, bool),
                                                deterministic=True)
            self.states = tuple(np.array(s) for s in state)
            return actions
        state = tuple(s[:, rows] for s in self.states)
        actions, state = self.model.predict(obs, state=state, episode_start=np.zeros(rows.size, bool),
                                            deterministic=True)
        for kept, new in zip(self.states, state):
            kept[:, rows] = new
        return actions


def _evaluate(model, env, agent: DDPGSettings, settings: TrainingSettings) -> dict:
    """The deterministic policy on the eval grid (the in-house trainer's evaluation; no critic estimate)."""
    x0, x_target = training_configurations(env, settings.eval_grid_points)
    if agent.algorithm == "recurrent_ppo":
        act = _Recurrent(model)
    else:
        def act(obs, _sim_state):
            return model.predict(obs, deterministic=True)[0]
    result: PairEvaluation = evaluate_pairs(act, env, x0, x_target, settings.eval_max_steps, gamma=agent.gamma,
                                            success_absorbing=agent.success_end == "absorbing")
    taken = result.actions[np.isfinite(result.actions[..., 0])]
    low, high = env.single_action_space.low, env.single_action_space.high
    at_bound = (np.minimum(taken - low, high - taken) < 0.01 * (high - low)).mean()
    return {"eval_success": result.success_rate, "eval_mean_steps": result.mean_steps_to_target,
            "eval_final_distance": float(result.final_distance.mean()), "eval_q_initial": np.nan,
            "eval_mc_return": float(result.discounted_return.mean()),
            "eval_action_mean": taken.mean(axis=0).tolist(), "eval_action_at_bound": float(at_bound)}


def _callback(env, agent: DDPGSettings, settings: TrainingSettings, state: dict, bar, save):
    """SB3's callback: the episodes into the log, the evaluations, the checkpoints, the progress bar."""
    from stable_baselines3.common.callbacks import BaseCallback

    n = env.num_envs
    every, ckpt_every = settings.eval_every_env_steps, settings.checkpoint_every_env_steps

    class Recorder(BaseCallback):
        def _on_step(self) -> bool:
            log: TrainingLog = state["log"]
            rewards, dones, infos = self.locals["rewards"], self.locals["dones"], self.locals["infos"]
            state["ep_return"] += rewards
            state["ep_length"] += 1
            step = self.num_timesteps
            for i in np.flatnonzero(dones):
                info = infos[i]
                state["failures"] += bool(info["failed"])
                log.add(episode_end_step=step, episode_return=float(state["ep_return"][i]),
                        episode_length=int(state["ep_length"][i]), episode_success=float(info["success"]),
                        episode_failed=float(info["failed"]),
                        episode_final_distance=float(np.mean(np.abs(info["x"] - info["x_target"]))))
                state["ep_return"][i], state["ep_length"][i] = 0.0, 0
            now = time.perf_counter()
            log.add(step=step, **dict.fromkeys(_UNLOGGED, np.nan), noise_std_bar=np.nan, failures=state["failures"],
                    steps_per_second=n / max(now - state["last"], 1e-12))
            state["last"] = now
            if every and step // every > (step - n) // every:
                evaluate_now(self.model, step)
            if ckpt_every and step // ckpt_every > (step - n) // ckpt_every:
                save(self.model)
            bar.update(n)
            return True

    def evaluate_now(model, step):
        t = time.perf_counter()
        row = _evaluate(model, env.env, agent, settings)
        log: TrainingLog = state["log"]
        log.evals["eval_step"].append(step)
        for key, value in row.items():
            log.evals[key].append(value)
        best = state["best"]
        score = (row["eval_success"], -np.nan_to_num(row["eval_mean_steps"], nan=np.inf))
        if best is None or score > (best["success"], -np.nan_to_num(best["mean_steps"], nan=np.inf)):
            state["best_actor"] = _actor(model, agent, env).state_dict() if agent.algorithm != "recurrent_ppo" \
                else None
            state["best"] = {"step": step, "success": row["eval_success"], "mean_steps": row["eval_mean_steps"]}
        log.seconds["evaluation"] += time.perf_counter() - t
        state["last"] = time.perf_counter()

    return Recorder(), evaluate_now


def _actor(model, agent: DDPGSettings, env) -> Actor:
    """The model's deterministic policy as bubblerep's actor network."""
    space = env.action_space
    actor = Actor(env.observation_space.shape[0], space.shape[0], agent.hidden_layers, agent.activation, space.low,
                  space.high, policy_output(agent))
    actor.net.load_state_dict({k.removeprefix("net."): v for k, v in actor_weights(model, agent).items()})
    return actor


def train_sb3(env, agent: DDPGSettings, settings: TrainingSettings, *, checkpoint: str | Path | None = None,
              resume: str | Path | None = None, progress: bool = True) -> SB3Result:
    """Train ``agent.algorithm`` (one of :data:`~bubblerep.agents.settings.SB3_ALGORITHMS`) for
    ``settings.total_env_steps`` environment steps.

    Args:
        env: a :class:`~bubblerep.envs.vector_env.BubblePositionVectorEnv` of ``settings.num_envs`` environments
            with SAME_STEP autoreset.
        agent, settings: the ``agent`` and ``training`` config sections.
        checkpoint: write the model, its replay buffer and the log here every ``checkpoint_every_env_steps``
            and at the end.
        resume: continue from this checkpoint (not bit for bit: see the module's docstring).
        progress: draw a progress bar.

    Returns:
        the model, the training log (:func:`~bubblerep.agents.train.log_dataset`), the actor and the best
        evaluation's weights.

    Raises:
        ParameterError: an algorithm that is not SB3's, or an env of another size.
    """
    from ..envs.sb3 import BubbleSB3VecEnv

    if agent.algorithm not in SB3_ALGORITHMS:
        raise ParameterError(f"agent.algorithm = {agent.algorithm!r} is the in-house trainer's "
                             "(bubblerep.agents.train)")
    if env.num_envs != settings.num_envs:
        raise ParameterError(f"the env has {env.num_envs} environments, training.num_envs = {settings.num_envs}")
    if settings.demonstrations != "none":
        raise ParameterError("training.demonstrations is the in-house trainer's (agent.algorithm ddpg or td3)")
    torch.set_num_threads(settings.torch_threads)
    device = resolve_device(settings.device)
    vec = BubbleSB3VecEnv(env)
    vec.seed(settings.seed)
    n = env.num_envs
    model = build_model(vec, agent, settings, device)
    state = {"log": TrainingLog(), "best": None, "best_actor": None, "failures": 0,
             "ep_return": np.zeros(n), "ep_length": np.zeros(n, np.int64), "last": time.perf_counter()}
    done = 0
    if resume is not None:
        model, state, done = _restore(resume, vec, agent, device, state)
    here, machines = machine_label(), list(state["log"].trained_on)
    state["log"].trained_on = machines if here in machines else [*machines, here]

    log = state["log"]
    booked = {"at": time.perf_counter(), "evaluation": log.seconds["evaluation"], "stepping": vec.seconds_stepping}

    def book():
        """The clock since the last booking into the log, so that a checkpoint carries it to a resumed run:
        the simulation, and the rest of SB3's time (its updates and its own bookkeeping) as updates."""
        now, simulation = time.perf_counter(), vec.seconds_stepping - booked["stepping"]
        log.seconds["simulation"] += simulation
        log.seconds["updates"] += now - booked["at"] - simulation - (log.seconds["evaluation"] - booked["evaluation"])
        booked.update(at=now, evaluation=log.seconds["evaluation"], stepping=vec.seconds_stepping)

    def save(current):
        book()
        _save(checkpoint, current, state)

    with progress_bar(total=settings.total_env_steps, initial=done, unit="step", desc=f"training {agent.algorithm}",
                      disable=not progress) as bar:
        recorder, evaluate_now = _callback(vec, agent, settings, state, bar, save if checkpoint else (lambda m: None))
        if done < settings.total_env_steps:
            model.learn(settings.total_env_steps - done, callback=recorder, reset_num_timesteps=resume is None)
        book()
    steps = model.num_timesteps
    evals = state["log"].evals["eval_step"]
    if settings.eval_every_env_steps and (not evals or evals[-1] != steps):
        evaluate_now(model, steps)
    if checkpoint is not None:
        save(model)
    actor = _actor(model, agent, vec) if agent.algorithm != "recurrent_ppo" else None
    result = SB3Result(model=model, log=log_dataset(state["log"]), actor=actor, best_actor=state["best_actor"],
                       best=state["best"])
    if state["best"] is not None:
        result.log.attrs.update({f"best_{k}": v for k, v in state["best"].items()})
    return result


def _save(path, model, state) -> None:
    """The model, its replay buffer and the log in one torch file, written atomically."""
    from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

    model_bytes = io.BytesIO()
    model.save(model_bytes)
    buffer = None
    if isinstance(model, OffPolicyAlgorithm):
        buffer = io.BytesIO()
        model.save_replay_buffer(buffer)
        buffer = buffer.getvalue()
    kept = {k: v for k, v in state.items() if k != "last"}
    with atomic_path(path) as tmp:
        torch.save({"model": model_bytes.getvalue(), "buffer": buffer, "state": kept,
                    "steps": model.num_timesteps}, tmp)


def _restore(path, vec, agent: DDPGSettings, device, state):
    """A checkpoint's model (on ``vec``), its replay buffer and log: (model, state, env steps done)."""
    from stable_baselines3 import PPO, SAC, TD3

    saved = torch.load(path, map_location=device, weights_only=False)
    if agent.algorithm == "recurrent_ppo":
        from sb3_contrib import RecurrentPPO as cls
    else:
        cls = {"ppo": PPO, "sac": SAC, "sb3_td3": TD3}[agent.algorithm]
    model = cls.load(io.BytesIO(saved["model"]), env=vec, device=device)
    if saved["buffer"] is not None:
        model.load_replay_buffer(io.BytesIO(saved["buffer"]))
    restored = {**state, **saved["state"], "last": time.perf_counter()}
    return model, restored, int(saved["steps"])
