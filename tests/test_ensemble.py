"""The statistical half of chaos and reproducibility: ensembles of starts 1e-9 apart, their summaries, the seed
choice on them, and the predictability horizon."""

from dataclasses import replace

import numpy as np
import pytest
import xarray as xr

from bubblerep.experiments.evaluate.ensemble import ensemble_starts, summarise
from bubblerep.experiments.maps.chaos import rest_state, step_growth
from bubblerep.experiments.sweep.summary import pick_by_ensemble
from bubblerep.params import Solver, System

SOLVER = Solver(method="dop853")


def test_the_starts_are_the_unperturbed_one_and_k_spacings_above():
    starts = ensemble_starts(0.05, 4, 1e-9)
    assert starts[0] == 0.05 and np.allclose(np.diff(starts), 1e-9, rtol=1e-6)


def test_quantiles_are_members_own_times_and_a_miss_counts_as_never():
    s = summarise([300, 350, 350, 400, -1, -1])
    assert (s.q1, s.median, s.q3) == (350, 350, np.inf)  # 3 of 6 at or below 350: the median is a member's
    assert s.reached == pytest.approx(4 / 6) and s.unperturbed == 300
    assert summarise([-1, -1, 300]).median == np.inf  # fewer than half reach
    assert summarise([-1, 300]).unperturbed == np.inf
    assert summarise([-1, -1]).text() == "none of 2 members reached"
    assert summarise([300, 350, 400, 450]).text() == (
        "median 350 cycles (quartiles 300-400), 4 of 4 reached; unperturbed 300")
    with pytest.raises(ValueError):
        summarise([])


def test_the_case_study_policy_is_the_seed_whose_selection_ensemble_does_best():
    logs = {seed: xr.Dataset(attrs={"best_success": success, "best_mean_steps": 4.0})
            for seed, success in ((1, 1.0), (2, 0.9), (3, 0.9))}
    seeds = xr.Dataset({"selection_cycles": (("seed", "member"), [[250, 250, -1, 250], [300, 300, 300, 300],
                                                                  [250, 250, 250, 250]])},
                       coords={"seed": [1, 2, 3]})
    assert pick_by_ensemble(logs, seeds) == 3  # all reach and fastest; seed 1's miss outweighs its evaluation
    tied = seeds.copy(data={"selection_cycles": np.full((3, 4), 250)})
    assert pick_by_ensemble(logs, tied) == 1  # a tie on the ensembles: the best evaluation during training


def test_without_driving_a_shift_neither_grows_nor_shrinks():
    """At zero amplitude the bubble stays at rest: the shift after a step is the shift (to rounding)."""
    growth = step_growth(System(), SOLVER, rest_state(0.1, SOLVER.h_init_cycles)[None], 0.0, 0.0, 50, 1e-9)
    assert growth[0] == pytest.approx(1.0, abs=1e-6)


def test_a_weak_push_is_regular_and_the_strong_corner_chaotic():
    """The growth map's two regimes at the issue's documented points: a weak 25 kHz push from 0.05 keeps a 1e-9
    shift below 10; (0.87, 0.90) bar from 0.125 (the case study's step 5) grows it past 1e3."""
    states = np.stack([rest_state(0.05, SOLVER.h_init_cycles), rest_state(0.125, SOLVER.h_init_cycles)])
    growth = step_growth(System(), SOLVER, states, np.array([0.4, 0.87]), np.array([0.0, 0.9]), 50, 1e-9)
    assert growth[0] < 10 and growth[1] > 1e3


def test_the_portable_policy_ensemble_member_0_is_the_single_run(tmp_path):
    """The ensemble plays its members in one batch; the unperturbed member must be the single run, bit for bit."""
    from pathlib import Path

    from bubblerep.agents.policy import load_policy
    from bubblerep.controllers import PolicyController
    from bubblerep.envs.settings import EnvSettings
    from bubblerep.experiments.evaluate.evaluation import case_study
    from bubblerep.experiments.evaluate.settings import EvaluationSettings

    policy = load_policy(Path(__file__).resolve().parents[1] / "models" / "case_study_policy.pt")
    evaluation = replace(EvaluationSettings(), case_max_steps=2, case_ensemble_members=3)
    ds = case_study({"policy": PolicyController(policy)}, System(), SOLVER, EnvSettings(), evaluation)
    assert ds.ensemble_x_mean.shape == (1, 3, 100)
    assert np.array_equal(ds.ensemble_x_mean.values[0, 0], ds.x_mean.values[0].astype(np.float32))
    assert np.array_equal(ds.step_action.values[0], ds.pa.values[0])
    assert np.array_equal(ds.member_point_state.values[0], ds.point_state.values)
