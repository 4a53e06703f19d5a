"""The tables a publish derives from a run's datasets too large to commit: Fig. 2's ends, the case study's
steps, the linear comparison, the integrators' maps, the radius study's velocity maps."""

import csv
import io

import numpy as np
import xarray as xr

from bubblerep.experiments.publish.derived import (
    CASE_STUDY_COLUMNS,
    DRIFT_COLUMNS,
    RADIUS_COLUMNS,
    bifurcation_ends_csv,
    case_study_steps_csv,
    derived_tables,
    integrators_csv,
    linear_drift_csv,
    linear_push_csv,
    push_map_summary_csv,
    velocity_by_radius_csv,
)


def _case_study(step_cycles=50):
    """Two controllers: one of three steps, one of two (its third step NaN, as the case study pads it)."""
    pa = np.array([[[0.84, 0.0], [0.56, 0.0], [0.86, 0.70]], [[1.0, 0.0], [0.5, 0.25], [np.nan, np.nan]]])
    cycles = 3 * step_cycles
    x = np.stack([np.linspace(0.05, 0.25, cycles), np.r_[np.linspace(0.05, 0.2, 2 * step_cycles),
                                                          np.full(step_cycles, np.nan)]])
    return xr.Dataset({"pa": (("controller", "step", "component"), pa), "x_mean": (("controller", "cycle"), x)},
                      coords={"controller": ["policy", "constant_push"], "step": [1, 2, 3],
                              "cycle": np.arange(1, cycles + 1)},
                      attrs={"step_cycles": step_cycles})


def test_the_case_study_steps_are_each_controllers_actions_and_its_position_at_each_steps_end():
    ds = _case_study()
    rows = list(csv.DictReader(io.StringIO(case_study_steps_csv(ds))))
    assert tuple(rows[0]) == CASE_STUDY_COLUMNS
    assert [(r["controller"], r["step"], r["cycle_end"]) for r in rows] == [
        ("policy", "1", "50"), ("policy", "2", "100"), ("policy", "3", "150"),
        ("constant_push", "1", "50"), ("constant_push", "2", "100")]  # no row past the last step played
    assert [(r["pa0_bar"], r["pa1_bar"]) for r in rows[:3]] == [("0.8400", "0.0000"), ("0.5600", "0.0000"),
                                                                 ("0.8600", "0.7000")]
    ends = [float(r["x_end_over_lambda"]) for r in rows]
    expected = [ds.x_mean.values[0, 49], ds.x_mean.values[0, 99], 0.25, ds.x_mean.values[1, 49], 0.2]
    assert np.allclose(ends, expected, atol=5e-6)


def _rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def test_the_linear_table_has_every_amplitude_linear_theory_reaches_and_blanks_where_the_simulation_does_not():
    ds = xr.Dataset({"case_simulated_cycles": (("rule", "amplitude"), [[2000.0, np.nan, 1000.0], [np.nan] * 3]),
                     "case_linear_cycles": (("rule", "amplitude"), [[2500.0, 1600.0, np.inf], [800.0, 0.0, 400.0]])},
                    coords={"rule": ["single_component", "faster_component"], "amplitude": [0.2, 0.25, 0.4]})
    rows = [(r["rule"], r["amplitude_bar"], r["simulated_cycles"], r["linear_cycles"], r["simulated_over_linear"])
            for r in _rows(linear_push_csv(ds))]
    assert rows == [("single_component", "0.20", "2000", "2500", "0.8000"),
                    ("single_component", "0.25", "", "1600", ""),
                    ("faster_component", "0.20", "", "800", ""), ("faster_component", "0.40", "", "400", "")]


