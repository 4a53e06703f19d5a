"""The universal study's screening (docs "Universal control", The study): each run scored by its own training
evaluations, by the rule the plan fixed before the runs.

A seed's screening score is the mean of its success over the three sizes' 7 x 7 grids together at its last
four evaluations up to the screening budget (52 500 to 60 000 steps); per R0 the same mean of that size's
grid. A variant's score is its seeds' mean, with a bootstrap interval; beside it P(variant > recipe), the
chance that a random seed of the variant scores above a random seed of the recipe. The recipe's seeds
are its shipped 120 000-step logs cut at the screening budget (constant exploration noise: their first
60 000 steps are the 60 000-step run).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from ... import markdown
from ..sweep_statistics.bootstrap import generator, improvement_interval, mean_interval

SCREEN_STEPS = (52_500, 55_000, 57_500, 60_000)
FULL_STEPS = (112_500, 115_000, 117_500, 120_000)  # the same window at the full budget
RECIPE = "universal"
MARGIN = 0.02  # a variant must beat the recipe's score by more than this to be chosen


def seed_scores(log: xr.Dataset, steps=SCREEN_STEPS) -> dict[str, float]:
    """One seed's screening scores.

    Args:
        log: a training log with evaluations at several radii (``eval_success``, ``eval_success_by_radius``).
        steps: the evaluations' steps whose mean is the score.

    Returns:
        ``{"all": ..., "54": ..., "60": ..., "66": ...}``: the mean success over ``steps``, the three sizes' pairs
        together and each size alone.

    Raises:
        ValueError: the log has no evaluation at one of ``steps`` (a run not yet that far).
    """
    at = np.isin(log.eval_step.values, steps)
    if at.sum() != len(steps):
        raise ValueError(f"the log has evaluations at {sorted(set(log.eval_step.values) & set(steps))}, not at "
                         f"every one of {list(steps)}")
    scores = {"all": float(log.eval_success.values[at].mean())}
    for k, radius in enumerate(log.eval_radius_um.values):
        scores[f"{radius:g}"] = float(log.eval_success_by_radius.values[at, k].mean())
    return scores


def screening_table(logs: Mapping[str, Mapping[int, xr.Dataset]], confidence: float = 0.95,
                    resamples: int = 10_000, seed: int = 0, steps=SCREEN_STEPS):
    """Per variant and size: the mean over seeds with its interval, and P(variant > recipe).

    Args:
        logs: variant -> seed -> its training log (the recipe among them as :data:`RECIPE`).
        confidence, resamples, seed: the bootstrap's level, resamples and seed.
        steps: the evaluations scored (:func:`seed_scores`; :data:`FULL_STEPS` at the full budget).

    Returns:
        a pandas DataFrame: variant, size, seeds, per-seed scores, mean, low, high, P(> recipe) with its interval.
    """
    import pandas as pd

    scores = {variant: {s: seed_scores(log, steps) for s, log in seeds.items()} for variant, seeds in logs.items()}
    rows = []
    for variant, per_seed in scores.items():
        for size in next(iter(per_seed.values())):
            values = [per_seed[s][size] for s in sorted(per_seed)]
            mean, low, high = mean_interval(values, confidence, resamples, generator(seed, f"{variant}/{size}"))
            row = {"variant": variant, "size": size, "seeds": len(values),
                   "per_seed": " ".join(f"{s}:{per_seed[s][size]:.3f}" for s in sorted(per_seed)),
                   "mean": mean, "low": low, "high": high}
            if variant != RECIPE and RECIPE in scores:
                recipe = [scores[RECIPE][s][size] for s in sorted(scores[RECIPE])]
                p, p_low, p_high = improvement_interval(values, recipe, confidence, resamples,
                                                        generator(seed, f"{variant}>{RECIPE}/{size}"))
                row.update({"p_above_recipe": p, "p_low": p_low, "p_high": p_high})
            rows.append(row)
    return pd.DataFrame(rows)


def pick_variant(table) -> str:
    """The plan's rule: the variant with the highest score over the three sizes together, if it beats the recipe's by
    more than :data:`MARGIN`; else the recipe.

    Args:
        table: :func:`screening_table`'s frame.

    Returns:
        the chosen variant's name.
    """
    overall = table[table["size"] == "all"].set_index("variant")["mean"]
    best = overall.idxmax()
    if RECIPE in overall.index and overall[best] <= overall[RECIPE] + MARGIN:
        return RECIPE
    return str(best)


def table_markdown(table, picked: str | None = None) -> str:
    """The universal page's table of a window: per variant its mean over seeds [interval] over the three sizes
    together, P(variant > recipe) [interval], then each size's.

    Args:
        table: :func:`screening_table`'s frame.
        picked: the variant to set in bold (the plan's pick), or None.

    Returns:
        the Markdown table.
    """
    def cell(row, bold=False):
        mean = f"{100 * row['mean']:.1f} %"
        return f"{'**' + mean + '**' if bold else mean} [{100 * row['low']:.1f}, {100 * row['high']:.1f}]"

    sizes = [s for s in dict.fromkeys(table["size"]) if s != "all"]
    lines = []
    for variant, rows in table.groupby("variant", sort=False):
        by = rows.set_index("size")
        overall = by.loc["all"]
        p = (f"{overall['p_above_recipe']:.2f} [{overall['p_low']:.2f}, {overall['p_high']:.2f}]"
             if variant != RECIPE and "p_above_recipe" in by and overall["p_above_recipe"] == overall["p_above_recipe"]
             else "–")
        name = f"`{variant}`" + (" (the recipe)" if variant == RECIPE else "")
        lines.append([name, int(overall["seeds"]), cell(overall, variant == picked), p,
                      *(cell(by.loc[s]) for s in sizes)])
    return markdown.table(["variant", "seeds", "all three sizes", "P(> recipe)", *(f"{s} µm" for s in sizes)], lines)


def _pct(value: float) -> str:
    return f"{100 * value:.1f} %"


def seeds_markdown(logs: Mapping[str, Mapping[int, xr.Dataset]], steps=SCREEN_STEPS) -> str:
    """The universal page's table of each screened run and seed: its own clock, then its scores over the three
    sizes and at each (:func:`seed_scores`).

    Args:
        logs: variant -> seed -> its training log (the recipe, :data:`RECIPE`, cut at the window: no clock).
        steps: the evaluations scored.

    Returns:
        the Markdown table.
    """
    from ..training.jobs import run_minutes

    lines = []
    for variant, seeds in logs.items():
        for seed, log in seeds.items():
            scores = seed_scores(log, steps)
            name = f"`{variant}`" + (" (the recipe, cut at the window)" if variant == RECIPE and seed == min(seeds)
                                     else "")
            clock = "–" if variant == RECIPE else f"{run_minutes(log):.1f} min"
            lines.append([name, seed, clock, *(_pct(v) for v in scores.values())])
    sizes = [k for k in seed_scores(next(iter(next(iter(logs.values())).values())), steps) if k != "all"]
    return markdown.table(["run", "seed", "its own clock", "all three sizes", *(f"{s} µm" for s in sizes)], lines)


def full_budget_markdown(seeds: Mapping[int, xr.Dataset]) -> str:
    """The universal page's table of the pick's full-budget seeds: the clock, the best evaluation over the three
    sizes, its step, each size's success there, and the score of the last four evaluations (:data:`FULL_STEPS`).

    Args:
        seeds: seed -> its training log.

    Returns:
        the Markdown table.
    """
    from ..training.jobs import run_minutes

    lines = []
    for seed, log in seeds.items():
        at = list(log.eval_step.values).index(int(log.attrs["best_step"]))
        lines.append([seed, f"{run_minutes(log):.1f} min", _pct(float(log.attrs["best_success"])),
                      f"{int(log.attrs['best_step']):,} steps".replace(",", " "),
                      *(_pct(float(v)) for v in log.eval_success_by_radius.values[at]),
                      _pct(seed_scores(log, FULL_STEPS)["all"])])
    radii = next(iter(seeds.values())).eval_radius_um.values
    return markdown.table(["seed", "its own clock", "best evaluation (three sizes)", "at",
                           *(f"{r:g} µm" for r in radii), "its last four (112 500–120 000)"], lines)

