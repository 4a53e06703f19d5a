"""A stopped run's state, kept in the repository so that a new machine resumes it (docs "The paper run").

``save`` copies what the run has finished (``results/RUN``, ``figures/RUN``, ``logs/RUN``) into a tracked
folder (``runs/RUN/``) with Snakemake's record of each output (``.snakemake/metadata``: the code, params and
inputs it was made from) and a manifest of modification times, which git does not keep and Snakemake compares.
Outputs Snakemake marks incomplete (a job cut mid-way) are left out; the checkpoint of a training job that had
not finished is kept, so that it resumes where it was (a checkpoint is a param, not an output). ``restore``
puts it all back with those times, and Snakemake then runs only the rest.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
from pathlib import Path

from ..io import write_text

MANIFEST = "manifest.json"
_TOPS = ("results", "figures", "logs")
METADATA, _INCOMPLETE = Path(".snakemake") / "metadata", Path(".snakemake") / "incomplete"


def snakemake_records(folder: Path) -> dict[str, Path]:
    """Snakemake's per-output records under ``folder`` (its file names: the output path, URL-safe base64, split
    into folders named with a leading @ where long) by the output path they stand for."""
    out = {}
    for path in folder.rglob("*") if folder.is_dir() else ():
        if path.is_file():
            name = "".join(part.removeprefix("@") for part in path.relative_to(folder).parts)
            try:
                out[base64.urlsafe_b64decode(name + "=" * (-len(name) % 4)).decode()] = path
            except (ValueError, UnicodeDecodeError):
                continue  # not a record of Snakemake's
    return out


def _finished_files(run: str, root: Path) -> list[Path]:
    """The run's files (relative to ``root``) that a stop leaves usable: no incomplete output, and of a training
    job's checkpoint only the unfinished job's (a finished job's log.nc stands beside it)."""
    incomplete = set(snakemake_records(root / _INCOMPLETE))
    files = []
    for top in _TOPS:
        for path in sorted((root / top / run).rglob("*")):
            rel = path.relative_to(root)
            if not path.is_file() or rel.as_posix() in incomplete:
                continue
            if path.name == "checkpoint.pt" and (path.parent / "log.nc").is_file():
                continue
            files.append(rel)
    return files


def save_state(run: str, root: str | Path = ".", to: str | Path | None = None) -> Path:
    """Copy the run's finished files, their Snakemake records and their modification times into ``to``.

    Args:
        run: the run's name.
        root: the run's working directory.
        to: the state folder (default ``runs/RUN`` under ``root``); its saved part is replaced (what else it
            holds, the run's record and log, stays).

    Returns:
        the manifest written.
    """
    root = Path(root)
    to = Path(to) if to else root / "runs" / run
    for part in ("files", "metadata"):
        shutil.rmtree(to / part, ignore_errors=True)
    files = _finished_files(run, root)
    records = snakemake_records(root / METADATA)
    manifest = {"run": run, "files": {}, "metadata": {}}  # metadata: output -> its record's path under it
    for rel in files:
        target = to / "files" / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(root / rel, target)
        manifest["files"][rel.as_posix()] = (root / rel).stat().st_mtime_ns
        if rel.as_posix() in records:
            record = records[rel.as_posix()].relative_to(root / METADATA)
            (to / "metadata" / record).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(root / METADATA / record, to / "metadata" / record)
            manifest["metadata"][rel.as_posix()] = record.as_posix()
    return write_text(to / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True) + "\n")


def restore_state(run: str, root: str | Path = ".", source: str | Path | None = None) -> int:
    """Put a saved state back: the files with their modification times, and Snakemake's records of them.

    Args:
        run: the run's name.
        root: the working directory to restore into.
        source: the state folder (default ``runs/RUN`` under ``root``).

    Returns:
        how many files were restored (0 where there is no saved state).
    """
    root = Path(root)
    source = Path(source) if source else root / "runs" / run
    if not (source / MANIFEST).is_file():
        return 0
    manifest = json.loads((source / MANIFEST).read_text())
    for rel, mtime_ns in manifest["files"].items():
        target = root / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source / "files" / rel, target)
        os.utime(target, ns=(mtime_ns, mtime_ns))
    for record in manifest["metadata"].values():
        target = root / METADATA / record
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source / "metadata" / record, target)
    return len(manifest["files"])
