"""The integrator core (both methods) and its drivers: accuracy against references, failure statuses,
batch consistency. Every test taking ``solver`` runs for RKCK45 and for DOP853."""

import math

import numpy as np
import pytest

from bubblerep.params import InitialState, ParameterError, Solver, System
from bubblerep.solvers.batch import solve_batch, solve_trajectory
from bubblerep.solvers.reference import solve_trajectory_lsoda
from bubblerep.solvers.status import Status

METHODS = ("rkck45", "dop853")


@pytest.fixture(params=METHODS, scope="module")
def solver(request):
    return Solver(method=request.param)


def rest(x):
    return np.array([1.0, 0.0, x, 0.0])


@pytest.mark.parametrize("x0", [0.05, 0.15])
def test_core_matches_lsoda_in_the_regular_regime(system, solver, x0):
    rk = solve_trajectory(system, solver, InitialState(x_over_lambda=x0), 50, 0.2, 0.0)
    ref = solve_trajectory_lsoda(system, solver, InitialState(x_over_lambda=x0), 50, 0.2, 0.0)
    assert rk.ok and ref.ok
    assert abs(rk.x_final - ref.x_final) < 1e-9
    np.testing.assert_allclose(rk.x_mean, ref.x_mean, rtol=0, atol=1e-9)
    assert abs(rk.state[0] - ref.state[0]) < 1e-6
    # a real drift happened (the comparison is not between two bubbles at rest)
    assert abs(rk.x_final - x0) > 1e-4


@pytest.mark.parametrize("method", METHODS)
def test_converges_with_tolerance(system, method):
    """Global error shrinks with the tolerance: 1e-8 is worse than 1e-10 against 1e-12."""
    def x_final(tol):
        solver = Solver(method=method, atol=tol, rtol=tol, h_min_cycles=1e-14)
        return solve_trajectory(system, solver, rest(0.1), 20, 0.5, 0.3).x_final
    reference = x_final(1e-12)
    assert abs(x_final(1e-10) - reference) < abs(x_final(1e-8) - reference)
    assert abs(x_final(1e-10) - reference) < 1e-9


def test_drag_only_decay_is_exponential(system, solver):
    """No sound field, initial translational speed: Levich drag gives x' = x'_0 exp(-Dt tau)."""
    from bubblerep.physics.model import DRAG, coefficients

    initial = InitialState(x_over_lambda=0.1, x_velocity_m_s=0.01)
    y0 = initial.dimensionless(system)
    traj = solve_trajectory(system, solver, initial, 3, 0.0, 0.0)
    dt = coefficients(system, 0.0, 0.0)[DRAG]
    expected = 0.1 + y0[3] * (1.0 - math.exp(-dt * 3)) / dt
    assert traj.ok
    assert traj.x_final == pytest.approx(expected, rel=1e-6)
    assert traj.state[3] == pytest.approx(y0[3] * math.exp(-dt * 3), rel=1e-5)


def test_rest_without_driving_stays_at_rest(system, solver):
    traj = solve_trajectory(system, solver, rest(0.2), 5, 0.0, 0.0)
    np.testing.assert_allclose(traj.state, rest(0.2), atol=1e-12)
    np.testing.assert_allclose(traj.x_mean, 0.2, atol=1e-12)


def test_cycle_means_match_the_analytic_drag_decay(system, solver):
    """The integral component gives cycle means exact to tolerance: mean of x0 + v0 (1 - e^(-Dt tau)) / Dt."""
    from bubblerep.physics.model import DRAG, coefficients

    initial = InitialState(x_over_lambda=0.1, x_velocity_m_s=0.01)
    v0 = initial.dimensionless(system)[3]
    dt = coefficients(system, 0.0, 0.0)[DRAG]
    traj = solve_trajectory(system, solver, initial, 4, 0.0, 0.0)
    k = np.arange(4)
    expected = 0.1 + v0 / dt * (1.0 - (np.exp(-dt * k) - np.exp(-dt * (k + 1))) / dt)
    np.testing.assert_allclose(traj.x_mean, expected, rtol=1e-9)


