"""The whole run's record: Snakemake's job count and cores from its output and command line, the machine, and
one segment per start, written as the run goes, resumed on the same commit only."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from bubblerep.bookkeeping import run_record
from bubblerep.bookkeeping.machine import machine
from bubblerep.bookkeeping.run_record import cores_of, jobs_done, own_cpu_seconds
from bubblerep.cli import main

SNAKEMAKE_TAIL = """[Wed Dec 16 18:00:00 2026]
Finished jobid: 3 (Rule: fig1)
39 of 40 steps (98%) done
Finished jobid: 0 (Rule: all)
40 of 40 steps (100%) done
"""
COMMIT = "0123456789abcdef0123456789abcdef01234567"


@pytest.fixture
def clean_commit(monkeypatch):
    monkeypatch.setattr(run_record, "git_commit", lambda: COMMIT)


def record_of(tmp_path, *script_lines, code=0):
    """run-record on a Python command printing Snakemake's lines; the exit code and the record."""
    script = "; ".join([*(f"print({line!r}, flush=True)" for line in script_lines), f"raise SystemExit({code})"])
    out, log = tmp_path / "run.json", tmp_path / "run.log"
    exit_code = main(["run-record", "--out", str(out), "--log", str(log), "--",
                      sys.executable, "-c", script, "--cores", "2"])
    return exit_code, json.loads(out.read_text())


def test_jobs_and_cores_are_read_from_snakemakes_output_and_command():
    assert jobs_done(SNAKEMAKE_TAIL) == 40
    assert jobs_done("1 of 2 steps (50%) done") is None  # an unfinished run has no count
    assert cores_of(["snakemake", "--cores", "2", "all"]) == 2
    assert cores_of(["snakemake", "--cores=16", "all"]) == 16
    assert cores_of(["snakemake", "-c", "4"]) == 4 and cores_of(["snakemake", "all"]) is None


def test_machine_names_cpu_cores_and_memory():
    m = machine()
    assert m["logical_cores"] >= 1 and m["cpu"] and m["python"].count(".") == 2
    assert m["memory_gib"] is None or m["memory_gib"] > 0


def test_a_segment_keeps_the_exit_code_the_jobs_and_the_machine(tmp_path, capsys, clean_commit):
    code, record = record_of(tmp_path, *SNAKEMAKE_TAIL.splitlines(), code=3)
    assert code == 3 and record["exit_code"] == 3 and record["commit"] == COMMIT
    (segment,) = record["segments"]
    assert segment["state"] == "failed" and segment["jobs_finished"] == 1  # fig1; the target `all` is no job
    assert record["jobs"] == 40 and record["cores"] == 2 and segment["torch_cpu_capability"]
    assert segment["core_minutes"] == pytest.approx(2 * segment["wall_seconds"] / 60, abs=0.1)
    assert 0 <= segment["scheduler_cpu_minutes"] <= segment["cpu_minutes"] + 0.01  # the command's own, in its total
    assert record["start_utc"] <= record["end_utc"] and record["start_utc"].endswith("+00:00")
    log = (tmp_path / "run.log").read_text()
    assert log.startswith("# run-record: segment 1 started") and "40 of 40 steps" in capsys.readouterr().out


def test_the_record_is_on_disk_while_the_run_goes(tmp_path, clean_commit):
    out = tmp_path / "run.json"
    peek = f"import json; print('jobs on disk:', json.load(open({str(out)!r}))['segments'][-1]['jobs_finished'])"
    script = f"print('Finished jobid: 1 (Rule: fig1)', flush=True); import time; time.sleep(0.5); {peek}"
    main(["run-record", "--out", str(out), "--log", str(tmp_path / "run.log"), "--", sys.executable, "-c", script])
    assert "jobs on disk: 1" in (tmp_path / "run.log").read_text()