def test_the_map_summary_counts_the_cells_it_names():
    axis = [0.1, 0.2, 0.3]
    nan = np.nan
    push = [[nan, 100.0, 200.0], [nan, nan, 50.0], [nan, nan, nan]]  # row x0 = 0.3 has no cell with x_T > x0
    linear = [[nan, 400.0, 100.0], [nan, nan, 300.0], [nan, nan, nan]]
    policy = [[50.0, 150.0, 100.0], [50.0, 50.0, 400.0], [nan, 50.0, 50.0]]
    ds = xr.Dataset({"map_push_cycles": (("x0", "x_target"), push), "map_linear_cycles": (("x0", "x_target"), linear),
                     "map_policy_cycles": (("x0", "x_target"), policy)}, coords={"x0": axis, "x_target": axis},
                    attrs={"map_cells_compared": 3, "map_median_simulated_over_linear": 0.5})
    values = [r["value"] for r in _rows(push_map_summary_csv(ds, step_cycles=50))]
    # linear > 150 cycles with the agent arriving: (0.1, 0.2) and (0.2, 0.3); the agent faster on the first only
    assert values == ["3", "0.5000", "2", "0.5000", "3", "1.0000", ""]
    push[1][2] = nan  # now the push misses the one cell right of x0 = 0.2: more than half of that row's
    ds["map_push_cycles"] = (("x0", "x_target"), push)
    assert [r["value"] for r in _rows(push_map_summary_csv(ds, 50))][5:] == ["0.6667", "0.2000"]


def test_the_integrators_table_takes_each_start_with_the_policys_action_there():
    pa = np.array([0.0, 0.5, 1.0])
    ends = np.zeros((2, 2, 3, 3))
    ends[0, 0] = 0.1 + 0.01 * np.arange(9).reshape(3, 3)  # point 2 from x = 0.1: the fastest at (1.0, 1.0)
    ends[0, 1] = ends[0, 0]
    ends[1, 0] = 0.2 + 0.001 * np.arange(9).reshape(3, 3)
    ends[1, 1] = ends[1, 0]
    ends[1, 1, 0, 2] = 0.3  # step 2: the second integrator ends far apart at (0, 1.0), its optimum there
    chaos = xr.Dataset({"integrator_x_final": (("start", "integrator", "pa0", "pa1"), ends),
                        "integrator_apart": (("start", "pa0", "pa1"), np.abs(ends[:, 0] - ends[:, 1])),
                        "integrators_disagree": ("start", [0.0, 1 / 9])},
                       coords={"start": ["point 2", "step 2"], "integrator": ["dop853", "rkck45"], "pa0": pa,
                               "pa1": pa})
    state = np.zeros((2, 6))
    state[:, 2] = [0.1, 0.2]
    case = xr.Dataset({"point_state": (("point", "state"), state), "point_action": (("point", "component"),
                                                                                    [[0.9, 0.1], [0.4, 0.6]]),
                       "step_state": (("controller", "case_step", "state"), state[None]),
                       "step_action": (("controller", "case_step", "component"), [[[0.9, 0.1], [0.1, 0.9]]])},
                      coords={"point": [1, 2], "case_step": [1, 2]}, attrs={"x_target": 0.25})
    rows = _rows(integrators_csv(chaos, case))
    assert [(r["start"], r["x_over_lambda"], r["policy_pa0_bar"], r["policy_pa1_bar"]) for r in rows] == [
        ("point 2", "0.20000", "0.4000", "0.6000"), ("step 2", "0.20000", "0.1000", "0.9000")]
    assert [(r["optimum_dop853_pa0_bar"], r["optimum_dop853_pa1_bar"]) for r in rows] == [("1.0000", "1.0000")] * 2
    assert (rows[1]["optimum_rkck45_pa0_bar"], rows[1]["optimum_rkck45_pa1_bar"]) == ("0.0000", "1.0000")
    assert float(rows[1]["max_apart_over_lambda"]) == float(rows[1]["policy_cell_apart_over_lambda"]) > 0.09
    assert rows[1]["cells_apart_share"] == "0.1111" and float(rows[0]["max_apart_over_lambda"]) == 0


