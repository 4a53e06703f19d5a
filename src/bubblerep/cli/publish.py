"""The publish stage (workflow/rules/publish.smk): ``publish``, a finished run into docs/ and models/."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..params import ParameterError


def _publish(args: argparse.Namespace) -> int:
    from ..experiments.publish.release import publish, published_files, run_commit, run_log, write_manifest

    root = Path(args.root)
    also = tuple(Path(path) for path in args.also)
    if args.manifest_only:  # a run published by a checkout from before the manifest: its record names the commit
        commit = run_commit(args.run, root)
        if commit is None:
            raise ParameterError(f"--manifest-only: no record of run {args.run} (runs/{args.run}/record.json or "
                                 f"docs/{args.run}_run.json under {root})")
        files = [path for path in published_files(args.run, root) if path.is_file()] + [root / p for p in also]
        print(f"wrote {write_manifest(root, files, commit)} ({len(files)} files)")
        return 0
    log = run_log(args.run, root)
    config = None
    if args.config:
        import yaml

        config = yaml.safe_load(Path(args.config).read_text())
    written = publish(args.run, root, log, args.cores, also, config, args.checkout or root, tuple(args.targets))
    print(f"published {len(written)} files from results/{args.run}, figures/{args.run} and logs/{args.run} "
          f"into {root}/docs and {root}/models, their manifest {written[-1]}" +
          (f" (packing from {log})" if log else " (no run log: no packing)"))
    return 0


def _published_check(args: argparse.Namespace) -> int:
    import json

    from ..experiments.publish.currency import stale_files

    manifest = json.loads(Path(args.manifest).read_text())
    if "provenance" not in manifest and not args.markdown:
        raise ParameterError(f"{args.manifest} has no provenance (published before it was recorded): "
                             "publish the run again with --config")
    if args.markdown:
        from ..experiments.publish.currency import currency_table
        from ..io import write_text

        print(f"wrote {write_text(Path(args.markdown), currency_table(manifest, Path(args.checkout)))}")
        return 0
    stale = stale_files(manifest, Path(args.checkout))
    for name, reason in sorted(stale.items()):
        print(f"stale: {name}: {reason}")
    judged = len(manifest["provenance"]["sources"]) + sum(len(s["sources"]) for s in manifest.get("studies", []))
    print(f"{len(stale)} of {judged} published files stale at {args.checkout} (the run's and the studies')")
    return 1 if stale else 0


def _publish_study(args: argparse.Namespace) -> int:
    import json

    import yaml

    from ..experiments.publish.release import MANIFEST
    from ..experiments.publish.studies import merged_config, study_entry, with_entry

    root, checkout = Path(args.root), Path(args.checkout)
    if not (checkout / ".snakemake" / "metadata").is_dir():
        raise ParameterError(f"--checkout {checkout}: no .snakemake/metadata (not a folder a study's jobs ran in)")
    manifest_path = Path(args.manifest) if args.manifest else root / MANIFEST
    manifest = json.loads(manifest_path.read_text())
    configs = [checkout / "config" / "config.yaml", *(Path(f) for f in args.configfile)]
    config = merged_config(*(yaml.safe_load(f.read_text()) or {} for f in configs))
    published = sorted({p for pattern in args.files for p in root.glob(pattern) if p.is_file()})
    if not published:
        raise ParameterError(f"--files {' '.join(args.files)}: no file under {root}")
    entry = study_entry(args.study, checkout, config, published, root)
    manifest["studies"] = with_entry(manifest.get("studies", []), entry)
    manifest_path.write_text(json.dumps(manifest, indent=1) + "\n")
    print(f"{args.study} from {checkout.name} ({entry['commit'][:7]}): {len(entry['sources'])} of {len(published)} "
          f"files are copies of its outputs ({len(entry['records'])} records kept) -> {manifest_path}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    command = stages.add_parser("publish", help="a finished run into docs/ and models/ (what snakemake publish runs)",
                            description="Copies the run's figures, tables and claims into docs/, its benchmark "
                                        "files into docs/stage_times/ with their tables in docs/stage_times.md "
                                        "(the packing too, from the run's log: runs/RUN/run.log where run-record "
                                        "keeps it, else docs/RUN_run.log), writes the cards of the policies it "
                                        "trained into models/, and last docs/published.json: the commit of the "
                                        "run's record (runs/RUN/record.json, else docs/RUN_run.json; this "
                                        "checkout's without one), this checkout's, the SHA-256 of every file "
                                        "published and, with --config, the run's provenance: its Snakemake "
                                        "records, config and targets, what each file is made from, from which "
                                        "a later checkout tells which published files it would compute "
                                        "otherwise (bubblerep published-check).",
                            epilog="example: bubblerep publish --run paper --also docs/report.html   (after "
                                   "snakemake --cores 2 all and its --report)")
    command.add_argument("--run", required=True, metavar="NAME", help="the run's name (run_name: paper, quick, ...)")
    command.add_argument("--root", default=".", metavar="DIR", help="the run's working directory (default: here)")
    command.add_argument("--cores", type=int, default=2, metavar="N", help="the run's --cores (default 2)")
    command.add_argument("--also", nargs="*", default=[], metavar="FILE",
                     help="files published beside the run's (the report), relative to ROOT: in the manifest too")
    command.add_argument("--config", metavar="FILE.yaml",
                         help="the config the run ran on (the publish rule writes it): the manifest then records "
                              "the run's provenance")
    command.add_argument("--checkout", metavar="DIR",
                         help="the checkout that ran it, its Snakefile's folder (default: ROOT)")
    command.add_argument("--targets", nargs="+", default=["all"], metavar="TARGET",
                         help="the targets the run ran (default: all)")
    command.add_argument("--manifest-only", action="store_true",
                     help="write only the manifest of what a publish of the run writes, with the commit of the "
                          "run's record (runs/RUN/record.json, else docs/RUN_run.json): for a run published by a "
                          "checkout from before the manifest")
    command.set_defaults(func=_publish)
    study = stages.add_parser("publish-study", help="a study's provenance from the checkout its jobs ran in",
                              description="Finds, among the outputs Snakemake recorded in a study's checkout, "
                                          "the ones the committed files are byte-for-byte copies of, and writes "
                                          "their records, those of everything upstream, the study's config and "
                                          "the SHA-256 of the committed files its jobs read into the manifest's "
                                          "studies (one entry per checkout, replaced where it is there): "
                                          "bubblerep published-check judges them beside the run. A later "
                                          "publish keeps them.",
                              epilog="example: bubblerep publish-study --study two_bubbles --checkout "
                                     "../pair-final-a --files 'docs/two_bubbles/**/*' 'models/two_bubble_policy.*'")
    study.add_argument("--study", required=True, metavar="NAME", help="the study's name (agents, two_bubbles)")
    study.add_argument("--checkout", required=True, metavar="DIR",
                       help="the checkout the study's jobs ran in (its .snakemake/metadata)")
    study.add_argument("--configfile", nargs="*", default=[], metavar="FILE",
                       help="the config files its jobs ran on after its config/config.yaml, as given to snakemake")
    study.add_argument("--files", nargs="+", required=True, metavar="GLOB",
                       help="the committed files to look for, relative to ROOT")
    study.add_argument("--root", default=".", metavar="DIR", help="the repository published into (default: here)")
    study.add_argument("--manifest", metavar="FILE", help="the manifest (default ROOT/docs/published.json)")
    study.set_defaults(func=_publish_study)
    check = stages.add_parser("published-check", help="which published files a checkout would compute otherwise",
                              description="Replays the manifest's Snakemake records beside placeholders and asks "
                                          "Snakemake, on the run's config and targets, what the checkout would "
                                          "remake (its code, params or inputs changed, or a job's upstream); "
                                          "a published file made from such a file is stale, as is one whose "
                                          "upstream read a committed file that has changed since, publish's own "
                                          "work where publish's code changed, and all where constraints.txt "
                                          "changed; the studies published from their own runs alike, each on "
                                          "its own config (bubblerep publish-study). Exit 1 where any is stale.",
                              epilog="example: bubblerep published-check   (at the repository's root)")
    check.add_argument("--manifest", default="docs/published.json", metavar="FILE",
                       help="the publish's manifest (default docs/published.json)")
    check.add_argument("--checkout", default=".", metavar="DIR", help="the checkout judged (default: here)")
    check.add_argument("--markdown", metavar="FILE.md",
                       help="write a table instead: the run and each study's checkout, its files, how many are "
                            "current and why the rest are not (exit 0)")
    check.set_defaults(func=_published_check)
