"""The DDPG training loop: any Gymnasium 1.x vector env with NEXT_STEP autoreset, CPU or CUDA.

One iteration steps all N environments once, stores the N transitions (minus
those of environments that were autoresetting, whose action was ignored),
then makes ``N * updates_per_env_step`` gradient updates once ``learning_starts``
environment steps of uniform random actions are collected. With
``eval_every_env_steps`` the deterministic policy is evaluated on a fixed grid of
(x0, x_T) pairs (success, steps, critic estimate against the Monte-Carlo return,
the actions it picks; with ``eval_radii_um`` at each of those exact bubble sizes) and the
best policy so far is kept. Everything random
draws from one seed; a checkpoint holds all state (networks, optimizers,
buffer, random generators, the environments' simulation state, the log), so
that N steps, a resume and M more steps equal N + M steps straight through.
"""

from __future__ import annotations

import random
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import torch
import xarray as xr

from ..bookkeeping.machine import machine_label
from ..io import atomic_path, cf_attrs
from ..params import ParameterError
from ..progress import progress_bar
from .ddpg import DDPG, ReplayBuffer
from .evaluate import PairEvaluation, evaluate_pairs, training_configurations
from .settings import DDPGSettings, TrainingSettings


def resolve_device(name: str) -> torch.device:
    """The torch device of ``training.device``.

    Args:
        name: ``auto`` (CUDA when torch sees a device, else the CPU), ``cpu`` or ``cuda``.

    Returns:
        the device.

    Raises:
        ParameterError: ``cuda`` where torch sees no CUDA device.
    """
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cuda" and not torch.cuda.is_available():
        raise ParameterError("training.device = 'cuda' but torch sees no CUDA device")
    return torch.device(name)


# per episode and per global step: name -> (dim, dtype, units, long_name); the log's lists and the
# NetCDF's variables are both made from this one table
_LOG_FIELDS = {
    "episode_return": ("episode", float, "1", "undiscounted episodic return"),
    "episode_length": ("episode", np.int64, "1", "episode length in environment steps"),
    "episode_success": ("episode", float, "1", "target reached (1), not (0), unknown (NaN)"),
    "episode_failed": ("episode", float, "1", "simulation failed (1), not (0), unknown (NaN)"),
    "episode_final_distance": ("episode", float, "lambda0", "|x - x_T| at the episode's end (two bubbles: their mean)"),
    "critic_loss": ("step", float, "1", "mean critic loss"),
    "actor_loss": ("step", float, "1", "mean actor loss"),
    "actor_grad_norm": ("step", float, "1", "mean actor gradient norm (before clipping)"),
    "actor_saturation": ("step", float, "1", "fraction of actor pre-tanh outputs with |tanh| > 0.99"),
    "noise_std_bar": ("step", float, "bar", "exploration noise std (first component)"),
    "failures": ("step", np.int64, "1", "failed simulations so far"),
    "steps_per_second": ("step", float, "s-1", "environment steps per second (iteration)"),
}
# the coordinates: the global step at each episode's end and at each iteration
_COORDS = {"episode_end_step": ("episode", "global environment step at the episode's end"),
           "step": ("step", "global environment step")}
# per evaluation: name -> (long_name, units); eval_action_mean has a component axis
_EVAL_FIELDS = {
    "eval_step": ("global environment step of the evaluation", "1"),
    "eval_success": ("fraction of the eval grid's pairs that reach the target", "1"),
    "eval_mean_steps": ("mean actions to the target over the successful pairs", "1"),
    "eval_final_distance": ("mean |x - x_T| at the episode's end", "lambda0"),
    "eval_q_initial": ("mean critic estimate Q(s0, pi(s0)) over the pairs", "1"),
    "eval_mc_return": ("mean discounted return of the deterministic episodes (with the hold tail)", "1"),
    "eval_action_mean": ("mean deterministic action over all steps taken (the two-bubble phase: cycles)", "bar"),
    "eval_action_at_bound": ("fraction of deterministic actions within 1% of a bound", "1"),
}
_UPDATE_FIELDS = ("critic_loss", "actor_loss", "actor_grad_norm", "actor_saturation")  # means over an iteration
# with training.eval_radii_um: the eval grid's success at each radius (dims eval, eval_radius_um)
_BY_RADIUS = ("eval_success_by_radius", "fraction of the eval grid's pairs that reach the target, at each R0")