def test_the_radius_table_reads_each_size_from_its_file_and_correlates_with_the_middle_one(tmp_path):
    pa = [0.0, 1.0]
    for radius, velocity in ((54, [[1.0, 2.0], [3.0, -4.0]]), (60, [[1.0, 2.0], [3.0, 4.0]]),
                             (66, [[-1.0, -2.0], [-3.0, -4.0]])):
        xr.Dataset({"velocity": (("pa0", "pa1"), 1e-3 * np.array(velocity))}, coords={"pa0": pa, "pa1": pa},
                   attrs={"x_target": 0.25, "state": [1.0, 0.0, 0.05, 0.0], "optimum_pa_bar": [1.0, 1.0],
                          "optimum_velocity": 4e-3, "agent_pa_bar": [0.9, 0.0], "agent_velocity": 2.5e-3}
                   ).to_netcdf(tmp_path / f"velocity_{radius}um.nc")
    rows = _rows(velocity_by_radius_csv(sorted(tmp_path.glob("*.nc"), reverse=True)))
    assert tuple(rows[0]) == RADIUS_COLUMNS
    assert [r["radius_um"] for r in rows] == ["54", "60", "66"]
    assert [r["share_toward_target"] for r in rows] == ["0.7500", "1.0000", "0.0000"]
    assert [r["correlation_with_middle_radius"] for r in rows][1:] == ["1.0000", "-1.0000"]
    assert rows[0]["optimum_velocity_lambda_per_kcycle"] == "4.0000" and rows[0]["policy_pa0_bar"] == "0.9000"


def test_a_table_whose_datasets_the_run_did_not_make_is_not_derived(tmp_path):
    (tmp_path / "results/run/evaluate").mkdir(parents=True)
    (tmp_path / "results/run/evaluate/linear_vs_simulated.nc").touch()
    found = {table.relative_to(tmp_path).as_posix(): [s.name for s in sources]
             for sources, table in derived_tables("run", tmp_path)}
    assert found == {"docs/evaluate/linear_vs_simulated.csv": ["linear_vs_simulated.nc"]}  # no case study, chaos, maps
    (tmp_path / "results/run/evaluate/case_study.nc").touch()
    found = {table.name: [s.name for s in sources] for sources, table in derived_tables("run", tmp_path)}
    assert found["push_map_summary.csv"] == ["linear_vs_simulated.nc", "case_study.nc"]


def test_the_bifurcation_table_gives_each_levels_lowest_and_highest_end_over_the_starts():
    def level(pa1, x):  # x: (pa0, x0, cycle)
        return xr.Dataset({"x_mean": (("pa0", "x0", "cycle"), np.asarray(x))},
                          coords={"pa0": [0.1, 0.2], "x0": [0.1, 0.15], "pa1": pa1})

    high = level(0.2, np.full((2, 2, 3), 0.05))
    low = level(0.1, [[[0.12, 0.13, 0.14], [0.13, 0.13, 0.13]], [[0.2, 0.2, 0.2], [0.04, 0.04, np.nan]]])
    rows = [tuple(r.values()) for r in _rows(bifurcation_ends_csv([high, low]))]
    assert rows == [("0.100", "0.1000", "2", "0.13000", "0.13000"), ("0.100", "0.2000", "2", "0.04000", "0.20000"),
                    ("0.200", "0.1000", "2", "0.05000", "0.05000"), ("0.200", "0.2000", "2", "0.05000", "0.05000")]


def test_the_drift_table_has_a_row_per_case_and_start_and_the_ratio_less_one():
    ds = xr.Dataset({"simulated_drift": (("case", "x0"), [[2e-5, 1e-5], [-4e-4, 1e-4]]),
                     "linear_drift": (("case", "x0"), [[1e-5, 1e-5], [1e-4, 1e-4]]),
                     "mean_position": (("case", "x0"), [[0.071, 0.2], [0.08, 0.21]])},
                    coords={"component": ("case", ["f0", "f1"]), "pa": ("case", [0.2, 0.15]), "x0": [0.07, 0.2]})
    ds["simulated_over_linear"] = ds.simulated_drift / ds.linear_drift
    rows = _rows(linear_drift_csv(ds))
    assert tuple(rows[0]) == DRIFT_COLUMNS
    assert [(r["component"], r["pa_bar"], r["x0_over_lambda"]) for r in rows] == [
        ("f0", "0.2", "0.07"), ("f0", "0.2", "0.2"), ("f1", "0.15", "0.07"), ("f1", "0.15", "0.2")]
    assert [r["simulated_over_linear"] for r in rows] == ["2.0000", "1.0000", "-4.0000", "1.0000"]
    assert [r["relative_difference"] for r in rows] == ["1.0000", "0.0000", "-5.0000", "0.0000"]
    assert rows[2]["simulated_drift_lambda_per_kcycle"] == "-0.4" and rows[2]["mean_position_over_lambda"] == "0.08000"
