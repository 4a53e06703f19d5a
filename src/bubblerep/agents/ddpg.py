"""Deep Deterministic Policy Gradient (Lillicrap et al. 2016), the whole algorithm in one module.

Actor and critic with target copies updated softly (weight ``tau``), a replay
buffer, Gaussian exploration noise, learning starts (in the training loop) and
an optional policy delay (the actor and the targets update every
``policy_delay`` critic updates, as in CleanRL's DDPG, the paper's reference).
Targets do not bootstrap through ``terminated``; they do through truncation.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from .networks import Actor, Critic
from .settings import DDPGSettings


class ReplayBuffer:
    """Fixed-size ring buffer of transitions (obs, action, reward, next_obs, terminated), float32."""

    def __init__(self, capacity: int, obs_dim: int, act_dim: int):
        """An empty buffer.

        Args:
            capacity: how many transitions it holds before overwriting the oldest.
            obs_dim: the observation's length.
            act_dim: the action's length.
        """
        self.capacity = int(capacity)
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.actions = np.zeros((capacity, act_dim), np.float32)
        self.rewards = np.zeros(capacity, np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.terminated = np.zeros(capacity, np.float32)
        self.pos = 0
        self.size = 0

    def add(self, obs, actions, rewards, next_obs, terminated) -> None:
        """Add a batch of transitions (first axis); the oldest are overwritten when full.

        Args:
            obs, next_obs: (n, obs_dim) observations before and after the step.
            actions: (n, act_dim) actions taken, bar.
            rewards: (n,) rewards to store (see :meth:`DDPG.stored_transition`).
            terminated: (n,) whether the step is absorbing (no bootstrap through it).
        """
        n = len(rewards)
        idx = (self.pos + np.arange(n)) % self.capacity
        self.obs[idx], self.actions[idx], self.rewards[idx] = obs, actions, rewards
        self.next_obs[idx], self.terminated[idx] = next_obs, terminated
        self.pos = int((self.pos + n) % self.capacity)
        self.size = min(self.size + n, self.capacity)

    def sample(self, batch_size: int, rng: np.random.Generator, device) -> tuple[torch.Tensor, ...]:
        """A minibatch drawn uniformly with replacement from what is stored.

        Args:
            batch_size: how many transitions.
            rng: the training loop's generator (the draw is part of the reproducible stream).
            device: where the tensors go.

        Returns:
            (obs, actions, rewards, next_obs, terminated) as float32 tensors, first axis ``batch_size``.
        """
        idx = rng.integers(0, self.size, batch_size)
        return tuple(torch.as_tensor(a[idx], device=device)
                     for a in (self.obs, self.actions, self.rewards, self.next_obs, self.terminated))

    def state_dict(self) -> dict[str, Any]:
        """The buffer's arrays and ring position, for a checkpoint.

        Returns:
            ``{"obs", "actions", "rewards", "next_obs", "terminated", "pos", "size"}`` (the arrays themselves).
        """
        return {k: getattr(self, k) for k in ("obs", "actions", "rewards", "next_obs", "terminated", "pos", "size")}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore what :meth:`state_dict` returned (copies the arrays).

        Args:
            state: a mapping of :meth:`state_dict`'s keys.
        """
        for k, v in state.items():
            setattr(self, k, v.copy() if isinstance(v, np.ndarray) else v)


def soft_update(target: torch.nn.Module, source: torch.nn.Module, tau: float) -> None:
    """Polyak averaging of a target network: θ' ← τ θ + (1 - τ) θ', in place.

    Args:
        target: the target network θ'.
        source: the learned network θ.
        tau: the weight τ of the learned network, in (0, 1].
    """
    with torch.no_grad():
        for t, s in zip(target.parameters(), source.parameters()):
            t.mul_(1.0 - tau).add_(s, alpha=tau)


