"""The record of one whole run (``docs/paper_run.json``): what ran, from which commit, when, how long, where.

A run may take several starts (a session ends, a machine is lost): each start of ``bubblerep run-record`` on the
same record appends a **segment** (start, end, the CPU and torch's kernel capability, jobs finished,
core-minutes, the CPU-minutes of all it ran by the kernel's count and of Snakemake's own process) and the record
is rewritten as the run goes (at each finished job), so a killed run leaves its segment behind. A segment found
open when the next one starts was lost with its machine: its end is the last time it was seen. A record resumes
only on its own commit. The log is appended to, a header line per segment. The whole run's numbers are the
segments' sums; the number of jobs is Snakemake's own count from the last segment's output (its last ``N of M
steps (100%) done``).
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import re
import resource
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

from ..io import git_commit, write_text
from ..params import ParameterError
from .machine import machine, torch_capability

_DONE = re.compile(r"(\d+) of (\d+) steps \(100%\) done")
_FINISHED = re.compile(r"^Finished jobid: \d+ \(Rule: (\w+)\)")
_CORES = re.compile(r"(?:^|\s)(?:--cores|-c)[=\s]+(\d+)")


def jobs_done(output: str) -> int | None:
    """Snakemake's job count from its output: M of the last ``M of M steps (100%) done``."""
    found = _DONE.findall(output)
    return int(found[-1][1]) if found else None


def cores_of(command: list[str]) -> int | None:
    """The ``--cores N`` (or ``-c N``) a Snakemake command line asks for."""
    found = _CORES.search(" ".join(command))
    return int(found.group(1)) if found else None


def _utc_now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


def _seconds_between(start: str, end: str) -> float:
    return (_dt.datetime.fromisoformat(end) - _dt.datetime.fromisoformat(start)).total_seconds()


def load_record(path: str | Path, command: list[str], commit: str) -> dict:
    """The record to append a segment to: the one at ``path`` (its open segment closed as lost), or a new one.

    Args:
        path: the record's file.
        command: the command this start runs.
        commit: this checkout's commit (:func:`~bubblerep.io.git_commit`).

    Returns:
        the record, its earlier segments kept.

    Raises:
        ParameterError: the record was started on another commit (a run is one commit's), or from a dirty tree.
    """
    path = Path(path)
    if not path.exists():
        return {"command": shlex.join(command), "commit": commit, "segments": []}
    record = json.loads(path.read_text())
    if "segments" not in record:
        raise ParameterError(f"{path}: a finished single-start record; give --out a new file for a new run")
    if record["commit"] != commit:
        raise ParameterError(f"{path} records a run of commit {record['commit'][:12]}, this checkout is "
                             f"{commit[:12]}: a run resumes only on its own commit (check it out, or start a new "
                             "record)")
    for segment in record["segments"]:
        if segment.get("state") == "running":  # its process never came back: the machine went with it
            segment.update(state="lost", end_utc=segment["last_seen_utc"],
                           wall_seconds=round(_seconds_between(segment["start_utc"], segment["last_seen_utc"]), 1))
    return record


def summarise(record: dict) -> dict:
    """The whole run's numbers from its segments: first start, last end, summed wall time and core-minutes,
    the last segment's exit code, cores, job count and machine.

    Args:
        record: a record with ``segments``.

    Returns:
        the same record, its summary keys rewritten.
    """
    segments = record["segments"]
    last = segments[-1]
    record.update(start_utc=segments[0]["start_utc"], end_utc=last.get("end_utc"),
                  wall_seconds=round(sum(s.get("wall_seconds") or 0.0 for s in segments), 1),
                  core_minutes=round(sum(s.get("core_minutes") or 0.0 for s in segments), 1),
                  exit_code=last.get("exit_code"), cores=last["cores"], jobs=last.get("jobs"),
                  machine=last["machine"])
    return record


