"""A trained actor as a standalone file: architecture, action scaling and weights.

Loading needs torch and :mod:`bubblerep.agents.networks` only, not the training code. A loaded policy acts
through :class:`~bubblerep.agents.inference.PortableActor` (the same bits for every batch, torch kernel and
CPU); the torch network it was trained as stays at hand (:meth:`Policy.torch_actions`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from ..params import ParameterError
from .inference import PortableActor
from .networks import Actor

POLICY_FORMAT = "bubblerep-policy-1"
RECURRENT_FORMAT = "bubblerep-sb3-recurrent-1"  # an LSTM policy's SB3 model: trained and scored, not played here
# the env keys the observation reads
OBSERVATION_KEYS = ("observation_scale", "observe_radius", "radius_observation_um", "radius_observation_center_um")


def export_policy(agent, path: str | Path, metadata: dict[str, Any] | None = None,
                  state_dict: dict[str, Any] | None = None) -> Path:
    """Write the actor of a :class:`~bubblerep.agents.ddpg.DDPG` agent to ``path`` (a torch file, weights only).

    Args:
        agent: the trained agent (its settings give the architecture, its bounds the action scaling).
        path: the policy file to write; parent folders are made.
        metadata: stored with it (the training config, the selection, the best evaluation).
        state_dict: actor weights to write instead of the current ones (e.g. the best seen in training).

    Returns:
        ``path``.
    """
    actor = agent.actor
    return write_policy(path, obs_dim=actor.net[0].in_features, act_dim=actor.net[-1].out_features,
                        hidden_layers=agent.settings.hidden_layers, activation=agent.settings.activation,
                        action_low=agent.action_low, action_high=agent.action_high,
                        state_dict=state_dict or actor.state_dict(), metadata=metadata)


def write_policy(path: str | Path, *, obs_dim: int, act_dim: int, hidden_layers, activation: str, action_low,
                 action_high, state_dict: dict[str, Any], metadata: dict[str, Any] | None = None,
                 output: str = "tanh") -> Path:
    """Write a policy file: an actor's architecture, action scaling and weights (any trainer's).

    Args:
        path: the policy file to write; parent folders are made.
        obs_dim, act_dim: the observation's and the action's length.
        hidden_layers, activation: the network (:class:`~bubblerep.agents.networks.Actor`).
        action_low, action_high: the action bounds, bar.
        state_dict: the weights, as :class:`~bubblerep.agents.networks.Actor`'s ``net`` names them.
        metadata: stored with it (the training config, the selection, the best evaluation).
        output: how the last layer becomes an action (:data:`~bubblerep.agents.networks.OUTPUTS`).

    Returns:
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save({
        "format": POLICY_FORMAT,
        "obs_dim": int(obs_dim),
        "act_dim": int(act_dim),
        "hidden_layers": list(hidden_layers),
        "activation": activation,
        "output": output,
        "action_low": np.asarray(action_low).tolist(),
        "action_high": np.asarray(action_high).tolist(),
        "state_dict": {k: v.detach().cpu() for k, v in state_dict.items()},
        "metadata": metadata or {},
    }, path)
    return path


def write_recurrent_model(path: str | Path, model, metadata: dict[str, Any] | None = None) -> Path:
    """Write a recurrent SB3 model where a policy file goes (a training job's output): :func:`load_policy` refuses it
    in one line, since the portable inference plays feed-forward networks only.

    Args:
        path: the file to write.
        model: the trained ``RecurrentPPO`` model.
        metadata: stored with it (the training config, the best evaluation).

    Returns:
        ``path``.
    """
    import io

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    saved = io.BytesIO()
    model.save(saved)
    torch.save({"format": RECURRENT_FORMAT, "model": saved.getvalue(), "metadata": metadata or {}}, path)
    return path


class PolicyFileError(ParameterError):
    """A file that is not a bubblerep policy (a ``ValueError``: the CLI reports it in one line)."""


