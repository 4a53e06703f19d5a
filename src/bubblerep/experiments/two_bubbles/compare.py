"""The learned policy against the direct search on the same configurations: the goals' measures, and the case
study's configuration."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ... import markdown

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


def check_same_plays(search: xr.Dataset, policy: xr.Dataset) -> None:
    """Refuse two plays of different configurations or tasks (:func:`check_same_task`).

    Args:
        search, policy: the two plays.

    Raises:
        ValueError: their starts or targets differ, or their tasks.
    """
    check_same_task(search, policy)
    if not (np.array_equal(search.x0.values, policy.x0.values)
            and np.array_equal(search.x_target.values, policy.x_target.values)):
        raise ValueError("the search and the policy played different configurations")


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
    check_same_plays(search, policy)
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


def search_name(played: xr.Dataset) -> str:
    """A search's grid as its name, ``CxCxP`` (candidates per amplitude, phases tried): from its play's
    attributes, or for a play that predates them, from the ``two_bubbles_study`` section of the config it
    records."""
    if "search_candidates" in played.attrs:
        candidates, phases = played.attrs["search_candidates"], played.attrs["search_phases"]
    else:
        config = json.loads(played.attrs["config"])
        study = config["two_bubbles_study"]
        candidates = study["search_candidates"]
        phases = study["search_phases"] if config["two_bubbles"]["phase_control"] else 1
    return f"{candidates}x{candidates}x{phases}"


def cheapest_matching(searches: list[xr.Dataset], policy: xr.Dataset) -> xr.Dataset | None:
    """Of the searches played on the policy's configurations, the cheapest (fewest simulations a decision) that
    reaches as many of them as the policy does.

    Args:
        searches: plays of the direct search at different grids (their ``simulations_per_decision``).
        policy: the policy's play of the same configurations.

    Returns:
        that search's play, or None where none matches the policy.
    """
    reached = int(policy.success.sum())
    matching = [s for s in searches if int(s.success.sum()) >= reached]
    return min(matching, key=lambda s: s.attrs["simulations_per_decision"]) if matching else None


def decision_costs(benchmark: dict, simulations_per_decision: float) -> dict[str, float]:
    """A search's and the policy's decision cost from the two-bubble benchmark's side-by-side run
    (``benchmarks/results/two_bubbles.json``): the search's milliseconds as its simulations times the
    benchmark's milliseconds per simulated step of the pair with the phase, and one bubble's search over policy.

    Args:
        benchmark: the benchmark's record.
        simulations_per_decision: the search's simulated steps of the pair per decision.

    Returns:
        ``search_ms_per_decision``, ``policy_ms_per_decision``, ``search_over_policy_cost`` for the pair and
        ``one_bubble_search_over_policy_cost`` (the 11 x 11 search on one bubble against its policy).
    """
    phased = benchmark["decision"]["two_bubbles_with_phase"]
    search_ms = simulations_per_decision * phased["ms"] / phased["simulations_per_decision"]
    policy_ms = benchmark["policy_forward"]["two_bubbles_ms"]
    return {"search_ms_per_decision": search_ms, "policy_ms_per_decision": policy_ms,
            "search_over_policy_cost": search_ms / policy_ms,
            "one_bubble_search_over_policy_cost": benchmark["search_over_policy"]["one_bubble"]}


def matching_search_row(searches: list[xr.Dataset], policy: xr.Dataset, benchmark: dict) -> dict[str, object]:
    """The claims row's measures: the cheapest search that matches the policy (:func:`cheapest_matching`) and
    its decision cost against the policy's (:func:`decision_costs`); where none matches, the costliest played.

    Args:
        searches: the reference search and the coarser ones, played on the sample.
        policy: the policy's play of the sample.
        benchmark: the two-bubble benchmark's record.

    Returns:
        ``matching_search`` (its grid, or ``none``), the grid costed (``costed_search``), its reached count and
        simulations a decision, and :func:`decision_costs` measures for it (prefixed ``benchmark_``).
    """
    chosen = cheapest_matching(searches, policy)
    costed = chosen if chosen is not None else max(searches, key=lambda s: s.attrs["simulations_per_decision"])
    costs = decision_costs(benchmark, costed.attrs["simulations_per_decision"])
    return {"matching_search": search_name(chosen) if chosen is not None else "none",
            "costed_search": search_name(costed), "costed_search_reached": int(costed.success.sum()),
            "costed_simulations_per_decision": float(costed.attrs["simulations_per_decision"]),
            **{f"benchmark_{k}": v for k, v in costs.items()}}


def cost_and_success(searches: list[xr.Dataset], policy: xr.Dataset, benchmark: dict) -> list[tuple[str, float, int]]:
    """Each controller's decision cost against its success on the sample: the control figure's cost panel.

    Args:
        searches: the reference search and the coarser ones, played on the sample.
        policy: the policy's play of the sample.
        benchmark: the two-bubble benchmark's record (each cost from its side-by-side run, :func:`decision_costs`).

    Returns:
        (name, ms a decision, configurations reached): the searches by their grid (cheapest first), then
        ``policy``.
    """
    points = [(search_name(s), decision_costs(benchmark, s.attrs["simulations_per_decision"])["search_ms_per_decision"],
               int(s.success.sum())) for s in sorted(searches, key=lambda s: s.attrs["simulations_per_decision"])]
    return [*points, ("policy", benchmark["policy_forward"]["two_bubbles_ms"], int(policy.success.sum()))]


def plays_markdown(plays: dict[str, xr.Dataset]) -> str:
    """The plays of one set of configurations side by side, one row a controller (the results page's block).

    Args:
        plays: name -> a :func:`~bubblerep.experiments.two_bubbles.sample.play` result (the reference search,
            the coarser ones, the policy), all of the same configurations.

    Returns:
        a markdown table: configurations reached (share), touching, mean steps over those reached, decisions,
        simulations and milliseconds a decision (as played, beside other jobs), the coupling's share of the steps.
    """
    rows = []
    for name, played in plays.items():
        reached = played.success.values
        steps = played.steps_to_target.values[reached]
        sims = played.attrs.get("simulations_per_decision")
        rows.append([name, f"{int(reached.sum())} of {reached.size} ({reached.mean():.1%})",
                     int(played.touching.sum()), f"{steps.mean():.2f}" if steps.size else "-",
                     int(played.attrs["decisions"]), f"{sims:.0f}" if sims is not None else "-",
                     _milliseconds(1e3 * played.attrs["decision_seconds"]),
                     f"{played.attrs['coupling_matters_share']:.0%}"])
    return markdown.table(["controller", "reached", "touching", "mean steps (reached)", "decisions",
                           "simulations a decision", "ms a decision (as played)", "steps the coupling matters in"],
                          rows)


# the configurations by where the targets lie from the starts (x/lambda0 grows to the window's right end)
DIRECTIONS = (("both to the left", lambda shift: shift.max(axis=1) < 0),
              ("both to the right", lambda shift: shift.min(axis=1) > 0),
              ("one each way", lambda shift: (shift.max(axis=1) >= 0) & (shift.min(axis=1) <= 0)))


def directions_markdown(plays: dict[str, xr.Dataset]) -> str:
    """The configurations each controller reaches, by the way the targets lie from the starts, with how hard it
    drives and how far it moves the pair on its first step there: where a controller falls short (the results
    page's block).

    Args:
        plays: name -> a play of the same configurations.

    Returns:
        a markdown table, one row a direction (its count of configurations); per controller the configurations
        reached, the mean first PA0 and PA1 (bar) and the pair's mean first-step shift (lambda0, both bubbles).
    """
    first = next(iter(plays.values()))
    shift = first.x_target.values - first.x0.values
    rows = []
    for label, selects in DIRECTIONS:
        chosen = selects(shift)
        row = [label, int(chosen.sum())]
        for played in plays.values():
            action = played.action.values[chosen, 0, :2].mean(axis=0)
            moved = (played.x.values[chosen, 1, :] - played.x.values[chosen, 0, :]).mean()
            row += [int(played.success.values[chosen].sum()), f"{action[0]:.2f}, {action[1]:.2f}", f"{moved:+.4f}"]
        rows.append(row)
    columns = [f"{name}: {what}" for name in plays for what in ("reached", "first PA0, PA1 (bar)",
                                                                "first step's shift (λ0)")]
    return markdown.table(["targets from the starts", "configurations", *columns], rows)


def _milliseconds(ms: float) -> str:
    """A decision's cost as the table shows it: whole milliseconds for a search, three decimals for a policy."""
    return f"{ms:.0f}" if ms >= 1 else f"{ms:.3f}"

