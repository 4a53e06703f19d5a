"""The multilayer perceptrons of the actor and the critic (also what an exported policy rebuilds)."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh}


def mlp(n_in: int, hidden: Sequence[int], n_out: int, activation: str) -> nn.Sequential:
    """Linear layers with ``activation`` between them, none after the last."""
    layers: list[nn.Module] = []
    sizes = [n_in, *hidden]
    for a, b in zip(sizes[:-1], sizes[1:]):
        layers += [nn.Linear(a, b), ACTIVATIONS[activation]()]
    layers.append(nn.Linear(sizes[-1], n_out))
    return nn.Sequential(*layers)


class Actor(nn.Module):
    """obs -> tanh -> a = (high - low)/2 * y + (high + low)/2 (the paper's rescaling, Section 3.1)."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int], activation: str, low, high):
        super().__init__()
        self.net = mlp(obs_dim, hidden, act_dim, activation)
        low = torch.as_tensor(low, dtype=torch.float32)
        high = torch.as_tensor(high, dtype=torch.float32)
        self.register_buffer("action_scale", (high - low) / 2.0)
        self.register_buffer("action_bias", (high + low) / 2.0)

    def squash(self, pre_tanh: torch.Tensor) -> torch.Tensor:
        """The network's raw output -> action in [low, high]."""
        return self.action_scale * torch.tanh(pre_tanh) + self.action_bias

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.squash(self.net(obs))


class Critic(nn.Module):
    """(obs, action) -> Q."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int], activation: str):
        super().__init__()
        self.net = mlp(obs_dim + act_dim, hidden, 1, activation)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.net(torch.cat([obs, action], dim=-1)).squeeze(-1)
