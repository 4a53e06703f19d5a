"""Gymnasium environments of the position-control problem (single and batched).

The environment classes take validated objects (system, solver, env settings); a
config mapping becomes those objects here, at the entry points (``gymnasium.make``,
:func:`make_env`, :func:`vector_from_config`), once.
"""

ENV_ID = "bubblerep/BubblePosition-v0"
TWO_BUBBLE_ENV_ID = "bubblerep/TwoBubblePosition-v0"


ENV_SECTIONS = ("liquid", "bubble", "drive", "model", "solver", "env", "randomization")


def config_objects(config):
    """The environment's validated objects from a config mapping or the path of a config file (YAML).

    Only the sections the environment reads are built (:data:`ENV_SECTIONS`); a pipeline config's other
    sections are the stages' (``bubblerep.config.validate_config`` checks a whole config).

    Args:
        config: a config mapping, the path of a YAML config file, or None for the package defaults.

    Returns:
        (system, solver, env settings, randomization).
    """
    import os

    from ..params import ParameterError, Solver, System, read_config
    from .randomization import Randomization
    from .settings import EnvSettings

    if isinstance(config, (str, os.PathLike)):
        config = read_config(config)
    config = dict(config or {})
    for name in ENV_SECTIONS:
        if config.get(name) is not None and not isinstance(config[name], dict):
            raise ParameterError(f"config section {name} must be a mapping of keys, got {config[name]!r}")
    return (System.from_dict(config), Solver.from_dict(config.get("solver")), EnvSettings.from_dict(config.get("env")),
            Randomization.from_dict(config.get("randomization")))


def two_bubble_config_objects(config):
    """The two-bubble environment's validated objects from a config mapping or a YAML file's path.

    Args:
        config: a config mapping, the path of a YAML config file, or None for the package defaults.

    Returns:
        (system, solver, env settings, the ``two_bubbles`` task).
    """
    import os

    from ..params import read_config
    from .two_bubble_settings import TwoBubbleTask

    if isinstance(config, (str, os.PathLike)):
        config = read_config(config)
    system, solver, settings, _ = config_objects(config)
    return system, solver, settings, TwoBubbleTask.from_dict((config or {}).get("two_bubbles"))


def _refuse_unknown(given, accepted: tuple[str, ...], also: str = "", env_id: str = ENV_ID) -> None:
    """A keyword the entry point does not take: a TypeError that names it, the nearest accepted one and all
    of them (gymnasium re-raises the creator's error; its message is what the user reads)."""
    import difflib

    unknown = sorted(set(given) - set(accepted))
    if unknown:
        near = {k: difflib.get_close_matches(k, accepted, n=1) for k in unknown}
        hints = "".join(f"; did you mean {m[0]!r} for {k!r}?" for k, m in near.items() if m)
        raise TypeError(f"{env_id} takes no keyword {', '.join(map(repr, unknown))}{hints} "
                        f"(accepted: {', '.join(accepted)}{also})")


def _build(env_id: str, config, kwargs, num_envs: int | None = None):
    """The environment of ``env_id`` from a config: the single one (``num_envs`` None) or the batched one."""
    if num_envs is None:
        _refuse_unknown(kwargs, ("config",), also=", and gymnasium.make's own, such as max_episode_steps",
                        env_id=env_id)
    else:
        _refuse_unknown(kwargs, ("config", "max_episode_steps", "autoreset_mode"), env_id=env_id)
    if env_id == TWO_BUBBLE_ENV_ID:
        from .two_bubble_env import TwoBubblePositionEnv, TwoBubblePositionVectorEnv

        objects = two_bubble_config_objects(config)
        return TwoBubblePositionEnv(*objects) if num_envs is None else TwoBubblePositionVectorEnv(
            num_envs, *objects, **kwargs)
    from .bubble_env import BubblePositionEnv
    from .vector_env import BubblePositionVectorEnv

    system, solver, settings, randomization = config_objects(config)
    if num_envs is None:
        return BubblePositionEnv(system, solver, settings, randomization)
    return BubblePositionVectorEnv(num_envs, system, solver, settings, randomization=randomization, **kwargs)


def single_from_config(config=None, **unknown):
    """:class:`~bubblerep.envs.bubble_env.BubblePositionEnv` of a config (no TimeLimit: :func:`make_env` adds it).

    Args:
        config: a config mapping, the path of a YAML config file, or None for the package defaults.

    Returns:
        the environment, built from the config's physics, ``solver``, ``env`` and ``randomization`` sections.

    Raises:
        TypeError: another keyword (a typo of ``config``).
    """
    return _build(ENV_ID, config, unknown)


def vector_from_config(num_envs: int = 1, config=None, **kwargs):
    """:class:`~bubblerep.envs.vector_env.BubblePositionVectorEnv` of a config (``gymnasium.make_vec``'s entry).

    Args:
        num_envs: how many environments step together.
        config: a config mapping, the path of a YAML config file, or None for the package defaults.
        **kwargs: passed to the class (``max_episode_steps``, ``autoreset_mode``).

    Returns:
        the batched environment.

    Raises:
        TypeError: a keyword neither this function nor the class takes.
    """
    return _build(ENV_ID, config, kwargs, num_envs)


def _two_bubble_single(config=None, **unknown):
    return _build(TWO_BUBBLE_ENV_ID, config, unknown)


def _two_bubble_vector(num_envs: int = 1, config=None, **kwargs):
    return _build(TWO_BUBBLE_ENV_ID, config, kwargs, num_envs)


def register_envs() -> None:
    """Register ``bubblerep/BubblePosition-v0`` and ``bubblerep/TwoBubblePosition-v0`` (done on
    ``import bubblerep`` when gymnasium is present)."""
    import gymnasium

    from .settings import EnvSettings

    entries = {ENV_ID: ("single_from_config", "vector_from_config"),
               TWO_BUBBLE_ENV_ID: ("_two_bubble_single", "_two_bubble_vector")}
    for env_id, (single, vector) in entries.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=f"bubblerep.envs:{single}",
                               vector_entry_point=f"bubblerep.envs:{vector}",
                               max_episode_steps=EnvSettings().max_episode_steps)


def make_env(config=None, *, two_bubbles: bool = False):
    """``gymnasium.make`` of the environment with the TimeLimit of ``config["env"]["max_episode_steps"]``.

    (A plain ``gymnasium.make(ENV_ID, config=...)`` truncates at the registered default, 12,
    unless ``max_episode_steps=`` is passed as well.)

    Args:
        config: a config mapping, the path of a YAML config file, or None for the package defaults.
        two_bubbles: the two-bubble environment (``bubblerep/TwoBubblePosition-v0``) instead of the single one.

    Returns:
        the wrapped environment (``TimeLimit`` and Gymnasium's checkers).
    """
    import gymnasium

    register_envs()
    limit = config_objects(config)[2].max_episode_steps
    return gymnasium.make(TWO_BUBBLE_ENV_ID if two_bubbles else ENV_ID, config=config, max_episode_steps=limit)
