"""bubblerep: reproduction of "Position control of an acoustic cavitation bubble by reinforcement learning"."""

__version__ = "0.1.0"

#: package folders holding numba-compiled code (and everything it calls)
_JIT_SOURCES = ("physics", "solvers", "envs")


def _configure_numba_cache() -> None:
    """Key numba's on-disk cache on the source of all compiled code.

    numba's ``cache=True`` invalidates a function when its own file changes, not when
    a function it calls from another file does (the RKCK core inlines the model's
    right-hand side): an edit of ``physics/model.py`` would otherwise leave the solver
    running the old equations. A folder per source hash makes any edit recompile.
    ``NUMBA_CACHE_DIR``, if set, is respected.
    """
    import hashlib
    import os
    from pathlib import Path

    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    import numba

    root = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for folder in _JIT_SOURCES:
        for file in sorted((root / folder).rglob("*.py")):
            digest.update(file.relative_to(root).as_posix().encode() + file.read_bytes())
    cache_home = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    numba.config.CACHE_DIR = str(cache_home / "bubblerep" / f"numba-{digest.hexdigest()[:16]}")


_configure_numba_cache()


def _register_envs() -> None:
    """Make ``gymnasium.make("bubblerep/BubblePosition-v0")`` work after ``import bubblerep``."""
    try:
        import gymnasium  # noqa: F401
    except ImportError:  # the physics and the pipeline do not need it
        return
    from .envs import register_envs

    register_envs()


_register_envs()
