"""The controllers and the evaluation stage: directions, map bookkeeping, the case-study points."""

import numpy as np
import pytest

from bubblerep.controllers import ConstantPush, DirectSearch, LinearFeedback, PolicyController
from bubblerep.envs.settings import EnvSettings
from bubblerep.experiments.evaluate.evaluation import case_study, make_controller, push_scan
from bubblerep.experiments.evaluate.evaluation_map import evaluation_map
from bubblerep.experiments.evaluate.settings import EvaluationSettings
from bubblerep.params import Solver, System
from bubblerep.solvers.batch import solve_batch

SMALL = EvaluationSettings(map_points=3, max_steps=3, push_pa_start_bar=0.14, push_pa_stop_bar=0.3,
                           push_pa_steps=2, push_max_steps=3, search_candidates=3, search_map_points=3,
                           case_max_steps=4)


def state(x, target):
    x = np.atleast_1d(np.asarray(x, float))
    return {"y": np.stack([np.ones_like(x), 0 * x, x, 0 * x], axis=1), "tau": 0 * x, "h": 0 * x + 1e-4,
            "x_target": np.broadcast_to(np.asarray(target, float), x.shape).copy()}


def test_linear_feedback_directions_at_hand_checked_positions():
    lin = LinearFeedback(System(), (0.2, 0.1), step_cycles=50, tolerance_over_lambda=0.01)
    # below the f1 antinode (0.125) both antinodes attract upward; far from the target: both at their limits
    np.testing.assert_allclose(lin(None, state(0.06, 0.24)), [[0.2, 0.1]])
    # between 0.125 and 0.25 f1 pulls back to 0.125, f0 up to 0.25: up needs f0 alone, down f1 alone
    up, down = lin(None, state([0.2, 0.2], [0.24, 0.13]))
    assert up[0] > 0 and up[1] == 0 and down[0] == 0 and down[1] > 0
    # within the tolerance: hold (no force)
    np.testing.assert_array_equal(lin(None, state(0.2, 0.205)), [[0.0, 0.0]])


def test_linear_feedback_does_not_overshoot_in_linear_theory():
    from bubblerep.physics.linear import drift_lambda_per_cycle

    lin = LinearFeedback(System(), (0.2, 0.1), step_cycles=50, tolerance_over_lambda=1e-4)
    far, near = lin(None, state([0.2, 0.2], [0.24, 0.2003]))
    assert drift_lambda_per_cycle(System(), 0.2, *far) * 50 > 0.0003  # at the limit it would overshoot...
    assert drift_lambda_per_cycle(System(), 0.2, *near) * 50 == pytest.approx(0.0003, rel=1e-9)  # ...so it lands


def test_constant_push_uses_the_component_pointing_to_the_target():
    push = ConstantPush(System(), 0.5)
    pa = push(None, state([0.2, 0.2, 0.1], [0.24, 0.13, 0.2]))
    np.testing.assert_array_equal(pa[0], [0.5, 0.0])   # up from 0.2: f0 only
    np.testing.assert_array_equal(pa[1], [0.0, 0.5])   # down from 0.2: f1 only
    assert (pa[2] == [0.0, 0.5]).all()                  # below 0.125 both push up: f1 is faster (near resonance)


def test_the_single_component_push_uses_its_component_alone_and_only_toward_the_target():
    f0 = ConstantPush(System(), 0.5, rule="single_component", component="f0")
    # x = 0.05, 0.1, 0.2 toward 0.25 (the f0 antinode: f0 pulls there from the whole window), 0.2 -> 0.1 (away)
    pa = f0(None, state([0.05, 0.1, 0.2, 0.2], [0.25, 0.25, 0.24, 0.1]))
    np.testing.assert_array_equal(pa, [[0.5, 0.0], [0.5, 0.0], [0.5, 0.0], [0.0, 0.0]])
    f1 = ConstantPush(System(), 0.3, rule="single_component", component="f1")
    # f1's antinode at 0.125: it pulls up below it, down above it
    pa = f1(None, state([0.1, 0.1, 0.2, 0.2], [0.12, 0.06, 0.13, 0.24]))
    np.testing.assert_array_equal(pa, [[0.0, 0.3], [0.0, 0.0], [0.0, 0.3], [0.0, 0.0]])
    with pytest.raises(ValueError, match="rule"):
        ConstantPush(System(), 0.5, rule="both")
    with pytest.raises(ValueError, match="component"):
        ConstantPush(System(), 0.5, rule="single_component", component="f2")


