"""bubblerep: reproduction of "Position control of an acoustic cavitation bubble by reinforcement learning"."""

__version__ = "0.1.0"


def _register_envs() -> None:
    """Make ``gymnasium.make("bubblerep/BubblePosition-v0")`` work after ``import bubblerep``."""
    try:
        import gymnasium  # noqa: F401
    except ImportError:  # the physics and the pipeline do not need it
        return
    from .envs import register_envs

    register_envs()


_register_envs()
