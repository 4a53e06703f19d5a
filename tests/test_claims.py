"""The claims table on a constructed results set: each verdict path."""

import json

import numpy as np
import pandas as pd
import xarray as xr

from bubblerep.experiments.claims import (
    CLAIMS,
    DIFFERS,
    NOT_COMPUTED,
    REPRODUCED,
    UNRESOLVED,
    evaluate_claims,
    markdown_table,
)
from bubblerep.experiments.linear_theory import linear_theory_dataset
from bubblerep.experiments.settings import LinearTheorySettings
from bubblerep.io import write_netcdf
from bubblerep.params import System

# a linear comparison's attributes (what linear_summary reads); the claims read the agent's cycles
LINEAR_SUMMARY = {"x0": 0.05, "x_target": 0.25, "case_policy_cycles": 250.0, "case_max_cycles": 20000,
                  "map_rule": "single_component", "map_amplitude_bar": 0.5, "map_max_cycles": 750,
                  "map_cells_compared": 10, "map_median_simulated_over_linear": 1.2}


def constructed(tmp_path):
    results, bench = tmp_path / "results", tmp_path / "benchmarks" / "results"
    write_netcdf(linear_theory_dataset(System(), LinearTheorySettings(points=41)), results / "linear_theory.nc")
    # no bifurcation file: its claims are not computed
    # the committed sweep on many seeds: one finding of each verdict, the Tanh finding not in the table
    statistics = tmp_path / "repo" / "docs" / "sweep" / "statistics"
    statistics.mkdir(parents=True)
    pd.DataFrame({"finding": ["two hidden layers of 128 is the best ReLU network",
                              *(f"larger ReLU networks did worse ({net})" for net in ("256-256", "128-128-128",
                                                                                       "256-256-256")),
                              "one hidden layer does not converge"],
                  "seeds": [5] * 5,
                  "verdict": ["unresolved", "contradicted", "reproduced", "not computed", "reproduced"],
                  "comparisons": [5, 1, 1, 1, 1], "comparisons_reproduced": [3, 0, 1, 0, 1],
                  "comparisons_contradicted": [0, 1, 0, 0, 0], "seeds_to_resolve": [14, None, None, None, None],
                  "one_seed_verdicts": ["1:reproduced 2:contradicted"] * 5}).to_csv(statistics / "findings.csv",
                                                                                   index=False)
    (results / "evaluate").mkdir(parents=True)
    pd.DataFrame({"controller": ["policy", "constant_push"], "success": [0.98, 0.2], "map_points": [101, 101],
                  "success_within_15_steps": [0.97, 0.2], "mean_steps_to_target": [4.0, 9.0],
                  "case_cycles": [300, 2200], "case_ratio_to_policy": [1.0, 2200 / 300],
                  "steps_over_direct_search": [1.4, 3.0], "cells_both_reach": [120, 40]}).to_csv(
        results / "evaluate" / "controllers.csv", index=False)
    rules = ["faster_component", "single_component"]
    write_netcdf(xr.Dataset({"fastest_cycles": ("rule", [17000, 2400]), "fastest_amplitude_bar": ("rule", [0.14, 0.5])},
                            coords={"rule": rules}), results / "evaluate" / "push_scan.nc")
    write_netcdf(xr.Dataset({"case_simulated_cycles": (("rule", "amplitude"), [[np.nan, 17000.0], [2400.0, 5000.0]])},
                            coords={"rule": rules, "amplitude": [0.5, 0.14]}, attrs=LINEAR_SUMMARY),
                 results / "evaluate" / "linear_vs_simulated.nc")
    (results / "velocity_maps").mkdir()
    pd.DataFrame({"agent_pa0_bar": [0.95, 0.6], "agent_pa1_bar": [0.0, 0.1], "optimum_pa0_bar": [1.0, 1.0],
                  "optimum_pa1_bar": [0.0, 0.8], "agent_over_optimum": [0.97, 0.5]}).to_csv(
        results / "velocity_maps" / "summary.csv", index=False)
    (results / "robustness").mkdir()
    pd.DataFrame({"policy": ["nominal", "nominal", "robust", "robust", "universal", "universal", "universal"],
                  "perturbation": ["nominal", "combined"] * 2 + ["nominal", "radius", "radius"],
                  "level": [0.0, 1.0] * 2 + [0.0, -0.1, 0.1], "success_mean": [0.98, 0.7, 0.97, 0.93, 0.99, 0.96, 0.94],
                  "success_min": [0.98, 0.68, 0.97, 0.9, 0.99, 0.96, 0.94],
                  "success_max": [0.98, 0.72, 0.97, 0.95, 0.99, 0.96, 0.94]}).to_csv(
        results / "robustness" / "summary.csv", index=False)
    bench.mkdir(parents=True)
    (bench / "policy_inference.json").write_text(json.dumps({"single_obs_ms": 0.05}))
    (bench / "velocity_map.json").write_text(json.dumps({"cuda_s": None, "cuda_device": None, "cpu_2threads_s": 200.0}))
    return results, bench, tmp_path / "repo"


