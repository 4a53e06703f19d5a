"""The multilayer perceptrons of the actor and the critic (also what an exported policy rebuilds)."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh}


def mlp(n_in: int, hidden: Sequence[int], n_out: int, activation: str) -> nn.Sequential:
    """Linear layers with ``activation`` between them, none after the last.

    Args:
        n_in: the input's length.
        hidden: the hidden layers' widths, e.g. (128, 128).
        n_out: the output's length.
        activation: ``relu`` or ``tanh``.

    Returns:
        the network.
    """
    layers: list[nn.Module] = []
    sizes = [n_in, *hidden]
    for a, b in zip(sizes[:-1], sizes[1:]):
        layers += [nn.Linear(a, b), ACTIVATIONS[activation]()]
    layers.append(nn.Linear(sizes[-1], n_out))
    return nn.Sequential(*layers)


# how the last layer's output u becomes an action: tanh, rescaled to [low, high] (DDPG, TD3, SAC), or u clipped to
# [low, high] (PPO's Gaussian mean, Stable-Baselines3's convention for an unsquashed Box action)
OUTPUTS = ("tanh", "clip")


class Actor(nn.Module):
    """obs -> tanh -> a = (high - low)/2 * y + (high + low)/2 (the paper's rescaling, Section 3.1), or with
    ``output="clip"`` the last layer's output clipped to [low, high]."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int], activation: str, low, high,
                 output: str = "tanh"):
        """A fresh actor.

        Args:
            obs_dim: the observation's length.
            act_dim: the action's length.
            hidden: the hidden layers' widths.
            activation: ``relu`` or ``tanh``.
            low, high: the action bounds, bar.
            output: one of :data:`OUTPUTS`.
        """
        super().__init__()
        if output not in OUTPUTS:
            raise ValueError(f"output = {output!r}: one of {', '.join(OUTPUTS)}")
        self.output = output
        self.net = mlp(obs_dim, hidden, act_dim, activation)
        low = torch.as_tensor(low, dtype=torch.float32)
        high = torch.as_tensor(high, dtype=torch.float32)
        self.register_buffer("action_scale", (high - low) / 2.0)
        self.register_buffer("action_bias", (high + low) / 2.0)

    def squash(self, pre_tanh: torch.Tensor) -> torch.Tensor:
        """The network's raw output u -> action (high - low)/2 tanh(u) + (high + low)/2 in [low, high].

        Args:
            pre_tanh: the last linear layer's output u.

        Returns:
            actions, bar.
        """
        return self.action_scale * torch.tanh(pre_tanh) + self.action_bias

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """The policy μ(s).

        Args:
            obs: observations, last axis obs_dim.

        Returns:
            actions in bar, last axis act_dim.
        """
        if self.output == "clip":
            low, high = self.action_bias - self.action_scale, self.action_bias + self.action_scale
            return torch.clamp(self.net(obs), low, high)
        return self.squash(self.net(obs))


class Critic(nn.Module):
    """(obs, action) -> Q."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: Sequence[int], activation: str):
        """A fresh critic.

        Args:
            obs_dim: the observation's length.
            act_dim: the action's length.
            hidden: the hidden layers' widths.
            activation: ``relu`` or ``tanh``.
        """
        super().__init__()
        self.net = mlp(obs_dim + act_dim, hidden, 1, activation)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """The action value Q(s, a).

        Args:
            obs: observations, last axis obs_dim.
            action: actions in bar, last axis act_dim.

        Returns:
            Q, the shape of the leading axes.
        """
        return self.net(torch.cat([obs, action], dim=-1)).squeeze(-1)
