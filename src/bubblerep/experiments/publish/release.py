"""Publishing a run: everything ``docs/``, ``models/`` and the README take from it, written in one step
(``snakemake publish``, after ``all``).

From the run's ``results/RUN``, ``figures/RUN`` and ``logs/RUN`` it copies the figures, the tables, the
claims and the small datasets the pages quote (:data:`COPIED`) and the rules' benchmark files, derives the
tables a page quotes from a dataset too large to commit (:mod:`~bubblerep.experiments.publish.derived`),
writes the stage-time tables (with the packing, from
the run's own log where ``run-record`` keeps one) and the cards of the policies the run trained (the
case-study policy and each seed of its network, and the robust policy where the run trained it). The report
(``snakemake --report``) is the rule's first command. The run's record and log are ``run-record``'s: it keeps
them beside the run's saved state while the run goes (``runs/RUN/record.json``, ``runs/RUN/run.log``: the log
the packing is read from) and copies them into ``docs/`` once the run has finished (``--final``).

Last, a manifest (:data:`MANIFEST`) names the commit that computed the run (its record's), the one that
published it and the SHA-256 of every file published, the report included: a test holds each committed copy
to it, so a result replaced later by other code shows.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shutil
from collections.abc import Callable
from pathlib import Path

from ...bookkeeping.stage_times import SUFFIX, markdown_table, read_benchmarks
from ...io import git_commit, load_netcdf, write_text
from ..training.jobs import job_dir
from .derived import derived_tables, write_derived_tables

# (source under the run's folders, its place under the publishing root); {run} is the run's name
COPIED = (
    ("figures/{run}/*.png", "docs/figures"),
    ("figures/{run}/*.pdf", "docs/figures"),
    ("results/{run}/claims.csv", "docs"),
    ("results/{run}/claims.md", "docs"),
    ("results/{run}/train/summary.*", "docs/sweep"),
    ("results/{run}/evaluate/controllers.*", "docs/evaluate"),
    ("results/{run}/evaluate/push_scan.nc", "docs/evaluate"),
    ("results/{run}/chaos/chaos.nc", "docs/chaos"),
    ("results/{run}/velocity_maps/ensemble.nc", "docs/velocity_maps"),
    ("results/{run}/velocity_maps/summary.*", "docs/velocity_maps"),
    ("results/{run}/robustness/summary.*", "docs/robustness"),
    ("results/{run}/universal/radius_study.*", "docs/universal"),
    ("results/{run}/universal/universal.nc", "docs/universal"),
)
STAGE_TIMES = "docs/stage_times"
MANIFEST = "docs/published.json"


def copied_files(run: str, root: Path) -> list[tuple[Path, Path]]:
    """The run's files :data:`COPIED` names that exist, each with its destination.

    Args:
        run: the run's name (``run_name``: paper, quick, ...).
        root: the working directory the run wrote under, and the one published into.

    Returns:
        (source, destination) pairs, sorted.
    """
    pairs = []
    for pattern, folder in COPIED:
        pairs += [(path, root / folder / path.name) for path in sorted(root.glob(pattern.format(run=run)))]
    return pairs


def _copy(source: Path, target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(source, target)
    return target


def publish_benchmarks(run: str, root: Path) -> list[Path]:
    """The rules' benchmark files of the run, under :data:`STAGE_TIMES` (the folder emptied first: a run's own).

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        the files written.
    """
    logs, target = root / "logs" / run, root / STAGE_TIMES
    shutil.rmtree(target, ignore_errors=True)
    return [_copy(path, target / path.relative_to(logs)) for path in sorted(logs.rglob(f"*{SUFFIX}"))]


def stage_times_markdown(root: Path, run_log: Path | None, cores: int, record: Path | None = None) -> str:
    """The stage-time tables of the published benchmark files, with the packing where the run's log is given.

    Args:
        root: the publishing root (its :data:`STAGE_TIMES`).
        run_log: the run's Snakemake log (``run-record --log``), or None.
        cores: the run's ``--cores``.
        record: the run's record (``run-record``), for the packing by the kernel's count; None: without it.

    Returns:
        the Markdown (``docs/stage_times.md``).
    """
    rows = read_benchmarks(root / STAGE_TIMES)
    text = markdown_table(rows)
    if run_log is not None and run_log.is_file():
        from ...bookkeeping.packing import kernel_packing, packing_table, run_packing

        kernel = kernel_packing(json.loads(record.read_text())) if record is not None else None
        text += "\nPacking:\n\n" + packing_table(run_packing(run_log, rows, cores), kernel)
    return text


def _grid_of(path: Path) -> dict:
    from ..evaluate.evaluation_map import map_summary

    return dataclasses.asdict(map_summary(load_netcdf(path)))


def _nominal_grid(robustness_nc: Path, policy: str) -> dict:
    """A policy's grid score from the robustness stage's exact-model condition (the same grid of (x0, x_T) and
    step limit a ``evaluate policy-grid`` plays)."""
    ds = load_netcdf(robustness_nc)
    row = ds.sel(policy=policy).isel(condition=list(ds.perturbation.values).index("nominal"))
    return {"points": int(ds.attrs["grid_points"]), "max_steps": int(ds.attrs["max_steps"]),
            "success_rate": float(row.success), "mean_steps_to_target": float(row.mean_steps)}


def _write_card(policy: Path, log: Path, grid: dict, out: Path, robustness_csv: Path | None = None,
                robustness_policy: str = "universal") -> Path:
    from ...agents.policy_card import write_card

    return write_card(policy, load_netcdf(log), grid, out, robustness_csv, robustness_policy)


def card_jobs(run: str, root: Path) -> list[tuple[Path, Callable[[], Path], list[Path]]]:
    """The cards a publish of the run writes into ``models/``, each with the call that writes it: the
    case-study policy (scored on the evaluation map) and every seed of its network (on its final grid), and
    the robust policy (on the robustness stage's exact-model grid, with every condition) where it was trained.

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        (card, writer, the run's files it is made from) triples, the policy first; none for a policy the run
        took from ``models/``.
    """
    results, models = root / "results" / run, root / "models"
    jobs = []

    def job(out: Path, policy: Path, log: Path, grid_file: Path, grid: Callable[[Path], dict], *robustness) -> None:
        jobs.append((out, lambda: _write_card(policy, log, grid(grid_file), out, *robustness),
                     [policy, log, grid_file, *robustness[:1]]))

    chosen = json.loads((results / "case_study" / "policy.json").read_text())
    if chosen["source"] == "trained":
        for seed in sorted(p.parent for p in (results / "train" / chosen["run"]).glob("seed*/grid.nc")):
            job(models / f"case_study_{seed.name}.json", seed / "policy.pt", seed / "log.nc", seed / "grid.nc",
                _grid_of)
        trained = job_dir(results / "train", chosen["run"], chosen["seed"])
        job(models / "case_study_policy.json", results / "case_study" / "policy.pt", trained / "log.nc",
            results / "evaluate" / "map_policy.nc", _grid_of)
    robust = results / "robust" / "policy.json"
    if robust.is_file() and json.loads(robust.read_text())["source"] == "trained":
        chosen, stage = json.loads(robust.read_text()), results / "robustness"
        job(models / "robust_policy.json", results / "robust" / "policy.pt",
            job_dir(stage, chosen["run"], chosen["seed"]) / "log.nc", stage / "robustness.nc",
            lambda path: _nominal_grid(path, "robust"), stage / "summary.csv", "robust")
    return jobs


def published_files(run: str, root: Path) -> list[Path]:
    """Every file a publish of the run writes (the copies, the benchmark files and their tables, each card and
    the policy beside it), found without writing any.

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        the paths, sorted.
    """
    files = [target for _, target in copied_files(run, root)]
    files += [table for _, table in derived_tables(run, root)]
    files += [root / STAGE_TIMES / path.relative_to(root / "logs" / run)
              for path in (root / "logs" / run).rglob(f"*{SUFFIX}")]
    files.append(root / "docs" / "stage_times.md")
    for card, _, _ in card_jobs(run, root):
        files += [card, card.with_suffix(".pt")]
    return sorted(files)


def _run_file(run: str, root: Path, kept: str, final: str) -> Path | None:
    """A run's file where ``run-record`` keeps it while the run goes (``runs/RUN/KEPT``), else where ``--final``
    copies it once the run has finished (``docs/RUN_FINAL``); None where neither is."""
    return next((p for p in (root / "runs" / run / kept, root / "docs" / f"{run}_{final}") if p.is_file()), None)


def run_log(run: str, root: Path) -> Path | None:
    """The run's own Snakemake log, the one the packing is read from.

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        ``runs/RUN/run.log``, else ``docs/RUN_run.log``, or None for a run without one.
    """
    return _run_file(run, root, "run.log", "run.log")


def run_record(run: str, root: Path) -> Path | None:
    """The run's record (``runs/RUN/record.json`` while it goes, else ``docs/RUN_run.json``), or None."""
    return _run_file(run, root, "record.json", "run.json")


def run_commit(run: str, root: Path) -> str | None:
    """The commit whose code computed the run: its record's (``runs/RUN/record.json`` while it goes, else
    ``docs/RUN_run.json``).

    Args:
        run: the run's name.
        root: the working directory.

    Returns:
        the commit, or None for a run without a record.
    """
    record = run_record(run, root)
    return json.loads(record.read_text())["commit"] if record else None


def write_manifest(root: Path, files: list[Path], commit: str, provenance: dict | None = None) -> Path:
    """:data:`MANIFEST`: the commit that computed the published files, the one that published them (this
    checkout's: they differ where the publish came later), each file's SHA-256 and, where given, the run's
    provenance, from which a later checkout judges each file current or stale
    (:mod:`~bubblerep.experiments.publish.currency`); the studies an earlier manifest there lists
    (:mod:`~bubblerep.experiments.publish.studies`) are kept.

    Args:
        root: the publishing root; the manifest names files relative to it.
        files: the published files (each must exist).
        commit: the run's code commit (its record's).
        provenance: :func:`~bubblerep.experiments.publish.currency.provenance`, or None.

    Returns:
        the manifest's path.
    """
    digests = {path.relative_to(root).as_posix(): hashlib.sha256(path.read_bytes()).hexdigest()
               for path in sorted(files)}
    manifest = {"commit": commit, "published_by": git_commit(), "files": digests}
    if provenance is not None:
        manifest["provenance"] = provenance
    previous = root / MANIFEST  # the studies published from their own runs stay (bubblerep publish-study)
    studies = json.loads(previous.read_text()).get("studies") if previous.is_file() else None
    if studies:
        manifest["studies"] = studies
    return write_text(root / MANIFEST, json.dumps(manifest, indent=1) + "\n")


def publish(run: str, root: str | Path = ".", run_log: str | Path | None = None, cores: int = 2,
            also: tuple[Path, ...] = (), config: dict | None = None, checkout: str | Path | None = None,
            targets: tuple[str, ...] = ("all",)) -> list[Path]:
    """Publish the run: the copies, the benchmark files, the stage-time tables, the cards and the manifest.

    Args:
        run: the run's name.
        root: the working directory the run wrote under (the repository's root for the paper run).
        run_log: the run's Snakemake log, for the packing (None: the tables without it).
        cores: the run's ``--cores``.
        also: files published beside these, named in the manifest too (the report, made from the figures).
        config: the config the run ran on: the manifest then records the run's provenance (None: it does not).
        checkout: the checkout that ran it (default ``root``).
        targets: the targets it ran.

    Returns:
        every file written, the manifest last.
    """
    root = Path(root)
    copies = copied_files(run, root)
    written = [_copy(source, target) for source, target in copies]
    benchmark_files = publish_benchmarks(run, root)
    written += benchmark_files
    written.append(write_text(root / "docs" / "stage_times.md",
                              stage_times_markdown(root, Path(run_log) if run_log else None, cores,
                                                   run_record(run, root))))
    written += write_derived_tables(run, root)
    cards = card_jobs(run, root)
    for card, write, _ in cards:
        written += [write(), card.with_suffix(".pt")]
    files = [*written, *(root / path for path in also)]
    recorded = None
    if config is not None:
        from ...bookkeeping.provenance import kept_records
        from .currency import provenance

        checkout = Path(checkout) if checkout else root
        records = kept_records(root, checkout, [f"results/{run}/", f"figures/{run}/"])
        sources = file_sources(run, root, records, copies, benchmark_files, cards, also, derived_tables(run, root))
        recorded = provenance(records, checkout, config, targets, sources)
    return written + [write_manifest(root, files, run_commit(run, root) or git_commit(), recorded)]


def file_sources(run: str, root: Path, records: dict[str, dict], copies: list[tuple[Path, Path]],
                 benchmark_files: list[Path], cards: list[tuple[Path, Callable[[], Path], list[Path]]],
                 also: tuple[Path, ...], derived: list[tuple[list[Path], Path]] = ()) -> dict[str, dict]:
    """What each published file is made from: a copy of a run file (its benchmark file: of the job's outputs),
    or publish's own work from run files (the stage-time table from every timed job, a derived table from its
    datasets, a card from its policy, log and grid, the files ``also`` names from the run's figures).

    Args:
        run: the run's name.
        root: the working directory.
        records: the run's kept Snakemake records.
        copies: :func:`copied_files`.
        benchmark_files: the published benchmark files.
        cards: :func:`card_jobs`.
        also: the files published beside (the report).
        derived: :func:`~bubblerep.experiments.publish.derived.derived_tables`.

    Returns:
        published file -> {"made_by": copy or publish, "from": the run's files}, paths relative to ``root``.
    """
    from .currency import COPY, PUBLISH, benchmark_sources

    def rel(path: Path) -> str:
        return path.relative_to(root).as_posix()

    timed = benchmark_sources(records)
    sources = {rel(target): {"made_by": COPY, "from": [rel(source)]} for source, target in copies}
    for path in benchmark_files:
        sources[rel(path)] = {"made_by": COPY,
                              "from": timed.get(f"logs/{run}/{path.relative_to(root / STAGE_TIMES).as_posix()}", [])}
    sources.update({rel(table): {"made_by": PUBLISH, "from": [rel(source) for source in made_from]}
                    for made_from, table in derived})
    sources["docs/stage_times.md"] = {"made_by": PUBLISH, "from": sorted({s for v in timed.values() for s in v})}
    for card, _, made_from in cards:
        sources[rel(card)] = {"made_by": PUBLISH, "from": [rel(path) for path in made_from]}
        sources[rel(card.with_suffix(".pt"))] = {"made_by": COPY, "from": [rel(made_from[0])]}
    figures = sorted(name for name in records if name.startswith(f"figures/{run}/"))
    sources.update({Path(path).as_posix(): {"made_by": PUBLISH, "from": figures} for path in also})
    return sources
