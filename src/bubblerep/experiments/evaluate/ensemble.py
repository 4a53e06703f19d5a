"""One trajectory as an ensemble: the same episode from starts k * spacing apart (k = 0, ..., members - 1).

The strongly driven bubble is chaotic: two starts 1e-9 λ0 apart (the solver's tolerance) can end one
50-cycle step 0.01 λ0 apart, so a single trajectory's time to the target is one draw of a
distribution. Member 0 is the unperturbed start; the others are perturbed below anything a
measurement or the integrator resolves. What a single-trajectory result reports is the ensemble's
median, its quartiles, the share of members that reach the target, and the unperturbed member.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from ...agents.evaluate import PairEvaluation, evaluate_pairs


def ensemble_starts(x0: float, members: int, spacing: float) -> np.ndarray:
    """The members' starts.

    Args:
        x0: the unperturbed start, λ0.
        members: the ensemble's size.
        spacing: the starts' spacing, λ0.

    Returns:
        (members,) x0 + k spacing for k = 0, ..., members - 1 (member 0 unperturbed), λ0.
    """
    return x0 + spacing * np.arange(members)


def play_ensemble(controller, env_like, x0: float, x_target: float, max_steps: int, members: int,
                  spacing: float) -> PairEvaluation:
    """Every member of the ensemble from ``x0`` to ``x_target``, in one batched env, trajectories recorded.

    Args:
        controller: (batched observations, simulation state) -> actions in bar.
        env_like: the batched env whose physics, solver and env settings are used.
        x0, x_target: the unperturbed start and the target, λ0.
        max_steps: the step limit.
        members: the ensemble's size.
        spacing: the starts' spacing, λ0.

    Returns:
        the per-member outcome, with each step's start state and the per-cycle positions.
    """
    starts = ensemble_starts(x0, members, spacing)
    return evaluate_pairs(controller, env_like, starts, np.full(members, x_target), max_steps,
                          record_trajectories=True)


@dataclass(frozen=True)
class EnsembleSummary:
    """An ensemble's times to the target: quantiles over every member, a member not reaching counted as infinite."""

    members: int
    reached: float        # share of members that reach the target
    median: float         # cycles (inf: fewer than half reach)
    q1: float             # lower quartile, cycles
    q3: float             # upper quartile, cycles (inf: fewer than three quarters reach)
    unperturbed: float    # member 0's cycles (inf: not reached)

    def text(self, unit: str = "cycles") -> str:
        """The summary in words.

        Args:
            unit: the times' unit.

        Returns:
            ``median 350 cycles (quartiles 300-400), 36 of 40 reached; unperturbed 300``.
        """
        def show(value):
            return f"{value:.0f}" if np.isfinite(value) else "not reached"

        if self.reached == 0:
            return f"none of {self.members} members reached"
        return (f"median {show(self.median)}{f' {unit}' if np.isfinite(self.median) else ''} (quartiles "
                f"{show(self.q1)}-{show(self.q3)}), {round(self.reached * self.members)} of {self.members} reached; "
                f"unperturbed {show(self.unperturbed)}")


def summarise(cycles) -> EnsembleSummary:
    """The summary of an ensemble's cycles to the target.

    Quantiles are members' own values (``inverted_cdf``: the smallest value at or below which the share lies),
    so a median is a time some member took, never a mean of two.

    Args:
        cycles: (members,) cycles to the target; negative: not reached.

    Returns:
        the summary.
    """
    cycles = np.asarray(cycles, float)
    if cycles.size == 0:
        raise ValueError("an ensemble needs at least one member")
    times = np.where(cycles >= 0, cycles, np.inf)
    q1, median, q3 = np.quantile(times, [0.25, 0.5, 0.75], method="inverted_cdf")
    return EnsembleSummary(members=cycles.size, reached=float(np.mean(cycles >= 0)), median=float(median),
                           q1=float(q1), q3=float(q3), unperturbed=float(times[0]))


def seed_ensembles(policies, system, solver, env_settings, evaluation) -> xr.Dataset:
    """Each seed's policy of the case-study network as an ensemble: on the selection episode and on the case study.

    The selection episode (``evaluation.selection_*``, within ``evaluation.max_steps``) is where the case-study
    policy is chosen among the seeds
    (:func:`~bubblerep.experiments.training.selection.pick_best_evaluated_seed`); the case study
    itself is where every seed is judged (the claims), so the choice never sees what it is judged by.

    Args:
        policies: seed -> its loaded policy.
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        evaluation: the ``evaluation`` section.

    Returns:
        dims (seed, member): ``selection_cycles`` and ``ensemble_cycles`` (-1: not reached).
    """
    from ...controllers import PolicyController
    from ...envs.vector_env import BubblePositionVectorEnv
    from ...io import cf_attrs

    env = BubblePositionVectorEnv(1, system, solver, env_settings)
    members, spacing = evaluation.case_ensemble_members, evaluation.case_ensemble_spacing_over_lambda
    episodes = {"selection": (evaluation.selection_x0_over_lambda, evaluation.selection_x_target_over_lambda,
                              evaluation.max_steps),
                "ensemble": (evaluation.case_x0_over_lambda, evaluation.case_x_target_over_lambda,
                             evaluation.case_max_steps)}
    cycles = {name: np.full((len(policies), members), -1) for name in episodes}
    for i, policy in enumerate(policies.values()):
        for name, (x0, x_target, max_steps) in episodes.items():
            e = play_ensemble(PolicyController(policy), env, x0, x_target, max_steps, members, spacing)
            cycles[name][i] = e.cycles_to_target(env_settings.step_cycles)
    dims = ("seed", "member")
    return xr.Dataset(
        {"selection_cycles": (dims, cycles["selection"],
                              cf_attrs("acoustic cycles", "the selection episode's cycles to "
                                                                               "the target; -1: not reached")),
         "ensemble_cycles": (dims, cycles["ensemble"], cf_attrs("acoustic cycles", "the case study's cycles to the "
                                                                             "target; -1: not reached"))},
        coords={"seed": ("seed", np.array(list(policies), np.int64)), "member": ("member", np.arange(members))},
        attrs={"selection_x0": evaluation.selection_x0_over_lambda,
               "selection_x_target": evaluation.selection_x_target_over_lambda,
               "selection_max_steps": evaluation.max_steps, "x0": evaluation.case_x0_over_lambda,
               "x_target": evaluation.case_x_target_over_lambda, "max_steps": evaluation.case_max_steps,
               "ensemble_spacing_over_lambda": spacing},
    )
