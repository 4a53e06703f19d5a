"""The case-study policy: the seed of the case-study network whose selection ensemble reaches most often, and the
record of that choice."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..evaluate.ensemble import summarise
from ..training.selection import best_evaluated
from .summary import pick_by_ensemble


def ensemble_chosen(logs: dict[int, Any], policies: dict[int, Path], run: str, seeds) -> tuple[Path, dict[str, Any]]:
    """The case-study policy by its seeds' selection ensembles
    (:func:`~bubblerep.experiments.sweep.summary.pick_by_ensemble`), and the record of that choice, with what the
    earlier rule (the best evaluation during training) would have chosen beside it.

    Args:
        logs: seed -> the case-study network's training log.
        policies: seed -> its policy file.
        run: the case-study network's run.
        seeds: the seeds' selection ensembles (``sweep seeds``).

    Returns:
        the chosen policy file, and the record of the choice.
    """
    seed = pick_by_ensemble(logs, seeds)
    _, earlier = best_evaluated(logs, policies, run)
    ensembles = {int(s): summarise(seeds.selection_cycles.sel(seed=s).values) for s in seeds.seed.values}
    return policies[seed], {
        **earlier, "seed": seed, "policy": str(policies[seed]),
        "rule": (f"the seed whose ensemble ({seeds.sizes['member']} starts "
                 f"{seeds.attrs['ensemble_spacing_over_lambda']:g} lambda0 apart) from {seeds.attrs['selection_x0']:g} "
                 f"to {seeds.attrs['selection_x_target']:g} lambda0 reaches most often, then the lowest median "
                 f"cycles, then the best evaluation during training"),
        # cycles: null where the quantile's member did not reach (JSON has no infinity)
        "selection_ensemble": {s: {"reached": e.reached, **{key: value if np.isfinite(value) else None for key, value
                                                            in (("median_cycles", e.median), ("q1", e.q1),
                                                                ("q3", e.q3))}}
                               for s, e in ensembles.items()},
        "earlier_rule": {"rule": earlier["rule"], "seed": earlier["seed"]}}
