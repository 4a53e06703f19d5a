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

from .. import markdown
from .stage_times import minutes_text

# the executor's line per submission; its log path is logs/slurm/rule_RULE/WILDCARDS/ID.log
_SUBMITTED = re.compile(r"Job (\d+) has been submitted with SLURM jobid (\d+) \(log: (\S+?)\)?\.?$")
_STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
_FINISH = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")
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


def _normalised(name: str) -> str:
    """A job's wildcard values as the executor joins them (``train_relu_128_1``), from a benchmark name
    (``train/relu_128/seed1``): the rules' literal ``seed`` and the separators dropped."""
    return re.sub(r"[/_]+", "_", name.replace("seed", "")).strip("_")


def _benchmark_row(rule: str, wildcards: str, benchmarks: list[dict]) -> dict:
    """The benchmark row of the job whose executor log folder is ``rule_RULE/WILDCARDS`` ({} if none)."""
    key = _normalised(wildcards)
    for row in benchmarks:
        name = row["job"]
        if _normalised(name) == key or (wildcards == rule and name.split("/")[-1] == rule):
            return row
    return {}


def _read_log(log: str | Path) -> tuple[list[tuple[int, int, str]], dict[int, str], float]:
    """(Snakemake job, SLURM job, its executor log) per submission, each job's rule, and the wall seconds
    from the log's first time stamp to its last job's finish."""
    submitted, rules, first, last, stamp = [], {}, None, None, None
    for line in Path(log).read_text().splitlines():
        if m := _STAMP.match(line):
            stamp = datetime.strptime(" ".join(m.group(1).split()), "%a %b %d %H:%M:%S %Y")
            first = first or stamp
        elif m := _SUBMITTED.search(line):
            submitted.append((int(m.group(1)), int(m.group(2)), m.group(3)))
        elif m := _FINISH.match(line):
            rules[int(m.group(1))], last = m.group(2), stamp
    wall = (last - first).total_seconds() if first and last else float("nan")
    return submitted, rules, wall


def cluster_jobs(log: str | Path, jobcomp: str | Path, benchmarks: list[dict]) -> list[ClusterJob]:
    """Every job the run submitted, joined across the three files.

    Args:
        log: the run's Snakemake log (its output).
        jobcomp: the scheduler's job log.
        benchmarks: the run's benchmark rows (``stage_times.read_benchmarks``).

    Returns:
        The jobs in submission order.

    Raises:
        ValueError: the log submitted no SLURM job, or a submitted job is missing from the job log.
    """
    submitted, rules, _ = _read_log(log)
    if not submitted:
        raise ValueError(f"{log} submitted no SLURM job: not a run with the slurm executor?")
    finished = read_jobcomp(jobcomp)
    out = []
    for jobid, slurm_id, job_log in submitted:
        if slurm_id not in finished:
            raise ValueError(f"SLURM job {slurm_id} is not in the job log {jobcomp}")
        fields = finished[slurm_id]
        start, end = (datetime.fromisoformat(fields[k]) for k in ("StartTime", "EndTime"))
        folder = Path(job_log).parent
        rule = rules.get(jobid, folder.parent.name.removeprefix("rule_"))
        used = _benchmark_row(rule, folder.name if folder.parent.name.startswith("rule_") else rule, benchmarks)
        tres = dict(item.split("=", 1) for item in fields.get("Tres", "").split(",") if "=" in item)
        limit = fields.get("TimeLimit", "")
        out.append(ClusterJob(slurm_id=slurm_id, rule=rule, state=fields.get("JobState", "?"),
                              elapsed_s=(end - start).total_seconds(), cpus=int(tres.get("cpu", 0)),
                              mem_mb=_mem_mb(fields.get("Tres", "")),
                              time_limit_min=float(limit) if limit.isdigit() else float("nan"),
                              cpu_s=used.get("cpu_seconds", float("nan")),
                              max_rss_mb=used.get("max_rss_mb", float("nan"))))
    return out


def wall_seconds(log: str | Path) -> float:
    """A run's wall time from its Snakemake log: its first time stamp to its last job's finish.

    Args:
        log: the run's Snakemake log.

    Returns:
        seconds (one-second resolution, the log's).
    """
    return _read_log(log)[2]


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

    header = ["SLURM job", "rule", "state", "elapsed", "CPUs", "memory asked (MB)", "memory used, peak RSS (MB)",
              "time limit (min)", "CPU time used"]
    rows = [(j.slurm_id, j.rule, j.state, minutes_text(j.elapsed_s), j.cpus, f"{j.mem_mb:.0f}",
             measured(j.max_rss_mb, "{:.0f}".format), f"{j.time_limit_min:.0f}", measured(j.cpu_s, minutes_text))
            for j in jobs]
    lines = [markdown.table(header, rows).rstrip("\n")]
    lines += ["", f"Wall time through SLURM: **{minutes_text(cluster_wall_s)}** ({len(jobs)} jobs)."]
    if local_wall_s is not None:
        lines[-1] += (f" The same config run locally on the same machine: {minutes_text(local_wall_s)} "
                      f"({cluster_wall_s / local_wall_s:.2f} x).")
    return "\n".join(lines) + "\n"
