"""Deep Deterministic Policy Gradient (Lillicrap et al. 2016), the whole algorithm in one module.

Actor and critic with target copies updated softly (weight ``tau``), a replay
buffer, Gaussian exploration noise, learning starts (in the training loop) and
an optional policy delay (the actor and the targets update every
``policy_delay`` critic updates, as in CleanRL's DDPG, the paper's reference).
Targets do not bootstrap through ``terminated``; they do through truncation.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from .networks import Actor, Critic
from .settings import DDPGSettings


class ReplayBuffer:
    """Fixed-size ring buffer of transitions (obs, action, reward, next_obs, terminated), float32."""

    def __init__(self, capacity: int, obs_dim: int, act_dim: int):
        self.capacity = int(capacity)
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.actions = np.zeros((capacity, act_dim), np.float32)
        self.rewards = np.zeros(capacity, np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.terminated = np.zeros(capacity, np.float32)
        self.pos = 0
        self.size = 0

    def add(self, obs, actions, rewards, next_obs, terminated) -> None:
        """Add a batch of transitions (first axis); the oldest are overwritten when full."""
        n = len(rewards)
        idx = (self.pos + np.arange(n)) % self.capacity
        self.obs[idx], self.actions[idx], self.rewards[idx] = obs, actions, rewards
        self.next_obs[idx], self.terminated[idx] = next_obs, terminated
        self.pos = int((self.pos + n) % self.capacity)
        self.size = min(self.size + n, self.capacity)

    def sample(self, batch_size: int, rng: np.random.Generator, device) -> tuple[torch.Tensor, ...]:
        idx = rng.integers(0, self.size, batch_size)
        return tuple(torch.as_tensor(a[idx], device=device)
                     for a in (self.obs, self.actions, self.rewards, self.next_obs, self.terminated))

    def state_dict(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("obs", "actions", "rewards", "next_obs", "terminated", "pos", "size")}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for k, v in state.items():
            setattr(self, k, v.copy() if isinstance(v, np.ndarray) else v)


def soft_update(target: torch.nn.Module, source: torch.nn.Module, tau: float) -> None:
    """target <- tau * source + (1 - tau) * target."""
    with torch.no_grad():
        for t, s in zip(target.parameters(), source.parameters()):
            t.mul_(1.0 - tau).add_(s, alpha=tau)


class DDPG:
    """Networks, optimizers and the update rule; the training loop lives in :mod:`.train`."""

    def __init__(self, settings: DDPGSettings, obs_dim: int, act_dim: int, action_low, action_high,
                 device: torch.device):
        self.settings, self.device = settings, device
        hidden, act = settings.hidden_layers, settings.activation
        self.actor = Actor(obs_dim, act_dim, hidden, act, action_low, action_high).to(device)
        self.critic = Critic(obs_dim, act_dim, hidden, act).to(device)
        self.actor_target = copy.deepcopy(self.actor)
        self.critic_target = copy.deepcopy(self.critic)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=settings.learning_rate)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), lr=settings.learning_rate)
        self.action_low = np.asarray(action_low, np.float32)
        self.action_high = np.asarray(action_high, np.float32)
        half_range = (self.action_high - self.action_low) / 2.0
        self.noise_std = settings.exploration_noise * (half_range if settings.noise_space == "normalized" else 1.0)
        self.updates = 0

    def act(self, obs: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        """Deterministic action, plus Gaussian exploration noise if ``rng`` is given; clipped to the bounds."""
        with torch.no_grad():
            action = self.actor(torch.as_tensor(obs, dtype=torch.float32, device=self.device)).cpu().numpy()
        if rng is not None:
            action = action + rng.normal(0.0, 1.0, action.shape) * self.noise_std
        return np.clip(action, self.action_low, self.action_high).astype(np.float32)

    def update(self, batch: tuple[torch.Tensor, ...]) -> tuple[float, float | None]:
        """One critic step (and, every ``policy_delay``, one actor step and soft target updates)."""
        obs, actions, rewards, next_obs, terminated = batch
        s = self.settings
        with torch.no_grad():
            next_q = self.critic_target(next_obs, self.actor_target(next_obs))
            target = rewards + s.gamma * (1.0 - terminated) * next_q
        critic_loss = F.mse_loss(self.critic(obs, actions), target)
        self.critic_opt.zero_grad()
        critic_loss.backward()
        self.critic_opt.step()

        actor_loss = None
        self.updates += 1
        if self.updates % s.policy_delay == 0:
            loss = -self.critic(obs, self.actor(obs)).mean()
            self.actor_opt.zero_grad()
            loss.backward()
            self.actor_opt.step()
            soft_update(self.actor_target, self.actor, s.tau)
            soft_update(self.critic_target, self.critic, s.tau)
            actor_loss = loss.detach().item()
        return critic_loss.detach().item(), actor_loss

    def state_dict(self) -> dict[str, Any]:
        return {name: getattr(self, name).state_dict() for name in
                ("actor", "critic", "actor_target", "critic_target", "actor_opt", "critic_opt")} | {
                    "updates": self.updates}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for name in ("actor", "critic", "actor_target", "critic_target", "actor_opt", "critic_opt"):
            getattr(self, name).load_state_dict(state[name])
        self.updates = state["updates"]
