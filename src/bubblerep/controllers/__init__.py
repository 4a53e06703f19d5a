"""Controllers: what chooses the amplitudes [PA0, PA1] (bar) each environment step, batched.

Every controller is called as ``controller(obs, state)`` with the batched observation
(n, 3) and the environments' simulation state (:meth:`BubblePositionVectorEnv.simulation_state`:
``y`` (n, 4), ``tau``, ``h``, ``x_target``; in an evaluation also ``rows``, the indices of
the environments asked: only the running episodes are), and returns (n, 2) amplitudes in bar.
The trained policy reads only ``obs``; the baselines read the true position and target.
"""

from .base import Controller, PolicyController, TimedController
from .constant_push import ConstantPush
from .direct_search import DirectSearch
from .linear_feedback import LinearFeedback

__all__ = ["Controller", "PolicyController", "TimedController", "ConstantPush", "LinearFeedback", "DirectSearch"]
