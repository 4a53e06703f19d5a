"""The two-bubble direct search: its choice is the candidate whose step the environment rewards most (checked by
stepping the environment once per candidate), and looking two steps ahead costs m more simulations per first step
that goes on."""

import numpy as np
from gymnasium.vector import AutoresetMode

from bubblerep.controllers.two_bubble_search import TwoBubbleDirectSearch
from bubblerep.envs import two_bubble_config_objects
from bubblerep.envs.two_bubble_env import TwoBubblePositionVectorEnv

CONFIG = {"env": {"step_cycles": 5, "success_reward": 100.0, "failure_penalty": -100.0},
          "two_bubbles": {"targets": "uniform"}}
OBJECTS = two_bubble_config_objects(CONFIG)


def _env(n):
    env = TwoBubblePositionVectorEnv(n, *OBJECTS, autoreset_mode=AutoresetMode.DISABLED)
    obs, _ = env.reset(seed=3, options={"x0": (0.12, 0.15), "x_target": (0.125, 0.16)})
    return env, obs


def test_the_search_takes_the_candidate_the_environment_rewards_most():
    search = TwoBubbleDirectSearch(*OBJECTS, candidates=3, threads=1)
    env, obs = _env(1)
    choice = search(obs, env.simulation_state())
    trial, _ = _env(len(search.grid))  # every candidate from the same state, one environment each
    rewards = trial.step(search.actions)[1]
    assert np.array_equal(choice[0], search.actions[np.argmax(rewards)])
    assert search.decisions == 1 and search.simulations == 9 and search.seconds > 0


def test_two_steps_ahead_cost_m_plus_m_per_going_candidate_and_keep_a_candidate_of_the_grid():
    """m first steps, then m second steps after each first step that did not end the episode (m^2 at most)."""
    search = TwoBubbleDirectSearch(*OBJECTS, candidates=2, lookahead=2, threads=1)
    env, obs = _env(1)
    choice = search(obs, env.simulation_state())
    trial, _ = _env(len(search.grid))
    going = np.count_nonzero(~trial.step(search.actions)[2])
    assert going > 0 and search.simulations == 4 + 4 * going
    assert any(np.array_equal(choice[0], row) for row in search.actions)


def test_the_search_command_plays_the_fixed_sample_and_writes_its_episodes(tmp_path, capsys):
    import json

    from bubblerep.cli import main
    from bubblerep.io import load_netcdf

    config = {**CONFIG, "two_bubbles_study": {"sample_size": 3, "search_max_steps": 2, "search_candidates": 2}}
    assert main(["two-bubbles", "search", "--config-json", json.dumps(config), "--out", str(tmp_path / "s.nc"),
                 "--no-progress"]) == 0
    assert "of 3 configurations reached" in capsys.readouterr().out
    ds = load_netcdf(tmp_path / "s.nc")
    assert ds.sizes["config"] == 3 and ds.x.shape == (3, 3, 2) and ds.action.shape == (3, 2, 2)
    assert (ds.steps <= 2).all() and ds.attrs["simulations_per_decision"] == 4
    assert np.array_equal(ds.x[:, 0].values, ds.x0.values)  # step 0 is the start
    again = TwoBubblePositionVectorEnv(3, *OBJECTS).reset(seed=2026)[1]  # the sample is the env's draw
    assert np.array_equal(ds.x_target.values, again["x_target"])


def test_the_coupling_share_of_a_step_is_measured_against_the_same_step_uncoupled():
    """The task's pair driven at 0.3 bar on both components: the coupling moves the bubbles too (a share above
    1e-3 of a displacement); with the coupling off in the task the steps are the uncoupled ones (share 0)."""
    from bubblerep.experiments.two_bubbles.sample import fixed_sample, play

    for coupled, check in ((True, lambda s: np.nanmax(s) > 1e-3), (False, lambda s: np.nanmax(s) < 1e-9)):
        config = {**CONFIG, "two_bubbles": {**CONFIG["two_bubbles"], "coupled": coupled}}
        objects = two_bubble_config_objects(config)
        sample = fixed_sample(objects, 2, 5)
        result = play(objects, lambda obs, state: np.full((len(obs), 2), 0.3), sample, 2)
        assert check(result.coupling_share.values), result.coupling_share.values
        assert 0.0 <= result.attrs["coupling_matters_share"] <= 1.0


def test_with_phase_control_the_search_tries_every_phase():
    config = {**CONFIG, "two_bubbles": {**CONFIG["two_bubbles"], "phase_control": True}}
    objects = two_bubble_config_objects(config)
    search = TwoBubbleDirectSearch(*objects, candidates=2, phases=3, threads=1)
    env = TwoBubblePositionVectorEnv(1, *objects, autoreset_mode=AutoresetMode.DISABLED)
    obs, _ = env.reset(seed=3, options={"x0": (0.12, 0.15), "x_target": (0.125, 0.16)})
    choice = search(obs, env.simulation_state())
    assert search.simulations == 12 and choice.shape == (1, 3)
    assert set(np.round(search.actions[:, 2], 6)) == set(np.round(np.arange(3) / 3, 6))
