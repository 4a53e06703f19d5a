"""The robustness stage: its conditions, its section, and a policy's success under each perturbation."""

import numpy as np
import pytest

from bubblerep.config import validate_config
from bubblerep.envs.randomization import Randomization
from bubblerep.envs.settings import EnvSettings
from bubblerep.experiments.robustness.perturbed import robustness, summary_table
from bubblerep.experiments.robustness.settings import Robustness
from bubblerep.params import ParameterError, Solver, System

SMALL = {"eval_grid_points": 2, "eval_max_steps": 2, "radius_levels": [-0.05, 0.05], "amplitude_error_levels": [0.2],
         "position_noise_levels": [0.004], "noise_seeds": [1, 2]}


def test_conditions_sweep_each_perturbation_alone_then_all_at_each_training_runs_ranges():
    settings = validate_config({"robustness": SMALL}).robustness
    training = settings.training_ranges({})
    assert training == {
        "combined": Randomization(radius_relative_spread=0.05, amplitude_error=0.1, position_noise_over_lambda=0.002),
        "combined_universal": Randomization(radius_relative_spread=0.1, amplitude_error=0.1,
                                            position_noise_over_lambda=0.002)}
    conditions = settings.conditions(training)
    assert [(c.perturbation, c.level, c.noise_seed) for c in conditions] == [
        ("nominal", 0.0, 0), ("radius", -0.05, 0), ("radius", 0.05, 0), ("amplitude_error", 0.2, 1),
        ("amplitude_error", 0.2, 2), ("position_noise", 0.004, 1), ("position_noise", 0.004, 2),
        ("combined", 1.0, 1), ("combined", 1.0, 2), ("combined_universal", 1.0, 1), ("combined_universal", 1.0, 2)]
    assert conditions[-1].randomization == training["combined_universal"]
    assert conditions[3].randomization == Randomization(amplitude_error=0.2)
    assert not conditions[1].randomization.enabled and conditions[1].radius_change == -0.05


@pytest.mark.parametrize("bad, key", [({"radius_levels": [0.6]}, "radius_levels"),
                                      ({"amplitude_error_levels": []}, "amplitude_error_levels"),
                                      ({"noise_seeds": [1, 1]}, "noise_seeds"),
                                      ({"robust_run": "other"}, "robust_run")])
def test_bad_robustness_keys_are_errors(bad, key):
    with pytest.raises(ParameterError, match=key):
        Robustness.from_config(bad, {})


def test_a_policy_doing_nothing_succeeds_only_on_the_diagonal_and_its_perturbed_runs_are_seeded():
    """Zero amplitudes: the bubble stays; a pair succeeds only where it starts on its target, whatever
    the radius or the amplitude error, while position noise moves no bubble either."""
    settings = Robustness.from_config(SMALL, {})
    still = {"nominal": lambda obs: np.zeros((len(obs), 2)), "robust": lambda obs: np.zeros((len(obs), 2))}
    training = settings.training_ranges({})
    ds = robustness(still, System(), Solver(), EnvSettings(), settings, training, threads=1)
    np.testing.assert_array_equal(ds.success.values, 0.5)  # 2 of the 2 x 2 pairs start on their target
    np.testing.assert_allclose(ds.radius_um.values[:3], [60.0, 57.0, 63.0])
    table = summary_table(ds)
    assert len(table) == 2 * 7 and (table.loc[table.perturbation.str.startswith("combined"), "noise_seeds"] == 2).all()


def test_the_packing_model_ranks_the_paper_configs_jobs_as_the_paper_run_measured_them():
    from bubblerep.config import read_config
    from bubblerep.experiments.training.runs import expected_core_minutes
    from bubblerep.params import results_only

    raw = results_only(read_config("config/config.yaml"))
    cfg = validate_config(raw)
    sweep = {run: expected_core_minutes(cfg.sweep.run_config(raw, run, 1)) for run in cfg.sweep.runs}
    # measured on the Xeon (docs/paper_run_xeon/stage_times.md): 8.0, 8.0, 9.0, 9.5, 13.4, 15.4 core-minutes
    order = ["relu_128", "relu_64_64", "relu_128_128", "relu_128_128_128", "relu_256_256", "relu_256_256_256"]
    assert sorted(order, key=sweep.get) == order
    assert sweep["relu_64_64"] == pytest.approx(8.0, rel=0.1)
    assert sweep["relu_256_256_256"] == pytest.approx(15.4, rel=0.1)
    universal = expected_core_minutes(cfg.robustness.run_config(raw, "universal", 1))
    assert universal > max(sweep.values())  # twice the steps, three eval sizes: the longest job, started first


def test_the_pages_table_names_each_condition_and_shows_the_seed_range():
    import pandas as pd

    from bubblerep.experiments.robustness.perturbed import condition_label, summary_markdown

    assert condition_label("radius", -0.025, 60.0) == "R0 −2.5 % (58.5 µm)"
    assert condition_label("position_noise", 0.002, 60.0) == "position noise 0.002 λ0"
    table = pd.DataFrame({"policy": ["a", "b", "a", "b"],
                          "perturbation": ["nominal", "nominal", "combined", "combined"],
                          "level": [0.0, 0.0, 1.0, 1.0], "success_mean": [0.99, 0.98, 0.914, 0.917],
                          "success_min": [0.99, 0.98, 0.912, 0.917], "success_max": [0.99, 0.98, 0.916, 0.917],
                          "mean_steps": [3.5] * 4, "noise_seeds": [1, 1, 2, 2]})
    assert summary_markdown(table, 60.0).splitlines() == [
        "| condition | a policy | b policy |", "|---|---|---|", "| the exact model | 99.0 % | 98.0 % |",
        "| all at the robust run's ranges | 91.4 % (91.2–91.6) | 91.7 % |"]
