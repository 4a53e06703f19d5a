"""Per-trajectory outcome of an integration: a status code, never an exception from a batch."""

from __future__ import annotations

import enum


class Status(enum.IntEnum):
    OK = 0
    #: the initial state (or coefficients) is not finite, or R <= 0
    NONFINITE = 1
    #: a rejected step shrank below ``solver.h_min_cycles`` (e.g. a violent collapse)
    STEP_UNDERFLOW = 2
    #: the trajectory used ``solver.max_steps`` steps (accepted + rejected)
    MAX_STEPS = 3
    #: the SciPy reference integrator reported failure
    SCIPY_FAILED = 4
    #: two bubbles touched (their centres at most the sum of their radii apart): the pair's integration stops
    TOUCHING = 5


STATUS_FLAG_ATTRS = {
    "flag_values": [int(s) for s in Status],
    "flag_meanings": " ".join(s.name.lower() for s in Status),
}
