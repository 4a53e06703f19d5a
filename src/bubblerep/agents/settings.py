"""The ``agent`` and ``training`` config sections (plain data: importing them needs no torch)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from ..params import Section, bounded, choice

# the algorithms Stable-Baselines3 (and sb3-contrib) train (bubblerep.agents.sb3_train; the sb3 extra)
SB3_ALGORITHMS = ("sb3_td3", "sac", "ppo", "recurrent_ppo")

@dataclass(frozen=True)
class DDPGSettings(Section):
    """The ``agent`` config section: hyperparameters (paper Table 1) and the network."""

    SECTION: ClassVar[str] = "agent"
    learning_rate: float = bounded(2.5e-4, 0.0, lo_open=True, doc="Adam, actor and critic")
    fused_adam: bool = field(default=False, metadata={
        "doc": "Adam's fused kernel (torch's fused=True): the same update rule, other float rounding; "
               "its speed is measured in docs/learning.md"})
    gamma: float = bounded(0.99, 0.0, 1.0, hi_open=True, doc="discount factor")
    batch_size: int = bounded(256, 1)
    buffer_size: int = bounded(10_000, 1, unit="transitions")
    tau: float = bounded(5e-3, 0.0, 1.0, lo_open=True, doc="soft target update weight")
    exploration_noise: float = bounded(0.1, 0.0, doc="std of the Gaussian action noise")
    # The paper's 0.1 does not say in which units; CleanRL, its reference, scales the noise
    # by the action half-range, i.e. 0.1 in the [-1, 1] space of the tanh output (0.05 bar here).
    noise_space: str = choice("normalized", ("normalized", "action"),
                              doc="normalized: std = noise * (high - low)/2; action: std = noise in action units")
    noise_decay_env_steps: int = bounded(0, 0, doc="0: constant noise; else the std falls linearly from "
                                                  "exploration_noise to exploration_noise_final over this many "
                                                  "environment steps after learning_starts")
    exploration_noise_final: float = bounded(0.0, 0.0, doc="the std at the end of the decay (same units)")
    # The paper ends an episode at success; the tables do not say whether the learner treats
    # the reached target as absorbing (no value after it) or bootstraps through it.
    success_end: str = choice("absorbing", ("absorbing", "bootstrap", "hold"),
                              doc="what the learner makes of a reached target: absorbing (value 0 after it), "
                                  "bootstrap (as through a truncation: the task goes on), or hold (absorbing, "
                                  "with the value of keeping that reward forever, r / (1 - gamma))")
    policy_delay: int = bounded(2, 1, doc="critic updates per actor and target update")
    grad_clip_norm: float = bounded(0.0, 0.0, doc="0: off; else clip each network's gradient norm to this")
    algorithm: str = choice("ddpg", ("ddpg", "td3", *SB3_ALGORITHMS),
                            doc="ddpg, td3 (twin critics and target-policy smoothing, Fujimoto et al. 2018, noise 0.2 "
                                "clipped at 0.5 in the tanh space): the in-house trainer; sb3_td3 (SB3's TD3 as the "
                                "recipe's DDPG: one critic, no smoothing), sac, ppo, recurrent_ppo: Stable-Baselines3 "
                                "(the sb3 extra), with learning_rate, gamma, batch_size, the network and, off-policy, "
                                "buffer_size, tau (and sb3_td3's noise and policy_delay) from this section")
    rollout_steps: int = bounded(128, 1, unit="steps per environment",
                                 doc="ppo and recurrent_ppo only: the rollout between updates")
    epochs: int = bounded(10, 1, doc="ppo and recurrent_ppo only: passes over each rollout")
    hidden_layers: tuple[int, ...] = bounded((256, 256), 1, unit="neurons per hidden layer")
    activation: str = choice("tanh", ("relu", "tanh"), doc="hidden-layer activation")


@dataclass(frozen=True)
class TrainingSettings(Section):
    """The ``training`` config section."""

    SECTION: ClassVar[str] = "training"
    total_env_steps: int = bounded(100_000, 1, unit="environment steps (all environments)")
    num_envs: int = bounded(1, 1, doc="environments stepped together (one batched call)")
    seed: int = bounded(1, 0)
    device: str = choice("auto", ("auto", "cpu", "cuda"), doc="auto: CUDA if available")
    torch_threads: int = bounded(1, 1, doc="fixed, since the thread count changes float results")
    learning_starts: int = bounded(1000, 0, unit="environment steps of uniform random actions")
    updates_per_env_step: int = bounded(1, 1)
    checkpoint_every_env_steps: int = bounded(0, 0, doc="0: only at the end")
    eval_every_env_steps: int = bounded(0, 0, doc="0: no evaluation during training; else the deterministic "
                                                  "policy is evaluated on the eval grid this often")
    eval_grid_points: int = bounded(7, 1, doc="the eval grid: this many x0 times this many x_T, evenly "
                                              "spaced over the env window")
    eval_max_steps: int = bounded(15, 1, unit="actions per evaluation episode")
    eval_radii_um: tuple[float, ...] = bounded((), 0.0, lo_open=True, unit="um",
                                               doc="empty: evaluate on the training env; else the eval grid at "
                                                   "each of these exact R0 (the other randomisation kept), "
                                                   "logged per radius, the policy selected on their pooled pairs",
                                               may_be_empty=True)
    demonstrations: str = choice("none", ("none", "direct_search"),
                                 doc="direct_search: the replay buffer starts with the direct search's transitions "
                                     "(bubblerep demonstrations; the in-house trainer only), not counted as "
                                     "environment steps")
    demonstration_episodes: int = bounded(256, 1, doc="with demonstrations: the direct search's episodes from "
                                                     "uniform random (x0, x_T) pairs (about 3 transitions each)")
    demonstration_seed: int = bounded(0, 0, doc="with demonstrations: the draws of their (x0, x_T) pairs")
    policy_selection: str = choice("last", ("last", "best"),
                                   doc="the exported policy: the last, or the best on the eval grid "
                                       "(highest success, then fewest steps)")