def test_a_second_start_appends_a_segment_and_closes_a_lost_one(tmp_path, clean_commit):
    record_of(tmp_path, "Finished jobid: 1 (Rule: a)", code=1)
    out = tmp_path / "run.json"
    lost = json.loads(out.read_text())
    lost["segments"][0].update(state="running", end_utc=None, last_seen_utc="2026-12-18T07:00:00+00:00",
                               start_utc="2026-12-18T06:00:00+00:00", wall_seconds=None)
    out.write_text(json.dumps(lost))  # as a machine lost mid-run leaves it
    code, record = record_of(tmp_path, "Finished jobid: 2 (Rule: b)", "Finished jobid: 3 (Rule: c)")
    first, second = record["segments"]
    assert first["state"] == "lost" and first["wall_seconds"] == 3600.0 and first["end_utc"] == first["last_seen_utc"]
    assert code == 0 and second["state"] == "finished" and second["jobs_finished"] == 2
    assert record["wall_seconds"] == pytest.approx(3600.0 + second["wall_seconds"], abs=0.2)
    assert (tmp_path / "run.log").read_text().count("# run-record: segment") == 2  # appended, not overwritten


def test_a_run_resumes_only_on_its_own_commit_and_from_a_clean_tree(tmp_path, monkeypatch, capsys, clean_commit):
    record_of(tmp_path, "Finished jobid: 1 (Rule: a)")
    monkeypatch.setattr(run_record, "git_commit", lambda: "f" * 40)
    args = ["run-record", "--out", str(tmp_path / "run.json"), "--log", str(tmp_path / "run.log"), "--", "true"]
    assert main(args) == 2 and "resumes only on its own commit" in capsys.readouterr().err
    monkeypatch.setattr(run_record, "git_commit", lambda: COMMIT + "-dirty")
    args[2] = str(tmp_path / "new.json")
    assert main(args) == 2 and "clean commit" in capsys.readouterr().err
    assert len(json.loads((tmp_path / "run.json").read_text())["segments"]) == 1


def test_a_stop_ends_the_command_and_its_jobs_and_the_segment_says_interrupted(tmp_path):
    """The CLI in its own process (a clean git checkout of its own: GIT_DIR), stopped with SIGTERM: the command
    (here a parent that catches SIGTERM and waits for its job, as Snakemake does) and its job both end."""
    repo = tmp_path / "repo"
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    subprocess.run(["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q",
                    "--allow-empty", "-m", "t"], check=True)
    env = {"GIT_DIR": str(repo / ".git"), "GIT_WORK_TREE": str(repo), "PATH": "/usr/bin:/bin"}
    out = tmp_path / "run.json"
    job = tmp_path / "job.pid"
    script = ("import signal, subprocess, sys; signal.signal(signal.SIGTERM, lambda *_: None); "
              f"job = subprocess.Popen(['sleep', '60']); open({str(job)!r}, 'w').write(str(job.pid)); "
              "print('Finished jobid: 1 (Rule: a)', flush=True); job.wait(); sys.exit(1)")
    proc = subprocess.Popen([sys.executable, "-m", "bubblerep", "run-record", "--out", str(out), "--log",
                             str(tmp_path / "run.log"), "--", sys.executable, "-c", script], env=env)
    deadline = time.monotonic() + 120  # a loaded machine may take long to start Python twice
    while not (job.exists() and out.exists() and json.loads(out.read_text())["segments"][-1]["jobs_finished"] == 1):
        assert time.monotonic() < deadline and proc.poll() is None, "the command never reached its first job"
        time.sleep(0.1)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=30) != 0
    with pytest.raises(ProcessLookupError):  # the job is gone (not even a zombie: its parent reaped it)
        os.kill(int(job.read_text()), 0)
    (segment,) = json.loads(out.read_text())["segments"]
    assert segment["state"] == "interrupted" and segment["stopped_by"] == "SIGTERM" and segment["wall_seconds"] < 30


def test_a_finished_run_copies_its_record_and_log_where_the_repository_keeps_them(tmp_path, clean_commit):
    out, log, final = tmp_path / "runs" / "record.json", tmp_path / "runs" / "run.log", tmp_path / "docs" / "run.json"
    args = ["run-record", "--out", str(out), "--log", str(log), "--final", str(final), "--"]
    assert main([*args, sys.executable, "-c", "raise SystemExit(1)"]) == 1 and not final.exists()  # not finished
    assert main([*args, sys.executable, "-c", "print('done')"]) == 0
    assert json.loads(final.read_text()) == json.loads(out.read_text())
    assert final.with_suffix(".log").read_text() == log.read_text()


def test_a_process_own_cpu_time_is_read_from_proc_and_none_for_one_that_is_gone():
    own = own_cpu_seconds(os.getpid())
    times = os.times()
    assert own == pytest.approx(times.user + times.system, abs=0.05)
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    assert own_cpu_seconds(child.pid) is None
