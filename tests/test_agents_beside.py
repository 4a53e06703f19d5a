"""Figs. 6-7 for the agents study's pick beside the paper's agent: each policy's case-study ensemble with its
trajectories and its first action at point 1 (the velocity map's own computation), and the figure."""

import numpy as np

from bubblerep.agents.policy import load_policy
from bubblerep.config import validate_config
from bubblerep.experiments.agents.beside import case_studies
from bubblerep.experiments.maps.settings import VelocityMapSettings
from bubblerep.experiments.maps.velocity_map import velocity_map, velocity_summary

CFG = validate_config({"evaluation": {"case_max_steps": 3, "case_ensemble_members": 2}})


def test_each_policy_plays_the_case_ensemble_and_its_point1_action_is_the_maps():
    from bubblerep.plots.agents_beside import plot

    seeds = {f"seed{k}": load_policy(f"models/case_study_seed{k}.pt") for k in (1, 2)}
    settings = {name: (policy, policy.observation_settings(CFG.env)) for name, policy in seeds.items()}
    case = case_studies(settings, CFG.system, CFG.solver, CFG.evaluation)
    assert case.sizes == {"policy": 2, "member": 2, "cycle": 150, "step": 3, "component": 2}
    assert (np.abs(case.x_cycles.isel(cycle=0) - CFG.evaluation.case_x0_over_lambda) < 1e-3).all()
    start = np.array([1.0, 0.0, CFG.evaluation.case_x0_over_lambda, 0.0, 0.0, CFG.solver.h_init_cycles])
    first = case.point1_action_bar.sel(policy="seed1").values
    np.testing.assert_allclose(first, seeds["seed1"](np.float32([0.25, 0.05, 0.05]) * 4)[:2], atol=1e-6)
    grid = VelocityMapSettings.from_dict({"pa0_points": 2, "pa1_points": 2, "backend": "cpu"})
    point1 = velocity_map(CFG.system, CFG.solver, start, first, CFG.evaluation.case_x_target_over_lambda,
                          CFG.env.step_cycles, grid)
    assert float(case.point1_velocity.sel(policy="seed1")) == np.float64(velocity_summary(point1).agent_velocity)
    fig = plot(case, point1)
    assert len(fig.axes) == 4  # the ensembles, the amplitudes, the map and its colour bar