@dataclass
class TrainingLog:
    """What the loop records, one list per variable of :data:`_LOG_FIELDS`, :data:`_COORDS` and
    :data:`_EVAL_FIELDS`, and the seconds spent per activity; :func:`log_dataset` makes the NetCDF."""

    series: dict[str, list] = field(default_factory=lambda: {k: [] for k in (*_LOG_FIELDS, *_COORDS)})
    evals: dict[str, list] = field(default_factory=lambda: {k: [] for k in _EVAL_FIELDS})
    seconds: dict[str, float] = field(default_factory=lambda: {
        "simulation": 0.0, "updates": 0.0, "evaluation": 0.0, "other": 0.0})
    eval_radii_um: tuple[float, ...] = ()  # training.eval_radii_um: then evals also holds _BY_RADIUS's name
    trained_on: list[str] = field(default_factory=list)  # each machine that trained it (CPU, torch kernels), in order

    def add(self, **values) -> None:
        for key, value in values.items():
            self.series[key].append(value)


@dataclass
class TrainResult:
    agent: DDPG
    buffer: ReplayBuffer
    log: xr.Dataset
    best_actor: dict | None = None  # the actor's state_dict at the best evaluation (None without evaluation)
    best: dict | None = None        # that evaluation: step, success, mean steps

    @property
    def actor(self):
        """The trained actor (:class:`~bubblerep.agents.networks.Actor`)."""
        return self.agent.actor

    def export_state(self, selection: str) -> dict:
        """The actor weights to export.

        Args:
            selection: ``last`` or ``best`` (``best`` falls back to the last when nothing was evaluated).

        Returns:
            the actor's ``state_dict``.
        """
        if selection == "best" and self.best_actor is not None:
            return self.best_actor
        return self.actor.state_dict()


def log_dataset(log: TrainingLog) -> xr.Dataset:
    """The training log as a Dataset: the per-episode and per-step series, the evaluations, the seconds.

    Args:
        log: what the loop recorded.

    Returns:
        dims ``episode``, ``step``, ``eval`` and ``component``, one variable per ``_LOG_FIELDS`` and
        ``_EVAL_FIELDS`` entry with CF units; attributes ``seconds_<phase>`` (s) and ``fraction_<phase>``.
    """
    total = sum(log.seconds.values()) or 1.0
    means = log.evals.get("eval_action_mean") or [[0.0, 0.0]]
    width = len(means[0])  # PA0, PA1 (and the two-bubble task's phase)
    data = {name: (dim, np.array(log.series[name], dtype), cf_attrs(units, long_name))
            for name, (dim, dtype, units, long_name) in _LOG_FIELDS.items()}
    for name, (long_name, units) in _EVAL_FIELDS.items():
        if name != "eval_step":
            values = np.array(log.evals[name], float)
            dims = ("eval", "component") if name == "eval_action_mean" else ("eval",)
            data[name] = (dims, values.reshape(-1, width) if len(dims) == 2 else values, cf_attrs(units, long_name))
    coords = {name: (dim, np.array(log.series[name], np.int64), cf_attrs("1", long_name))
              for name, (dim, long_name) in _COORDS.items()}
    if log.eval_radii_um:
        name, long_name = _BY_RADIUS
        data[name] = (("eval", "eval_radius_um"), np.array(log.evals[name], float).reshape(-1, len(log.eval_radii_um)),
                      cf_attrs("1", long_name))
        coords["eval_radius_um"] = ("eval_radius_um", np.array(log.eval_radii_um, float),
                                    cf_attrs("um", "R0 of the eval"))
    return xr.Dataset(
        data,
        coords={"eval_step": ("eval", np.array(log.evals["eval_step"], np.int64),
                              cf_attrs("1", _EVAL_FIELDS["eval_step"][0])),
                "component": ("component", ["pa0", "pa1", "phase1"][:width],
                              {"long_name": "action component: pressure amplitudes (bar), the f1 phase (cycles)"}),
                **coords},
        attrs={f"seconds_{k}": v for k, v in log.seconds.items()}
        | {f"fraction_{k}": v / total for k, v in log.seconds.items()}
        | ({"trained_on": " then ".join(log.trained_on)} if log.trained_on else {}),
    )


