"""The agents study's screening (docs/results/agents.md): each run scored by its own training evaluations, by the
rule the plan fixed before the runs.

A seed's measure M is the expected number of actions to the target on the 7 x 7 evaluation grid at the
evaluation that exported its policy (its best), an unreached pair counted as one action more than the
evaluation allows: M = s * (mean actions over the reached pairs) + (1 - s) * (eval_max_steps + 1), s the
success. Lower is better. P(variant > recipe) is P(M_variant < M_recipe), the chance that a random seed of
the variant needs fewer actions than a random seed of the recipe, with a stratified bootstrap interval.
"""

from __future__ import annotations

import json
from collections.abc import Mapping

import numpy as np
import xarray as xr

from ... import markdown
from ..sweep_statistics.bootstrap import generator, improvement_interval, mean_interval
from ..training.jobs import run_minutes

RECIPE = "recipe"  # the baseline's name: the five-seed study's tanh_256_256 runs (docs/sweep/seeds)


def seed_measure(log: xr.Dataset) -> float:
    """One seed's M from its training log's best evaluation.

    Args:
        log: a training log (or its shipped per-episode part) with ``best_success``, ``best_mean_steps`` and
            its ``config``.

    Returns:
        M, in actions.

    Raises:
        ValueError: the log has no best evaluation (a run that never evaluated).
    """
    if "best_success" not in log.attrs:
        raise ValueError("the log has no best evaluation (best_success): the run never evaluated its policy")
    unreached = json.loads(log.attrs["config"])["training"]["eval_max_steps"] + 1
    success = float(log.attrs["best_success"])
    mean_steps = float(log.attrs["best_mean_steps"]) if success > 0 else 0.0
    return success * mean_steps + (1 - success) * unreached


def screening_table(logs: Mapping[str, Mapping[int, xr.Dataset]], confidence: float = 0.95,
                    resamples: int = 10_000, seed: int = 0):
    """Per variant: its seeds' M, their mean with its interval, the worst seed, P(variant > recipe), the minutes.

    Args:
        logs: variant -> seed -> its training log, the recipe among them as :data:`RECIPE`.
        confidence, resamples, seed: the bootstrap's level, resamples and seed.

    Returns:
        a pandas DataFrame, one row per variant in the order given.

    Raises:
        ValueError: no recipe among ``logs``, or a variant without a seed.
    """
    import pandas as pd

    if RECIPE not in logs:
        raise ValueError(f"no {RECIPE!r} among the variants {', '.join(logs)}: P(variant > recipe) needs it")
    measures = {}
    for variant, seeds in logs.items():
        if not seeds:
            raise ValueError(f"variant {variant!r} has no finished seed")
        measures[variant] = {s: seed_measure(seeds[s]) for s in sorted(seeds)}
    recipe = list(measures[RECIPE].values())
    rows = []
    for variant, per_seed in measures.items():
        values = list(per_seed.values())
        mean, low, high = mean_interval(values, confidence, resamples, generator(seed, f"agents/{variant}/M"))
        row = {"variant": variant, "seeds": len(values),
               "per_seed": " ".join(f"{s}:{m:.2f}" for s, m in per_seed.items()),
               "mean": mean, "low": low, "high": high, "worst": max(values),
               "minutes": float(np.mean([run_minutes(log) for log in logs[variant].values()]))}
        if variant != RECIPE:  # fewer actions is better: P(M_variant < M_recipe) = P(-M_variant > -M_recipe)
            p, p_low, p_high = improvement_interval([-v for v in values], [-v for v in recipe], confidence,
                                                    resamples, generator(seed, f"agents/{variant}>{RECIPE}/M"))
            row.update({"p_above_recipe": p, "p_low": p_low, "p_high": p_high})
        rows.append(row)
    return pd.DataFrame(rows)


def pick_variant(table, exclude=()) -> str | None:
    """The plan's rule: the variant with the highest P(variant > recipe), a tie to the one with fewer minutes.

    Args:
        table: :func:`screening_table`'s frame.
        exclude: runs that are not candidates (the cross-check).

    Returns:
        the chosen variant, or None when no variant's P is above 0.5 (the plan then trains the recipe at the
        longer budget).
    """
    variants = table[(table["variant"] != RECIPE) & ~table["variant"].isin(list(exclude))]
    if variants.empty or not (variants["p_above_recipe"] > 0.5).any():
        return None
    best = variants.sort_values(["p_above_recipe", "minutes"], ascending=[False, True], kind="stable")
    return str(best.iloc[0]["variant"])


def table_markdown(table, picked: str | None = None) -> str:
    """The agents page's screening table: per variant the seeds' M, the mean [interval], the worst seed,
    P(variant > recipe) [interval] and the minutes a run took.

    Args:
        table: :func:`screening_table`'s frame.
        picked: the variant to set in bold (the plan's pick), or None.

    Returns:
        the Markdown table.
    """
    lines = []
    for _, row in table.iterrows():
        mean = f"{row['mean']:.2f}"
        p = (f"{row['p_above_recipe']:.2f} [{row['p_low']:.2f}, {row['p_high']:.2f}]"
             if row["variant"] != RECIPE else "–")
        name = f"`{row['variant']}`" + (" (the paper's recipe)" if row["variant"] == RECIPE else "")
        lines.append([name, int(row["seeds"]), row["per_seed"],
                      f"{'**' + mean + '**' if row['variant'] == picked else mean} "
                      f"[{row['low']:.2f}, {row['high']:.2f}]", f"{row['worst']:.2f}", p, f"{row['minutes']:.1f}"])
    return markdown.table(["variant", "seeds", "M per seed (seed:M)", "mean M [95 %]", "worst seed", "P(> recipe)",
                           "minutes a run"], lines)


def runs_markdown(logs: Mapping[str, Mapping[int, xr.Dataset]]) -> str:
    """The agents page's table of every run: its best evaluation during training (step, success, mean actions over
    the reached pairs), M, its own clock, the machine and the commit it trained on.

    Args:
        logs: variant -> seed -> its training log.

    Returns:
        the Markdown table.
    """
    lines = []
    for variant, seeds in logs.items():
        for seed, log in seeds.items():
            attrs = log.attrs
            lines.append([f"`{variant}`", seed, f"{int(attrs['best_step']):,}".replace(",", " "),
                          f"{100 * float(attrs['best_success']):.1f} %", f"{float(attrs['best_mean_steps']):.2f}",
                          f"{seed_measure(log):.2f}", f"{run_minutes(log):.1f} min", attrs.get("trained_on", "–"),
                          f"`{str(attrs.get('git_commit', ''))[:7]}`"])
    return markdown.table(["variant", "seed", "best evaluation at", "success", "mean actions", "M", "its own clock",
                           "trained on", "commit"], lines)

