"""The DDPG training loop: any Gymnasium 1.x vector env with NEXT_STEP autoreset, CPU or CUDA.

One iteration steps all N environments once, stores the N transitions (minus
those of environments that were autoresetting, whose action was ignored),
then makes ``N * updates_per_env_step`` gradient updates once ``learning_starts``
environment steps of uniform random actions are collected. With
``eval_every_env_steps`` the deterministic policy is evaluated on a fixed grid of
(x0, x_T) pairs (success, steps, critic estimate against the Monte-Carlo return,
the actions it picks) and the best policy so far is kept. Everything random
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

from ..io import atomic_path, cf
from ..params import ParameterError
from ..progress import progress_bar
from .ddpg import DDPG, ReplayBuffer
from .evaluate import evaluate_pairs, grid_pairs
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
    episode_final_distance: list[float] = field(default_factory=list)
    step: list[int] = field(default_factory=list)
    critic_loss: list[float] = field(default_factory=list)
    actor_loss: list[float] = field(default_factory=list)
    actor_grad_norm: list[float] = field(default_factory=list)
    actor_saturation: list[float] = field(default_factory=list)
    noise_std_bar: list[float] = field(default_factory=list)
    failures: list[int] = field(default_factory=list)
    steps_per_second: list[float] = field(default_factory=list)
    evals: dict[str, list] = field(default_factory=lambda: {k: [] for k in _EVAL_FIELDS})
    seconds: dict[str, float] = field(default_factory=lambda: {
        "simulation": 0.0, "updates": 0.0, "evaluation": 0.0, "other": 0.0})


# per evaluation: name -> (long_name, units); eval_action_mean has a component axis
_EVAL_FIELDS = {
    "eval_step": ("global environment step of the evaluation", "1"),
    "eval_success": ("fraction of the eval grid's pairs that reach the target", "1"),
    "eval_mean_steps": ("mean actions to the target over the successful pairs", "1"),
    "eval_final_distance": ("mean |x - x_T| at the episode's end", "lambda0"),
    "eval_q_initial": ("mean critic estimate Q(s0, pi(s0)) over the pairs", "1"),
    "eval_mc_return": ("mean discounted return of the deterministic episodes (with the hold tail)", "1"),
    "eval_action_mean": ("mean deterministic action over all steps taken", "bar"),
    "eval_action_at_bound": ("fraction of deterministic actions within 1% of a bound", "1"),
}


@dataclass
class TrainResult:
    agent: DDPG
    buffer: ReplayBuffer
    log: xr.Dataset
    best_actor: dict | None = None  # the actor's state_dict at the best evaluation (None without evaluation)
    best: dict | None = None        # that evaluation: step, success, mean steps

    def export_state(self, selection: str) -> dict:
        """The actor weights to export: ``last`` or ``best`` (the last when nothing was evaluated)."""
        if selection == "best" and self.best_actor is not None:
            return self.best_actor
        return self.agent.actor.state_dict()


# per episode and per global step: name (a _Log list) -> (dim, dtype, units, long_name)
_LOG_FIELDS = {
    "episode_return": ("episode", float, "1", "undiscounted episodic return"),
    "episode_length": ("episode", np.int64, "1", "episode length in environment steps"),
    "episode_success": ("episode", float, "1", "target reached (1), not (0), unknown (NaN)"),
    "episode_failed": ("episode", float, "1", "simulation failed (1), not (0), unknown (NaN)"),
    "episode_final_distance": ("episode", float, "lambda0", "|x - x_T| at the episode's end"),
    "critic_loss": ("step", float, "1", "mean critic loss"),
    "actor_loss": ("step", float, "1", "mean actor loss"),
    "actor_grad_norm": ("step", float, "1", "mean actor gradient norm (before clipping)"),
    "actor_saturation": ("step", float, "1", "fraction of actor pre-tanh outputs with |tanh| > 0.99"),
    "noise_std_bar": ("step", float, "bar", "exploration noise std (first component)"),
    "failures": ("step", np.int64, "1", "failed simulations so far"),
    "steps_per_second": ("step", float, "s-1", "environment steps per second (iteration)"),
}


def log_dataset(log: _Log) -> xr.Dataset:
    total = sum(log.seconds.values()) or 1.0
    data = {name: (dim, np.array(getattr(log, name), dtype), cf(units, long_name))
            for name, (dim, dtype, units, long_name) in _LOG_FIELDS.items()}
    for name, (long_name, units) in _EVAL_FIELDS.items():
        if name != "eval_step":
            values = np.array(log.evals[name], float)
            dims = ("eval", "component") if name == "eval_action_mean" else ("eval",)
            data[name] = (dims, values.reshape(-1, 2) if len(dims) == 2 else values, cf(units, long_name))
    return xr.Dataset(
        data,
        coords={
            "eval_step": ("eval", np.array(log.evals["eval_step"], np.int64), cf("1", _EVAL_FIELDS["eval_step"][0])),
            "component": ("component", ["pa0", "pa1"], {"long_name": "pressure-amplitude component"}),
            "episode_end_step": ("episode", np.array(log.episode_step, np.int64),
                                 cf("1", "global environment step at the episode's end")),
            "step": ("step", np.array(log.step, np.int64), cf("1", "global environment step")),
        },
        attrs={f"seconds_{k}": v for k, v in log.seconds.items()}
        | {f"fraction_{k}": v / total for k, v in log.seconds.items()},
    )


def _evaluate(agent: DDPG, env, agent_settings: DDPGSettings, settings: TrainingSettings):
    """The deterministic policy on the eval grid, and the critic's view of its start states."""
    env_settings = env.settings
    x0, x_target = grid_pairs(env_settings.x_min_over_lambda, env_settings.x_max_over_lambda,
                              settings.eval_grid_points)
    result = evaluate_pairs(lambda obs, state: agent.act(obs), env, x0, x_target, settings.eval_max_steps,
                            gamma=agent_settings.gamma, success_absorbing=agent_settings.success_end == "absorbing")
    with torch.no_grad():
        obs = torch.as_tensor(result.first_obs, device=agent.device)
        q0 = agent.critic(obs, agent.actor(obs)).cpu().numpy()
    taken = result.actions[np.isfinite(result.actions[..., 0])]
    span = agent.action_high - agent.action_low
    at_bound = (np.minimum(taken - agent.action_low, agent.action_high - taken) < 0.01 * span).mean()
    return result, {
        "eval_success": result.success_rate, "eval_mean_steps": result.mean_steps_to_target,
        "eval_final_distance": float(result.final_distance.mean()), "eval_q_initial": float(q0.mean()),
        "eval_mc_return": float(result.discounted_return.mean()),
        "eval_action_mean": taken.mean(axis=0).tolist(), "eval_action_at_bound": float(at_bound),
    }