def test_batch_equals_single_runs_and_is_thread_independent(system, solver):
    pa0 = np.array([0.2, 0.5, 0.3, 0.8])
    pa1 = np.array([0.0, 0.3, 0.1, 0.2])
    y0 = np.stack([rest(x) for x in (0.05, 0.1, 0.15, 0.2)])
    one = solve_batch(system, solver, pa0, pa1, y0, 6, 4, threads=1)
    two = solve_batch(system, solver, pa0, pa1, y0, 6, 4, threads=2, chunk_cycles=4)
    for name in ("state", "x_mean", "r_min", "r_max", "accepted_steps", "rejected_steps", "status"):
        np.testing.assert_array_equal(getattr(one, name), getattr(two, name), err_msg=name)
    for i in range(4):
        single = solve_trajectory(system, solver, y0[i], 6, pa0[i], pa1[i], n_record=4)
        np.testing.assert_array_equal(single.state, one.state[i])
        np.testing.assert_array_equal(single.x_mean, one.x_mean[i])
        assert single.accepted_steps == one.accepted_steps[i]


def test_per_row_radii_equal_single_runs_of_systems_at_those_radii(system, solver):
    radii = np.array([54.0, 57.0, 60.0, 63.0, 66.0])
    y0 = np.stack([rest(0.12)] * radii.size)  # one state, one action: the radius alone tells the rows apart
    batch = solve_batch(system, solver, 0.5, 0.3, y0, 4, 4, threads=2, radius_um=radii)
    for i, radius in enumerate(radii):
        alone = solve_trajectory(System.from_dict({"bubble": {"equilibrium_radius_um": float(radius)}}), solver,
                                 y0[i], 4, 0.5, 0.3)
        np.testing.assert_array_equal(alone.state, batch.state[i])
        np.testing.assert_array_equal(alone.x_mean, batch.x_mean[i])
        assert alone.accepted_steps == batch.accepted_steps[i]
    assert len({tuple(row) for row in batch.state}) == radii.size  # and the radii do matter
    default = solve_batch(system, solver, 0.5, 0.3, y0[:1], 4, 4, threads=1)
    np.testing.assert_array_equal(default.state, batch.state[2:3])  # 60 um is the system's own
    with pytest.raises(ParameterError, match="radius_um"):
        solve_batch(system, solver, 0.5, 0.3, y0[:1], 4, radius_um=-1.0)


def test_identical_rows_are_integrated_once_with_the_same_result(system, solver, monkeypatch):
    import bubblerep.solvers.batch as batch

    pa0, pa1 = np.array([0.2, 0.5]), np.array([0.0, 0.3])
    y0 = np.stack([rest(x) for x in (0.05, 0.1)])
    distinct = solve_batch(system, solver, pa0, pa1, y0, 6, 4, threads=1)
    rows_integrated = []
    runner = batch._rows_runner("cpu")
    monkeypatch.setattr(batch, "_rows_runner", lambda backend: lambda y, *a: (rows_integrated.append(len(y)),
                                                                              runner(y, *a)))
    order = np.array([1, 0, 1, 1, 0])
    repeated = solve_batch(system, solver, pa0[order], pa1[order], y0[order], 6, 4, threads=1)
    assert rows_integrated == [2]
    for name in ("state", "tau", "h_next_cycles", "x_mean", "r_min", "r_max", "accepted_steps", "status"):
        np.testing.assert_array_equal(getattr(repeated, name), getattr(distinct, name)[order], err_msg=name)
    # a row differing in one input (here the step proposal) is its own problem
    rows_integrated.clear()
    solve_batch(system, solver, pa0[[0, 0]], pa1[[0, 0]], y0[[0, 0]], 6, 4, h0_cycles=[1e-4, 2e-4], threads=1)
    assert rows_integrated == [2]


@pytest.mark.parametrize("chunk", [1, 2, 3, 5])
def test_chunking_changes_nothing_even_before_the_recorded_cycles(system, solver, chunk):
    y0 = np.stack([rest(x) for x in (0.07, 0.17)])
    whole = solve_batch(system, solver, [0.3, 0.6], 0.2, y0, 9, 3, threads=1)
    chunked = solve_batch(system, solver, [0.3, 0.6], 0.2, y0, 9, 3, threads=1, chunk_cycles=chunk)
    for name in ("state", "x_mean", "r_min", "r_max", "accepted_steps", "status"):
        np.testing.assert_array_equal(getattr(whole, name), getattr(chunked, name), err_msg=name)
    assert np.isfinite(chunked.x_mean).all()


def test_continuing_from_a_result_equals_one_long_run(system, solver):
    """The state, phase and step proposal carry over (as between environment steps)."""
    first = solve_trajectory(system, solver, rest(0.12), 3, 0.4, 0.2)
    second = solve_trajectory(system, solver, first.state, 2, 0.4, 0.2, tau0=first.tau,
                              h0_cycles=first.h_next_cycles)
    straight = solve_trajectory(system, solver, rest(0.12), 5, 0.4, 0.2)
    np.testing.assert_array_equal(second.state, straight.state)
    np.testing.assert_array_equal(np.concatenate([first.x_mean, second.x_mean]), straight.x_mean)