class Policy:
    """obs (…, obs_dim) -> action (…, act_dim), deterministic, on the CPU, each observation computed alone."""

    def __init__(self, spec: dict[str, Any]):
        """The actor rebuilt from a loaded policy file's contents.

        Args:
            spec: what :func:`write_policy` wrote.

        Raises:
            PolicyFileError: ``spec`` is not of :data:`POLICY_FORMAT`.
        """
        if isinstance(spec, dict) and spec.get("format") == RECURRENT_FORMAT:
            raise PolicyFileError("a recurrent SB3 model (recurrent_ppo), not a policy the portable inference plays "
                                  "(feed-forward networks only): load it with sb3_contrib.RecurrentPPO from its "
                                  "'model' bytes")
        if not isinstance(spec, dict) or spec.get("format") != POLICY_FORMAT:
            found = spec.get("format") if isinstance(spec, dict) else type(spec).__name__
            raise PolicyFileError(f"not a bubblerep policy (format {found!r}, expected {POLICY_FORMAT!r})")
        self.spec = spec
        output = spec.get("output", "tanh")  # a file written before PPO's policies: tanh
        self.actor = Actor(spec["obs_dim"], spec["act_dim"], spec["hidden_layers"], spec["activation"],
                           spec["action_low"], spec["action_high"], output)
        self.actor.load_state_dict(spec["state_dict"])
        self.actor.eval()
        self.portable = PortableActor(spec["state_dict"], spec["activation"], spec["action_low"],
                                      spec["action_high"], output)

    @property
    def obs_dim(self) -> int:
        return self.spec["obs_dim"]

    @property
    def config(self) -> dict[str, Any]:
        """The resolved config of the job that trained this policy (physics, solver, env, randomisation,
        agent, training): the one source of the env it was trained on."""
        config = self.spec["metadata"].get("config")
        if not config:
            raise PolicyFileError("this policy file records no training config (exported by hand?)")
        return config

    @property
    def observation_layout(self) -> tuple[str, ...]:
        """What each value of the observation is, in order (from the env section it was trained on)."""
        from ..envs.settings import EnvSettings

        return EnvSettings.from_dict(self.config.get("env")).observation_layout

    def observation_settings(self, env_settings):
        """An env section that builds the observation this policy was trained on.

        Args:
            env_settings: the env section to play it in (window, steps, reward).

        Returns:
            ``env_settings`` with the policy's observation keys (:data:`OBSERVATION_KEYS`); unchanged for a policy
            that records no config (exported by hand).
        """
        from dataclasses import replace

        from ..envs.settings import EnvSettings

        if not self.spec["metadata"].get("config"):
            return env_settings
        own = EnvSettings.from_dict(self.config.get("env"))
        return replace(env_settings, **{key: getattr(own, key) for key in OBSERVATION_KEYS})

    def make_env(self):
        """``gymnasium.make`` of the environment this policy was trained on (its own config, its TimeLimit)."""
        from ..envs import make_env

        return make_env(self.config)

    def __call__(self, obs) -> np.ndarray:
        """The deterministic action of each observation (the portable forward pass: an observation's action
        is the same bits alone, anywhere in any batch, under any torch kernel choice and CPU).

        Args:
            obs: (..., obs_dim) observations, as the policy's env builds them (:attr:`observation_layout`).

        Returns:
            (..., act_dim) float32 actions, bar.

        Raises:
            ValueError: an observation of the wrong length (naming the layout) or not finite.
        """
        obs = self._checked(obs)
        return self.portable(obs.reshape(-1, self.obs_dim)).reshape(*obs.shape[:-1], self.spec["act_dim"])

    def torch_actions(self, obs) -> np.ndarray:
        """The same actions from the torch network the policy was trained as (batch- and kernel-dependent in its
        last bits: the training's path, kept for comparison).

        Args:
            obs: (..., obs_dim) observations.

        Returns:
            (..., act_dim) float32 actions, bar.
        """
        with torch.no_grad():
            return self.actor(torch.as_tensor(self._checked(obs))).numpy()

    def _checked(self, obs) -> np.ndarray:
        obs = np.asarray(obs, np.float32)
        if obs.shape[-1] != self.obs_dim:
            layout = ""
            if self.spec["metadata"].get("config"):
                layout = f" ({', '.join(self.observation_layout)})"
            raise ValueError(f"observation has {obs.shape[-1]} values; the policy takes {self.obs_dim}{layout}")
        if not np.isfinite(obs).all():
            shown = np.array2string(obs, precision=4, threshold=12)
            raise ValueError(f"observation {shown} is not finite: the policy takes finite positions")
        return obs


def load_policy(path: str | Path) -> Policy:
    """The policy in a file written by :func:`write_policy`.

    Args:
        path: the policy file (``models/*.pt``, ``results/*/policy.pt``).

    Returns:
        the policy, on the CPU.

    Raises:
        FileNotFoundError: no such file.
        PolicyFileError: a ``ValueError`` naming the file, if it holds no bubblerep policy.
    """
    path = Path(path)
    if path.is_dir():
        raise PolicyFileError(f"{path} is a directory, not a policy file (models/*.pt, a job's policy.pt)")
    if not path.is_file():
        raise FileNotFoundError(f"no such policy file: {path}")
    try:
        spec = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises pickle, zip and runtime errors alike for a foreign file
        raise PolicyFileError(f"{path} is not a bubblerep policy file: torch.load cannot read it "
                              f"({type(exc).__name__})") from None
    try:
        return Policy(spec)
    except PolicyFileError as exc:
        raise PolicyFileError(f"{path} is {exc}") from None
