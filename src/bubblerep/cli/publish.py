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
    written = publish(args.run, root, log, args.cores, also)
    print(f"published {len(written)} files from results/{args.run}, figures/{args.run} and logs/{args.run} "
          f"into {root}/docs and {root}/models, their manifest {written[-1]}" +
          (f" (packing from {log})" if log else " (no run log: no packing)"))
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
                                        "checkout's without one), this checkout's, and the SHA-256 of every file "
                                        "published.",
                            epilog="example: bubblerep publish --run paper --also docs/report.html   (after "
                                   "snakemake --cores 2 all and its --report)")
    command.add_argument("--run", required=True, metavar="NAME", help="the run's name (run_name: paper, quick, ...)")
    command.add_argument("--root", default=".", metavar="DIR", help="the run's working directory (default: here)")
    command.add_argument("--cores", type=int, default=2, metavar="N", help="the run's --cores (default 2)")
    command.add_argument("--also", nargs="*", default=[], metavar="FILE",
                     help="files published beside the run's (the report), relative to ROOT: in the manifest too")
    command.add_argument("--manifest-only", action="store_true",
                     help="write only the manifest of what a publish of the run writes, with the commit of the "
                          "run's record (runs/RUN/record.json, else docs/RUN_run.json): for a run published by a "
                          "checkout from before the manifest")
    command.set_defaults(func=_publish)
