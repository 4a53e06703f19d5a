"""Gymnasium environments of the position-control problem (single and batched).

The environment classes take validated objects (system, solver, env settings); a
config mapping becomes those objects here, at the entry points (``gymnasium.make``,
:func:`make_env`, :func:`vector_from_config`), once.
"""

ENV_ID = "bubblerep/BubblePosition-v0"


def _parts(config):
    """The env's objects from a config mapping or the path of a config file (YAML)."""
    import os

    from ..config import read_config, validate_config

    if isinstance(config, (str, os.PathLike)):
        config = read_config(config)
    cfg = validate_config(config)
    return cfg.system, cfg.solver, cfg.env, cfg.randomization


def single_from_config(config=None):
    """:class:`~bubblerep.envs.bubble_env.BubblePositionEnv` of a config (no TimeLimit: :func:`make_env` adds it).

    Args:
        config: a config mapping, the path of a YAML config file, or None for the package defaults.

    Returns:
        the environment, built from the config's physics, ``solver``, ``env`` and ``randomization`` sections.
    """
    from .bubble_env import BubblePositionEnv

    return BubblePositionEnv(*_parts(config))


def vector_from_config(num_envs: int = 1, config=None, **kwargs):
    """:class:`~bubblerep.envs.vector_env.BubblePositionVectorEnv` of a config (``gymnasium.make_vec``'s entry).

    Args:
        num_envs: how many environments step together.
        config: a config mapping, the path of a YAML config file, or None for the package defaults.
        **kwargs: passed to the class (``max_episode_steps``, ``autoreset_mode``).

    Returns:
        the batched environment.
    """
    from .vector_env import BubblePositionVectorEnv

    system, solver, settings, randomization = _parts(config)
    return BubblePositionVectorEnv(num_envs, system, solver, settings, randomization=randomization, **kwargs)


def register_envs() -> None:
    """Register ``bubblerep/BubblePosition-v0`` (done on ``import bubblerep`` when gymnasium is present)."""
    import gymnasium

    from .settings import EnvSettings

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="bubblerep.envs:single_from_config",
            vector_entry_point="bubblerep.envs:vector_from_config",
            max_episode_steps=EnvSettings().max_episode_steps,
        )


def make_env(config=None):
    """``gymnasium.make`` of the environment with the TimeLimit of ``config["env"]["max_episode_steps"]``.

    (A plain ``gymnasium.make(ENV_ID, config=...)`` truncates at the registered default, 12,
    unless ``max_episode_steps=`` is passed as well.)

    Args:
        config: a config mapping, the path of a YAML config file, or None for the package defaults.

    Returns:
        the wrapped environment (``TimeLimit`` and Gymnasium's checkers).
    """
    import gymnasium

    register_envs()
    limit = _parts(config)[2].max_episode_steps
    return gymnasium.make(ENV_ID, config=config, max_episode_steps=limit)
