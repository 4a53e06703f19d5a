"""bubblerep: reproduction of "Position control of an acoustic cavitation bubble by reinforcement learning"."""

__version__ = "0.1.0"
