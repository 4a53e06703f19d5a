"""How well a run kept its cores busy, from its own Snakemake log and benchmark files: no second run.

Snakemake's log gives each job's start and finish (one-second resolution) and its threads (a
``threads:`` line where it is more than one). A rule with a ``message:`` is logged as ``Job N: message``
and its shell command, without that block: its threads are then the command's ``--threads N`` (1 without),
its benchmark file the one named like its log (``> logs/RUN/NAME.log``: this workflow names both by the
job), and its rule the ``Finished jobid`` line's. The rules' ``benchmark:`` files give each job's CPU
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

The benchmark files undercount a job's CPU time: Snakemake samples it (``snakemake/benchmark.py``: every 0.5 s
for the first 30 samples, then every ``BENCHMARK_INTERVAL`` = 30 s) and keeps the last sample, so the CPU a
long job spends after its last sample, up to 30 s, is in no file, and shows as core-time held, not computing.
Where the run's record (``bubblerep run-record``) is given, the kernel's count is added: the CPU time of every
process the run started (their ``getrusage`` children's time, nothing sampled), less Snakemake's own process
where the record has it, against the core-minutes the run held (cores × its wall time, start-up included):
the packing by the kernel's count. A job a stop cut has its CPU in that count, so it is shown for a run of one
segment only.

A run of several starts (``bubblerep run-record`` appends a ``# run-record: segment N started`` line to its log
at each) is packed segment by segment and summed: the time between two segments (no machine) is no one's,
and a job a stop cut is core-time held without a result, restarted work counted as waste.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

from .. import markdown
from .stage_times import SUFFIX, minutes_text

_STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
_START = re.compile(r"^(?:local)?rule (\w+):$")
_FINISH = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")
_FIELD = re.compile(r"^\s+(\w+): (.*)$")
_MESSAGE = re.compile(r"^Job (\d+): ")
_SHELL = re.compile(r"^Shell command: (.*)$")
_THREADS = re.compile(r"--threads[= ](\d+)")
_LOG = re.compile(r">>? *(\S+)\.log(?: 2>&1)?\s*$")
_SEGMENT = re.compile(r"^# run-record: segment \d+ started")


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
    cut: bool = False  # a stop ended it (end_s: the segment's last time seen); its work is redone later
    benchmark_from_log: bool = False  # benchmark inferred from the log's name (a job logged by its message)


def read_segments(log_path: str | Path) -> list[list[ScheduledJob]]:
    """Every job of a Snakemake log with its start, finish and threads, in start order, per segment of the
    run (one for a log of one start); times in seconds from the segment's first start.

    Args:
        log_path: the run's log (Snakemake's output, as ``bubblerep run-record --log`` keeps it).

    Returns:
        per segment its jobs; a job the segment's end cut is ``cut``, ending at the segment's last time.

    Raises:
        ValueError: the log holds no job start.
    """
    lines = Path(log_path).read_text().splitlines()
    cuts = [i for i, line in enumerate(lines) if _SEGMENT.match(line)]
    parts = [lines[a:b] for a, b in zip([0, *cuts], [*cuts, len(lines)])]
    segments = [jobs for jobs in map(_schedule, parts) if jobs]
    if not segments:
        raise ValueError(f"no job start in {log_path}: not a Snakemake log?")
    return segments


def read_schedule(log_path: str | Path) -> list[ScheduledJob]:
    """The jobs of a log of one start (:func:`read_segments`'s first segment), an unfinished job's ``end_s`` NaN.

    Args:
        log_path: the run's log.

    Returns:
        the jobs that started, in start order.

    Raises:
        ValueError: the log holds no job start.
    """
    jobs = read_segments(log_path)[0]
    for job in jobs:
        if job.cut:
            job.end_s, job.cut = float("nan"), False
    return jobs


def _schedule(lines: list[str]) -> list[ScheduledJob]:
    """One segment's jobs (see :func:`read_segments`)."""
    jobs: dict[int, ScheduledJob] = {}
    stamp = t0 = block = messaged = None  # block: the fields of a rule block; messaged: a `Job N:` start's job
    for line in [*lines, ""]:
        if block is not None and (m := _FIELD.match(line)):
            block[m.group(1)] = m.group(2).strip()
            continue
        if block is not None:  # a start block ends at its first unindented line
            jobs[int(block["jobid"])] = ScheduledJob(
                jobid=int(block["jobid"]), rule=block["rule"], threads=int(block.get("threads", 1)),
                benchmark=block.get("benchmark"), start_s=block["start_s"])
            block = None
        if m := _STAMP.match(line):
            stamp, messaged = datetime.strptime(" ".join(m.group(1).split()), "%a %b %d %H:%M:%S %Y"), None
            t0 = t0 or stamp
        elif (m := _START.match(line)) and stamp is not None:
            block = {"rule": m.group(1), "start_s": (stamp - t0).total_seconds()}
        elif (m := _MESSAGE.match(line)) and stamp is not None:
            messaged = jobs[int(m.group(1))] = ScheduledJob(jobid=int(m.group(1)), rule="?", threads=1,
                                                            benchmark=None, start_s=(stamp - t0).total_seconds())
        elif (m := _SHELL.match(line)) and messaged is not None:
            _read_command(messaged, m.group(1))
        elif (m := _FINISH.match(line)) and int(m.group(1)) in jobs:
            job = jobs[int(m.group(1))]
            job.end_s, job.rule = (stamp - t0).total_seconds(), m.group(2)
    for job in jobs.values():
        if job.end_s != job.end_s:
            job.end_s, job.cut = (stamp - t0).total_seconds(), True
    return sorted(jobs.values(), key=lambda j: (j.start_s, j.jobid))


def _read_command(job: ScheduledJob, command: str) -> None:
    """A job logged by its message: its threads and benchmark file from its shell command."""
    if m := _THREADS.search(command):
        job.threads = int(m.group(1))
    if m := _LOG.search(command):
        job.benchmark, job.benchmark_from_log = f"{m.group(1)}{SUFFIX}", True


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
        if job.benchmark is None or job.cut:  # a cut job's benchmark file is its rerun's
            continue
        matches = [cpu for name, cpu in by_job.items() if job.benchmark.endswith(f"/{name}{SUFFIX}")]
        if not matches and job.benchmark_from_log:  # a rule with a log and no benchmark: no CPU time to show
            continue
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
    return {"cores": cores, "wall_s": wall, "core_s": cpu, "floor_s": cpu / cores,
            "ratio": wall * cores / cpu if cpu else float("inf"),  # a segment of cut jobs alone computed nothing
            "idle_core_s": idle, "no_job_core_s": no_job, "held_idle_core_s": idle - no_job,
            "gap_s": gap, "gap_start_s": gap_start}


def run_packing(log_path: str | Path, benchmarks: list[dict], cores: int) -> dict:
    """The whole run's packing over its segments: each segment packed alone (:func:`packing_summary`, its cut
    jobs holding their cores to the stop with no CPU time to show), then summed; the longest free stretch is
    the longest of any segment's.

    Args:
        log_path: the run's log (:func:`read_segments`).
        benchmarks: the run's benchmark rows.
        cores: the run's ``--cores``.

    Returns:
        :func:`packing_summary`'s keys over the run, and ``segments`` (how many).
    """
    parts = [packing_summary(attach_cpu_times(jobs, benchmarks), cores) for jobs in read_segments(log_path)]
    total = {key: sum(p[key] for p in parts) for key in ("wall_s", "core_s", "idle_core_s", "no_job_core_s",
                                                         "held_idle_core_s")}
    longest = max(parts, key=lambda p: p["gap_s"])
    return {**total, "cores": cores, "floor_s": total["core_s"] / cores,
            "ratio": total["wall_s"] * cores / total["core_s"], "gap_s": longest["gap_s"],
            "gap_start_s": longest["gap_start_s"], "segments": len(parts)}


def kernel_packing(record: dict) -> dict:
    """The packing by the kernel's count, from a run's record (a run of one segment, finished).

    Args:
        record: the run's record (:mod:`bubblerep.bookkeeping.run_record`).

    Returns:
        ``held_s`` (the core-seconds the run held: cores × wall time), ``cpu_s`` (the CPU time of every process
        it started), ``scheduler_cpu_s`` (Snakemake's own; None where the record has none), ``work_cpu_s``
        (the jobs': the CPU time less Snakemake's where known) and ``ratio`` (held / work).

    Raises:
        ValueError: the record has several segments, or no CPU count (an unfinished segment, an old record).
    """
    if "segments" not in record:
        raise ValueError("a record from before run-record kept segments: it has no CPU count")
    if len(record["segments"]) != 1:
        raise ValueError(f"a run of {len(record['segments'])} segments: a stop's cut jobs are in the kernel's count")
    segment = record["segments"][0]
    if segment.get("cpu_minutes") is None or segment.get("core_minutes") is None:
        raise ValueError("the record's segment has no CPU count: it did not finish")
    held, cpu = 60.0 * segment["core_minutes"], 60.0 * segment["cpu_minutes"]
    own = segment.get("scheduler_cpu_minutes")
    scheduler = None if own is None else 60.0 * own
    work = cpu - (scheduler or 0.0)
    return {"held_s": held, "cpu_s": cpu, "scheduler_cpu_s": scheduler, "work_cpu_s": work, "ratio": held / work}


def _intervals(jobs: list[ScheduledJob]):
    """The consecutive intervals between any two job starts or finishes."""
    edges = sorted({t for j in jobs for t in (j.start_s, j.end_s)})
    return zip(edges[:-1], edges[1:])


def packing_table(summary: dict, kernel: dict | None = None) -> str:
    """The packing as a Markdown table (what ``bubblerep stage-times --schedule`` adds), with the packing by the
    kernel's count (:func:`kernel_packing`) where given."""
    c = summary["cores"]
    over = f", summed over its {summary['segments']} segments" if summary.get("segments", 1) > 1 else ""
    rows = [
        (f"wall time (first job's start to last job's end{over})", minutes_text(summary["wall_s"])),
        ("core-minutes (CPU time of every job, its benchmark file's: sampled)", f"{summary['core_s'] / 60:.1f}"),
        (f"floor on {c} cores (core-minutes / {c})", minutes_text(summary["floor_s"])),
        ("packing ratio (wall time / floor; 1 is perfect)", f"{summary['ratio']:.2f}"),
        (f"idle core-minutes ({c} × wall time − core-minutes)", f"{summary['idle_core_s'] / 60:.1f}"),
        ("… with no job on the core (the order of jobs)", f"{summary['no_job_core_s'] / 60:.1f}"),
        ("… held by a job, not computing (the jobs themselves)", f"{summary['held_idle_core_s'] / 60:.1f}"),
        ("the longest stretch with a core free", f"{minutes_text(summary['gap_s'])}, from minute "
                                                  f"{summary['gap_start_s'] / 60:.1f}"),
    ]
    if kernel is not None:
        own = kernel["scheduler_cpu_s"]
        rows += [
            (f"by the kernel's count: core-minutes held ({c} × the run's wall time)", f"{kernel['held_s'] / 60:.1f}"),
            ("… CPU-minutes of every process the run started", f"{kernel['cpu_s'] / 60:.1f}"),
            ("… of them Snakemake's own", "not recorded (counted as work)" if own is None else f"{own / 60:.2f}"),
            ("packing ratio by the kernel's count (held / the jobs' CPU-minutes)", f"{kernel['ratio']:.3f}"),
        ]
    return markdown.table(["packing", "measured"], rows)