def train(env, agent_settings: DDPGSettings, settings: TrainingSettings, *, checkpoint: str | Path | None = None,
          resume: str | Path | None = None, progress: bool = True) -> TrainResult:
    """Train DDPG on ``env`` (a vector env of ``settings.num_envs`` environments) for ``total_env_steps``.

    Evaluation during training (``eval_every_env_steps``) needs bubblerep's vector env.
    """
    n = env.num_envs
    if n != settings.num_envs:
        raise ParameterError(f"the env has {n} environments, training.num_envs = {settings.num_envs}")
    torch.set_num_threads(settings.torch_threads)
    device = resolve_device(settings.device)
    seed = settings.seed
    random.seed(seed)
    np.random.seed(seed)  # noqa: NPY002 (the legacy global RNG, for code that still draws from it)
    torch.manual_seed(seed)
    obs_dim = env.single_observation_space.shape[0]
    low, high = env.single_action_space.low, env.single_action_space.high
    agent = DDPG(agent_settings, obs_dim, low.size, low, high, device)
    buffer = ReplayBuffer(agent_settings.buffer_size, obs_dim, low.size)
    rng = np.random.default_rng(seed)  # exploration, random actions, replay sampling
    log = _Log()
    best_actor, best = None, None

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
        best_actor, best = state["best_actor"], state["best"]

    def save(path):
        state = {"agent": agent.state_dict(), "buffer": buffer.state_dict(), "rng": rng.bit_generator.state,
                 "torch_rng": torch.get_rng_state(), "env": env.get_state() if hasattr(env, "get_state") else None,
                 "log": log, "obs": obs, "prev_done": prev_done, "ep_return": ep_return, "ep_length": ep_length,
                 "global_step": global_step, "failures": failures, "best_actor": best_actor, "best": best,
                 "settings": {"agent": agent_settings.to_dict(), "training": settings.to_dict()}}
        with atomic_path(path) as tmp:  # a job killed mid-write keeps its previous checkpoint, never a torn one
            torch.save(state, tmp)

    def evaluate_now():
        nonlocal best_actor, best
        t = time.perf_counter()
        _, row = _evaluate(agent, env, agent_settings, settings)
        log.evals["eval_step"].append(global_step)
        for key, value in row.items():
            log.evals[key].append(value)
        score = (row["eval_success"], -np.nan_to_num(row["eval_mean_steps"], nan=np.inf))
        if best is None or score > (best["success"], -np.nan_to_num(best["mean_steps"], nan=np.inf)):
            best_actor = {k: v.detach().clone() for k, v in agent.actor.state_dict().items()}
            best = {"step": global_step, "success": row["eval_success"], "mean_steps": row["eval_mean_steps"]}
        log.seconds["evaluation"] += time.perf_counter() - t

    every = settings.eval_every_env_steps
    bar = progress_bar(total=settings.total_env_steps, initial=global_step, unit="step", desc="training",
                       disable=not progress)
    next_checkpoint = global_step + (settings.checkpoint_every_env_steps or settings.total_env_steps + 1)
    with bar:
        while global_step < settings.total_env_steps:
            t0 = time.perf_counter()
            noise_std = agent.noise_std(global_step - settings.learning_starts)
            if global_step < settings.learning_starts:
                actions = rng.uniform(low, high, (n, low.size)).astype(np.float32)
            else:
                actions = agent.act(obs, rng, noise_std)
            t1 = time.perf_counter()
            next_obs, rewards, terminated, truncated, info = env.step(actions)
            t2 = time.perf_counter()

            keep = ~prev_done  # an autoresetting environment ignored its action: no transition
            absorbing, stored = terminated, rewards
            success = np.asarray(info.get("success", np.zeros(n, bool)))
            if agent_settings.success_end == "bootstrap":
                absorbing = terminated & ~success
            elif agent_settings.success_end == "hold":
                stored = np.where(success, rewards / (1.0 - agent_settings.gamma), rewards)
            buffer.add(obs[keep], actions[keep], stored[keep], next_obs[keep], absorbing[keep])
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
                log.episode_final_distance.append(float(abs(info["x"][i] - info["x_target"][i]))
                                                  if "x_target" in info else np.nan)
                ep_return[i], ep_length[i] = 0.0, 0
            prev_done = terminated | truncated
            obs = next_obs
            t3 = time.perf_counter()

            updates = []
            if global_step > settings.learning_starts:
                updates = [agent.update(buffer.sample(agent_settings.batch_size, rng, device))
                           for _ in range(n * settings.updates_per_env_step)]
            t4 = time.perf_counter()

            log.step.append(global_step)
            for key in ("critic_loss", "actor_loss", "actor_grad_norm", "actor_saturation"):
                values = [u[key] for u in updates if key in u]
                getattr(log, key).append(float(np.mean(values)) if values else np.nan)
            log.noise_std_bar.append(float(noise_std[0]))
            log.failures.append(failures)
            log.steps_per_second.append(n / max(t4 - t0, 1e-12))
            log.seconds["simulation"] += t2 - t1
            log.seconds["updates"] += t4 - t3
            log.seconds["other"] += (t1 - t0) + (t3 - t2)
            if every and global_step // every > (global_step - n) // every:
                evaluate_now()
            bar.update(n)
            if log.episode_return:
                postfix = {"ret": f"{np.mean(log.episode_return[-20:]):.2f}", "fail": failures}
                if best is not None:
                    postfix["eval"] = f"{log.evals['eval_success'][-1]:.2f}"
                bar.set_postfix(postfix, refresh=False)
            if checkpoint is not None and global_step >= next_checkpoint:
                save(checkpoint)
                next_checkpoint += settings.checkpoint_every_env_steps
    if every and (not log.evals["eval_step"] or log.evals["eval_step"][-1] != global_step):
        evaluate_now()
    if checkpoint is not None:
        save(checkpoint)
    result = TrainResult(agent=agent, buffer=buffer, log=log_dataset(log), best_actor=best_actor, best=best)
    if best is not None:
        result.log.attrs.update({f"best_{k}": v for k, v in best.items()})
    return result
