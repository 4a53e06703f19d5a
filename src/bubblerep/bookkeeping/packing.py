"""How well a run kept its cores busy, from its own Snakemake log and benchmark files: no second run.

Snakemake's log gives each job's start and finish (one-second resolution) and its threads (a
``threads:`` line where it is more than one); the rules' ``benchmark:`` files give each job's CPU
time (:mod:`bubblerep.bookkeeping.stage_times`). Over the run's wall time W (first start to last finish) on C
cores:

- core-minutes: the sum of the jobs' CPU time, what the run computed;
- the floor: core-minutes / C, the wall time of perfect packing;
- the packing ratio: W / floor (1 is perfect; issue goal ≤ 1.05);
- idle core-minutes: C·W − core-minutes, the sum of two parts:
  - *no job*: core-time with no job on it (C minus the running jobs' threads, where positive),
    which ordering the jobs can win back;
  - *held, not computing*: core-time a job held (threads × its wall time) without computing on it
    (a two-thread stage's serial parts, a job's start-up), which only the job itself can win back;
- the longest stretch with a core free, and when it began: where the order of jobs lost most.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

from .stage_times import SUFFIX, minutes_text

_STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
_START = re.compile(r"^(?:local)?rule (\w+):$")
_FINISH = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")
_FIELD = re.compile(r"^\s+(\w+): (.*)$")


@dataclass
class ScheduledJob:
    """One job as the log saw it: ``start_s``/``end_s`` in seconds from the run's first start."""

    jobid: int
    rule: str
    threads: int
    benchmark: str | None
    start_s: float
    end_s: float = float("nan")
    cpu_seconds: float = 0.0


def read_schedule(log_path: str | Path) -> list[ScheduledJob]:
    """Every job of a Snakemake log with its start, finish and threads, in start order.

    Args:
        log_path: the run's log (Snakemake's output, as ``bubblerep run-record --log`` keeps it).

    Returns:
        The jobs that started, ``end_s`` NaN for one that never finished (a killed run).

    Raises:
        ValueError: the log holds no job start.
    """
    jobs: dict[int, ScheduledJob] = {}
    stamp = t0 = block = None  # block: the fields of the job start being read
    for line in [*Path(log_path).read_text().splitlines(), ""]:
        if block is not None and (m := _FIELD.match(line)):
            block[m.group(1)] = m.group(2).strip()
            continue
        if block is not None:  # a start block ends at its first unindented line
            jobs[int(block["jobid"])] = ScheduledJob(
                jobid=int(block["jobid"]), rule=block["rule"], threads=int(block.get("threads", 1)),
                benchmark=block.get("benchmark"), start_s=block["start_s"])
            block = None
        if m := _STAMP.match(line):
            stamp = datetime.strptime(" ".join(m.group(1).split()), "%a %b %d %H:%M:%S %Y")
            t0 = t0 or stamp
        elif (m := _START.match(line)) and stamp is not None:
            block = {"rule": m.group(1), "start_s": (stamp - t0).total_seconds()}
        elif (m := _FINISH.match(line)) and int(m.group(1)) in jobs:
            jobs[int(m.group(1))].end_s = (stamp - t0).total_seconds()
    if not jobs:
        raise ValueError(f"no job start in {log_path}: not a Snakemake log?")
    return sorted(jobs.values(), key=lambda j: (j.start_s, j.jobid))


def attach_cpu_times(jobs: list[ScheduledJob], benchmarks: list[dict]) -> list[ScheduledJob]:
    """Each job's CPU time from its benchmark row (``stage_times.read_benchmarks``); 0 without one.

    Args:
        jobs: the schedule (:func:`read_schedule`).
        benchmarks: the run's benchmark rows, ``job`` being the path under the run's log folder.

    Returns:
        The same jobs, ``cpu_seconds`` set.

    Raises:
        ValueError: a job's benchmark file is not among the rows (the wrong run's benchmarks).
    """
    by_job = {row["job"]: row["cpu_seconds"] for row in benchmarks}
    for job in jobs:
        if job.benchmark is None:
            continue
        matches = [cpu for name, cpu in by_job.items() if job.benchmark.endswith(f"/{name}{SUFFIX}")]
        if len(matches) != 1:
            raise ValueError(f"job {job.jobid} ({job.rule}): its benchmark {job.benchmark} is not among the "
                             f"{len(by_job)} benchmark files given")
        job.cpu_seconds = matches[0]
    return jobs


