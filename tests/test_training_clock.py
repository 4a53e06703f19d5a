"""A study's compute table from its training logs' own clocks (bookkeeping/training_clock.py)."""

import netCDF4
import pytest

from bubblerep.bookkeeping.training_clock import TIMERS, clock_table, job_minutes, run_logs


def _log(path, seconds):
    path.parent.mkdir(parents=True)
    with netCDF4.Dataset(path, "w") as ds:
        for name, value in zip(TIMERS, seconds):
            ds.setncattr(name, value)


def test_each_run_sums_its_seeds_timers_in_seed_order_and_the_table_sums_the_runs(tmp_path):
    _log(tmp_path / "a" / "seed10" / "episodes.nc", [600, 300, 240, 60])  # 20 minutes
    _log(tmp_path / "a" / "seed2" / "episodes.nc", [60, 0, 0, 0])
    _log(tmp_path / "b" / "seed1" / "episodes.nc", [30, 30, 30, 30])
    assert [p.parent.name for p in run_logs(tmp_path / "a")] == ["seed2", "seed10"]
    assert job_minutes(tmp_path / "a" / "seed10" / "episodes.nc") == pytest.approx(20.0)
    lines = clock_table({"a": tmp_path / "a", "b": tmp_path / "b"}).splitlines()
    assert lines[2:] == ["| `a` | 2, 10 | 1.0 + 20.0 | 21.0 |", "| `b` | 1 | 2.0 | 2.0 |",
                         "| **all** |  |  | **23.0** |"]


def test_a_folder_without_logs_or_a_log_without_timers_is_refused(tmp_path):
    with pytest.raises(FileNotFoundError, match="no seed"):
        run_logs(tmp_path)
    _log(tmp_path / "c" / "seed1" / "episodes.nc", [1.0])
    with pytest.raises(ValueError, match="not a training log"):
        job_minutes(tmp_path / "c" / "seed1" / "episodes.nc")
