"""The DDPG training loop: any Gymnasium 1.x vector env with NEXT_STEP autoreset, CPU or CUDA.

One iteration steps all N environments once, stores the N transitions (minus
those of environments that were autoresetting, whose action was ignored),
then makes ``N * updates_per_env_step`` gradient updates once ``learning_starts``
environment steps of uniform random actions are collected. Everything random
draws from one seed; a checkpoint holds all state (networks, optimizers,
buffer, random generators, the environments' simulation state, the log), so
that N steps, a resume and M more steps equal N + M steps straight through.
"""

from __future__ import annotations

import random
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
import xarray as xr
from tqdm.auto import tqdm

from ..params import ParameterError
from .ddpg import DDPG, ReplayBuffer
from .settings import DDPGSettings, TrainingSettings


def resolve_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cuda" and not torch.cuda.is_available():
        raise ParameterError("training.device = 'cuda' but torch sees no CUDA device")
    return torch.device(name)


@dataclass
class _Log:
    """What the loop records; becomes the training NetCDF (see :func:`log_dataset`)."""

    episode_step: list[int] = field(default_factory=list)
    episode_return: list[float] = field(default_factory=list)
    episode_length: list[int] = field(default_factory=list)
    episode_success: list[float] = field(default_factory=list)
    episode_failed: list[float] = field(default_factory=list)
    step: list[int] = field(default_factory=list)
    critic_loss: list[float] = field(default_factory=list)
    actor_loss: list[float] = field(default_factory=list)
    failures: list[int] = field(default_factory=list)
    steps_per_second: list[float] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=lambda: {"simulation": 0.0, "updates": 0.0, "other": 0.0})


@dataclass
class TrainResult:
    agent: DDPG
    buffer: ReplayBuffer
    log: xr.Dataset


def log_dataset(log: _Log) -> xr.Dataset:
    ep = {"units": "1"}
    total = sum(log.seconds.values()) or 1.0
    return xr.Dataset(
        {
            "episode_return": ("episode", np.array(log.episode_return, float),
                               {**ep, "long_name": "undiscounted episodic return"}),
            "episode_length": ("episode", np.array(log.episode_length, np.int64),
                               {**ep, "long_name": "episode length in environment steps"}),
            "episode_success": ("episode", np.array(log.episode_success, float),
                                {**ep, "long_name": "target reached (1), not (0), unknown (NaN)"}),
            "episode_failed": ("episode", np.array(log.episode_failed, float),
                               {**ep, "long_name": "simulation failed (1), not (0), unknown (NaN)"}),
            "critic_loss": ("step", np.array(log.critic_loss, float), {**ep, "long_name": "mean critic loss"}),
            "actor_loss": ("step", np.array(log.actor_loss, float), {**ep, "long_name": "mean actor loss"}),
            "failures": ("step", np.array(log.failures, np.int64),
                         {**ep, "long_name": "failed simulations so far"}),
            "steps_per_second": ("step", np.array(log.steps_per_second, float),
                                 {"units": "s-1", "long_name": "environment steps per second (iteration)"}),
        },
        coords={
            "episode_end_step": ("episode", np.array(log.episode_step, np.int64),
                                 {**ep, "long_name": "global environment step at the episode's end"}),
            "step": ("step", np.array(log.step, np.int64), {**ep, "long_name": "global environment step"}),
        },
        attrs={f"seconds_{k}": v for k, v in log.seconds.items()}
        | {f"fraction_{k}": v / total for k, v in log.seconds.items()},
    )