def test_zero_amplitudes_succeed_only_where_x0_is_the_target():
    env = EnvSettings()
    ds = evaluation_map(lambda obs, s: np.zeros((len(obs), 2)), System(), Solver(), env, 3, 2)
    np.testing.assert_array_equal(ds.success.values, np.eye(3, dtype=np.int8))
    np.testing.assert_array_equal(ds.steps.values, np.where(np.eye(3), 1, -1))
    assert ds.attrs["success_rate"] == pytest.approx(1 / 3)


class CountingOracle:
    """Linear feedback (it reads the target) that counts how often each environment asks it."""

    name = "oracle"

    def __init__(self, n, tolerance):
        self.inner = LinearFeedback(System(), (0.2, 0.1), 50, tolerance)
        self.count = np.zeros(n, int)

    def __call__(self, obs, s):
        self.count[s["rows"]] += 1
        return self.inner(obs, s)


def test_map_steps_equal_the_oracles_own_count():
    env = EnvSettings()
    oracle = CountingOracle(9, env.success_tolerance_over_lambda)
    ds = evaluation_map(oracle, System(), Solver(), env, 3, 3)
    own = oracle.count.reshape(3, 3)
    np.testing.assert_array_equal(np.where(ds.success.values == 1, ds.steps.values, 3), own)
    assert ds.attrs["controller"] == "oracle" and ds.attrs["decisions"] == own.sum()
    assert ds.success.values.diagonal().all() and (own.diagonal() == 1).all()


@pytest.fixture(scope="module")
def tiny_policy():
    import torch

    from bubblerep.agents.networks import Actor

    torch.manual_seed(0)
    actor = Actor(3, 2, (8,), "tanh", [0.0, 0.0], [1.0, 1.0])
    return PolicyController(lambda obs: actor(torch.as_tensor(np.asarray(obs, np.float32))).detach().numpy())


@pytest.mark.parametrize("name", ["policy", "constant_push", "linear_feedback", "direct_search"])
def test_every_controller_on_a_3x3_map(name, tiny_policy):
    system, solver, env = System(), Solver(), EnvSettings()
    controller = make_controller(name, system, solver, env, SMALL, policy=tiny_policy.policy, push_amplitude_bar=0.14,
                                 threads=2)
    points = SMALL.search_map_points if name == "direct_search" else SMALL.map_points
    ds = evaluation_map(controller, system, solver, env, points, SMALL.max_steps)
    assert dict(ds.sizes) == {"x0": 3, "x_target": 3} and ds.attrs["controller"] == name
    if name != "policy":  # (an untrained policy may push away) x0 = x_T: a baseline holds, done in one step
        assert ds.success.values.diagonal().all()
    assert ((ds.steps.values > 0) == (ds.success.values == 1)).all() and ds.attrs["seconds_per_decision"] > 0
    if name == "direct_search":
        assert ds.attrs["success_rate"] > 1 / 3  # the one-step search reaches some off-diagonal targets
        # the pipeline runs its stages on one thread on 2 cores (stage_threads): the same numbers
        one = evaluation_map(make_controller(name, system, solver, env, SMALL, threads=1), system, solver, env,
                             points, SMALL.max_steps)
        for var in ds.data_vars:
            np.testing.assert_array_equal(one[var].values, ds[var].values, err_msg=var)