def test_failures_are_statuses_and_leave_neighbours_alone(system, solver):
    y0 = np.stack([rest(0.1), rest(0.1), rest(0.1), [np.nan, 0.0, 0.1, 0.0]])
    pa0 = [0.3, 1.0e5, 0.3, 0.3]  # an absurd amplitude (100 kbar): a violent collapse
    tiny_budget = Solver(method=solver.method, max_steps=100)
    result = solve_batch(system, solver, pa0, 0.1, y0, 4, threads=2)
    assert Status(result.status[0]) == Status.OK and Status(result.status[2]) == Status.OK
    assert Status(result.status[1]) in (Status.STEP_UNDERFLOW, Status.MAX_STEPS)
    assert Status(result.status[3]) == Status.NONFINITE
    assert result.n_failed == 2
    alone = solve_trajectory(system, solver, rest(0.1), 4, 0.3, 0.1)
    np.testing.assert_array_equal(result.state[0], alone.state)
    np.testing.assert_array_equal(result.x_mean[2], alone.x_mean)
    # failed runs: records from the failure on are NaN, flagged by the status, never silently
    assert np.isnan(result.x_mean[1, -1]) and np.isnan(result.x_mean[3]).all()

    budget = solve_batch(system, tiny_budget, [0.3, 0.3], 0.1, y0[:2], 4)
    assert list(budget.status) == [Status.MAX_STEPS] * 2
    assert np.all(budget.accepted_steps + budget.rejected_steps == 100)


def test_bad_batch_inputs_are_errors(system, solver):
    with pytest.raises(ParameterError, match="y0"):
        solve_batch(system, solver, 0.1, 0.1, np.zeros((3, 3)), 2)
    with pytest.raises(ParameterError, match="n_record"):
        solve_batch(system, solver, 0.1, 0.1, rest(0.1)[None], 2, 3)
    with pytest.raises(ParameterError, match="pa0_bar"):
        solve_batch(system, solver, [0.1, 0.2], 0.1, rest(0.1)[None], 2)
    with pytest.raises(ParameterError, match="backend"):
        solve_batch(system, solver, 0.1, 0.1, rest(0.1)[None], 2, backend="opencl")


# the regular cases of the solver benchmark: 50 cycles (one environment step) from rest
REGULAR_CASES = [(0.2, 0.0, 0.05), (0.2, 0.0, 0.15), (0.5, 0.3, 0.05), (0.5, 0.3, 0.15), (1.0, 0.8, 0.05)]


def test_dop853_agrees_with_rkck45_and_with_lsoda_at_tight_tolerance(system):
    pa0, pa1, x0 = (np.array(v) for v in zip(*REGULAR_CASES))
    y0 = np.stack([rest(x) for x in x0])
    runs = {m: solve_batch(system, Solver(method=m), pa0, pa1, y0, 50, 50, threads=2) for m in METHODS}
    assert (runs["dop853"].status == Status.OK).all()
    np.testing.assert_allclose(runs["dop853"].state[:, 2], runs["rkck45"].state[:, 2], rtol=0, atol=1e-9)
    np.testing.assert_allclose(runs["dop853"].x_mean, runs["rkck45"].x_mean, rtol=0, atol=1e-9)
    # fewer steps per cycle: the point of the method
    assert (runs["dop853"].accepted_steps * 3 < runs["rkck45"].accepted_steps).all()
    tight = Solver(method="dop853", atol=1e-12, rtol=1e-12, h_min_cycles=1e-14)
    dop = solve_trajectory(system, tight, rest(0.05), 50, 0.5, 0.3)
    ref = solve_trajectory_lsoda(system, tight, rest(0.05), 50, 0.5, 0.3)
    assert abs(dop.x_final - ref.x_final) < 1e-9
    np.testing.assert_allclose(dop.x_mean, ref.x_mean, rtol=0, atol=1e-9)


def test_rhs_evaluations_count_the_kept_first_stage(system):
    traj = solve_trajectory(system, Solver(method="dop853"), rest(0.1), 2, 0.5, 0.3)
    assert traj.rejected_steps > 0
    assert traj.rhs_evaluations == 12 * traj.accepted_steps + 11 * traj.rejected_steps