@dataclass
class LoopState:
    """What the loop carries from one iteration to the next (n environments)."""

    obs: np.ndarray                 # (n, obs_dim) the observations the next actions answer
    prev_done: np.ndarray           # (n,) the episode ended last step: the environment autoresets now
    ep_return: np.ndarray           # (n,) the running episodes' undiscounted returns
    ep_length: np.ndarray           # (n,) their lengths, in environment steps
    global_step: int = 0            # environment steps so far, all environments together
    failures: int = 0               # failed simulations so far
    log: TrainingLog = field(default_factory=TrainingLog)
    best_actor: dict | None = None  # the actor's weights at the best evaluation so far
    best: dict | None = None        # that evaluation: step, success, mean steps

    @classmethod
    def start(cls, obs: np.ndarray) -> LoopState:
        """The state before the first iteration.

        Args:
            obs: (n, obs_dim) the observations of the first reset.

        Returns:
            the state with zero returns, lengths and counters and an empty log.
        """
        n = len(obs)
        return cls(obs=obs, prev_done=np.zeros(n, bool), ep_return=np.zeros(n), ep_length=np.zeros(n, np.int64))


@dataclass
class Checkpoint:
    """A run's whole state in one file, so that N steps, a resume and M more equal N + M straight through."""

    agent: dict          # networks, targets, optimizers, update count
    buffer: dict         # the replay buffer
    rng: dict            # the generator of exploration, random actions and replay sampling
    torch_rng: torch.Tensor
    env: dict | None     # the environments' simulation state and generators
    loop: LoopState
    settings: dict       # the agent and training sections, for the record

    def save(self, path: str | Path) -> None:
        """Write the checkpoint atomically (a job killed mid-write keeps its previous checkpoint, never a torn one).

        Args:
            path: the checkpoint file.
        """
        with atomic_path(path) as tmp:
            torch.save(vars(self), tmp)

    @classmethod
    def load(cls, path: str | Path, device: torch.device) -> Checkpoint:
        """Read a checkpoint written by :meth:`save`.

        Args:
            path: the checkpoint file.
            device: where the networks' tensors go.

        Returns:
            the checkpoint.
        """
        return cls(**torch.load(path, map_location=device, weights_only=False))


def _evaluation_envs(env, radii_um: tuple[float, ...]) -> list:
    """The envs an evaluation plays: the training env, or one per R0 of ``training.eval_radii_um`` (that exact
    radius, the training env's other randomisation kept)."""
    if not radii_um:
        return [env]
    randomization = replace(env.randomization, radius_relative_spread=0.0)
    return [type(env)(1, env.system.with_radius(r), env.solver, env.settings, randomization=randomization)
            for r in radii_um]


