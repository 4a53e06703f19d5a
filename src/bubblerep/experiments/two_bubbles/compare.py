"""The learned policy against the direct search on the same configurations: the goals' measures, and the case
study's configuration."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

COUPLING_SHARE_GOAL = 0.25  # the coupling must matter on at least this share of the search's steps
# the sections that make the task: a search played (or committed) on other physics or another task is no reference
TASK_SECTIONS = ("liquid", "bubble", "drive", "model", "solver", "env", "two_bubbles")


def check_same_task(search: xr.Dataset, policy: xr.Dataset) -> None:
    """Refuse two plays of different tasks, by the configs they record (``config`` attribute; a play without
    one, made outside the pipeline, is not checked).

    Args:
        search, policy: the two plays.

    Raises:
        ValueError: a task section differs, named with both values.
    """
    if "config" not in search.attrs or "config" not in policy.attrs:
        return
    a, b = json.loads(search.attrs["config"]), json.loads(policy.attrs["config"])
    differ = [name for name in TASK_SECTIONS if a.get(name) != b.get(name)]
    if differ:
        detail = "; ".join(f"{name}: search {a.get(name)} vs policy {b.get(name)}" for name in differ)
        raise ValueError(f"the search and the policy played different tasks ({detail}): replay the search "
                         f"(two_bubbles_study.search: played) or commit one of this task")


def comparison(search: xr.Dataset, policy: xr.Dataset) -> dict[str, float]:
    """The policy's play of a set of configurations against the search's play of the same set.

    Args:
        search, policy: :func:`~bubblerep.experiments.two_bubbles.sample.play`'s results on one set.

    Returns:
        ``configurations``; ``search_reached`` and ``policy_reached`` (counts); ``policy_share_of_search``: of the
        configurations the search reaches, the share the policy reaches; ``steps_ratio``: the mean over the
        configurations both reach of the policy's steps over the search's (NaN where none); each controller's
        touching count and milliseconds a decision, their ratio; the coupling's share of the search's steps.

    Raises:
        ValueError: the two plays are of different configurations or tasks (:func:`check_same_task`).
    """
    check_same_task(search, policy)
    if not (np.array_equal(search.x0.values, policy.x0.values)
            and np.array_equal(search.x_target.values, policy.x_target.values)):
        raise ValueError("the search and the policy played different configurations")
    by_search, by_policy = search.success.values, policy.success.values
    both = by_search & by_policy
    ratio = policy.steps.values[both] / search.steps.values[both]
    search_ms, policy_ms = 1e3 * search.attrs["decision_seconds"], 1e3 * policy.attrs["decision_seconds"]
    return {"configurations": int(by_search.size), "search_reached": int(by_search.sum()),
            "policy_reached": int(by_policy.sum()),
            "policy_share_of_search": float(both.sum() / by_search.sum()) if by_search.any() else float("nan"),
            "steps_ratio": float(ratio.mean()) if ratio.size else float("nan"),
            "search_touching": int(search.touching.sum()), "policy_touching": int(policy.touching.sum()),
            "search_ms_per_decision": search_ms, "policy_ms_per_decision": policy_ms,
            "search_over_policy_cost": search_ms / policy_ms if policy_ms > 0 else float("nan"),
            "coupling_matters_share": float(search.attrs["coupling_matters_share"])}


def case_configuration(search: xr.Dataset, policy: xr.Dataset) -> int:
    """The case study's configuration: of those both reach, the one the search needs most steps for (then the
    longest way for the two bubbles together); where they share none, the search's longest reached one, then 0.

    Args:
        search, policy: the two plays of one set.

    Returns:
        the configuration's index.
    """
    travel = np.abs(search.x_target.values - search.x0.values).sum(axis=1)
    for chosen in (search.success.values & policy.success.values, search.success.values):
        if chosen.any():
            key = np.where(chosen, search.steps.values + travel, -np.inf)
            return int(np.argmax(key))
    return 0
