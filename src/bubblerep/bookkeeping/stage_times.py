"""The stage-time table from Snakemake's ``benchmark:`` files (``logs/<run_name>/**/*.benchmark.tsv``).

Each file holds one job's wall time (``s``), peak memory (``max_rss``, MB) and CPU time; a job is
named by its file's path under the folder (``train/relu_64_64/seed1``). Jobs are grouped by
their first path part (a stage: ``train``, ``evaluate``, ...); the table lists every job and a
total per group and overall; above it :func:`stage_table` gives the groups alone (the paper-run page's table).
"""

from __future__ import annotations

import csv
from pathlib import Path

SUFFIX = ".benchmark.tsv"


def read_benchmarks(folder: str | Path) -> list[dict]:
    """One row per benchmark file under ``folder``: job, group, seconds, max_rss_mb, cpu_seconds."""
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"no such folder: {folder}")
    rows = []
    for path in sorted(folder.rglob(f"*{SUFFIX}")):
        with path.open() as f:
            records = list(csv.DictReader(f, delimiter="\t"))
        if not records:
            continue
        last = records[-1]  # a rule run with repeats keeps the last
        job = str(path.relative_to(folder))[: -len(SUFFIX)]
        rows.append({"job": job, "group": job.split("/")[0] if "/" in job else job,
                     "seconds": float(last["s"]), "max_rss_mb": _number(last.get("max_rss")),
                     "cpu_seconds": _number(last.get("cpu_time"))})
    return rows


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return float("nan")


def minutes_text(seconds: float) -> str:
    """``100 min 03 s`` (whole seconds), or ``12.3 s`` under a minute: how the documentation writes a duration."""
    if seconds < 60:
        return f"{seconds:.1f} s"
    whole = round(seconds)
    return f"{whole // 60} min {whole % 60:02d} s"


def markdown_table(rows: list[dict]) -> str:
    """The stage table, then the job table (what ``bubblerep stage-times`` writes)."""
    return f"Per stage:\n\n{stage_table(rows)}\nPer job:\n\n{job_table(rows)}"


def job_table(rows: list[dict]) -> str:
    """Every job's wall time, peak memory and CPU time, a subtotal per group, the total (sums of wall time:
    jobs that ran side by side overlap, so the total is the serial cost, not the elapsed time)."""
    lines = ["| job | wall time | CPU time | peak memory (MB) |", "|---|---|---|---|"]
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(row["group"], []).append(row)
    for group, members in groups.items():
        for row in members:
            lines.append(f"| {row['job']} | {minutes_text(row['seconds'])} | {minutes_text(row['cpu_seconds'])} "
                         f"| {row['max_rss_mb']:.0f} |")
        if len(members) > 1:
            wall, cpu = (minutes_text(sum(r[k] for r in members)) for k in ("seconds", "cpu_seconds"))
            lines.append(f"| **{group}** ({len(members)} jobs) | **{wall}** | {cpu} | |")
    lines.append(f"| **all** ({len(rows)} jobs) | **{minutes_text(sum(r['seconds'] for r in rows))}** "
                 f"| {minutes_text(sum(r['cpu_seconds'] for r in rows))} | |")
    return "\n".join(lines) + "\n"


def stage_table(rows: list[dict]) -> str:
    """One row per stage (group): jobs, summed wall and CPU time, the cores its jobs kept busy on
    average (CPU / wall), the largest peak memory. Single jobs outside any folder (figures,
    tables) are one row together."""
    lumped = "figures, tables, small steps"
    stages: dict[str, list[dict]] = {}
    for row in sorted(rows, key=lambda r: r["group"] == r["job"]):  # the lumped row last
        stages.setdefault(row["group"] if row["group"] != row["job"] else lumped, []).append(row)
    lines = ["| stage | jobs | wall time (sum) | CPU time (sum) | cores busy | peak memory (MB) |",
             "|---|---|---|---|---|---|"]
    for stage, members in [*stages.items(), ("**all**", rows)]:
        wall, cpu = sum(r["seconds"] for r in members), sum(r["cpu_seconds"] for r in members)
        lines.append(f"| {stage} | {len(members)} | {minutes_text(wall)} | {minutes_text(cpu)} | {cpu / wall:.2f} "
                     f"| {max(r['max_rss_mb'] for r in members):.0f} |")
    return "\n".join(lines) + "\n"
