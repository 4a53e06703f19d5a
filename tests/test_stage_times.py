"""The stage-time table from Snakemake benchmark files."""

import pytest

from bubblerep.bookkeeping.stage_times import (
    job_table,
    markdown_table,
    other_cpu_estimate,
    read_benchmarks,
    stage_table,
)
from bubblerep.cli import main

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def write(path, seconds, rss, cpu):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER + f"{seconds}\t0:00:00\t{rss}\t1\t1\t1\t0\t0\t90\t{cpu}\n")


@pytest.fixture
def logs(tmp_path):
    write(tmp_path / "train" / "a" / "seed1.benchmark.tsv", 600.0, 500.5, 590.0)
    write(tmp_path / "train" / "b" / "seed1.benchmark.tsv", 65.5, 400, 60)
    write(tmp_path / "fig1.benchmark.tsv", 3.25, 120, 2)
    (tmp_path / "train" / "a" / "seed1.log").write_text("not a benchmark")
    return tmp_path


def test_rows_and_groups(logs):
    rows = read_benchmarks(logs)
    assert [r["job"] for r in rows] == ["fig1", "train/a/seed1", "train/b/seed1"]
    assert [r["group"] for r in rows] == ["fig1", "train", "train"]
    assert rows[1]["seconds"] == 600.0 and rows[1]["max_rss_mb"] == 500.5 and rows[2]["cpu_seconds"] == 60.0


def test_markdown_totals(logs):
    table = job_table(read_benchmarks(logs)).splitlines()
    assert "| fig1 | 3.2 s | 2.0 s | 120 |" in table
    assert "| **train** (2 jobs) | **11 min 06 s** | 10 min 50 s |  |" in table  # an empty cell: markdown.table_line
    assert table[-1] == "| **all** (3 jobs) | **11 min 09 s** | 10 min 52 s |  |"


def test_stage_table_sums_per_stage_and_lumps_single_jobs(logs):
    table = stage_table(read_benchmarks(logs)).splitlines()
    assert "| figures, tables, small steps | 1 | 3.2 s | 2.0 s | 0.62 | 120 |" in table
    assert "| train | 2 | 11 min 06 s | 10 min 50 s | 0.98 | 500 |" in table
    assert table[-1] == "| **all** | 3 | 11 min 09 s | 10 min 52 s | 0.97 | 500 |"


def test_command_writes_the_table_and_rejects_an_empty_folder(logs, tmp_path, capsys):
    assert main(["stage-times", "--logs", str(logs), "--out", str(tmp_path / "t.md")]) == 0
    rows = read_benchmarks(logs)
    assert (tmp_path / "t.md").read_text() == markdown_table(rows)
    assert markdown_table(rows).startswith("Per stage:\n\n" + stage_table(rows))
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["stage-times", "--logs", str(empty)]) == 2


def test_the_other_cpus_estimate_scales_each_stage_by_the_jobs_both_timed(logs, tmp_path_factory):
    """train/a took half the CPU time there: train's ratio is 0.5; fig1, not timed there, takes the overall
    ratio ((295 + 60) / (590 + 60)); a stage with no common job is not left out."""
    other = tmp_path_factory.mktemp("other")
    write(other / "train" / "a" / "seed1.benchmark.tsv", 300.0, 500, 295.0)
    write(other / "train" / "b" / "seed1.benchmark.tsv", 60.0, 400, 60)
    write(other / "velocity_maps" / "point1.benchmark.tsv", 60.0, 400, 60)
    rows = {row["stage"]: row for row in other_cpu_estimate(read_benchmarks(logs), read_benchmarks(other))}
    assert rows["train"]["common"] == 2 and rows["train"]["ratio"] == pytest.approx(355 / 650)
    small = rows["figures, tables, small steps"]
    assert small["common"] == 0 and small["estimate_seconds"] == pytest.approx(2 * 355 / 650)
    assert rows["**all**"]["estimate_seconds"] == pytest.approx(355 + 2 * 355 / 650)
    with pytest.raises(ValueError, match="no job in common"):
        other_cpu_estimate(read_benchmarks(logs), read_benchmarks(other / "velocity_maps"))


def test_stage_times_cli_adds_the_estimate_with_the_cpus_named(logs, tmp_path_factory, capsys):
    other = tmp_path_factory.mktemp("other")
    write(other / "fig1.benchmark.tsv", 3.0, 120, 4)
    assert main(["stage-times", "--logs", str(logs), "--other", str(other), "--cpus", "AMD", "Xeon"]) == 0
    out = capsys.readouterr().out
    assert "Estimated on Xeon:" in out and "| **all** | 10 min 52 s | 1 | 2.00 | 21 min 44 s |" in out
