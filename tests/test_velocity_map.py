"""The velocity-map experiment: its bookkeeping against direct runs, the optimum, the robustness means."""

import numpy as np
import pytest

from bubblerep.experiments.settings import VelocityMapSettings
from bubblerep.experiments.velocity_map import point_summary, resolve_backend, velocity_map
from bubblerep.params import ParameterError, Solver, System
from bubblerep.solvers.batch import solve_batch

STATE = np.array([1.0, 0.0, 0.1, 0.0, 0.0, 1e-4])


@pytest.fixture(scope="module")
def small_map():
    settings = VelocityMapSettings(pa0_points=4, pa1_points=3, pa_max_bar=0.6, backend="cpu", neighbourhood_bar=0.2)
    return velocity_map(System(), Solver(), STATE, np.array([0.35, 0.1]), 0.2, 10, settings, threads=2)


def test_cells_are_one_step_from_the_state(small_map):
    ds = small_map
    pa0, pa1 = 0.4, 0.3  # one grid cell
    run = solve_batch(System(), Solver(), pa0, pa1, STATE[None, :4], 10, 10, tau0=STATE[4], h0_cycles=STATE[5])
    cell = ds.sel(pa0=pa0, pa1=pa1, method="nearest")
    assert float(cell.x_final) == run.state[0, 2]
    assert float(cell.velocity) == pytest.approx((run.state[0, 2] - 0.1) / 10, rel=1e-12)
    assert float(cell.velocity_m_s) == pytest.approx(float(cell.velocity) * 1500.0)
    assert float(cell.r_max) == run.r_max.max() and int(cell.status) == 0


def test_agent_velocity_is_its_own_simulation_and_the_optimum_is_the_fastest_toward_the_target(small_map):
    ds = small_map
    run = solve_batch(System(), Solver(), 0.35, 0.1, STATE[None, :4], 10, 10, tau0=STATE[4], h0_cycles=STATE[5])
    assert ds.attrs["agent_velocity"] == pytest.approx((run.state[0, 2] - 0.1) / 10, rel=1e-12)
    best = np.unravel_index(np.nanargmax(ds.velocity.values), ds.velocity.shape)  # target above: max velocity
    np.testing.assert_array_equal(ds.attrs["optimum_pa_bar"], [ds.pa0.values[best[0]], ds.pa1.values[best[1]]])
    assert ds.attrs["optimum_velocity"] == ds.velocity.values[best]


def test_neighbourhood_means_by_hand(small_map):
    ds = small_map
    near = (np.abs(ds.pa0.values[:, None] - 0.35) <= 0.2) & (np.abs(ds.pa1.values[None, :] - 0.1) <= 0.2)
    assert ds.attrs["agent_neighbourhood_velocity"] == pytest.approx(ds.velocity.values[near].mean())
    table = point_summary([ds, ds])
    assert table["point"].tolist() == [1, 2] and table.loc[0, "agent_over_optimum"] <= 1.0


def test_a_target_below_flips_the_optimum():
    settings = VelocityMapSettings(pa0_points=3, pa1_points=3, pa_max_bar=0.3, backend="cpu")
    down = velocity_map(System(), Solver(), STATE, np.array([0.1, 0.1]), 0.06, 5, settings, threads=1)
    best = np.unravel_index(np.nanargmin(down.velocity.values), down.velocity.shape)
    np.testing.assert_array_equal(down.attrs["optimum_pa_bar"], [down.pa0.values[best[0]], down.pa1.values[best[1]]])


def test_backend_choice():
    assert resolve_backend("cpu") == "cpu"
    with pytest.raises(ParameterError, match="velocity_map.backend"):
        VelocityMapSettings(backend="opencl")