def test_every_verdict_path(tmp_path):
    results, bench, repo = constructed(tmp_path)
    table = evaluate_claims(results, bench, repo).set_index("claim")
    assert len(table) == len(CLAIMS)
    verdict = table["verdict"]
    assert verdict["resonance radius at f0 = 25 kHz"] == REPRODUCED
    assert table.loc["resonance radius at f0 = 25 kHz", "ours"] == "131.1 µm"
    assert (verdict[[c.claim for c in CLAIMS if c.source.startswith("bifurcation")]] == NOT_COMPUTED).all()
    assert verdict["from 0.05, high PA0 and zero PA1 push the bubble 'rapidly around 0.082'"] == NOT_COMPUTED
    # the training findings: the many-seed verdicts, the one-seed ones beside
    assert verdict["two hidden layers of 128 is the best ReLU network"] == UNRESOLVED
    assert table.loc["two hidden layers of 128 is the best ReLU network", "ours"] == (
        "unresolved on 5 seeds (3 of 5 reproduced, 0 contradicted); one seed each: 1:reproduced 2:contradicted; "
        "about 14 seeds per network would resolve it")
    assert verdict["larger ReLU networks did worse (256-256)"] == DIFFERS
    assert verdict["larger ReLU networks did worse (128-128-128)"] == REPRODUCED
    assert verdict["larger ReLU networks did worse (256-256-256)"] == NOT_COMPUTED
    assert verdict["Tanh converges slightly better, with the shortest episodes (256-256)"] == NOT_COMPUTED
    assert verdict["the RL agent reaches the target from 97 % of the (x0, x_T) map"] == REPRODUCED
    assert verdict["the RL agent does the case study 0.05 → 0.25 in about 300 cycles (2150 / 7.2)"] == REPRODUCED
    assert verdict["the RL agent moves the bubble within the shortest time"] == DIFFERS  # 1.4 > 1.25
    # the paper's reading is the single 25 kHz component's scan (2400 cycles: within 20 %), the other its own row
    assert verdict["the naive approach (a constant push) needs 2150 cycles from 0.05 to 0.25"] == REPRODUCED
    assert table.loc["the naive approach (a constant push) needs 2150 cycles from 0.05 to 0.25",
                     "ours"] == "2400 cycles at 0.5 bar"
    assert verdict["... read as: each step the component pushing toward the target, the faster one"] == DIFFERS
    assert verdict["... 7.2 times the RL agent's time"] == DIFFERS  # 2400 / 250 = 9.6: more than 20 % off
    assert table.loc["... 7.2 times the RL agent's time", "ours"] == "9.6× (2400 / 250 cycles)"
    assert verdict["Fig. 7, point 1: the direct search and the agent agree"] == REPRODUCED
    assert verdict["Fig. 7, point 2: the direct search's optimum at (1.0, 0.8) bar"] == REPRODUCED
    assert verdict["journal version: the RL agent performs well under domain randomisation"] == REPRODUCED
    assert table.loc["journal version: the RL agent performs well under domain randomisation", "ours"] == \
        "robust policy 93.0% (seeds 90.0%-95.0%); the nominal policy 70.0%"
    outlook = [c.claim for c in CLAIMS if c.claim.startswith("outlook")][0]
    assert verdict[outlook] == DIFFERS  # 94 % at +10 %: below 95 %
    assert table.loc[outlook, "ours"] == "universal policy 94.0%-99.0% over 3 sizes (worst at R0 x 1.1)"
    assert verdict["policy inference: 1.2 ms per decision (GPU, with transfer)"] == REPRODUCED
    assert verdict["a 256 × 256 direct-search map takes 4-5 s (GTX 1070)"] == DIFFERS
    md = markdown_table(evaluate_claims(results, bench, repo)).splitlines()
    assert len(md) == len(CLAIMS) + 2 and md[2].startswith("| resonance radius at f0 = 25 kHz | 131 µm | 131.1 µm |")


def test_command_writes_csv_and_markdown(tmp_path, capsys):
    from bubblerep.cli import main

    results, bench, repo = constructed(tmp_path)
    assert main(["claims", "--results", str(results), "--benchmarks", str(bench), "--repository", str(repo), "--csv",
                 str(results / "claims.csv")]) == 0
    assert pd.read_csv(results / "claims.csv").shape[0] == len(CLAIMS)
    assert (results / "claims.md").read_text().startswith("| claim |")
    assert "reproduced" in capsys.readouterr().out
