"""Gymnasium environments of the position-control problem (single and batched)."""

ENV_ID = "bubblerep/BubblePosition-v0"


def register_envs() -> None:
    """Register ``bubblerep/BubblePosition-v0`` (done on ``import bubblerep`` when gymnasium is present)."""
    import gymnasium

    from .settings import EnvSettings

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="bubblerep.envs.bubble_env:BubblePositionEnv",
            vector_entry_point="bubblerep.envs.vector_env:BubblePositionVectorEnv",
            max_episode_steps=EnvSettings().max_episode_steps,
        )


def make_env(config=None):
    """``gymnasium.make`` of the environment with the TimeLimit of ``config["env"]["max_episode_steps"]``.

    (A plain ``gymnasium.make(ENV_ID, config=...)`` truncates at the registered default, 12,
    unless ``max_episode_steps=`` is passed as well.)
    """
    import gymnasium

    from ..config import validate_config

    register_envs()
    limit = validate_config(config).env.max_episode_steps
    return gymnasium.make(ENV_ID, config=config, max_episode_steps=limit)