class _Segment:
    """One start's segment, kept in the record and written to disk as the run goes."""

    def __init__(self, record: dict, out: Path, command: list[str]):
        self.record, self.out, self.t0 = record, out, time.perf_counter()
        self.cpu0, self.stopped_by = _children_cpu_seconds(), None
        self.data = {"start_utc": _utc_now(), "last_seen_utc": _utc_now(), "end_utc": None, "state": "running",
                     "machine": machine(), "torch_cpu_capability": torch_capability(), "cores": cores_of(command),
                     "jobs_finished": 0, "wall_seconds": None, "core_minutes": None, "cpu_minutes": None,
                     "scheduler_cpu_minutes": None, "exit_code": None, "jobs": None}
        record["segments"].append(self.data)
        self.write()

    def write(self) -> None:
        write_text(self.out, json.dumps(summarise(self.record), indent=1) + "\n")

    def saw(self, line: str, pid: int) -> None:
        """Count a finished job (not the target rule ``all``) and write the record; note the command's own CPU time
        (``pid``'s, Snakemake's: the scheduler's share of ``cpu_minutes``), as of its latest line."""
        own = own_cpu_seconds(pid)
        if own is not None:
            self.data["scheduler_cpu_minutes"] = round(own / 60.0, 2)
        found = _FINISHED.match(line)
        if found:
            self.data["jobs_finished"] += found.group(1) != "all"
            self.data["last_seen_utc"] = _utc_now()
            self.write()

    def close(self, exit_code: int, output_tail: str) -> None:
        """End the segment: its wall time, exit code and state, core-minutes (cores x wall) and the CPU time of
        the command and everything it ran; write the record."""
        wall = time.perf_counter() - self.t0
        state = "finished" if exit_code == 0 else ("interrupted" if self.stopped_by else "failed")
        self.data.update(end_utc=_utc_now(), last_seen_utc=_utc_now(), wall_seconds=round(wall, 1),
                         exit_code=exit_code, jobs=jobs_done(output_tail), state=state,
                         core_minutes=round((self.data["cores"] or 1) * wall / 60.0, 1),
                         cpu_minutes=round((_children_cpu_seconds() - self.cpu0) / 60.0, 1))
        if self.stopped_by:
            self.data["stopped_by"] = signal.Signals(self.stopped_by).name
        self.write()


def own_cpu_seconds(pid: int) -> float | None:
    """User and system time of process ``pid`` itself, its children not counted (Linux's /proc; None where there
    is none or the process is gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime, stime: the stat's 14th, 15th


def _children_cpu_seconds() -> float:
    """User and system time of this process's finished children and theirs (Snakemake, its jobs)."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return children.ru_utime + children.ru_stime


def run_recorded(command: list[str], log: str | Path, out: str | Path) -> dict:
    """Run ``command`` as one segment of the run recorded at ``out``: echo its output, append it to ``log``,
    write the record at each finished job and at the end.

    Args:
        command: the command line (the run: ``snakemake --cores 2 all ...``).
        log: its output, appended to (a header line per segment).
        out: the record (JSON), created or resumed (:func:`load_record`).

    Returns:
        the record; its last segment's ``exit_code`` is the command's (a SIGTERM or SIGINT to this process ends
        the command and every process it started, as a SIGTERM to their group, and the segment says it was
        interrupted: the stop a session's end needs, no job left running).
    """
    out = Path(out)
    record = load_record(out, command, git_commit())
    if record["commit"].endswith("-dirty") or record["commit"] == "unknown":
        raise ParameterError(f"the checkout is {record['commit']}: a recorded run starts from a clean commit")
    segment = _Segment(record, out, command)
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    tail: list[str] = []
    # the command leads a process group of its own, and a stop goes to the whole group: Snakemake alone would
    # wait for its running jobs, and the jobs it starts in the background ignore SIGINT
    with open(log, "a") as keep, subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                                  text=True, bufsize=1, start_new_session=True) as proc:
        def forward(signum, _frame):
            segment.stopped_by = signum
            os.killpg(proc.pid, signal.SIGTERM)

        previous = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT)}
        keep.write(f"# run-record: segment {len(record['segments'])} started {segment.data['start_utc']} on "
                   f"{segment.data['machine']['cpu']} ({segment.data['torch_cpu_capability']})\n")
        try:
            for line in proc.stdout:
                sys.stdout.write(line)
                keep.write(line)
                keep.flush()
                tail = (tail + [line])[-200:]
                segment.saw(line, proc.pid)
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)
    segment.close(proc.returncode, "".join(tail))
    return record
