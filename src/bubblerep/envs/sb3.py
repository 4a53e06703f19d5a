"""The batched environment as Stable-Baselines3's ``VecEnv`` (the optional ``sb3`` extra).

SB3 takes its own ``VecEnv``, not a ``gymnasium.vector`` env: ``step_wait`` returns ``(obs, rewards, dones,
infos)`` with ``dones = terminated | truncated``, an ended episode already reset (its last observation in
``infos[i]["terminal_observation"]``) and ``infos[i]["TimeLimit.truncated"]`` where the time limit, not the
target or a failure, ended it (so that SB3 bootstraps there). The batched env's SAME_STEP autoreset gives
exactly that; seeds and reset options reach it through :meth:`seed` and :meth:`set_options`, as SB3 passes
them. The simulation stays one batched call per step: no per-environment loop but building the info dicts.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .vector_env import BubblePositionVectorEnv

INFO_KEYS = ("x", "x_target", "success", "failed", "left_window")  # what each env's info carries to SB3


class BubbleSB3VecEnv(VecEnv):
    """:class:`~bubblerep.envs.vector_env.BubblePositionVectorEnv` for Stable-Baselines3."""

    def __init__(self, env: BubblePositionVectorEnv):
        """Wrap a batched env.

        Args:
            env: a batched env with ``autoreset_mode=AutoresetMode.SAME_STEP``.
        """
        if env.metadata["autoreset_mode"] != AutoresetMode.SAME_STEP:
            raise ValueError("Stable-Baselines3 needs the batched env with autoreset_mode=AutoresetMode.SAME_STEP, "
                             f"got {env.metadata['autoreset_mode']}")
        self.env = env
        self._actions: np.ndarray | None = None
        self.seconds_stepping = 0.0  # wall time inside the batched env's steps (the simulation), s
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)

    def reset(self) -> np.ndarray:
        """Reset every environment with the seeds and options given since the last reset.

        Returns:
            the observations, (n, obs_dim) float32.
        """
        seeds = None if all(s is None for s in self._seeds) else [int(s or 0) for s in self._seeds]
        given = [o or {} for o in self._options]
        keys = set().union(*given)
        missing = sorted(k for k in keys if any(k not in o for o in given))
        if missing:
            raise ValueError(f"reset options {missing} given to some environments only: give them to all")
        options = {key: np.array([o[key] for o in given]) for key in keys}  # x0, x_target per environment
        obs, _ = self.env.reset(seed=seeds, options=options or None)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Keep the actions for :meth:`step_wait`.

        Args:
            actions: (n, 2) amplitudes (PA0, PA1) in bar.
        """
        self._actions = actions

    def step_wait(self):
        """Step every environment once (the batched env's one solver call).

        Returns:
            (observations, rewards float32, dones, one info dict per environment).
        """
        start = time.perf_counter()
        obs, reward, terminated, truncated, info = self.env.step(self._actions)
        self.seconds_stepping += time.perf_counter() - start
        dones = terminated | truncated
        infos: list[dict[str, Any]] = [{key: info[key][i] for key in INFO_KEYS} for i in range(self.num_envs)]
        for i in np.flatnonzero(dones):
            infos[i]["terminal_observation"] = info["final_obs"][i]
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            infos[i]["is_success"] = bool(info["success"][i])  # SB3's logger counts it at an episode's end
        return obs, reward.astype(np.float32), dones, infos

    def close(self) -> None:
        """Close the batched env."""
        self.env.close()

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        """An attribute of the batched env, once per environment asked for (they share it).

        Args:
            attr_name: the attribute.
            indices: which environments (None: all).

        Returns:
            the attribute's value, once per environment.
        """
        return [getattr(self.env, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        """Set an attribute of the batched env (every environment's: they share it).

        Args:
            attr_name: the attribute.
            value: its new value.
            indices: ignored: the environments share the attribute.
        """
        setattr(self.env, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        """Not offered: the environments step as one batch, not as separate objects.

        Args:
            method_name, method_args, indices, method_kwargs: SB3's call.

        Returns:
            nothing; raises NotImplementedError naming the batched env to call instead.
        """
        raise NotImplementedError("the environments step as one batch: call the batched env itself (.env)")

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        """Whether the environments are wrapped in ``wrapper_class``: never (they are one batched env).

        Args:
            wrapper_class: a Gymnasium wrapper class (SB3 asks for its ``Monitor``).
            indices: which environments (None: all).

        Returns:
            False per environment.
        """
        return [False] * len(self._get_indices(indices))
