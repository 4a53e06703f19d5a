"""The velocity-map experiment: its bookkeeping against direct runs, the optimum, the robustness means."""

import numpy as np
import pytest

from bubblerep.experiments.maps.settings import VelocityMapSettings
from bubblerep.experiments.maps.velocity_map import point_summary, resolve_backend, velocity_map
from bubblerep.params import ParameterError, Solver, System
from bubblerep.solvers.batch import solve_batch, solve_trajectory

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


def test_cpu_backend_on_an_8x8_grid_equals_single_trajectories():
    settings = VelocityMapSettings(pa0_points=8, pa1_points=8, pa_max_bar=0.7, backend="cpu")
    ds = velocity_map(System(), Solver(), STATE, np.array([0.1, 0.1]), 0.2, 4, settings, threads=2)
    for i, pa0 in enumerate(ds.pa0.values):
        for j, pa1 in enumerate(ds.pa1.values):
            single = solve_trajectory(System(), Solver(), STATE[:4], 4, pa0, pa1, tau0=STATE[4], h0_cycles=STATE[5])
            assert ds.x_final.values[i, j] == single.x_final
            assert ds.r_min.values[i, j] == single.r_min.min()


def test_a_failing_cell_is_reported_and_leaves_the_others_alone():
    settings = VelocityMapSettings(pa0_points=2, pa1_points=2, pa_max_bar=1.0, backend="cpu")
    tight = Solver(max_steps=100)  # enough for the undriven cell (h grows to h_max), not for 1 bar
    ds = velocity_map(System(), tight, STATE, np.array([0.0, 0.0]), 0.2, 2, settings, threads=2)
    free = velocity_map(System(), Solver(), STATE, np.array([0.0, 0.0]), 0.2, 2, settings, threads=2)
    failed = ds.status.values != 0
    assert failed.any() and not failed[0, 0] and ds.attrs["failed"] == failed.sum()
    assert np.isnan(ds.velocity.values[failed]).all()
    np.testing.assert_array_equal(ds.velocity.values[~failed], free.velocity.values[~failed])


def test_fig7_renders_from_small_maps(small_map, tmp_path):
    from bubblerep.plots import fig7
    from bubblerep.plots.style import save_figure

    paths = save_figure(fig7.plot([small_map] * 4), tmp_path / "f7", dpi=50)
    assert all(p.stat().st_size > 1000 for p in paths)


def test_the_map_starts_from_the_state_in_the_evaluation_output(tmp_path):
    import xarray as xr

    from bubblerep.cli import main
    from bubblerep.io import load_netcdf, write_netcdf

    states = np.array([[1.0, 0.0, 0.05, 0.0, 0.0, 1e-4], [1.01, 0.02, 0.07, 1e-5, 50.0, 3e-3]])
    case = xr.Dataset({"point_state": (("point", "state"), states),
                       "point_action": (("point", "component"), np.array([[0.5, 0.0], [0.3, 0.2]]))},
                      coords={"point": [1, 2]},
                      attrs={"x0": 0.05, "x_target": 0.25, "tolerance": 0.01, "step_cycles": 3, "max_steps": 60})
    write_netcdf(case, tmp_path / "case.nc")
    config = '{"velocity_map": {"pa0_points": 2, "pa1_points": 2, "backend": "cpu"}}'
    assert main(["velocity-map", "--case-study", str(tmp_path / "case.nc"), "--point", "2", "--config-json", config,
                 "--threads", "1", "--no-progress", "--out", str(tmp_path / "p2.nc")]) == 0
    ds = load_netcdf(tmp_path / "p2.nc")
    np.testing.assert_array_equal(ds.attrs["state"], states[1])
    np.testing.assert_array_equal(ds.attrs["agent_pa_bar"], [0.3, 0.2])
    direct = solve_trajectory(System(), Solver(), states[1, :4], 3, 0.3, 0.2, tau0=50.0, h0_cycles=3e-3)
    assert ds.attrs["agent_velocity"] == pytest.approx((direct.x_final - 0.07) / 3, rel=1e-12)
    assert main(["velocity-map", "--case-study", str(tmp_path / "case.nc"), "--point", "3", "--config-json", config,
                 "--out", str(tmp_path / "p3.nc")]) == 2
