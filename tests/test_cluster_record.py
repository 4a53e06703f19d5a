"""The cluster run's record, joined from constructed files in the formats Snakemake, SLURM and the rules write."""

import pytest

from bubblerep.bookkeeping.cluster_record import cluster_jobs, read_jobcomp, record_markdown, wall_seconds

LOG = """Using profile profiles/slurm for setting default command line arguments.
[Fri Dec 18 04:00:00 2026]
Job 3: Training train/a, seed 1 (DDPG; resumes from its checkpoint)
Reason: Missing output files: results/quick/train/a/seed1/log.nc
Job 3 has been submitted with SLURM jobid 7 (log: /w/logs/slurm/rule_train/train_a_1/7.log).
[Fri Dec 18 04:00:02 2026]
Job 5: Fig. 1
Job 5 has been submitted with SLURM jobid 8 (log: /w/logs/slurm/rule_fig1/8.log).
[Fri Dec 18 04:01:30 2026]
Finished jobid: 5 (Rule: fig1)
[Fri Dec 18 04:02:00 2026]
Finished jobid: 3 (Rule: train)
"""
JOBCOMP = (
    "JobId=7 UserId=root(0) Name=x JobState=COMPLETED Partition=local TimeLimit=40 StartTime=2026-12-18T04:00:01 "
    "EndTime=2026-12-18T04:01:58 NodeList=vm Tres=cpu=1,mem=700M,node=1,billing=1 ExitCode=0:0\n"
    "JobId=8 UserId=root(0) Name=x JobState=COMPLETED Partition=local TimeLimit=15 StartTime=2026-12-18T04:00:03 "
    "EndTime=2026-12-18T04:01:29 NodeList=vm Tres=cpu=1,mem=1G,node=1,billing=1 ExitCode=0:0\n")


def test_the_record_joins_snakemakes_log_the_job_log_and_the_benchmarks(tmp_path):
    (tmp_path / "run.log").write_text(LOG)
    (tmp_path / "jobcomp.log").write_text(JOBCOMP)
    benchmarks = [{"job": "train/a/seed1", "cpu_seconds": 110.0, "max_rss_mb": 512.0, "seconds": 115.0}]
    jobs = cluster_jobs(tmp_path / "run.log", tmp_path / "jobcomp.log", benchmarks)
    assert [(j.slurm_id, j.rule, j.state) for j in jobs] == [(7, "train", "COMPLETED"), (8, "fig1", "COMPLETED")]
    train, fig1 = jobs
    assert train.elapsed_s == 117 and train.mem_mb == 700 and train.time_limit_min == 40 and train.cpus == 1
    assert train.max_rss_mb == 512 and train.cpu_s == 110
    assert fig1.mem_mb == 1024 and fig1.max_rss_mb != fig1.max_rss_mb  # no benchmark file: not measured
    assert wall_seconds(tmp_path / "run.log") == 120
    text = record_markdown(jobs, 120, 100)
    assert "| 7 | train | COMPLETED | 1 min 57 s | 1 | 700 | 512 | 40 | 1 min 50 s |" in text
    assert "2 min 00 s" in text and "1.20 x" in text


def test_a_submitted_job_missing_from_the_job_log_is_an_error(tmp_path):
    (tmp_path / "run.log").write_text(LOG)
    (tmp_path / "jobcomp.log").write_text(JOBCOMP.splitlines()[0] + "\n")
    assert set(read_jobcomp(tmp_path / "jobcomp.log")) == {7}
    with pytest.raises(ValueError, match="SLURM job 8 is not in the job log"):
        cluster_jobs(tmp_path / "run.log", tmp_path / "jobcomp.log", [])
