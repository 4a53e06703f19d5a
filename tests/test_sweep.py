"""The training sweep's analysis: EMA, the run summary, the 'three best' rule, the findings, the figures."""

import json

import numpy as np
import pytest
import xarray as xr

from bubblerep.config import validate_config
from bubblerep.experiments.sweep import summary as sweep
from bubblerep.experiments.training.selection import pick_best_evaluated_seed
from bubblerep.params import ParameterError


def make_log(activation, layers, returns, lengths, successes, seconds=10.0, best=(0.5, 4.0)):
    return xr.Dataset(
        {"episode_return": ("episode", np.asarray(returns, float)),
         "episode_length": ("episode", np.asarray(lengths, np.int64)),
         "episode_success": ("episode", np.asarray(successes, float)),
         "failures": ("step", np.zeros(int(np.sum(lengths)), np.int64))},
        coords={"episode_end_step": ("episode", np.cumsum(lengths)),
                "step": ("step", np.arange(1, int(np.sum(lengths)) + 1))},
        attrs={"config": json.dumps({"agent": {"activation": activation, "hidden_layers": list(layers)},
                                     "env": {"max_episode_steps": 12}}),
               "seconds_simulation": seconds / 2, "seconds_updates": seconds / 2,
               "best_success": best[0], "best_mean_steps": best[1]},
    )


def test_ema_matches_a_hand_computed_case():
    # y0 = 1; y1 = 0.5*3 + 0.5*1 = 2; y2 = 0.5*(-2) + 0.5*2 = 0
    np.testing.assert_allclose(sweep.ema([1.0, 3.0, -2.0], 0.5), [1.0, 2.0, 0.0])
    assert sweep.ema([], 0.1).size == 0


def test_job_metrics_late_success_is_the_last_tenth_of_episodes():
    log = make_log("relu", (8,), [1.0] * 20, [12] * 18 + [2, 2], [0.0] * 18 + [1.0, 1.0], seconds=24.0)
    m = sweep.job_metrics(log, alpha=1.0)
    assert m["late_success_rate"] == 1.0 and m["final_ema_length"] == 2.0
    assert m["env_steps"] == 220 and m["env_steps_per_second"] == pytest.approx(220 / 24.0)


def synthetic_sweep():
    """Late success and final return per run chosen so that the two rankings differ."""
    def run(activation, layers, ret, length, success):
        return [make_log(activation, layers, [ret] * 10, [length] * 10, [success] * 10)]

    return {
        "relu_128": run("relu", (128,), 2.0, 12, 0.1),          # highest return, never arrives
        "relu_128_128": run("relu", (128, 128), 1.5, 6, 0.9),
        "relu_256_256": run("relu", (256, 256), 1.2, 7, 0.7),
        "tanh_256_256": run("tanh", (256, 256), 1.4, 4, 0.95),
        "tanh_128_128": run("tanh", (128, 128), 1.0, 9, 0.6),
    }


def test_three_best_rule_by_success_and_by_return():
    table = sweep.summary_table(synthetic_sweep(), alpha=0.5)
    assert sweep.best_runs(table, by="success") == ["tanh_256_256", "relu_128_128", "relu_256_256"]
    assert sweep.best_runs(table, by="return") == ["relu_128", "relu_128_128", "tanh_256_256"]


def test_ties_go_to_the_shorter_episodes():
    logs = {"a": [make_log("relu", (4,), [1.0], [9], [1.0])], "b": [make_log("relu", (8,), [1.0], [3], [1.0])]}
    assert sweep.best_runs(sweep.summary_table(logs, 1.0), by="success", k=1) == ["b"]


def test_paper_findings_verdicts():
    table = sweep.summary_table(synthetic_sweep(), alpha=0.5).set_index("run")
    # order: by activation, depth, width
    assert list(table.index) == ["relu_128", "relu_128_128", "relu_256_256", "tanh_128_128", "tanh_256_256"]
    assert table.loc["relu_128", "verdict"] == "agrees"           # one layer: late success 0.1 < 0.5
    assert table.loc["relu_128_128", "verdict"] == "differs"      # relu_128 has the higher return
    assert table.loc["relu_256_256", "verdict"] == "agrees"       # larger: lower return than 128-128
    assert table.loc["tanh_256_256", "verdict"] == "differs"
    # the finding names 256-256 Tanh only: 128-128 Tanh is no finding's
    assert table.loc["tanh_128_128", "paper_finding"] == table.loc["tanh_128_128", "verdict"] == ""
    # the statistics stage's names, from the one list (bubblerep.experiments.sweep.findings)
    assert table.loc["relu_256_256", "paper_finding"] == "larger ReLU networks did worse (256-256)"


def test_the_sweep_the_statistics_and_the_claims_loop_over_one_list_of_findings():
    from bubblerep.experiments.report.claims import CLAIMS
    from bubblerep.experiments.sweep.findings import paper_findings

    names = [f.name for f in paper_findings()]
    assert len(names) == 6
    assert [c.claim for c in CLAIMS if c.claim in names] == names


def test_case_study_seed_is_the_best_training_evaluation():
    logs = {1: make_log("tanh", (8,), [1], [1], [1], best=(0.8, 3.0)),
            2: make_log("tanh", (8,), [1], [1], [1], best=(0.9, 5.0)),
            3: make_log("tanh", (8,), [1], [1], [1], best=(0.9, 4.0))}
    assert pick_best_evaluated_seed(logs) == 3


def test_sweep_section_defaults_to_the_papers_eight_networks():
    cfg = validate_config({})
    assert list(cfg.sweep.runs) == ["relu_64_64", "relu_128_128", "relu_256_256", "relu_128_128_128",
                                    "relu_256_256_256", "relu_128", "tanh_128_128", "tanh_256_256"]
    assert cfg.sweep.case_study == "tanh_256_256" and cfg.sweep.seeds == (1,)
    agent = cfg.sweep.run_config({}, "relu_128_128_128", 4)
    assert agent["agent"]["hidden_layers"] == [128, 128, 128] and agent["training"]["seed"] == 4


@pytest.mark.parametrize("section, message", [
    ({"case_study": "nope"}, "sweep.case_study"),
    ({"case_study_policy": "downloaded"}, "sweep.case_study_policy"),
    ({"runs": {"x": {"agent": {"activation": "sigmoid"}}}, "case_study": "x"}, "sweep.runs.x"),
])
def test_bad_sweep_keys_are_named(section, message):
    with pytest.raises(ParameterError, match=message):
        validate_config({"sweep": section})


def test_figures_render_from_synthetic_logs(tmp_path):
    from bubblerep.plots import fig3, fig4
    from bubblerep.plots.style import save_figure

    logs = synthetic_sweep()
    logs["tanh_256_256"] = logs["tanh_256_256"] * 2  # two seeds: a band
    table = sweep.summary_table(logs, 0.1)
    written = save_figure(fig3.plot(logs, 0.1), tmp_path / "f3", dpi=50)
    written += save_figure(fig4.plot({r: logs[r] for r in sweep.best_runs(table)}, 0.1, 12), tmp_path / "f4", dpi=50)
    assert all(p.stat().st_size > 1000 for p in written)
    ax = fig3.plot(logs, 0.1).axes
    assert [len(a.get_lines()) for a in ax] == [3, 2]
