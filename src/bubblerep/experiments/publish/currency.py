"""Whether each published file is current at a checkout: the manifest's provenance and its judgement.

A publish records (:func:`provenance`) the run's Snakemake records
(:func:`~bubblerep.bookkeeping.provenance.kept_records`), the config and targets it ran, for every published
file the run's files it was made from (:func:`sources``), the SHA-256 of each checkout file a job read and
of ``constraints.txt``, and the hash of publish's own code. :func:`stale_files` judges them at a checkout. A
published file is stale where a run file it comes from would be remade (Snakemake's judgement: the job's code,
params or inputs changed, or a job's upstream of it), where a checkout file a job upstream of it read has
changed, where publish wrote it (a card, a table, the report) and publish's code changed, and everywhere where
``constraints.txt`` changed. A page, a test, or code no recorded job runs leaves every file current. The
studies published from their own runs are judged alike (:mod:`~bubblerep.experiments.publish.studies`).
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from pathlib import Path

from ...bookkeeping.provenance import ROOT_TOKEN, UPSTREAM, file_digests, outputs_to_remake, repository_inputs
from ...bookkeeping.stage_sources import stage_hash

PUBLISH_MODULES = ("experiments.publish.release", "experiments.publish.currency", "experiments.publish.studies",
                   "agents.policy_card")
PUBLISH_FILES = ("workflow/rules/publish.smk", "workflow/report/*")  # the rule's text, the report's captions
COPY, PUBLISH = "copy", "publish"  # how a published file was made from its sources


def publish_code_hash(checkout: str | Path) -> str:
    """The hash of the code ``snakemake publish`` runs at ``checkout``: ``bubblerep publish``'s command module
    and :data:`PUBLISH_MODULES` with all they import (as a rule's ``source`` param is), the publish rule's file
    and the report's captions (:data:`PUBLISH_FILES`), which the report is made from."""
    checkout = Path(checkout)
    digest = hashlib.sha256(stage_hash("publish", *PUBLISH_MODULES, root=checkout / "src" / "bubblerep").encode())
    for pattern in PUBLISH_FILES:
        for path in sorted(checkout.glob(pattern)):
            digest.update(path.relative_to(checkout).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def benchmark_sources(records: dict[str, dict]) -> dict[str, list[str]]:
    """Each job's benchmark file (``X.benchmark.tsv`` beside its log ``X.log``: the rules name both so) with
    the job's outputs."""
    sources: dict[str, list[str]] = {}
    for output, record in records.items():
        for log in record.get("log", []):
            if log.endswith(".log"):
                sources.setdefault(log.removesuffix(".log") + ".benchmark.tsv", []).append(output)
    return {name: sorted(outputs) for name, outputs in sources.items()}


def provenance(records: dict[str, dict], checkout: str | Path, config: dict, targets: Iterable[str],
               sources: dict[str, dict]) -> dict:
    """The manifest's ``provenance`` part.

    Args:
        records: the run's :func:`~bubblerep.bookkeeping.provenance.kept_records`.
        checkout: the checkout that ran it (the Snakefile's folder).
        config: the config it ran on (as the publish rule wrote it).
        targets: the targets it ran (``all``).
        sources: published file -> {"made_by": :data:`COPY` or :data:`PUBLISH`, "from": the run's files}.

    Returns:
        targets, config, records, sources, the checkout files' and ``constraints.txt``'s SHA-256, publish's
        code hash.
    """
    return {"targets": list(targets), "config": config, "records": records, "sources": sources,
            "checkout_inputs": file_digests(checkout, repository_inputs(records)),
            "constraints_sha256": file_digests(checkout, ["constraints.txt"])["constraints.txt"],
            "publish_code": publish_code_hash(checkout)}


def downstream(records: dict[str, dict], changed: set[str]) -> set[str]:
    """The recorded outputs that read any of ``changed`` (run outputs, or checkout files as ``{root}/NAME``),
    directly or through other recorded outputs."""
    stale, grown = set(), True
    while grown:
        grown = False
        for output, record in records.items():
            if output not in stale and any(name in changed or name in stale for name in record.get("input", [])):
                stale.add(output)
                grown = True
    return stale


def stale_files(manifest: dict, checkout: str | Path, studies: bool = True) -> dict[str, str]:
    """The published files of ``manifest`` that ``checkout`` would not compute as published, each with why:
    the run's (its ``provenance``) and each study's (its ``studies``, judged on the study's own config).

    Args:
        manifest: the publish's manifest (``docs/published.json``) with its ``provenance``.
        checkout: the checkout judged.
        studies: judge the studies too (one Snakemake DAG each), not only the run.

    Returns:
        published file -> the reason, for every stale one (empty: all current).
    """
    part, checkout = manifest["provenance"], Path(checkout)
    stale = _stale(part, checkout, part["targets"], publish_code_hash(checkout) != part["publish_code"])
    for study in manifest.get("studies", []) if studies else []:
        stale.update(stale_study_files(study, checkout))
    return stale


def currency_table(manifest: dict, checkout: str | Path) -> str:
    """A Markdown table of how current the run (where the manifest has its provenance) and each study's
    checkout are at ``checkout``: their files, how many are current, and each reason for the rest with its
    count (:func:`stale_files`)."""
    from ...markdown import table

    def row(label: str, commit: str, files: dict, stale: dict[str, str]) -> list[object]:
        reasons: dict[str, int] = {}
        for why in stale.values():  # the rule and Snakemake's status, not the file: one line per cause
            cause = why.split("would be remade (", 1)[-1].rstrip(")") if "would be remade" in why else why
            reasons[cause] = reasons.get(cause, 0) + 1
        causes = "; ".join(f"{cause} ({n})" for cause, n in sorted(reasons.items())) or "-"
        return [label, f"`{commit[:7]}`", len(files), len(files) - len(stale), causes]

    rows = [row("the paper run", manifest["commit"], manifest["provenance"]["sources"],
                stale_files(manifest, checkout, studies=False))] if "provenance" in manifest else []
    for study in manifest.get("studies", []):
        stale = {name: why.split(": ", 1)[1] for name, why in stale_study_files(study, checkout).items()}
        rows.append(row(f"{study['study']} ({study['checkout']})", study["commit"], study["sources"], stale))
    return table(["published by", "code commit", "files", "current", "stale: the rule that would remake them "
                  "and why (files)"], rows)


def _first_cause(records: dict[str, dict], remade: dict[str, str], output: str) -> str:
    """The output upstream of ``output`` (or itself) that Snakemake remakes for its own job, not for one
    upstream of it: the change a remade file comes from (the first in order, where there are several)."""
    seen, todo = set(), [output]
    while todo:
        name = todo.pop(0)
        if name in remade and not remade[name].endswith(UPSTREAM):
            return name
        seen.add(name)
        todo += sorted(i for i in records.get(name, {}).get("input", []) if i in remade and i not in seen)
    return output


def stale_study_files(study: dict, checkout: str | Path) -> dict[str, str]:
    """The files of one study's entry (:func:`~bubblerep.experiments.publish.studies.study_entry`) that
    ``checkout`` would not compute as published, on the study's own config, its targets the files it
    published from.

    Args:
        study: an entry of the manifest's ``studies``.
        checkout: the checkout judged.

    Returns:
        published file -> the study, its checkout and commit, and the reason.
    """
    targets = sorted({s for entry in study["sources"].values() for s in entry["from"]})
    label = f"study {study['study']} ({study['checkout']}, {study['commit'][:7]})"
    return {name: f"{label}: {why}" for name, why in _stale(study, Path(checkout), targets, False).items()}


def _stale(part: dict, checkout: Path, targets: list[str], publish_changed: bool) -> dict[str, str]:
    """Which of ``part``'s published files are stale at ``checkout`` (:func:`stale_files`), with why."""
    files = part["sources"]
    if file_digests(checkout, ["constraints.txt"])["constraints.txt"] != part["constraints_sha256"]:
        return dict.fromkeys(files, "constraints.txt changed")
    records = part["records"]
    remade = outputs_to_remake(records, checkout, part["config"], targets, benchmark_sources(records))
    changed = {f"{ROOT_TOKEN}/{name}" for name, digest in file_digests(checkout, part["checkout_inputs"]).items()
               if digest != part["checkout_inputs"][name]}
    reading = downstream(records, changed)
    stale = {}
    for name, entry in files.items():
        from_remade = sorted(s for s in entry["from"] if s in remade)
        if from_remade:
            cause = _first_cause(records, remade, from_remade[0])
            stale[name] = f"{cause} would be remade ({remade[cause]})"
        elif any(s in reading for s in entry["from"]):
            stale[name] = "a committed file a job upstream of it read has changed"
        elif entry["made_by"] == PUBLISH and publish_changed:
            stale[name] = "publish's code changed"
    return stale
