"""NetCDF writing: atomic, rewritable, provenance attributes."""

import json

import numpy as np
import pytest
import xarray as xr

from bubblerep.io import config_hash, load_netcdf, provenance, write_netcdf, write_text


def test_write_is_atomic_and_rewritable(tmp_path):
    path = tmp_path / "a.nc"
    ds = xr.Dataset({"v": ("x", np.arange(3.0), {"units": "1", "long_name": "v"})})
    write_netcdf(ds, path)
    loaded = load_netcdf(path)
    write_netcdf(ds * 2, path)  # the loaded file does not hold a lock
    xr.testing.assert_allclose(load_netcdf(path).v, 2 * loaded.v)
    assert [p.name for p in tmp_path.iterdir()] == ["a.nc"]


def test_failed_write_leaves_nothing(tmp_path):
    bad = xr.Dataset(attrs={"not_allowed": {"a": 1}})  # dict attributes cannot be written
    with pytest.raises(TypeError, match="Invalid value for attr"):
        write_netcdf(bad, tmp_path / "b.nc")
    assert not list(tmp_path.iterdir())


def test_provenance_is_deterministic_in_the_config():
    a = provenance("t", {"b": 1, "a": {"y": 2, "x": 1}}, seed=3)
    b = provenance("t", {"a": {"x": 1, "y": 2}, "b": 1}, seed=3)
    assert a["config_hash"] == b["config_hash"] == config_hash({"b": 1, "a": {"x": 1, "y": 2}})
    assert json.loads(a["config"]) == {"a": {"x": 1, "y": 2}, "b": 1}
    assert all(isinstance(v, (str, int)) for v in a.values())


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such NetCDF file"):
        load_netcdf(tmp_path / "missing.nc")


def test_written_files_respect_the_umask(tmp_path):
    import os

    old = os.umask(0o022)
    try:
        write_netcdf(xr.Dataset({"v": ("x", np.arange(2.0))}), tmp_path / "a.nc")
        write_text(tmp_path / "b.csv", "a,b\n")
    finally:
        os.umask(old)
    for name in ("a.nc", "b.csv"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o644  # readable by others, as open() would make it


def test_the_commit_is_the_codes_and_dirty_only_where_code_changed_not_the_results(tmp_path, monkeypatch):
    import subprocess

    from bubblerep.io import git_commit

    results = ("docs", "models", "tests", "runs/paper", "benchmarks/results")  # what a run or a session writes
    repo = tmp_path / "repo"
    for name in ("src/code.py", *(f"{path}/result.txt" for path in results)):
        (repo / name).parent.mkdir(parents=True, exist_ok=True)
        (repo / name).write_text("one\n")
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    subprocess.run(["git", "-C", str(repo), "add", "."], check=True)
    subprocess.run(["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "t"],
                   check=True)
    monkeypatch.setenv("GIT_DIR", str(repo / ".git"))
    monkeypatch.setenv("GIT_WORK_TREE", str(repo))
    clean = git_commit()
    assert len(clean) == 40
    for path in results:  # a policy shipped, a table written, a test edited: the code is the commit's
        (repo / path / "result.txt").write_text("two\n")
    assert git_commit() == clean
    subprocess.run(["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qam", "r"],
                   check=True)
    assert git_commit() == clean  # a commit of results alone: the code is still the first commit's
    (repo / "src" / "code.py").write_text("two\n")
    assert git_commit() == clean + "-dirty"


def test_provenance_names_a_path_inside_the_checkout_relative_to_its_root(tmp_path):
    from pathlib import Path

    from bubblerep.io import repo_relative

    root = Path(__file__).resolve().parents[1]
    assert repo_relative(root / "docs" / "sweep" / "seeds") == "docs/sweep/seeds"
    assert repo_relative(tmp_path / "elsewhere" / "runs") == "runs"  # outside it: no machine's path