def _evaluate(agent: DDPG, env, agent_settings: DDPGSettings, settings: TrainingSettings) -> dict[str, float]:
    """The deterministic policy on the eval grid (at each eval radius), and the critic's view of its start states."""
    x0, x_target = training_configurations(env, settings.eval_grid_points)
    parts = [evaluate_pairs(lambda obs, state: agent.act(obs), e, x0, x_target, settings.eval_max_steps,
                            gamma=agent_settings.gamma, success_absorbing=agent_settings.success_end == "absorbing")
             for e in _evaluation_envs(env, settings.eval_radii_um)]
    result = PairEvaluation.pooled(parts)
    with torch.no_grad():
        obs = torch.as_tensor(result.first_obs, device=agent.device)
        q0 = agent.critic(obs, agent.actor(obs)).cpu().numpy()
    taken = result.actions[np.isfinite(result.actions[..., 0])]
    span = agent.action_high - agent.action_low
    at_bound = (np.minimum(taken - agent.action_low, agent.action_high - taken) < 0.01 * span).mean()
    row = {
        "eval_success": result.success_rate, "eval_mean_steps": result.mean_steps_to_target,
        "eval_final_distance": float(result.final_distance.mean()), "eval_q_initial": float(q0.mean()),
        "eval_mc_return": float(result.discounted_return.mean()),
        "eval_action_mean": taken.mean(axis=0).tolist(), "eval_action_at_bound": float(at_bound),
    }
    if settings.eval_radii_um:
        row[_BY_RADIUS[0]] = [part.success_rate for part in parts]
    return row


def _evaluate_and_select(state: LoopState, agent: DDPG, env, agent_settings, settings) -> None:
    """Evaluate now, log it, and keep the actor if it is the best so far (success, then fewer steps)."""
    t = time.perf_counter()
    row = _evaluate(agent, env, agent_settings, settings)
    state.log.evals["eval_step"].append(state.global_step)
    for key, value in row.items():
        state.log.evals.setdefault(key, []).append(value)
    best = state.best
    score = (row["eval_success"], -np.nan_to_num(row["eval_mean_steps"], nan=np.inf))
    if best is None or score > (best["success"], -np.nan_to_num(best["mean_steps"], nan=np.inf)):
        state.best_actor = {k: v.detach().clone() for k, v in agent.actor.state_dict().items()}
        state.best = {"step": state.global_step, "success": row["eval_success"], "mean_steps": row["eval_mean_steps"]}
    state.log.seconds["evaluation"] += time.perf_counter() - t


def _seed(seed: int) -> None:
    """Python's, NumPy's legacy and torch's global generators (for code that still draws from them)."""
    random.seed(seed)
    np.random.seed(seed)  # noqa: NPY002 (the legacy global RNG)
    torch.manual_seed(seed)


def _choose_actions(agent: DDPG, state: LoopState, rng: np.random.Generator, settings: TrainingSettings, low, high):
    """(noise std in bar, actions): uniform random for ``learning_starts`` steps, then the actor plus noise."""
    noise_std = agent.noise_std(state.global_step - settings.learning_starts)
    if state.global_step < settings.learning_starts:
        return noise_std, rng.uniform(low, high, (len(state.obs), low.size)).astype(np.float32)
    return noise_std, agent.act(state.obs, rng, noise_std)


def _record_transitions(state: LoopState, agent: DDPG, buffer: ReplayBuffer, actions, next_obs, rewards,
                        terminated, truncated, info) -> None:
    """Store the step's transitions (not those of autoresetting environments, whose action was ignored),
    advance the episodes, log those that ended, and move on to ``next_obs``."""
    n = len(rewards)
    keep = ~state.prev_done
    success = np.asarray(info.get("success", np.zeros(n, bool)))
    stored, absorbing = agent.stored_transition(rewards, terminated, success)
    buffer.add(state.obs[keep], actions[keep], stored[keep], next_obs[keep], absorbing[keep])
    state.ep_return[keep] += rewards[keep]
    state.ep_length[keep] += 1
    failed = np.asarray(info.get("failed", np.zeros(n, bool))) & keep
    state.failures += int(failed.sum())
    done = (terminated | truncated) & keep
    state.global_step += n
    for i in np.flatnonzero(done):
        state.log.add(
            episode_end_step=state.global_step, episode_return=float(state.ep_return[i]),
            episode_length=int(state.ep_length[i]),
            episode_success=float(info["success"][i]) if "success" in info else np.nan,
            episode_failed=float(info["failed"][i]) if "failed" in info else np.nan,
            episode_final_distance=(float(np.mean(np.abs(info["x"][i] - info["x_target"][i])))  # two: their mean
                                    if "x_target" in info else np.nan))
        state.ep_return[i], state.ep_length[i] = 0.0, 0
    state.prev_done = terminated | truncated
    state.obs = next_obs


