"""The universal study's screening scores (the plan on the universal page), on constructed and on shipped logs."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from bubblerep.experiments.robustness.universal_study import RECIPE, pick_variant, screening_table, seed_scores
from bubblerep.io import load_netcdf

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "docs" / "universal" / "study"  # each run's seeds: RUN/seedK/episodes.nc (the recipe's: universal)


def constructed_log(pooled, by_radius, steps=(50_000, 52_500, 55_000, 57_500, 60_000, 62_500)):
    return xr.Dataset({"eval_success": ("eval", np.asarray(pooled, float)),
                       "eval_success_by_radius": (("eval", "eval_radius_um"), np.asarray(by_radius, float))},
                      coords={"eval_step": ("eval", np.asarray(steps)), "eval_radius_um": [54.0, 60.0, 66.0]})


def test_a_seed_is_scored_on_its_last_four_evaluations_up_to_60000_steps():
    log = constructed_log([0.0, 0.5, 0.6, 0.7, 0.8, 1.0], [[0.0, 0.0, 0.0]] + [[0.9, 1.0, 0.2]] * 5)
    scores = seed_scores(log)
    assert scores["all"] == pytest.approx(0.65) and scores["66"] == pytest.approx(0.2)
    with pytest.raises(ValueError, match="not at every one"):
        seed_scores(log.isel(eval=slice(0, 3)))


def test_the_recipe_wins_unless_a_variant_beats_it_by_more_than_two_points():
    recipe = {1: constructed_log([0.5] * 6, [[0.5] * 3] * 6), 2: constructed_log([0.7] * 6, [[0.7] * 3] * 6)}
    close = {1: constructed_log([0.61] * 6, [[0.6] * 3] * 6), 2: constructed_log([0.61] * 6, [[0.6] * 3] * 6)}
    table = screening_table({RECIPE: recipe, "close": close}, resamples=200)
    assert pick_variant(table) == RECIPE  # 0.61 against 0.60: within the margin
    better = {1: constructed_log([0.9] * 6, [[0.9] * 3] * 6), 2: constructed_log([0.8] * 6, [[0.8] * 3] * 6)}
    table = screening_table({RECIPE: recipe, "close": close, "better": better}, resamples=200)
    assert pick_variant(table) == "better"
    row = table[(table.variant == "better") & (table["size"] == "all")].iloc[0]
    assert row.p_above_recipe == 1.0 and row["mean"] == pytest.approx(0.85)


def test_the_shipped_recipe_logs_score_at_the_screening_budget():
    """The recipe's two shipped seeds, cut at 60 000 steps: seed 2 learned, seed 1 stalled (the universal page)."""
    scores = {seed: seed_scores(load_netcdf(STUDY / "universal" / f"seed{seed}" / "episodes.nc")) for seed in (1, 2)}
    assert scores[2]["all"] > scores[1]["all"] and 0 < scores[1]["all"] < 1


def test_the_universal_page_shows_the_studys_tables_as_its_shipped_logs_give_them():
    from bubblerep.experiments.robustness import universal_study as study
    from bubblerep.experiments.training.jobs import shipped_logs

    page = (ROOT / "docs" / "results" / "universal.md").read_text()

    def block(name):
        return page.split(f"<!-- {name}: begin -->\n", 1)[1].split(f"<!-- {name}: end -->", 1)[0].strip()

    logs = shipped_logs(STUDY, [RECIPE, "universal_centred", "universal_relu3", "universal_relu3_centred"])
    screening = screening_table(logs)
    assert pick_variant(screening) == "universal_relu3_centred"
    assert block("universal-seeds") == study.seeds_markdown(logs).strip()
    assert block("universal-screening") == study.table_markdown(screening, pick_variant(screening)).strip()
    full = shipped_logs(STUDY, [RECIPE, "universal_relu3_centred_120k"])
    assert block("universal-full-seeds") == study.full_budget_markdown(full["universal_relu3_centred_120k"]).strip()
    assert block("universal-full") == study.table_markdown(screening_table(full, steps=study.FULL_STEPS)).strip()