def packing_summary(jobs: list[ScheduledJob], cores: int) -> dict:
    """The run's packing on ``cores`` cores.

    Args:
        jobs: the schedule with CPU times (:func:`attach_cpu_times`), every job finished.
        cores: the cores the run was given (its ``--cores``).

    Returns:
        ``wall_s``, ``core_s`` (CPU), ``floor_s`` (core_s / cores), ``ratio`` (wall / floor),
        ``idle_core_s`` (cores·wall − CPU), ``no_job_core_s``, ``held_idle_core_s`` (their two parts),
        ``gap_s`` and ``gap_start_s`` (the longest stretch with a core free, and its start from the first
        job's start) and ``cores``.

    Raises:
        ValueError: a job never finished, or ``cores`` is not positive.
    """
    if cores < 1:
        raise ValueError(f"cores must be positive, got {cores}")
    if unfinished := [j.rule for j in jobs if not j.end_s == j.end_s]:
        raise ValueError(f"{len(unfinished)} jobs never finished ({', '.join(unfinished[:3])}): the run was cut")
    wall = max(j.end_s for j in jobs) - min(j.start_s for j in jobs)
    cpu = sum(j.cpu_seconds for j in jobs)
    no_job, gap, gap_start, open_since = 0.0, 0.0, 0.0, None
    for t_a, t_b in _intervals(jobs):
        busy = sum(min(j.threads, cores) for j in jobs if j.start_s <= t_a and j.end_s >= t_b)
        no_job += max(cores - busy, 0) * (t_b - t_a)
        open_since = (t_a if open_since is None else open_since) if busy < cores else None
        if open_since is not None and t_b - open_since > gap:
            gap, gap_start = t_b - open_since, open_since
    idle = cores * wall - cpu
    return {"cores": cores, "wall_s": wall, "core_s": cpu, "floor_s": cpu / cores, "ratio": wall * cores / cpu,
            "idle_core_s": idle, "no_job_core_s": no_job, "held_idle_core_s": idle - no_job,
            "gap_s": gap, "gap_start_s": gap_start}


def _intervals(jobs: list[ScheduledJob]):
    """The consecutive intervals between any two job starts or finishes."""
    edges = sorted({t for j in jobs for t in (j.start_s, j.end_s)})
    return zip(edges[:-1], edges[1:])


def packing_table(summary: dict) -> str:
    """The packing as a Markdown table (what ``bubblerep stage-times --schedule`` adds)."""
    c = summary["cores"]
    rows = [
        ("wall time (first job's start to last job's end)", minutes_text(summary["wall_s"])),
        ("core-minutes (CPU time of every job)", f"{summary['core_s'] / 60:.1f}"),
        (f"floor on {c} cores (core-minutes / {c})", minutes_text(summary["floor_s"])),
        ("packing ratio (wall time / floor; 1 is perfect)", f"{summary['ratio']:.2f}"),
        (f"idle core-minutes ({c} × wall time − core-minutes)", f"{summary['idle_core_s'] / 60:.1f}"),
        ("… with no job on the core (the order of jobs)", f"{summary['no_job_core_s'] / 60:.1f}"),
        ("… held by a job, not computing (the jobs themselves)", f"{summary['held_idle_core_s'] / 60:.1f}"),
        ("the longest stretch with a core free", f"{minutes_text(summary['gap_s'])}, from minute "
                                                  f"{summary['gap_start_s'] / 60:.1f}"),
    ]
    return "| packing | measured |\n|---|---|\n" + "".join(f"| {name} | {value} |\n" for name, value in rows)