def _learn(agent: DDPG, buffer: ReplayBuffer, rng, device, agent_settings, settings, state: LoopState) -> list:
    """``n * updates_per_env_step`` gradient updates once past ``learning_starts`` (their metrics)."""
    if state.global_step <= settings.learning_starts:
        return []
    return [agent.update(buffer.sample(agent_settings.batch_size, rng, device))
            for _ in range(len(state.obs) * settings.updates_per_env_step)]


def _log_iteration(state: LoopState, updates: list, noise_std, times) -> None:
    """One iteration's row: the updates' mean metrics, the noise, failures, speed, seconds per activity."""
    log = state.log
    t0, t1, t2, t3, t4 = times
    row = {}
    for key in _UPDATE_FIELDS:
        values = [u[key] for u in updates if key in u]
        row[key] = float(np.mean(values)) if values else np.nan
    log.add(step=state.global_step, **row, noise_std_bar=float(noise_std[0]), failures=state.failures,
            steps_per_second=len(state.obs) / max(t4 - t0, 1e-12))
    log.seconds["simulation"] += t2 - t1
    log.seconds["updates"] += t4 - t3
    log.seconds["other"] += (t1 - t0) + (t3 - t2)


def _show(bar, state: LoopState, n: int) -> None:
    bar.update(n)
    returns = state.log.series["episode_return"]
    if returns:
        postfix = {"ret": f"{np.mean(returns[-20:]):.2f}", "fail": state.failures}
        if state.best is not None:
            postfix["eval"] = f"{state.log.evals['eval_success'][-1]:.2f}"
        bar.set_postfix(postfix, refresh=False)


