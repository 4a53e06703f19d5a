"""The stage-time table from Snakemake benchmark files."""

import pytest

from bubblerep.bookkeeping.stage_times import job_table, markdown_table, read_benchmarks, stage_table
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
    assert "| **train** (2 jobs) | **11 min 06 s** | 10 min 50 s | |" in table
    assert table[-1] == "| **all** (3 jobs) | **11 min 09 s** | 10 min 52 s | |"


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
