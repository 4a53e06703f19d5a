"""The stage-time table from Snakemake's ``benchmark:`` files (``logs/<run_name>/**/*.benchmark.tsv``).

Each file holds one job's wall time (``s``), peak memory (``max_rss``, MB) and CPU time; a job is
named by its file's path under the folder (``train/relu_64_64/seed1``). Jobs are grouped by
their first path part (a stage: ``train``, ``evaluate``, ...); the table lists every job and a
total per group and overall; above it :func:`stage_table` gives the groups alone (the paper-run page's table).
"""

from __future__ import annotations

import csv
from pathlib import Path

from .. import markdown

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
    lines = []
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(row["group"], []).append(row)
    for group, members in groups.items():
        for row in members:
            lines.append((row["job"], minutes_text(row["seconds"]), minutes_text(row["cpu_seconds"]),
                          f"{row['max_rss_mb']:.0f}"))
        if len(members) > 1:
            wall, cpu = (minutes_text(sum(r[k] for r in members)) for k in ("seconds", "cpu_seconds"))
            lines.append((f"**{group}** ({len(members)} jobs)", f"**{wall}**", cpu, ""))
    lines.append((f"**all** ({len(rows)} jobs)", f"**{minutes_text(sum(r['seconds'] for r in rows))}**",
                  minutes_text(sum(r["cpu_seconds"] for r in rows)), ""))
    return markdown.table(["job", "wall time", "CPU time", "peak memory (MB)"], lines)


def _stages(rows: list[dict]) -> dict[str, list[dict]]:
    """The rows by stage (group); single jobs outside any folder (figures, tables) in one stage together, last."""
    stages: dict[str, list[dict]] = {}
    for row in sorted(rows, key=lambda r: r["group"] == r["job"]):
        stages.setdefault(row["group"] if row["group"] != row["job"] else "figures, tables, small steps",
                          []).append(row)
    return stages


def stage_table(rows: list[dict]) -> str:
    """One row per stage (group): jobs, summed wall and CPU time, the cores its jobs kept busy on
    average (CPU / wall), the largest peak memory. Single jobs outside any folder (figures,
    tables) are one row together."""
    stages = _stages(rows)
    lines = []
    for stage, members in [*stages.items(), ("**all**", rows)]:
        wall, cpu = sum(r["seconds"] for r in members), sum(r["cpu_seconds"] for r in members)
        lines.append((stage, len(members), minutes_text(wall), minutes_text(cpu), f"{cpu / wall:.2f}",
                      f"{max(r['max_rss_mb'] for r in members):.0f}"))
    return markdown.table(["stage", "jobs", "wall time (sum)", "CPU time (sum)", "cores busy", "peak memory (MB)"],
                          lines)


def other_cpu_estimate(rows: list[dict], other_rows: list[dict]) -> list[dict]:
    """The run's CPU time per stage carried over to another CPU, by the ratio of the two CPUs' CPU time on the
    jobs both timed (the same job names: an older run there); a stage with no such job takes the ratio over
    all of them. An estimate: the code of a job may have changed between the two runs.

    Args:
        rows: this run's benchmark rows (:func:`read_benchmarks`).
        other_rows: the other CPU's.

    Returns:
        one dict per stage and one for the whole run: ``stage``, ``cpu_seconds`` (here), ``common`` (jobs both
        timed), ``ratio`` (there over here), ``estimate_seconds`` (there).

    Raises:
        ValueError: the two runs timed no job in common.
    """
    other = {row["job"]: row["cpu_seconds"] for row in other_rows}

    def ratio(members):
        common = [row for row in members if row["job"] in other]
        here = sum(row["cpu_seconds"] for row in common)
        return len(common), (sum(other[row["job"]] for row in common) / here if here else None)

    total_common, overall = ratio(rows)
    if overall is None:
        raise ValueError("the two runs timed no job in common")
    out = []
    for stage, members in _stages(rows).items():
        common, found = ratio(members)
        cpu = sum(row["cpu_seconds"] for row in members)
        out.append({"stage": stage, "cpu_seconds": cpu, "common": common, "ratio": found or overall,
                    "estimate_seconds": cpu * (found or overall)})
    cpu, estimate = sum(r["cpu_seconds"] for r in out), sum(r["estimate_seconds"] for r in out)
    return out + [{"stage": "**all**", "cpu_seconds": cpu, "common": total_common, "ratio": estimate / cpu,
                   "estimate_seconds": estimate}]


def estimate_table(estimate: list[dict], here: str, other: str) -> str:
    """:func:`other_cpu_estimate` as Markdown, the CPUs named in the header."""
    return markdown.table(
        ["stage", f"CPU time on {here}", "jobs timed on both", f"{other} / {here}", f"{other}, estimated"],
        [(row["stage"], minutes_text(row["cpu_seconds"]), row["common"], f"{row['ratio']:.2f}",
          minutes_text(row["estimate_seconds"])) for row in estimate])
