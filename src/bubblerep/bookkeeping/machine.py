"""What this machine computes on, described once: its CPU model, cores, memory, OS, and the instruction set
torch's CPU kernels dispatch to (training is a draw per CPU and kernel level; the digests name the CPUs that
reproduced them). The run record, the digests and the trainer all read it here."""

from __future__ import annotations

import os
import platform
import re
from pathlib import Path


def cpu_model() -> str:
    """The CPU's model name (Linux's /proc/cpuinfo; elsewhere what :mod:`platform` says, or ``unknown``).

    Returns:
        e.g. ``AMD EPYC`` or ``Intel(R) Xeon(R) Platinum 8481C CPU @ 2.70GHz``.
    """
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        names = re.findall(r"^model name\s*:\s*(.+)$", cpuinfo.read_text(), flags=re.M)
        if names:
            return names[0].strip()
    return platform.processor() or "unknown"


def memory_gib() -> float | None:
    """The machine's memory in GiB (Linux's /proc/meminfo), None where unknown."""
    meminfo = Path("/proc/meminfo")
    if meminfo.is_file():
        kib = re.search(r"^MemTotal:\s+(\d+) kB", meminfo.read_text(), flags=re.M)
        return round(int(kib.group(1)) / 2**20, 1) if kib else None
    return None


def machine() -> dict:
    """CPU model, logical cores, memory, OS and Python of this machine (a run record's ``machine``)."""
    return {"cpu": cpu_model(), "logical_cores": os.cpu_count(), "memory_gib": memory_gib(),
            "os": platform.platform(), "python": platform.python_version()}


def torch_capability() -> str:
    """The instruction set torch's CPU kernels dispatch to here (AVX2, AVX512, ...): training rounds by it."""
    import torch

    return torch.backends.cpu.get_cpu_capability()


def machine_label() -> str:
    """What a training run here is a draw of: the CPU and the instruction set torch's kernels dispatch to."""
    return f"{cpu_model()}; torch CPU capability {torch_capability()}"
