"""Learning on two bubbles: ``bubblerep train --two-bubbles`` trains and exports a policy of the pair's spaces,
evaluated on the task's validation sample; ``two-bubbles play`` plays it on the fixed sample (and refuses a policy
of other spaces); the search's parts merge into the whole sample's play."""

import json

import numpy as np
import pytest
import torch

from bubblerep.agents.evaluate import training_configurations
from bubblerep.cli import main
from bubblerep.envs import two_bubble_config_objects
from bubblerep.envs.two_bubble_env import TwoBubblePositionVectorEnv
from bubblerep.experiments.two_bubbles.sample import fixed_sample, merged_parts, play
from bubblerep.io import load_netcdf

CONFIG = {"env": {"step_cycles": 5, "max_episode_steps": 3},
          "agent": {"hidden_layers": [16, 16], "batch_size": 8},
          "training": {"num_envs": 2, "learning_starts": 16, "eval_every_env_steps": 20, "eval_grid_points": 2,
                       "eval_max_steps": 2},
          "two_bubbles": {"phase_control": True}, "two_bubbles_study": {"sample_size": 3, "search_max_steps": 2}}


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pair")
    assert main(["train", "--config-json", json.dumps(CONFIG), "--two-bubbles", "--total-env-steps", "40",
                 "--log-out", str(folder / "log.nc"), "--policy-out", str(folder / "policy.pt"),
                 "--no-progress"]) == 0
    return folder


def test_a_run_on_the_pair_is_evaluated_on_the_validation_sample_and_exports_the_pairs_policy(trained):
    log = load_netcdf(trained / "log.nc")
    assert list(log.eval_step.values) == [20, 40] and np.isfinite(log.eval_final_distance).all()
    spec = torch.load(trained / "policy.pt", weights_only=True)
    assert (spec["obs_dim"], spec["act_dim"]) == (6, 3)  # PA0, PA1 and the 50 kHz phase
    assert log.eval_action_mean.shape == (2, 3) and list(log.component.values) == ["pa0", "pa1", "phase1"]
    env = TwoBubblePositionVectorEnv(1, *two_bubble_config_objects(CONFIG))
    x0, x_target = training_configurations(env, 2)
    again = env.drawn_configurations(4, env.task.validation_seed)
    assert x0.shape == (4, 2) and np.array_equal(x0, again[0]) and np.array_equal(x_target, again[1])
    sample = fixed_sample(two_bubble_config_objects(CONFIG), 3, 2026)
    assert not np.isin(x0, sample.x0.values).any()  # the validation sample is not the judged one


def test_play_runs_the_policy_on_the_sample_and_refuses_one_of_other_spaces(trained, tmp_path, capsys):
    out = tmp_path / "play.nc"
    assert main(["two-bubbles", "play", "--config-json", json.dumps(CONFIG), "--policy", str(trained / "policy.pt"),
                 "--out", str(out), "--no-progress"]) == 0
    assert "of 3 configurations reached" in capsys.readouterr().out
    ds = load_netcdf(out)
    assert ds.sizes["config"] == 3 and ds.action.shape == (3, 2, 3) and (ds.steps <= 2).all()
    # shipped: the card scores the policy by its play of the sample
    assert main(["policy", "card", "--policy", str(trained / "policy.pt"), "--log", str(trained / "log.nc"),
                 "--grid", str(out), "--out", str(tmp_path / "pair_policy.json")]) == 0
    scored = json.loads((tmp_path / "pair_policy.json").read_text())["grid_evaluation"]
    assert (scored["points"], scored["max_steps"]) == (3, 2)
    assert scored["success_rate"] == pytest.approx(float(ds.success.mean()))
    # the page's table: one row a play
    capsys.readouterr()
    assert main(["two-bubbles", "table", "--play", f"policy={out}", "--play", f"again={out}"]) == 0
    lines = capsys.readouterr().out.splitlines()
    reached = int(ds.success.sum())
    assert len(lines) == 4 and lines[2].startswith(f"| policy | {reached} of 3 (") and lines[3].startswith("| again |")
    assert main(["two-bubbles", "table", "--play", str(out)]) == 2
    assert "expected NAME=FILE" in capsys.readouterr().err
    unphased = {**CONFIG, "two_bubbles": {"phase_control": False}}
    assert main(["two-bubbles", "play", "--config-json", json.dumps(unphased), "--policy",
                 str(trained / "policy.pt"), "--out", str(out), "--no-progress"]) == 2
    assert "the two-bubble task takes 6 and 2" in capsys.readouterr().err


def test_the_parts_of_a_sample_merge_into_the_whole_samples_play():
    objects = two_bubble_config_objects(CONFIG)
    sample = fixed_sample(objects, 3, 11)

    def push(obs, state):
        return np.column_stack([np.full(len(obs), 0.4), 0.3 * state["x_target"][:, 0] / 0.25, np.full(len(obs), 0.3)])

    whole = play(objects, push, sample, 2)
    parts = merged_parts([play(objects, push, sample.isel(config=part), 2) for part in (slice(0, 2), slice(2, 3))])
    for name in ("success", "steps", "x", "action", "coupling_share"):
        np.testing.assert_array_equal(parts[name].values, whole[name].values)
    assert parts.attrs["decisions"] == whole.attrs["decisions"]
    assert parts.attrs["coupling_matters_share"] == whole.attrs["coupling_matters_share"]


def test_the_pair_policys_card_names_both_bubbles_observations(trained):
    from bubblerep.agents.policy_card import policy_card

    card = policy_card(trained / "policy.pt", load_netcdf(trained / "log.nc"), None, "0000000")
    assert len(card["observation"]) == 6 and card["observation"][3].startswith("bubble b: ")
    assert card["network"]["action_high"] == [1.0, 1.0, 1.0] and "two_bubbles" in card["config"]
    assert card["network"]["action"][2].startswith("phase of the 50 kHz wave")