def train(env, agent_settings: DDPGSettings, settings: TrainingSettings, *, checkpoint: str | Path | None = None,
          resume: str | Path | None = None, progress: bool = True, demonstrations=None) -> TrainResult:
    """Train DDPG on ``env`` for ``settings.total_env_steps`` environment steps.

    Args:
        env: a Gymnasium 1.x vector env of ``settings.num_envs`` environments with NEXT_STEP autoreset
            (evaluation during training and checkpoints need bubblerep's vector env).
        agent_settings, settings: the ``agent`` and ``training`` config sections.
        checkpoint: write the whole state here every ``checkpoint_every_env_steps`` and at the end.
        resume: continue from this checkpoint.
        progress: draw a progress bar.
        demonstrations: with ``training.demonstrations: direct_search``, the transitions stored in the replay
            buffer before the first step: (obs, actions in bar, rewards, next_obs, terminated, success), one row
            each (:func:`bubblerep.experiments.training.demonstrations.transitions`); a resumed run has them in its
            checkpoint's buffer.

    Returns:
        the agent, its buffer, the training log (:func:`log_dataset`) and the best evaluation's actor.

    Raises:
        ParameterError: an env of another size, or demonstrations asked for and not given (or the reverse).
    """
    n = env.num_envs
    if n != settings.num_envs:
        raise ParameterError(f"the env has {n} environments, training.num_envs = {settings.num_envs}")
    torch.set_num_threads(settings.torch_threads)
    device = resolve_device(settings.device)
    _seed(settings.seed)
    obs_dim = env.single_observation_space.shape[0]
    low, high = env.single_action_space.low, env.single_action_space.high
    agent = DDPG(agent_settings, obs_dim, low.size, low, high, device)
    buffer = ReplayBuffer(agent_settings.buffer_size, obs_dim, low.size)
    rng = np.random.default_rng(settings.seed)  # exploration, random actions, replay sampling
    if resume is None:
        _prefill(buffer, agent, settings, demonstrations)
        env.action_space.seed(settings.seed)
        state = LoopState.start(env.reset(seed=settings.seed)[0])
        state.log.eval_radii_um = tuple(settings.eval_radii_um)
    else:
        state = _restore(Checkpoint.load(resume, device), agent, buffer, rng, env)
    # training rounds by the CPU's kernels: a job resumed elsewhere names both (a checkpoint older than the field
    # has none)
    here, machines = machine_label(), list(getattr(state.log, "trained_on", []))
    state.log.trained_on = machines if here in machines else [*machines, here]

    def save(path):
        Checkpoint(agent=agent.state_dict(), buffer=buffer.state_dict(), rng=rng.bit_generator.state,
                   torch_rng=torch.get_rng_state(), env=env.get_state() if hasattr(env, "get_state") else None,
                   loop=state, settings={"agent": agent_settings.to_dict(), "training": settings.to_dict()}).save(path)

    every = settings.eval_every_env_steps
    next_checkpoint = state.global_step + (settings.checkpoint_every_env_steps or settings.total_env_steps + 1)
    with progress_bar(total=settings.total_env_steps, initial=state.global_step, unit="step", desc="training",
                      disable=not progress) as bar:
        while state.global_step < settings.total_env_steps:
            t0 = time.perf_counter()
            noise_std, actions = _choose_actions(agent, state, rng, settings, low, high)
            t1 = time.perf_counter()
            next_obs, rewards, terminated, truncated, info = env.step(actions)
            t2 = time.perf_counter()
            _record_transitions(state, agent, buffer, actions, next_obs, rewards, terminated, truncated, info)
            t3 = time.perf_counter()
            updates = _learn(agent, buffer, rng, device, agent_settings, settings, state)
            _log_iteration(state, updates, noise_std, (t0, t1, t2, t3, time.perf_counter()))
            if every and state.global_step // every > (state.global_step - n) // every:
                _evaluate_and_select(state, agent, env, agent_settings, settings)
            _show(bar, state, n)
            if checkpoint is not None and state.global_step >= next_checkpoint:
                save(checkpoint)
                next_checkpoint += settings.checkpoint_every_env_steps
    if every and (not state.log.evals["eval_step"] or state.log.evals["eval_step"][-1] != state.global_step):
        _evaluate_and_select(state, agent, env, agent_settings, settings)
    if checkpoint is not None:
        save(checkpoint)
    result = TrainResult(agent=agent, buffer=buffer, log=log_dataset(state.log), best_actor=state.best_actor,
                         best=state.best)
    if state.best is not None:
        result.log.attrs.update({f"best_{k}": v for k, v in state.best.items()})
    return result


def _prefill(buffer: ReplayBuffer, agent: DDPG, settings: TrainingSettings, demonstrations) -> None:
    """Store the demonstrations (``training.demonstrations``) in the fresh buffer, as the agent stores a step."""
    if (settings.demonstrations != "none") != (demonstrations is not None):
        raise ParameterError(f"training.demonstrations = {settings.demonstrations!r}, and demonstrations were "
                             f"{'not ' if demonstrations is None else ''}given (bubblerep train --demonstrations)")
    if demonstrations is not None:
        obs, actions, rewards, next_obs, terminated, success = demonstrations
        stored, absorbing = agent.stored_transition(rewards, terminated, success)
        buffer.add(obs, actions, stored, next_obs, absorbing)


def _restore(saved: Checkpoint, agent: DDPG, buffer: ReplayBuffer, rng: np.random.Generator, env) -> LoopState:
    """Put a checkpoint's state back into the agent, the buffer, the generators and the env."""
    if not hasattr(env, "set_state"):
        raise ParameterError("resume needs an environment with set_state (bubblerep's vector env)")
    agent.load_state_dict(saved.agent)
    buffer.load_state_dict(saved.buffer)
    rng.bit_generator.state = saved.rng
    torch.set_rng_state(saved.torch_rng)
    env.set_state(saved.env)
    return saved.loop
