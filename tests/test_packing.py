"""The packing of a run's cores, read from its Snakemake log and benchmark files."""

import json

import pytest
from test_stage_times import write

from bubblerep.bookkeeping.packing import (
    attach_cpu_times,
    kernel_packing,
    packing_summary,
    packing_table,
    read_schedule,
    run_packing,
)
from bubblerep.bookkeeping.stage_times import read_benchmarks
from bubblerep.cli import main


def start(stamp, rule, jobid, benchmark=None, threads=1):
    lines = [f"[Thu Dec 17 10:{stamp} 2026]", f"localrule {rule}:", f"    output: results/{rule}.nc",
             f"    jobid: {jobid}"]
    lines += [f"    benchmark: logs/run/{benchmark}.benchmark.tsv"] if benchmark else []
    lines += [f"    threads: {threads}"] if threads > 1 else []
    return lines + ["    resources: tmpdir=/tmp", f'Shell command: "python" -m bubblerep {rule} > log 2>&1']


def finish(stamp, rule, jobid):
    return [f"[Thu Dec 17 10:{stamp} 2026]", f"Finished jobid: {jobid} (Rule: {rule})", "1 of 4 steps (25%) done"]


@pytest.fixture
def run(tmp_path):
    """Two one-thread jobs from 00:00; the short one ends at 00:40, the long one at 01:40; a
    two-thread job waits for both (a core free for 60 s), 01:40 to 02:30; then the target."""
    log = ["Building DAG of jobs...", "Execute 2 jobs...", "",
           *start("00:00", "train", 1, "train/a"), *start("00:00", "train", 2, "train/b"),
           *finish("00:40", "train", 2), *finish("01:40", "train", 1),
           *start("01:40", "velocity_map", 3, "maps/p1", threads=2), *finish("02:30", "velocity_map", 3),
           *start("02:30", "all", 0), *finish("02:30", "all", 0)]
    (tmp_path / "run.log").write_text("\n".join(log) + "\n")
    logs = tmp_path / "logs"
    write(logs / "train" / "a.benchmark.tsv", 100.0, 500, 95.0)
    write(logs / "train" / "b.benchmark.tsv", 40.0, 500, 38.0)
    write(logs / "maps" / "p1.benchmark.tsv", 50.0, 300, 80.0)
    return tmp_path


def test_schedule_reads_starts_finishes_threads_and_cpu(run):
    jobs = attach_cpu_times(read_schedule(run / "run.log"), read_benchmarks(run / "logs"))
    assert [(j.jobid, j.rule, j.threads, j.start_s, j.end_s, j.cpu_seconds) for j in jobs] == [
        (1, "train", 1, 0.0, 100.0, 95.0), (2, "train", 1, 0.0, 40.0, 38.0),
        (3, "velocity_map", 2, 100.0, 150.0, 80.0), (0, "all", 1, 150.0, 150.0, 0.0)]


def test_summary_splits_the_idle_core_time(run):
    jobs = attach_cpu_times(read_schedule(run / "run.log"), read_benchmarks(run / "logs"))
    s = packing_summary(jobs, cores=2)
    assert s["wall_s"] == 150.0 and s["core_s"] == 213.0 and s["floor_s"] == 106.5
    assert s["ratio"] == pytest.approx(300 / 213)
    assert s["idle_core_s"] == pytest.approx(87.0)
    assert s["no_job_core_s"] == 60.0  # 00:40 to 01:40, one core free
    assert s["held_idle_core_s"] == pytest.approx(27.0)  # (100 + 40 + 2 x 50) core-seconds held, 213 computed
    assert (s["gap_s"], s["gap_start_s"]) == (60.0, 40.0)
    assert "| packing ratio (wall time / floor; 1 is perfect) | 1.41 |" in packing_table(s)


def test_wrong_benchmarks_a_cut_run_and_no_log_are_refused(run, tmp_path):
    with pytest.raises(ValueError, match="not among the 2 benchmark files"):
        attach_cpu_times(read_schedule(run / "run.log"), read_benchmarks(run / "logs")[:2])
    cut = run / "cut.log"
    cut.write_text("\n".join(start("00:00", "train", 1, "train/a")) + "\n")
    with pytest.raises(ValueError, match="1 jobs never finished"):
        packing_summary(read_schedule(cut), cores=2)
    (tmp_path / "empty.log").write_text("Building DAG of jobs...\n")
    with pytest.raises(ValueError, match="no job start"):
        read_schedule(tmp_path / "empty.log")


def test_command_appends_the_packing_and_refuses_a_bad_log(run, capsys):
    assert main(["stage-times", "--logs", str(run / "logs"), "--schedule", str(run / "run.log")]) == 0
    out = capsys.readouterr().out
    assert "\nPacking:\n\n| packing | measured |" in out
    assert "| … with no job on the core (the order of jobs) | 1.0 |" in out
    not_a_log = run / "logs" / "train" / "a.benchmark.tsv"
    assert main(["stage-times", "--logs", str(run / "logs"), "--schedule", str(not_a_log)]) == 2