def test_direct_search_picks_the_candidate_landing_closest():
    system, solver = System(), Solver()
    search = DirectSearch(system, solver, 3, (0.0, 1.0), step_cycles=50, threads=2)
    s = state(0.06, 0.09)
    choice = search(None, s)[0]
    ends = solve_batch(system, solver, search.grid[:, 0], search.grid[:, 1], np.repeat(s["y"], 9, axis=0), 50, 0,
                       threads=2).state[:, 2]
    assert tuple(choice) == tuple(search.grid[np.argmin(np.abs(ends - 0.09))])
    assert search.decisions == 1 and search.seconds_per_decision > 0


def test_push_scan_and_case_study_points_are_the_step_starts(tiny_policy):
    system, solver, env = System(), Solver(), EnvSettings()
    scan = push_scan(system, solver, env, SMALL)
    assert scan.sizes["amplitude"] == 2 and np.isfinite(scan.attrs["push_amplitude_bar"])
    assert scan.rule.values.tolist() == ["faster_component", "single_component"]
    for rule in scan.rule.values:  # each rule's fastest is the least of its own arriving cycles
        cycles = scan.cycles.sel(rule=rule).values
        assert int(scan.fastest_cycles.sel(rule=rule)) == (cycles[cycles > 0].min() if (cycles > 0).any() else -1)
    controllers = {name: make_controller(name, system, solver, env, SMALL, policy=tiny_policy.policy,
                                         push_amplitude_bar=scan.attrs["push_amplitude_bar"], threads=2)
                   for name in ("policy", "linear_feedback")}
    case = case_study(controllers, system, solver, env, SMALL)
    assert list(case.controller.values) == ["policy", "linear_feedback"]
    assert (case.seconds_per_decision.values > 0).all()
    actions = case.pa.sel(controller="policy").values
    n_steps = int(np.isfinite(actions[:, 0]).sum())
    assert case.point_step.values.tolist() == [1, 2, 3, n_steps]
    # a straight run with the recorded actions passes through each point's state
    y = np.array([[1.0, 0.0, SMALL.case_x0_over_lambda, 0.0]])
    tau, h = np.zeros(1), np.full(1, solver.h_init_cycles)
    for step in range(1, n_steps + 1):
        for k in np.flatnonzero(case.point_step.values == step):
            np.testing.assert_array_equal(case.point_state.values[k], np.concatenate([y[0], tau, h]))
            np.testing.assert_array_equal(case.point_action.values[k], actions[step - 1])
        run = solve_batch(system, solver, actions[step - 1, 0], actions[step - 1, 1], y, 50, 0, tau0=tau, h0_cycles=h,
                          threads=1)
        y, tau, h = run.state, run.tau, run.h_next_cycles


def test_constant_push_with_one_amplitude_per_environment_follows_the_rows_asked():
    from bubblerep.agents.evaluate import evaluate_pairs
    from bubblerep.envs.vector_env import BubblePositionVectorEnv

    push = ConstantPush(System(), [0.1, 0.2, 0.3])
    s = state([0.2, 0.2], [0.24, 0.24])
    s["rows"] = np.array([0, 2])
    np.testing.assert_array_equal(push(None, s), [[0.1, 0.0], [0.3, 0.0]])
    # the first episode ends at once (x0 = x_T), the second goes on with its own amplitude
    env = BubblePositionVectorEnv(1, System(), Solver(), EnvSettings())
    res = evaluate_pairs(ConstantPush(System(), [0.14, 0.3]), env, [0.1, 0.1], [0.1, 0.2], 3)
    assert res.steps.tolist() == [1, 3] and res.success.tolist() == [True, False]
    np.testing.assert_array_equal(res.actions[1, :, 0], [0.0, 0.0, 0.0])  # both push up from 0.1; f1 is faster
    np.testing.assert_allclose(res.actions[1, :, 1], [0.3, 0.3, 0.3], rtol=1e-6)  # at its own 0.3 bar
