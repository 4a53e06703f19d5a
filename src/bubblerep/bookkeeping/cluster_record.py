"""A record of one run on a SLURM cluster: each job's SLURM id, state, elapsed time, what it asked for and
what it used, from the run's own files: Snakemake's log (which Snakemake job went to which SLURM job, and
what its rule declared), the scheduler's job log (``jobcomp/filetxt``: state, start, end, granted CPUs,
memory and time) and the rules' benchmark files (CPU time and peak memory used). No accounting database.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

from .packing import read_schedule
from .stage_times import SUFFIX, minutes_text

_SUBMITTED = re.compile(r"Job (\d+) has been submitted with SLURM jobid (\d+)")
_JOBCOMP_FIELD = re.compile(r"(\w+)=(\S*)")


@dataclass(frozen=True)
class ClusterJob:
    """One SLURM job of the run: ``mem_mb`` and ``time_limit_min`` as granted, ``max_rss_mb`` as used."""

    slurm_id: int
    rule: str
    state: str
    elapsed_s: float
    cpus: int
    mem_mb: float
    time_limit_min: float
    cpu_s: float
    max_rss_mb: float


def read_jobcomp(path: str | Path) -> dict[int, dict[str, str]]:
    """The scheduler's job log (``JobCompType=jobcomp/filetxt``): one ``key=value`` line per finished job.

    Args:
        path: the log (``JobCompLoc``).

    Returns:
        SLURM job id -> its fields (``JobState``, ``StartTime``, ``EndTime``, ``Tres``, ``TimeLimit``, ...).
    """
    jobs = {}
    for line in Path(path).read_text().splitlines():
        fields = dict(_JOBCOMP_FIELD.findall(line))
        if "JobId" in fields:
            jobs[int(fields["JobId"])] = fields
    return jobs


def _mem_mb(tres: str) -> float:
    memory = dict(item.split("=", 1) for item in tres.split(",") if "=" in item).get("mem", "")
    scale = {"K": 1 / 1024, "M": 1.0, "G": 1024.0, "T": 1024.0**2}
    return float(memory[:-1]) * scale[memory[-1]] if memory and memory[-1] in scale else float("nan")


def cluster_jobs(log: str | Path, jobcomp: str | Path, benchmarks: list[dict]) -> list[ClusterJob]:
    """Every job the run submitted, joined across the three files.

    Args:
        log: the run's Snakemake log.
        jobcomp: the scheduler's job log.
        benchmarks: the run's benchmark rows (``stage_times.read_benchmarks``).

    Returns:
        The jobs in submission order.

    Raises:
        ValueError: the log submitted no SLURM job, or a submitted job is missing from the job log.
    """
    text = Path(log).read_text()
    submitted = [(int(a), int(b)) for a, b in _SUBMITTED.findall(text)]
    if not submitted:
        raise ValueError(f"{log} submitted no SLURM job: not a run with the slurm executor?")
    schedule = {job.jobid: job for job in read_schedule(log)}
    finished = read_jobcomp(jobcomp)
    usage = {row["job"]: row for row in benchmarks}
    out = []
    for jobid, slurm_id in submitted:
        if slurm_id not in finished:
            raise ValueError(f"SLURM job {slurm_id} is not in the job log {jobcomp}")
        fields, job = finished[slurm_id], schedule.get(jobid)
        start, end = (datetime.fromisoformat(fields[k]) for k in ("StartTime", "EndTime"))
        bench = job.benchmark if job else None
        used = next((row for name, row in usage.items() if bench and bench.endswith(f"/{name}{SUFFIX}")), {})
        cpus = dict(item.split("=", 1) for item in fields.get("Tres", "").split(",") if "=" in item).get("cpu", "0")
        limit = fields.get("TimeLimit", "")
        out.append(ClusterJob(slurm_id=slurm_id, rule=job.rule if job else "?", state=fields.get("JobState", "?"),
                              elapsed_s=(end - start).total_seconds(), cpus=int(cpus), mem_mb=_mem_mb(fields["Tres"]),
                              time_limit_min=float(limit) if limit.isdigit() else float("nan"),
                              cpu_s=used.get("cpu_seconds", float("nan")),
                              max_rss_mb=used.get("max_rss_mb", float("nan"))))
    return out


def wall_seconds(log: str | Path) -> float:
    """A run's wall time from its Snakemake log: its first job's start to its last job's finish.

    Args:
        log: the run's Snakemake log.

    Returns:
        seconds (one-second resolution, the log's).
    """
    jobs = read_schedule(log)
    return max(job.end_s for job in jobs) - min(job.start_s for job in jobs)


def record_markdown(jobs: list[ClusterJob], cluster_wall_s: float, local_wall_s: float | None = None) -> str:
    """The record as Markdown: one row per SLURM job, then the wall times.

    Args:
        jobs: :func:`cluster_jobs`.
        cluster_wall_s: the cluster run's wall time.
        local_wall_s: the local run's of the same config on the same machine, if measured.

    Returns:
        the Markdown.
    """
    def measured(value, text):
        return "–" if value != value else text(value)  # NaN: the rule has no benchmark file

    lines = ["| SLURM job | rule | state | elapsed | CPUs | memory asked (MB) | memory used, peak RSS (MB) "
             "| time limit (min) | CPU time used |", "|---|---|---|---|---|---|---|---|---|"]
    for j in jobs:
        rss, cpu = measured(j.max_rss_mb, "{:.0f}".format), measured(j.cpu_s, minutes_text)
        lines.append(f"| {j.slurm_id} | {j.rule} | {j.state} | {minutes_text(j.elapsed_s)} | {j.cpus} | {j.mem_mb:.0f} "
                     f"| {rss} | {j.time_limit_min:.0f} | {cpu} |")
    lines += ["", f"Wall time through SLURM: **{minutes_text(cluster_wall_s)}** ({len(jobs)} jobs)."]
    if local_wall_s is not None:
        lines[-1] += (f" The same config run locally on the same machine: {minutes_text(local_wall_s)} "
                      f"({cluster_wall_s / local_wall_s:.2f} x).")
    return "\n".join(lines) + "\n"
