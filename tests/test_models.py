"""The committed policies: each loads, and matches its card (network, weights' hash, what it was trained on)."""

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

from bubblerep.agents.policy import load_policy

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
_SWEEP = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["sweep"]
SEEDS = _SWEEP["runs"][_SWEEP["case_study"]]["seeds"]  # every seed of the case-study network is shipped
SHIPPED = ["case_study_policy", *(f"case_study_seed{s}" for s in SEEDS), "robust_policy", "universal_policy",
           "agents_policy", "two_bubble_policy"]


@pytest.mark.parametrize("name", SHIPPED)
def test_a_committed_policy_loads_and_matches_its_card(name):
    path, card = MODELS / f"{name}.pt", json.loads((MODELS / f"{name}.json").read_text())
    policy = load_policy(path)
    spec = torch.load(path, map_location="cpu", weights_only=True)
    assert card["policy"] == path.name
    assert card["policy_sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    assert card["network"]["hidden_layers"] == spec["hidden_layers"] == list(card["config"]["agent"]["hidden_layers"])
    assert card["network"]["activation"] == spec["activation"] == card["config"]["agent"]["activation"]
    observation = np.full(policy.obs_dim, 0.4, np.float32)  # positions (and for the universal policy R0 / 60 um)
    action = policy(observation)  # the amplitudes (and for the two-bubble policy the 50 kHz wave's phase)
    assert action.shape == (len(spec["action_low"]),) and np.all((action >= 0) & (action <= 1))


@pytest.mark.parametrize("seed", SEEDS)
def test_the_seed_policies_are_the_case_study_networks_seeds(seed):
    card = json.loads((MODELS / f"case_study_seed{seed}.json").read_text())
    assert card["config"]["training"]["seed"] == seed
    assert card["grid_evaluation"]["points"] == 21 and card["grid_evaluation"]["max_steps"] == 15


def test_the_robust_policy_was_trained_with_randomisation():
    randomization = json.loads((MODELS / "robust_policy.json").read_text())["config"]["randomization"]
    assert randomization["radius_relative_spread"] > 0 and randomization["amplitude_error"] > 0
    assert randomization["position_noise_over_lambda"] > 0


def test_a_committed_policy_is_recorded_with_the_seed_its_card_names(tmp_path):
    from bubblerep.experiments.training.selection import committed_policy

    _, selection = committed_policy(str(MODELS / "case_study_policy.pt"))
    card = json.loads((MODELS / "case_study_policy.json").read_text())
    assert selection["source"] == "committed" and selection["seed"] == card["config"]["training"]["seed"]
    bare = tmp_path / "bare.pt"  # no card beside it: no seed to record
    bare.write_bytes((MODELS / "case_study_policy.pt").read_bytes())
    assert "seed" not in committed_policy(str(bare))[1]


def test_the_universal_policy_observes_r0_and_ships_its_training_budget():
    card = json.loads((MODELS / "universal_policy.json").read_text())
    policy = load_policy(MODELS / "universal_policy.pt")
    assert policy.observation_layout[-1].startswith("(R0-60um)") and policy.obs_dim == 4
    config, robustness = card["config"], yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["robustness"]
    run = robustness["runs"][robustness["universal_run"]]  # the paper config's universal run trained it
    for section, overrides in run.items():
        if section != "seeds":
            assert {key: config[section][key] for key in overrides} == overrides, section
    budget_seeds = sorted(int(p.stem.removeprefix("seed")) for p in (MODELS / "universal_training").glob("seed*.nc"))
    assert budget_seeds == run["seeds"] and config["training"]["seed"] in budget_seeds
    assert {r["perturbation"] for r in card["robustness_evaluation"]} >= {"nominal", "radius", "combined_universal"}
    from bubblerep.io import load_netcdf

    budget = sorted((MODELS / "universal_training").glob("seed*.nc"))
    assert len(budget) >= 2  # the "at least 2 seeds", each one's per-episode log shipped
    for path in budget:
        log = load_netcdf(path)
        assert "eval_success_by_radius" in log and log.sizes["episode"] > 0


def test_the_agents_policy_is_the_picked_variants_seed_the_selection_chose():
    """models/agents_policy.pt is the agents study's pick (agents.chosen) at the seed its selection ensembles chose,
    byte for byte the shipped run's policy, with that run's config."""
    agents = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["agents"]
    selection = json.loads((ROOT / "docs" / "agents" / "selection.json").read_text())
    card = json.loads((MODELS / "agents_policy.json").read_text())
    assert selection["run"] == agents["chosen"] and selection["seed"] in agents["runs"][agents["chosen"]]["seeds"]
    run = ROOT / "docs" / "agents" / "runs" / agents["chosen"] / f"seed{selection['seed']}"
    assert (MODELS / "agents_policy.pt").read_bytes() == (run / "policy.pt").read_bytes()
    assert card["config"]["agent"]["algorithm"] == agents["runs"][agents["chosen"]]["agent"]["algorithm"]
    assert card["config"]["training"]["seed"] == selection["seed"]
    assert card["grid_evaluation"]["points"] == agents["eval_grid_points"] == 21


def test_the_two_bubble_policy_is_the_pair_studys_seed_the_selection_chose():
    """models/two_bubble_policy.pt is two_bubbles_study.chosen at its best-evaluated seed
    (docs/two_bubbles/selection.json), byte for byte that shipped run's policy, trained on the paper config's
    task: both bubbles' observations in, both amplitudes and the phase out, scored on the 200-configuration sample."""
    from bubblerep.envs.two_bubble_settings import TwoBubbleTask

    paper = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    study = paper["two_bubbles_study"]
    selection = json.loads((ROOT / "docs" / "two_bubbles" / "selection.json").read_text())
    card = json.loads((MODELS / "two_bubble_policy.json").read_text())
    assert selection["run"] == study["chosen"] and selection["seed"] in study["seeds"]
    run = ROOT / "docs" / "two_bubbles" / "runs" / study["chosen"] / f"seed{selection['seed']}"
    assert (MODELS / "two_bubble_policy.pt").read_bytes() == (run / "policy.pt").read_bytes()
    assert card["config"]["training"]["seed"] == selection["seed"]
    assert card["config"]["two_bubbles"] == TwoBubbleTask.from_dict(paper["two_bubbles"]).to_dict()
    assert load_policy(MODELS / "two_bubble_policy.pt").obs_dim == 6 and len(card["network"]["action"]) == 3
    assert card["grid_evaluation"]["points"] == 200
