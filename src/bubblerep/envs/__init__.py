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