def train(env, agent_settings: DDPGSettings, settings: TrainingSettings, *, checkpoint: str | Path | None = None,
          resume: str | Path | None = None, progress: bool = True) -> TrainResult:
    """Train DDPG on ``env`` (a vector env of ``settings.num_envs`` environments) for ``total_env_steps``."""
    n = env.num_envs
    if n != settings.num_envs:
        raise ParameterError(f"the env has {n} environments, training.num_envs = {settings.num_envs}")
    torch.set_num_threads(settings.torch_threads)
    device = resolve_device(settings.device)
    seed = settings.seed
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)
    obs_dim = env.single_observation_space.shape[0]
    low, high = env.single_action_space.low, env.single_action_space.high
    agent = DDPG(agent_settings, obs_dim, low.size, low, high, device)
    buffer = ReplayBuffer(agent_settings.buffer_size, obs_dim, low.size)
    rng = np.random.default_rng(seed)  # exploration, random actions, replay sampling
    log = _Log()

    if resume is None:
        env.action_space.seed(seed)
        obs, _ = env.reset(seed=seed)
        global_step, failures = 0, 0
        prev_done = np.zeros(n, bool)
        ep_return, ep_length = np.zeros(n), np.zeros(n, np.int64)
    else:
        state = torch.load(resume, map_location=device, weights_only=False)
        if not hasattr(env, "set_state"):
            raise ParameterError("resume needs an environment with set_state (bubblerep's vector env)")
        agent.load_state_dict(state["agent"])
        buffer.load_state_dict(state["buffer"])
        rng.bit_generator.state = state["rng"]
        torch.set_rng_state(state["torch_rng"])
        env.set_state(state["env"])
        log = state["log"]
        obs, prev_done = state["obs"], state["prev_done"]
        ep_return, ep_length = state["ep_return"], state["ep_length"]
        global_step, failures = state["global_step"], state["failures"]

    def save(path):
        torch.save({"agent": agent.state_dict(), "buffer": buffer.state_dict(), "rng": rng.bit_generator.state,
                    "torch_rng": torch.get_rng_state(), "env": env.get_state() if hasattr(env, "get_state") else None,
                    "log": log, "obs": obs, "prev_done": prev_done, "ep_return": ep_return, "ep_length": ep_length,
                    "global_step": global_step, "failures": failures,
                    "settings": {"agent": agent_settings.to_dict(), "training": settings.to_dict()}}, path)

    bar = tqdm(total=settings.total_env_steps, initial=global_step, unit="step", desc="training",
               disable=not progress, leave=False)
    next_checkpoint = global_step + (settings.checkpoint_every_env_steps or settings.total_env_steps + 1)
    with bar:
        while global_step < settings.total_env_steps:
            t0 = time.perf_counter()
            if global_step < settings.learning_starts:
                actions = rng.uniform(low, high, (n, low.size)).astype(np.float32)
            else:
                actions = agent.act(obs, rng)
            t1 = time.perf_counter()
            next_obs, rewards, terminated, truncated, info = env.step(actions)
            t2 = time.perf_counter()

            keep = ~prev_done  # an autoresetting environment ignored its action: no transition
            buffer.add(obs[keep], actions[keep], rewards[keep], next_obs[keep], terminated[keep])
            ep_return[keep] += rewards[keep]
            ep_length[keep] += 1
            failed = np.asarray(info.get("failed", np.zeros(n, bool))) & keep
            failures += int(failed.sum())
            done = (terminated | truncated) & keep
            global_step += n
            for i in np.flatnonzero(done):
                log.episode_step.append(global_step)
                log.episode_return.append(float(ep_return[i]))
                log.episode_length.append(int(ep_length[i]))
                log.episode_success.append(float(info["success"][i]) if "success" in info else np.nan)
                log.episode_failed.append(float(info["failed"][i]) if "failed" in info else np.nan)
                ep_return[i], ep_length[i] = 0.0, 0
            prev_done = terminated | truncated
            obs = next_obs
            t3 = time.perf_counter()

            critic_losses, actor_losses = [], []
            if global_step > settings.learning_starts:
                for _ in range(n * settings.updates_per_env_step):
                    critic, actor = agent.update(buffer.sample(agent_settings.batch_size, rng, device))
                    critic_losses.append(critic)
                    if actor is not None:
                        actor_losses.append(actor)
            t4 = time.perf_counter()

            log.step.append(global_step)
            log.critic_loss.append(float(np.mean(critic_losses)) if critic_losses else np.nan)
            log.actor_loss.append(float(np.mean(actor_losses)) if actor_losses else np.nan)
            log.failures.append(failures)
            log.steps_per_second.append(n / max(t4 - t0, 1e-12))
            log.seconds["simulation"] += t2 - t1
            log.seconds["updates"] += t4 - t3
            log.seconds["other"] += (t1 - t0) + (t3 - t2)
            bar.update(n)
            if log.episode_return:
                bar.set_postfix(ret=f"{np.mean(log.episode_return[-20:]):.2f}", fail=failures, refresh=False)
            if checkpoint is not None and global_step >= next_checkpoint:
                save(checkpoint)
                next_checkpoint += settings.checkpoint_every_env_steps
    if checkpoint is not None:
        save(checkpoint)
    return TrainResult(agent=agent, buffer=buffer, log=log_dataset(log))
