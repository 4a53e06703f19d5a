"""The tables a publish derives from a run's datasets too large to commit: the case study's steps."""

import csv
import io

import numpy as np
import xarray as xr

from bubblerep.experiments.publish.derived import CASE_STUDY_COLUMNS, case_study_steps_csv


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
