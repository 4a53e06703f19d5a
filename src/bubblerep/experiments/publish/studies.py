"""The studies published from their own runs (the agents, the two bubbles): their provenance in the manifest.

A study ran in checkouts of its own, one per batch of jobs, each at its own commit, and its files were copied
into docs/ and models/ from there. :func:`study_entry` finds, in one such checkout, the run file each
published file is a byte-for-byte copy of, and keeps what the paper run's provenance keeps
(:func:`~bubblerep.experiments.publish.currency.provenance`): the Snakemake records of those files and of
everything upstream of them, the config the checkout ran on, the SHA-256 of the committed files its jobs read
and of ``constraints.txt``. The manifest's ``studies`` part holds one entry per checkout, and
:func:`~bubblerep.experiments.publish.currency.stale_files` judges them beside the run: a study's file is
current where its own checkout's jobs are what HEAD would run, on the study's own config.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
from collections.abc import Iterable
from pathlib import Path

from ...bookkeeping.provenance import file_digests, kept_records, repository_inputs
from ...io import CODE_PATHS
from .currency import COPY, benchmark_sources


def merged_config(*configs: dict) -> dict:
    """Config files merged as Snakemake merges ``--configfile A B``: a later file's keys replace the earlier's,
    a mapping merged key by key."""
    merged: dict = {}
    for config in configs:
        for key, value in config.items():
            if isinstance(value, dict) and isinstance(merged.get(key), dict):
                merged[key] = merged_config(merged[key], value)
            else:
                merged[key] = value
    return merged


def code_commit(checkout: str | Path) -> str:
    """The last commit of ``checkout`` that changed its code (:data:`~bubblerep.io.CODE_PATHS`)."""
    return subprocess.run(["git", "log", "-1", "--format=%H", "HEAD", "--", *CODE_PATHS,
                           ":(exclude)benchmarks/results"], cwd=checkout,
                          capture_output=True, text=True, check=True).stdout.strip()


def _job(record: dict) -> str:
    """What the records of one job's outputs share (Snakemake keeps one per output)."""
    return json.dumps([record.get(key) for key in ("rule", "shellcmd", "params", "input", "log")])


def upstream_records(records: dict[str, dict], outputs: Iterable[str]) -> dict[str, dict]:
    """The records of ``outputs``, of the other outputs of their jobs (a job with a missing output is judged
    otherwise), and of every recorded output they were made from, directly or not."""
    jobs: dict[str, list[str]] = {}
    for name, record in records.items():
        jobs.setdefault(_job(record), []).append(name)
    todo, kept = list(outputs), {}
    while todo:
        name = todo.pop()
        if name in records and name not in kept:
            kept[name] = records[name]
            todo += [*records[name].get("input", []), *jobs[_job(records[name])]]
    return dict(sorted(kept.items()))


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def study_entry(study: str, checkout: str | Path, config: dict, published: Iterable[Path],
                root: str | Path) -> dict:
    """One checkout's part of a study, for the manifest's ``studies``.

    Args:
        study: the study's name (``agents``, ``two_bubbles``).
        checkout: the checkout the study's jobs ran in (its working directory and Snakefile's folder).
        config: the config they ran on (its config/config.yaml merged with the overlays given).
        published: the committed files to look for among its outputs (under ``root``).
        root: the repository the files were published into.

    Returns:
        study, checkout's folder name, code commit, config, ``sources`` (published file -> {"made_by": copy,
        "from": the run's files}), ``files`` (their SHA-256), the records upstream of them, the committed
        inputs' and ``constraints.txt``'s SHA-256. A published file none of its outputs equals is left out.
    """
    checkout, root = Path(checkout).resolve(), Path(root)
    records = kept_records(checkout, checkout, ["results/", "figures/"])
    made = {name: [name] for name in records if (checkout / name).is_file()}
    made.update((bench, outputs) for bench, outputs in benchmark_sources(records).items()
                if (checkout / bench).is_file())  # a job's benchmark file: made with the job's outputs
    by_digest: dict[str, list[str]] = {}
    for name, outputs in made.items():
        by_digest.setdefault(_sha256(checkout / name), outputs)
    sources, files = {}, {}
    for path in sorted(published):
        digest = _sha256(path)
        if digest in by_digest:
            name = path.relative_to(root).as_posix()
            sources[name], files[name] = {"made_by": COPY, "from": by_digest[digest]}, digest
    kept = upstream_records(records, {s for entry in sources.values() for s in entry["from"]})
    return {"study": study, "checkout": checkout.name, "commit": code_commit(checkout), "config": config,
            "sources": sources, "files": files, "records": kept,
            "checkout_inputs": file_digests(checkout, repository_inputs(kept)),
            "constraints_sha256": file_digests(checkout, ["constraints.txt"])["constraints.txt"]}


def with_entry(studies: list[dict], entry: dict) -> list[dict]:
    """``studies`` with ``entry`` in place of the one of the same study and checkout, else added (not where it
    holds no file); a file another checkout's entry holds stays there: the first checkout whose job made those
    bytes made it (a later one's copy, a selection's, is not where it was computed)."""
    others = [e for e in studies if (e["study"], e["checkout"]) != (entry["study"], entry["checkout"])]
    held = {name for other in others for name in other["sources"]}
    entry = {**entry, "sources": {k: v for k, v in entry["sources"].items() if k not in held},
             "files": {k: v for k, v in entry["files"].items() if k not in held}}
    return sorted([e for e in [*others, entry] if e["sources"]], key=lambda e: (e["study"], e["checkout"]))
