"""The whole run's record: Snakemake's job count and cores from its output and command line, the machine."""

import json
import sys

from bubblerep.bookkeeping.run_record import cores_of, jobs_done, machine
from bubblerep.cli import main

SNAKEMAKE_TAIL = """[Wed Dec 16 18:00:00 2026]
Finished jobid: 3 (Rule: fig1)
39 of 40 steps (98%) done
Finished jobid: 0 (Rule: all)
40 of 40 steps (100%) done
"""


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


def test_run_record_runs_the_command_and_keeps_its_exit_code(tmp_path, capsys):
    out, log = tmp_path / "run.json", tmp_path / "run.log"
    script = "import sys; print('2 of 2 steps (100%) done'); sys.exit(3)"
    command = [sys.executable, "-c", script, "--cores", "2"]
    code = main(["run-record", "--out", str(out), "--log", str(log), "--", *command])
    record = json.loads(out.read_text())
    assert code == 3 and record["exit_code"] == 3
    assert record["jobs"] == 2 and record["cores"] == 2 and record["wall_seconds"] >= 0
    assert record["start_utc"] <= record["end_utc"] and record["start_utc"].endswith("+00:00")
    assert "2 of 2 steps" in log.read_text() and "2 of 2 steps" in capsys.readouterr().out
