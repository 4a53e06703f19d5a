"""The record of one whole run (``docs/paper_run.json``): what ran, from which commit, when, how long, where.

The command runs as a child process whose output is shown and kept in a log; the number of jobs is
Snakemake's own count from that output (its last ``N of M steps (100%) done``).
"""

from __future__ import annotations

import datetime as _dt
import os
import platform
import re
import shlex
import subprocess
import sys
import time
from pathlib import Path

from ..io import git_commit

_DONE = re.compile(r"(\d+) of (\d+) steps \(100%\) done")
_CORES = re.compile(r"(?:^|\s)(?:--cores|-c)[=\s]+(\d+)")


def machine() -> dict:
    """CPU model, logical cores, memory and OS of this machine (Linux's /proc where it has one)."""
    cpu, mem_gib = platform.processor() or "unknown", None
    cpuinfo, meminfo = Path("/proc/cpuinfo"), Path("/proc/meminfo")
    if cpuinfo.exists():
        names = re.findall(r"^model name\s*:\s*(.+)$", cpuinfo.read_text(), flags=re.M)
        cpu = names[0].strip() if names else cpu
    if meminfo.exists():
        kib = re.search(r"^MemTotal:\s+(\d+) kB", meminfo.read_text(), flags=re.M)
        mem_gib = round(int(kib.group(1)) / 2**20, 1) if kib else None
    return {"cpu": cpu, "logical_cores": os.cpu_count(), "memory_gib": mem_gib, "os": platform.platform(),
            "python": platform.python_version()}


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


def run_recorded(command: list[str], log: str | Path) -> dict:
    """Run ``command``, echo and log its output, and return the record (the run's exit code included)."""
    commit, start = git_commit(), _utc_now()
    t0 = time.perf_counter()
    lines = []
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w") as out, subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                                 text=True, bufsize=1) as proc:
        for line in proc.stdout:
            sys.stdout.write(line)
            out.write(line)
            out.flush()
            lines.append(line)
    wall = time.perf_counter() - t0
    return {"command": shlex.join(command), "commit": commit, "start_utc": start, "end_utc": _utc_now(),
            "wall_seconds": round(wall, 1), "exit_code": proc.returncode, "cores": cores_of(command),
            "jobs": jobs_done("".join(lines)), "machine": machine()}
