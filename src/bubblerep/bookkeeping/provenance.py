"""Whether published results are still what the code at HEAD computes: judged by stage, not by commit.

A run's Snakemake records (``.snakemake/metadata``, one per output: the rule, its shell text or run block,
its params, which hold the stage's code hash and its config sections, and its inputs) are kept with the
published files, the checkout's path written as :data:`ROOT_TOKEN` so that they hold in any clone. To judge
them at another commit, :func:`outputs_to_remake` puts them into an empty working directory beside an empty
placeholder for every output (dated a day ahead, so that no modification time triggers anything) and asks
Snakemake, on the run's own config and targets, which outputs it would remake
(``--summary --rerun-triggers params code input``): those whose code, params or set of inputs changed, and
everything downstream of them, by Snakemake's own rules. A file the checkout holds that a job read (a
committed reference, a benchmark record) counts by its SHA-256, which the records keep beside
(:func:`repository_inputs`). Snakemake's ``--list-changes params`` is not used: in 9.27 it lists the first
output of every job, changed or not.

Standard library only, as its sibling :mod:`~bubblerep.bookkeeping.run_state`.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable
from pathlib import Path

from .run_state import METADATA, snakemake_records

ROOT_TOKEN = "{root}"  # the checkout's absolute path in a kept record
NOT_IN_DAG = "(none: not in the targets' DAG)"  # the rule of a recorded output the targets no longer make
UPSTREAM = "upstream remade"  # why Snakemake remakes an output whose own job is unchanged
_AHEAD_S = 86400.0  # the placeholders' modification time, ahead of any checkout's files


def kept_records(workdir: str | Path, root: str | Path, prefixes: Iterable[str]) -> dict[str, dict]:
    """Snakemake's records of the outputs under ``prefixes`` (``results/paper/``, ``figures/paper/``), for
    keeping with a publish.

    Args:
        workdir: the run's working directory (its ``.snakemake/metadata``).
        root: the checkout whose path the records hold (the Snakefile's folder), written as :data:`ROOT_TOKEN`.
        prefixes: the output paths' beginnings to keep (relative to ``workdir``).

    Returns:
        output path -> its record, without the times, host-specific fields and checksums Snakemake keeps.
    """
    prefixes = tuple(prefixes)
    kept = {}
    for output, path in sorted(snakemake_records(Path(workdir) / METADATA).items()):
        if not output.startswith(prefixes):
            continue
        record = json.loads(path.read_text())
        if record.get("incomplete"):
            continue
        for key in ("starttime", "endtime", "job_hash", "external_jobid", "input_checksums"):
            record.pop(key, None)
        kept[output] = json.loads(json.dumps(record).replace(str(Path(root).resolve()), ROOT_TOKEN))
    return kept


def repository_inputs(records: dict[str, dict]) -> list[str]:
    """The checkout's own files the recorded jobs read (``{root}/...`` inputs), relative to the checkout."""
    prefix = ROOT_TOKEN + "/"
    return sorted({name.removeprefix(prefix) for record in records.values() for name in record.get("input", [])
                   if name.startswith(prefix)})


def file_digests(root: str | Path, names: Iterable[str]) -> dict[str, str | None]:
    """SHA-256 of each file under ``root`` (None for one that is not there)."""
    root = Path(root)
    return {name: (hashlib.sha256((root / name).read_bytes()).hexdigest() if (root / name).is_file() else None)
            for name in names}


def record_path(output: str) -> Path:
    """Where Snakemake keeps an output's record under ``.snakemake/metadata``: the path in URL-safe base64,
    cut into folders named with a leading @ where it is longer than a file name may be."""
    encoded = base64.urlsafe_b64encode(output.encode()).decode()
    limit = (os.pathconf("/", "PC_NAME_MAX") if os.name == "posix" else 255) - 1
    parts = [encoded[i:i + limit] for i in range(0, len(encoded), limit)]
    return Path(*["@" + part for part in parts[:-1]], parts[-1])


def write_placeholders(records: dict[str, dict], workdir: str | Path, root: str | Path,
                       also: Iterable[str] = ()) -> None:
    """An empty file for every recorded output and its record, the records pointing at ``root``.

    Args:
        records: :func:`kept_records`.
        workdir: an empty working directory.
        root: the checkout judged (its path replaces :data:`ROOT_TOKEN`).
        also: more files a job leaves that Snakemake counts as its outputs but keeps no record of (its
            benchmark file).
    """
    workdir, ahead = Path(workdir), time.time() + _AHEAD_S
    text = str(Path(root).resolve())
    for name in [*records, *also]:
        placeholder = workdir / name
        placeholder.parent.mkdir(parents=True, exist_ok=True)
        placeholder.touch()
        os.utime(placeholder, (ahead, ahead))
    for output, record in records.items():
        target = workdir / METADATA / record_path(output)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(json.dumps(record).replace(ROOT_TOKEN, text))


def pending_outputs(summary: str) -> tuple[dict[str, str], set[str]]:
    """The outputs a ``snakemake --summary`` table plans to remake (``update pending``), each with its rule and
    Snakemake's reason (``rule NAME: params changed``), and every output it lists."""
    lines = [line.split("\t") for line in summary.splitlines() if "\t" in line]
    if not lines or lines[0][0] != "output_file":
        raise ValueError("not a snakemake --summary table:\n" + summary[-2000:])
    header = lines[0]
    column = {name: header.index(name) for name in ("output_file", "rule", "status", "plan")}
    rows = [dict(zip(column, (row[i] for i in column.values()))) for row in lines[1:] if len(row) == len(header)]
    because = {"ok": UPSTREAM}  # Snakemake's status of a job remade for one upstream of it
    pending = {row["output_file"]: f"rule {row['rule']}: {because.get(row['status'], row['status'])}"
               for row in rows if row["plan"] == "update pending"}
    return pending, {row["output_file"] for row in rows}


def outputs_to_remake(records: dict[str, dict], root: str | Path, config: dict, targets: Iterable[str],
                      also: Iterable[str] = (), extra_args: Iterable[str] = ()) -> dict[str, str]:
    """The recorded outputs the checkout at ``root`` would remake, on the recorded run's config and targets.

    Args:
        records: :func:`kept_records` of the run.
        root: the checkout judged (its ``Snakefile``).
        config: the run's config (as its publish wrote it).
        targets: the run's targets (``all``).
        also: the jobs' files without a record that Snakemake wants to see (:func:`write_placeholders`).
        extra_args: more ``snakemake`` arguments.

    Returns:
        output -> its rule and Snakemake's reason (:func:`pending_outputs`), for every output Snakemake would
        remake: its job's code, params or inputs changed,
        or those of a job upstream; an output no longer in the targets' DAG (its rule gone, or not run for
        them) as :data:`NOT_IN_DAG`, since nothing says it would come out the same.

    Raises:
        RuntimeError: Snakemake did not build the DAG (its message's end).
    """
    root = Path(root).resolve()
    with tempfile.TemporaryDirectory(prefix="bubblerep-provenance-") as tmp:
        workdir = Path(tmp) / "run"
        write_placeholders(records, workdir, root, also)
        configfile = Path(tmp) / "config.json"  # YAML is a superset of JSON
        configfile.write_text(json.dumps(config))
        done = subprocess.run(
            [sys.executable, "-m", "snakemake", "--snakefile", str(root / "Snakefile"), "--directory",
             str(workdir), "--configfile", str(configfile), "--rerun-triggers", "params", "code", "input",
             "--summary", "--nolock", *extra_args, *targets],
            capture_output=True, text=True, cwd=root, env={**os.environ, "PYTHONPATH": str(root / "src")})
    if done.returncode != 0:
        raise RuntimeError(f"snakemake --summary failed ({done.returncode}):\n{done.stderr[-3000:]}")
    pending, listed = pending_outputs(done.stdout)
    return {output: pending.get(output, NOT_IN_DAG) for output in records
            if output in pending or output not in listed}
