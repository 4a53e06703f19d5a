"""Robust control (the journal version's domain randomisation): policies under the uncertainty of an experiment.

Each perturbation is swept alone over its levels, then all of them together at the robust
policy's training ranges and at the universal policy's (R0 over a wider range): the bubble's
radius (fixed per level: R0 (1 + level)), a relative amplitude error per step, Gaussian noise on
the observed positions. Every condition plays each policy deterministically from the pairs of a
grid of (x0, x_T), several noise seeds per random level (the radius levels are exact, one run
each). The ``robustness`` config section is a run set too: its runs are the robust and the
universal policy's trainings (the recipe with ``randomization`` on).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from ... import markdown
from ...agents.evaluate import evaluate_pairs, grid_pairs
from ...controllers import PolicyController
from ...envs.randomization import Randomization
from ...envs.vector_env import BubblePositionVectorEnv
from ...io import cf_attrs
from ...params import System, canonical_json
from ...progress import progress_bar
from .settings import Robustness


def observed_by(policy, env_settings):
    """The env section a policy is played in: a :class:`~bubblerep.agents.policy.Policy`'s own observation keys.

    Args:
        policy: a policy file's policy, or any callable observation -> action.
        env_settings: the ``env`` section.

    Returns:
        :meth:`Policy.observation_settings` of ``env_settings``, or ``env_settings`` for another callable.
    """
    own = getattr(policy, "observation_settings", None)
    return own(env_settings) if own is not None else env_settings


def robustness(policies: Mapping[str, Any], system: System, solver, env_settings, settings: Robustness,
               training: Mapping[str, Randomization], threads: int | None = None, progress: bool = False) -> xr.Dataset:
    """Success and mean steps of each policy under every condition of the robustness stage.

    Args:
        policies: name -> callable observation -> action (bar); a :class:`~bubblerep.agents.policy.Policy` is
            played in an env that builds the observation it was trained on (a universal policy observes R0).
        system, solver, env_settings: the physics, the integrator, the ``env`` section.
        settings: the ``robustness`` section (perturbations, levels, noise seeds, grid).
        training: combined condition -> its training ranges (:meth:`Robustness.training_ranges`).
        threads: numba threads.
        progress: draw a progress bar (one tick per policy and condition).

    Returns:
        dims (policy, condition): success rate and mean steps on the grid; per condition its
        perturbation, level, noise seed and R0 (µm).
    """
    from dataclasses import replace

    conditions = settings.conditions(training)
    x0, x_target = grid_pairs(env_settings.x_min_over_lambda, env_settings.x_max_over_lambda,
                              settings.eval_grid_points)
    if threads is not None:
        env_settings = replace(env_settings, threads=threads)
    success = np.zeros((len(policies), len(conditions)))
    steps = np.full((len(policies), len(conditions)), np.nan)
    radius0 = system.bubble.equilibrium_radius_um
    observing = [observed_by(policy, env_settings) for policy in policies.values()]
    with progress_bar(total=len(conditions) * len(policies), desc="robustness", unit="grid",
                      disable=not progress) as bar:
        for j, condition in enumerate(conditions):
            perturbed = system.with_radius(radius0 * (1.0 + condition.radius_change))
            for i, policy in enumerate(policies.values()):
                env = BubblePositionVectorEnv(1, perturbed, solver, observing[i], randomization=condition.randomization)
                res = evaluate_pairs(PolicyController(policy), env, x0, x_target, settings.eval_max_steps,
                                     seed=condition.noise_seed)
                success[i, j], steps[i, j] = res.success_rate, res.mean_steps_to_target
                bar.update()
    dims = ("policy", "condition")
    return xr.Dataset(
        {"success": (dims, success, cf_attrs("1", "share of the grid's pairs reaching the target")),
         "mean_steps": (dims, steps, cf_attrs("1", "mean steps of the pairs reaching it"))},
        coords={"policy": ("policy", list(policies)),
                "perturbation": ("condition", [c.perturbation for c in conditions]),
                "level": ("condition", [c.level for c in conditions]),
                "noise_seed": ("condition", [c.noise_seed for c in conditions]),
                "radius_um": ("condition", [radius0 * (1.0 + c.radius_change) for c in conditions],
                              cf_attrs("um", "bubble R0"))},
        attrs={"grid_points": settings.eval_grid_points, "max_steps": settings.eval_max_steps,
               "training_ranges": canonical_json({name: r.to_dict() for name, r in training.items()})},
    )


def summary_table(ds: xr.Dataset):
    """Per policy, perturbation and level: success mean, min and max over the noise seeds, mean steps.

    Args:
        ds: :func:`robustness`'s dataset.

    Returns:
        a pandas DataFrame.
    """
    import pandas as pd

    df = ds.to_dataframe().reset_index()
    grouped = df.groupby(["policy", "perturbation", "level"], sort=False)
    return pd.DataFrame({"success_mean": grouped["success"].mean(), "success_min": grouped["success"].min(),
                         "success_max": grouped["success"].max(), "mean_steps": grouped["mean_steps"].mean(),
                         "noise_seeds": grouped["success"].count()}).reset_index()


def condition_label(perturbation: str, level: float, radius0_um: float) -> str:
    """How the documentation names a condition: ``R0 -10 % (54 µm)``, ``amplitude error 5 %``, ...

    Args:
        perturbation: the condition's perturbation (``nominal``, ``radius``, ... ``combined_universal``).
        level: its level (radius: relative change of R0; amplitude error: relative; noise: λ0).
        radius0_um: the nominal R0, µm.

    Returns:
        the label.
    """
    if perturbation == "radius":
        return f"R0 {100 * level:+g} % ({radius0_um * (1 + level):.1f} µm)".replace("-", "−")
    return {"nominal": "the exact model", "amplitude_error": f"amplitude error {100 * level:g} %",
            "position_noise": f"position noise {level:g} λ0",
            "combined": "all at the robust run's ranges",
            "combined_universal": "all at the universal run's ranges"}.get(perturbation, f"{perturbation} {level:g}")


def summary_markdown(table, radius0_um: float) -> str:
    """The robustness page's table: one row per condition, one column per policy, the success in
    per cent with its range over the noise seeds where they differ.

    Args:
        table: :func:`summary_table`'s frame (or the ``summary.csv`` read back).
        radius0_um: the nominal R0, µm.

    Returns:
        the Markdown table.
    """
    policies = list(dict.fromkeys(table["policy"]))
    lines = []
    for (perturbation, level), rows in table.groupby(["perturbation", "level"], sort=False):
        cells = []
        for policy in policies:
            r = rows[rows["policy"] == policy].iloc[0]
            spread = (f" ({100 * r.success_min:.1f}–{100 * r.success_max:.1f})"
                      if r.success_max > r.success_min else "")
            cells.append(f"{100 * r.success_mean:.1f} %{spread}")
        lines.append([condition_label(perturbation, level, radius0_um), *cells])
    return markdown.table(["condition", *(f"{p} policy" for p in policies)], lines)