def test_a_run_of_two_segments_is_packed_per_segment_and_the_cut_work_is_waste(run):
    """Segment 1: job 1 runs 00:00-00:40 and is cut there (the stop); segment 2, an hour later: job 1 again,
    00:00-01:40, beside job 2 (00:00-00:40)."""
    from bubblerep.bookkeeping.packing import read_segments, run_packing

    log = ["# run-record: segment 1 started 2026-12-17T10:00:00+00:00 on CPU A (AVX2)",
           *start("00:00", "train", 1, "train/a"), "[Thu Dec 17 10:00:40 2026]", "Terminating processes",
           "# run-record: segment 2 started 2026-12-17T11:00:00+00:00 on CPU B (AVX512)",
           *start("00:00", "train", 1, "train/a"), *start("00:00", "train", 2, "train/b"),
           *finish("00:40", "train", 2), *finish("01:40", "train", 1)]
    (run / "segments.log").write_text("\n".join(log) + "\n")
    first, second = read_segments(run / "segments.log")
    assert [(j.jobid, j.end_s, j.cut) for j in first] == [(1, 40.0, True)]
    s = run_packing(run / "segments.log", read_benchmarks(run / "logs"), cores=2)
    assert s["segments"] == 2 and s["wall_s"] == 140.0  # 40 + 100 s: the hour between is no one's
    assert s["core_s"] == 133.0  # 95 + 38: the cut job's 40 s show no CPU time (its benchmark is the rerun's)
    assert s["idle_core_s"] == pytest.approx(2 * 140 - 133)  # the cut work among it
    assert "summed over its 2 segments" in packing_table(s)


def test_a_job_logged_by_its_message_takes_its_threads_and_benchmark_from_its_command(tmp_path):
    """A rule with a message: is logged as `Job N: message`, no rule block: the command's --threads and its
    log's name (the benchmark file beside it) stand in, the Finished line names the rule; a rule with a log
    and no benchmark file shows no CPU time."""
    log = ["[Thu Dec 17 10:00:00 2026]", "Job 4: Velocity map from point 1",
           "Reason: Missing output files: results/p1.nc",
           'Shell command: "python" -m bubblerep velocity-map --threads 2 > logs/run/maps/p1.log 2>&1',
           "[Thu Dec 17 10:00:00 2026]", "Job 5: Publishing", "Reason: forced",
           'Shell command: "python" -m bubblerep publish > logs/run/publish.log 2>&1',
           *finish("00:50", "velocity_map", 4), *finish("00:50", "publish", 5)]
    (tmp_path / "run.log").write_text("\n".join(log) + "\n")
    write(tmp_path / "logs" / "maps" / "p1.benchmark.tsv", 50.0, 300, 80.0)
    jobs = attach_cpu_times(read_schedule(tmp_path / "run.log"), read_benchmarks(tmp_path / "logs"))
    assert [(j.jobid, j.rule, j.threads, j.end_s, j.cpu_seconds) for j in jobs] == [
        (4, "velocity_map", 2, 50.0, 80.0), (5, "publish", 1, 50.0, 0.0)]


def _record(*segments):
    return {"segments": [dict(core_minutes=core, cpu_minutes=cpu, scheduler_cpu_minutes=own)
                         for core, cpu, own in segments]}


def test_the_kernels_count_takes_snakemakes_own_cpu_out_of_the_work_and_refuses_a_cut_or_open_run():
    kernel = kernel_packing(_record((210.0, 201.0, 1.0)))
    assert kernel["held_s"] == 12600.0 and kernel["work_cpu_s"] == 12000.0 and kernel["ratio"] == 1.05
    unmeasured = kernel_packing(_record((210.0, 201.0, None)))  # a record from before the scheduler's count
    assert unmeasured["scheduler_cpu_s"] is None and unmeasured["work_cpu_s"] == 12060.0
    with pytest.raises(ValueError, match="2 segments"):
        kernel_packing(_record((1.0, 1.0, 0.0), (1.0, 1.0, 0.0)))
    with pytest.raises(ValueError, match="did not finish"):
        kernel_packing(_record((None, None, None)))


def test_the_command_adds_the_kernels_count_from_the_runs_record(run, tmp_path, capsys):
    record = tmp_path / "record.json"
    record.write_text(json.dumps(_record((10.0, 9.5, 0.1))))
    assert main(["stage-times", "--logs", str(run / "logs"), "--schedule", str(run / "run.log"),
                 "--record", str(record)]) == 0
    out = capsys.readouterr().out
    assert "| … of them Snakemake's own | 0.10 |" in out
    assert "| packing ratio by the kernel's count (held / the jobs' CPU-minutes) | 1.064 |" in out
    summary = run_packing(run / "run.log", read_benchmarks(run / "logs"), 2)
    assert "| … of them Snakemake's own | not recorded (counted as work) |" in packing_table(
        summary, kernel_packing(_record((10.0, 9.5, None))))


def test_a_record_from_before_segments_is_refused_in_words(run, tmp_path):
    record = tmp_path / "old.json"
    record.write_text(json.dumps({"commit": "abc", "wall_seconds": 60.0}))
    with pytest.raises(ValueError, match="before run-record kept segments"):
        kernel_packing(json.loads(record.read_text()))
    assert main(["stage-times", "--logs", str(run / "logs"), "--schedule", str(run / "run.log"),
                 "--record", str(record)]) == 2