class DDPG:
    """Networks, optimizers and the update rule; the training loop lives in :mod:`.train`.

    With ``algorithm = td3`` (a diagnostic, not the paper's method) a second critic is
    kept, targets take the smaller of the two target critics, and the target action is
    smoothed with clipped Gaussian noise (Fujimoto et al. 2018).
    """

    TD3_TARGET_NOISE, TD3_NOISE_CLIP = 0.2, 0.5  # in the [-1, 1] tanh space (Fujimoto et al.)

    def __init__(self, settings: DDPGSettings, obs_dim: int, act_dim: int, action_low, action_high,
                 device: torch.device):
        """Fresh networks, their target copies and two Adam optimizers.

        Args:
            settings: the ``agent`` section (layers, activation, learning rate, tau, gamma, ...).
            obs_dim: the observation's length (3, or 4 with ``env.observe_radius``).
            act_dim: the action's length (2).
            action_low, action_high: the action bounds, bar (the actor's tanh is scaled onto them).
            device: where the networks live.
        """
        self.settings, self.device = settings, device
        hidden, act = settings.hidden_layers, settings.activation
        self.actor = Actor(obs_dim, act_dim, hidden, act, action_low, action_high).to(device)
        n_critics = 2 if settings.algorithm == "td3" else 1
        self.critics = torch.nn.ModuleList(Critic(obs_dim, act_dim, hidden, act) for _ in range(n_critics)).to(device)
        self.actor_target = copy.deepcopy(self.actor)
        self.critics_target = copy.deepcopy(self.critics)
        # fused only when asked: torch's default kernel is what every earlier result was computed with
        adam = {"lr": settings.learning_rate} | ({"fused": True} if settings.fused_adam else {})
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), **adam)
        self.critic_opt = torch.optim.Adam(self.critics.parameters(), **adam)
        self.action_low = np.asarray(action_low, np.float32)
        self.action_high = np.asarray(action_high, np.float32)
        self.half_range = (self.action_high - self.action_low) / 2.0
        self.updates = 0

    @property
    def critic(self) -> Critic:
        """The (first) critic: Q(obs, action)."""
        return self.critics[0]

    def noise_std(self, env_steps_learning: int) -> np.ndarray:
        """The exploration noise's standard deviation per action component.

        σ = σ0 + min(n / n_decay, 1) (σ_final - σ0) (constant σ0 without ``noise_decay_env_steps``), times half
        the action range with ``noise_space: normalized``.

        Args:
            env_steps_learning: environment steps taken since learning started.

        Returns:
            (act_dim,) standard deviations, bar.
        """
        s = self.settings
        std = s.exploration_noise
        if s.noise_decay_env_steps:
            frac = min(max(env_steps_learning, 0) / s.noise_decay_env_steps, 1.0)
            std = std + frac * (s.exploration_noise_final - std)
        return std * (self.half_range if s.noise_space == "normalized" else np.ones_like(self.half_range))

    def act(self, obs: np.ndarray, rng: np.random.Generator | None = None,
            noise_std: np.ndarray | None = None) -> np.ndarray:
        """The actor's action, plus Gaussian exploration noise if ``rng`` is given; clipped to the bounds.

        Args:
            obs: (n, obs_dim) or (obs_dim,) observations.
            rng: the generator of the noise; None for the deterministic action.
            noise_std: the noise's std per component, bar (default: :meth:`noise_std` at 0 steps).

        Returns:
            float32 actions in bar, the shape of the actor's output.
        """
        with torch.no_grad():
            action = self.actor(torch.as_tensor(obs, dtype=torch.float32, device=self.device)).cpu().numpy()
        if rng is not None:
            std = self.noise_std(0) if noise_std is None else noise_std
            action = action + rng.normal(0.0, 1.0, action.shape) * std
        return np.clip(action, self.action_low, self.action_high).astype(np.float32)

    def stored_transition(self, rewards: np.ndarray, terminated: np.ndarray,
                          success: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(reward, absorbing) to store for a step, by what a reached target means (``success_end``).

        * ``absorbing``: the episode ended, nothing after it (the paper's termination read literally);
        * ``bootstrap``: a reached target is bootstrapped through like a truncation, so only a failure is
          absorbing;
        * ``hold``: absorbing, with the value of keeping the reward forever, r / (1 - γ).

        Args:
            rewards: (n,) the steps' rewards.
            terminated: (n,) the env's terminated flags.
            success: (n,) whether the step reached the target.

        Returns:
            (rewards to store, absorbing flags), each (n,).
        """
        if self.settings.success_end == "bootstrap":
            return rewards, terminated & ~success
        if self.settings.success_end == "hold":
            return np.where(success, rewards / (1.0 - self.settings.gamma), rewards), terminated
        return rewards, terminated

    def _target_action(self, next_obs: torch.Tensor) -> torch.Tensor:
        action = self.actor_target(next_obs)
        if self.settings.algorithm != "td3":
            return action
        scale = self.actor.action_scale
        noise = (torch.randn_like(action) * self.TD3_TARGET_NOISE).clamp(-self.TD3_NOISE_CLIP, self.TD3_NOISE_CLIP)
        low, high = self.actor.action_bias - scale, self.actor.action_bias + scale
        return torch.max(torch.min(action + noise * scale, high), low)

    def _step(self, optimizer, loss, params, measure: bool = True) -> float:
        """One optimizer step; returns the gradient norm before any clipping (NaN if neither asked nor clipped)."""
        optimizer.zero_grad()
        loss.backward()
        norm = math.nan
        if self.settings.grad_clip_norm or measure:  # the norm costs a pass over every gradient
            norm = float(torch.nn.utils.clip_grad_norm_(params, self.settings.grad_clip_norm or math.inf))
        optimizer.step()
        return norm

    def update(self, batch: tuple[torch.Tensor, ...]) -> dict[str, float]:
        """One critic step (and, every ``policy_delay``, one actor step and soft target updates).

        With target networks μ', Q' and a minibatch (s, a, r, s', d):

            y = r + γ (1 - d) Q'(s', μ'(s'))         (TD3: min over two Q', μ'(s') plus clipped noise)
            L_Q = mean (Q(s, a) - y)^2                (summed over the critics)
            L_μ = -mean Q(s, μ(s))                    (every ``policy_delay`` critic steps, then the
                                                       targets' Polyak update with ``tau``)

        Args:
            batch: (obs, actions, rewards, next_obs, terminated) tensors from :meth:`ReplayBuffer.sample`.

        Returns:
            ``critic_loss`` (per critic) and, on actor steps, ``actor_loss``, ``actor_grad_norm`` and
            ``actor_saturation`` (the fraction of pre-tanh outputs beyond |u| > 2.65, i.e. |tanh| > 0.99).
        """
        obs, actions, rewards, next_obs, terminated = batch
        s = self.settings
        with torch.no_grad():
            next_action = self._target_action(next_obs)
            next_q = torch.stack([c(next_obs, next_action) for c in self.critics_target]).min(dim=0).values
            target = rewards + s.gamma * (1.0 - terminated) * next_q
        critic_loss = sum(F.mse_loss(c(obs, actions), target) for c in self.critics)
        self._step(self.critic_opt, critic_loss, self.critics.parameters(), measure=False)
        out = {"critic_loss": critic_loss.detach().item() / len(self.critics)}

        self.updates += 1
        if self.updates % s.policy_delay == 0:
            pre_tanh = self.actor.net(obs)
            loss = -self.critic(obs, self.actor.squash(pre_tanh)).mean()
            out["actor_grad_norm"] = self._step(self.actor_opt, loss, self.actor.parameters())
            out["actor_loss"] = loss.detach().item()
            out["actor_saturation"] = float((pre_tanh.detach().abs() > 2.65).float().mean())
            soft_update(self.actor_target, self.actor, s.tau)
            soft_update(self.critics_target, self.critics, s.tau)
        return out

    _MODULES = ("actor", "critics", "actor_target", "critics_target", "actor_opt", "critic_opt")

    def state_dict(self) -> dict[str, Any]:
        """Every network's and optimizer's state and the update count, for a checkpoint.

        Returns:
            one ``state_dict`` per module of ``_MODULES``, and ``updates``.
        """
        return {name: getattr(self, name).state_dict() for name in self._MODULES} | {"updates": self.updates}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore what :meth:`state_dict` returned.

        Args:
            state: a mapping of :meth:`state_dict`'s keys.
        """
        for name in self._MODULES:
            getattr(self, name).load_state_dict(state[name])
        self.updates = state["updates"]
