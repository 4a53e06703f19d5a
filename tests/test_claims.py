"""The claims table on a constructed results set: each verdict path."""

import json

import numpy as np
import pandas as pd
import xarray as xr

from bubblerep.experiments.physics.linear_theory import linear_theory_dataset
from bubblerep.experiments.physics.settings import LinearTheorySettings
from bubblerep.experiments.report.claims import (
    CLAIMS,
    DIFFERS,
    NOT_COMPUTED,
    REPRODUCED,
    UNRESOLVED,
    evaluate_claims,
    markdown_table,
)
from bubblerep.io import write_netcdf
from bubblerep.params import System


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
    members = np.arange(40)
    write_netcdf(xr.Dataset({"fastest_cycles": ("rule", [17000, 2400]), "fastest_amplitude_bar": ("rule", [0.14, 0.5]),
                             "fastest_ensemble_cycles": (("rule", "member"), [[17000] * 40, [2400] * 40])},
                            coords={"rule": rules, "member": members}), results / "evaluate" / "push_scan.nc")
    # the case study's ensembles: the agent 300 x 10, 350 x 20, not reached x 10 (median 350); the push 3500
    agent = [300] * 10 + [350] * 20 + [-1] * 10
    write_netcdf(xr.Dataset({"ensemble_cycles": (("controller", "member"), [agent, [3500] * 40])},
                            coords={"controller": ["policy", "constant_push"], "member": members}),
                 results / "evaluate" / "case_study.nc")
    write_netcdf(xr.Dataset({"ensemble_cycles": (("seed", "member"), [agent, [450] * 40])},
                            coords={"seed": [1, 2], "member": members}), results / "evaluate" / "case_study_seeds.nc")
    (results / "velocity_maps").mkdir()
    pd.DataFrame({"agent_pa0_bar": [0.95, 0.6], "agent_pa1_bar": [0.0, 0.1], "optimum_pa0_bar": [1.0, 1.0],
                  "optimum_pa1_bar": [0.0, 0.8], "agent_over_optimum": [0.97, 0.5]}).to_csv(
        results / "velocity_maps" / "summary.csv", index=False)
    # point 2's optimum on 16 members: 12 at the paper's (1.0, 0.8), 4 elsewhere
    optima = np.array([[1.0, 0.8]] * 12 + [[0.87, 0.0]] * 4)
    optimum = (("point", "member", "component"), np.stack([optima, optima[::-1]]))
    write_netcdf(xr.Dataset({"optimum_pa_bar": optimum}, coords={"point": [2, 3], "member": np.arange(16)}),
                 results / "velocity_maps" / "ensemble.nc")
    (results / "robustness").mkdir()
    pd.DataFrame({"policy": ["nominal", "nominal", "robust", "robust", "universal", "universal", "universal"],
                  "perturbation": ["nominal", "combined"] * 2 + ["nominal", "radius", "radius"],
                  "level": [0.0, 1.0] * 2 + [0.0, -0.1, 0.1], "success_mean": [0.98, 0.7, 0.97, 0.93, 0.99, 0.96, 0.94],
                  "success_min": [0.98, 0.68, 0.97, 0.9, 0.99, 0.96, 0.94],
                  "success_max": [0.98, 0.72, 0.97, 0.95, 0.99, 0.96, 0.94]}).to_csv(
        results / "robustness" / "summary.csv", index=False)
    # the agents study's goals: seed 2 misses the grid's 98 %, so the row differs although the shipped seed is fast
    goals = pd.DataFrame({"policy": ["recipe", "sac_seed1", "sac_seed2"], "shipped": [False, True, False],
                          "grid_success": [0.99, 1.0, 0.97], "steps_over_search": [1.5, 0.95, 1.05],
                          "cells_search_only": [1, 0, 0], "case_median_cycles": [300.0, 250.0, 300.0],
                          "case_reached": [40, 40, 39], "case_members": [40, 40, 40],
                          "point1_over_optimum": [0.53, 0.97, 0.9]})
    (tmp_path / "repo" / "docs" / "agents").mkdir(parents=True)
    goals.to_csv(tmp_path / "repo" / "docs" / "agents" / "goals.csv", index=False)
    # two bubbles: the policy reaches 150 of 200; the 5 x 5 x 2 search is the cheapest that reaches as many
    (tmp_path / "repo" / "docs" / "two_bubbles").mkdir(parents=True)
    pd.DataFrame({"configurations_set": ["sample", "slice"], "configurations": [200, 40], "search_reached": [170, 30],
                  "policy_reached": [150, 25], "matching_search": ["5x5x2", ""], "costed_search": ["5x5x2", ""],
                  "costed_search_reached": [155, np.nan], "costed_simulations_per_decision": [50.0, np.nan],
                  "benchmark_search_ms_per_decision": [1500.0, np.nan],
                  "benchmark_policy_ms_per_decision": [0.03, np.nan],
                  "benchmark_search_over_policy_cost": [5e4, np.nan],
                  "benchmark_one_bubble_search_over_policy_cost": [3.6e4, np.nan]}).to_csv(
        tmp_path / "repo" / "docs" / "two_bubbles" / "comparison.csv", index=False)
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
    case = "the RL agent does the case study 0.05 → 0.25 in about 300 cycles (2150 / 7.2)"
    assert verdict[case] == REPRODUCED  # the ensemble's median 350 <= 1.2 x 299
    assert table.loc[case, "ours"] == "median 350 cycles (quartiles 300-350), 30 of 40 reached; unperturbed 300"
    # every seed's members together: the second seed's 450s make the median 450
    assert verdict["... on every seed of the case-study network"] == DIFFERS
    assert table.loc["... on every seed of the case-study network", "ours"].startswith(
        "2 seeds x 40 members: median 450 cycles")
    assert verdict["the RL agent moves the bubble within the shortest time"] == DIFFERS  # 1.4 > 1.25
    # the paper's reading is the single 25 kHz component's scan (2400 cycles: within 20 %), the other its own row
    assert verdict["the naive approach (a constant push) needs 2150 cycles from 0.05 to 0.25"] == REPRODUCED
    assert table.loc["the naive approach (a constant push) needs 2150 cycles from 0.05 to 0.25", "ours"] == (
        "at 0.5 bar: median 2400 cycles (quartiles 2400-2400), 40 of 40 reached; unperturbed 2400")
    assert verdict["... read as: each step the component pushing toward the target, the faster one"] == DIFFERS
    assert verdict["... 7.2 times the RL agent's time"] == DIFFERS  # 3500 / 350 = 10: more than 20 % off
    assert table.loc["... 7.2 times the RL agent's time", "ours"] == (
        "10.0× on the ensembles' medians (3500 / 350 cycles; unperturbed 3500 / 300)")
    assert verdict["Fig. 7, point 1: the direct search and the agent agree"] == REPRODUCED
    assert verdict["Fig. 7, point 2: the direct search's optimum at (1.0, 0.8) bar"] == REPRODUCED  # median 0 bar off
    assert "12 of them within 0.1 bar" in table.loc["Fig. 7, point 2: the direct search's optimum at (1.0, 0.8) bar",
                                                   "ours"]
    assert verdict["journal version: the RL agent performs well under domain randomisation"] == REPRODUCED
    assert table.loc["journal version: the RL agent performs well under domain randomisation", "ours"] == \
        "robust policy 93.0% (seeds 90.0%-95.0%); the nominal policy 70.0%"
    outlook = [c.claim for c in CLAIMS if c.claim.startswith("outlook")][0]
    assert verdict[outlook] == DIFFERS  # 94 % at +10 %: below 95 %
    assert table.loc[outlook, "ours"] == "universal policy 94.0%-99.0% over 3 sizes (worst at R0 x 1.1)"
    agents = [c.claim for c in CLAIMS if c.claim.startswith("beyond the paper: an agent")][0]
    assert verdict[agents] == DIFFERS
    assert table.loc[agents, "ours"] == ("2 seeds: grid 97.0%-100.0%; the shipped sac_seed1 0.95 × the search's steps "
                                         "(seeds' median 1.00), point 1 97%; case study 39-40 of 40 arriving, "
                                         "medians 250-300 cycles")
    goals = repo / "docs" / "agents" / "goals.csv"
    pd.read_csv(goals).replace({"grid_success": {0.97: 0.99}}).to_csv(goals, index=False)
    assert evaluate_claims(results, bench, repo).set_index("claim").loc[agents, "verdict"] == REPRODUCED
    pair = [c.claim for c in CLAIMS if c.claim.startswith("conclusion: the direct search's")][0]
    assert verdict[pair] == REPRODUCED  # 5e4 policy decisions a search decision against one bubble's 3.6e4
    assert table.loc[pair, "ours"] == (
        "the policy reaches 150 of 200 (the search 170); the cheapest search reaching as many (5x5x2, 50 "
        "simulations): 1500 ms a decision, 5e+04 × the policy's 0.030 ms; one bubble's search 3.6e+04 ×")
    comparison = repo / "docs" / "two_bubbles" / "comparison.csv"
    pd.read_csv(comparison).replace({"benchmark_search_over_policy_cost": {5e4: 3e4}}).to_csv(comparison, index=False)
    assert evaluate_claims(results, bench, repo).set_index("claim").loc[pair, "verdict"] == DIFFERS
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
