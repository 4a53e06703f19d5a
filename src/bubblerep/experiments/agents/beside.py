"""Figs. 6-7 for the agents study's pick beside the paper's agent: each policy's case-study ensemble with its
trajectories, and its first action at Fig. 7's point 1 (the case study's start, the same state for every policy)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...controllers import PolicyController
from ...envs.vector_env import BubblePositionVectorEnv
from ...io import cf_attrs
from ..evaluate.ensemble import play_ensemble
from .goals import point1_velocity


def case_studies(policies, system, solver, evaluation) -> xr.Dataset:
    """Each named policy from the case study's start to its target, as its ensemble, trajectories kept.

    Args:
        policies: name -> (loaded policy, the ``env`` section it observes), in the figure's order.
        system, solver: the physics, the integrator.
        evaluation: the ``evaluation`` section (the case study, its ensemble, its step limit).

    Returns:
        on (policy, member): ``cycles_to_target`` (-1: not reached); on (policy, member, cycle) the per-cycle mean
        positions ``x_cycles``; on (policy, step, component) member 0's actions; on (policy, component) the first
        action ``point1_action_bar`` and on (policy,) its step's velocity toward the target ``point1_velocity``.
    """
    x0, x_target = evaluation.case_x0_over_lambda, evaluation.case_x_target_over_lambda
    played = [play_ensemble(PolicyController(policy), BubblePositionVectorEnv(1, system, solver, settings), x0,
                            x_target, evaluation.case_max_steps, evaluation.case_ensemble_members,
                            evaluation.case_ensemble_spacing_over_lambda) for policy, settings in policies.values()]
    first = [point1_velocity(policy, system, solver, settings, x0, x_target) for policy, settings in policies.values()]
    env_settings = next(iter(policies.values()))[1]
    cycles = env_settings.step_cycles
    return xr.Dataset(
        {"cycles_to_target": (("policy", "member"), np.stack([p.cycles_to_target(cycles) for p in played]),
                              cf_attrs("acoustic cycles", "cycles to the target; -1: not reached")),
         "x_cycles": (("policy", "member", "cycle"), np.stack([p.x_cycles for p in played]),
                      cf_attrs("1", "each cycle's mean position x/lambda0 (NaN after the episode)")),
         "action": (("policy", "step", "component"), np.stack([p.actions[0] for p in played]),
                    cf_attrs("bar", "member 0's amplitudes per step (NaN after its end)")),
         "point1_action_bar": (("policy", "component"), np.stack([a for a, _ in first]),
                               cf_attrs("bar", "the first action, at Fig. 7's point 1")),
         "point1_velocity": ("policy", np.array([v for _, v in first]),
                             cf_attrs("lambda0 per cycle", "the first step's velocity toward the target"))},
        coords={"policy": ("policy", list(policies)), "member": np.arange(evaluation.case_ensemble_members),
                "cycle": ("cycle", np.arange(1, played[0].x_cycles.shape[1] + 1), cf_attrs("1", "acoustic cycle")),
                "step": np.arange(evaluation.case_max_steps), "component": ["pa0", "pa1"]},
        attrs={"x0": x0, "x_target": x_target, "tolerance": env_settings.success_tolerance_over_lambda,
               "step_cycles": cycles, "ensemble_spacing_over_lambda": evaluation.case_ensemble_spacing_over_lambda})
