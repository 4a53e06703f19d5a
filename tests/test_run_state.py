"""A stopped run kept in the repository and put back (``bubblerep run-state``): what is kept, with its times, and
on the tiny config a resumed run that runs only the rest and equals an uninterrupted one."""

import base64
import json
import os
import shutil

import pytest

from bubblerep.bookkeeping.run_state import restore_state, save_state
from bubblerep.cli import main


def _record(output):
    """A Snakemake record (or incomplete marker) for ``output``, as Snakemake names it."""
    return base64.urlsafe_b64encode(output.encode()).decode()


def fake_run(root):
    """A run cut mid-way: two finished outputs with their records, one output Snakemake marks incomplete, a
    finished and an unfinished training job's checkpoints."""
    files = {"results/r/a.nc": "a", "figures/r/a.png": "png", "results/r/cut.nc": "half",
             "results/r/train/x/seed1/log.nc": "log", "results/r/train/x/seed1/checkpoint.pt": "done",
             "results/r/train/x/seed2/checkpoint.pt": "running", "logs/r/a.benchmark.tsv": "s\n1\n"}
    for i, (name, text) in enumerate(files.items()):
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text)
        os.utime(root / name, ns=(10**18 + i, 10**18 + i))
    for folder, output in ((".snakemake/metadata", "results/r/a.nc"), (".snakemake/incomplete", "results/r/cut.nc")):
        (root / folder).mkdir(parents=True, exist_ok=True)
        (root / folder / _record(output)).write_text(json.dumps({"code": "c"}))
    return files


def test_save_keeps_the_finished_files_their_times_and_records_and_restore_puts_them_back(tmp_path):
    run, fresh = tmp_path / "run", tmp_path / "fresh"
    files = fake_run(run)
    save_state("r", run, tmp_path / "state")
    kept = set(json.loads((tmp_path / "state" / "manifest.json").read_text())["files"])
    assert kept == set(files) - {"results/r/cut.nc", "results/r/train/x/seed1/checkpoint.pt"}
    assert restore_state("r", fresh, tmp_path / "state") == len(kept)
    for name in kept:
        assert (fresh / name).read_text() == files[name]
        assert (fresh / name).stat().st_mtime_ns == (run / name).stat().st_mtime_ns  # git keeps no times
    assert (fresh / ".snakemake" / "metadata" / _record("results/r/a.nc")).is_file()
    assert not (fresh / ".snakemake" / "incomplete").exists()
    assert restore_state("r", fresh, tmp_path / "nothing") == 0


def test_the_command_saves_under_runs_and_says_where(tmp_path, capsys):
    fake_run(tmp_path)
    (tmp_path / "runs" / "r").mkdir(parents=True)
    (tmp_path / "runs" / "r" / "record.json").write_text("{}")  # run-record's, beside the state
    assert main(["run-state", "save", "--run", "r", "--root", str(tmp_path)]) == 0
    assert (tmp_path / "runs" / "r" / "record.json").read_text() == "{}"
    assert (tmp_path / "runs" / "r" / "manifest.json").is_file() and "commit that folder" in capsys.readouterr().out
    shutil.rmtree(tmp_path / "results")
    assert main(["run-state", "restore", "--run", "r", "--root", str(tmp_path)]) == 0
    assert (tmp_path / "results" / "r" / "a.nc").read_text() == "a"


@pytest.mark.slow
def test_a_run_stopped_and_restored_on_a_fresh_folder_runs_only_the_rest_and_equals_the_whole(tiny_run, tmp_path):
    from test_pipeline import TINY, jobs_to_run, snakemake
    from test_slurm_cluster import same_netcdf

    first = snakemake(tmp_path, TINY, "fig1")  # the part that ran before the stop
    assert first.returncode == 0, first.stderr[-2000:]
    save_state("tiny", tmp_path)
    for name in ("results", "figures", "logs", ".snakemake"):  # the machine is gone
        shutil.rmtree(tmp_path / name)
    assert restore_state("tiny", tmp_path) > 0
    plan = snakemake(tmp_path, TINY, "-n", "fig1", "fig2")
    assert plan.returncode == 0 and jobs_to_run(plan) == {"bifurcation", "fig2"}, plan.stdout[-2000:]
    rest = snakemake(tmp_path, TINY, "fig1", "fig2")
    assert rest.returncode == 0, rest.stderr[-2000:]
    for name in ("linear_theory.nc", "bifurcation/pa1_0.100bar.nc"):
        assert same_netcdf(tiny_run / "results" / "tiny" / name, tmp_path / "results" / "tiny" / name) == []
