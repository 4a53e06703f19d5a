"""The run's report tables: ``stage-times`` and ``claims``."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..params import ParameterError


def _stage_times(args: argparse.Namespace) -> int:
    from ..io import write_text
    from ..stage_times import markdown_table, read_benchmarks

    rows = read_benchmarks(args.logs)
    if not rows:
        raise ParameterError(f"no *.benchmark.tsv under {args.logs}")
    table = markdown_table(rows)
    if args.out:
        print(f"wrote {write_text(args.out, table)}")
    else:
        print(table, end="")
    return 0


def _claims(args: argparse.Namespace) -> int:
    from ..experiments.claims import evaluate_claims, markdown_table
    from ..io import write_text

    table = evaluate_claims(args.results, args.benchmarks)
    write_text(args.csv, table.to_csv(index=False))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table))
    counts = table["verdict"].value_counts().to_dict()
    print(", ".join(f"{v}: {n}" for v, n in counts.items()))
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    st = stages.add_parser("stage-times", help="the stage-time table (Markdown) from Snakemake's benchmark files",
                           description="Reads LOGS/**/*.benchmark.tsv (every rule's benchmark: file) and prints two "
                                       "Markdown tables: per stage (jobs, summed wall and CPU time, cores busy, "
                                       "peak memory: the README's table), then per job with a subtotal per stage "
                                       "and the total.",
                           epilog="example: bubblerep stage-times --logs logs/paper")
    st.add_argument("--logs", required=True, metavar="DIR", help="a run's log folder, e.g. logs/paper")
    st.add_argument("--out", metavar="FILE.md", help="write here instead of printing")
    st.set_defaults(func=_stage_times)

    cl = stages.add_parser("claims", help="every claim of the paper against ours: CSV and Markdown",
                           description="Reads the run's results (linear theory, bifurcation, sweep summary, "
                                       "evaluation, velocity maps) and the benchmark records; one row per claim: "
                                       "paper value, ours, criterion, verdict (reproduced / differs / not computed).",
                           epilog="example: bubblerep claims --results results/paper --benchmarks benchmarks/results "
                                  "--csv results/paper/claims.csv")
    cl.add_argument("--results", required=True, metavar="DIR", help="a run's results folder")
    cl.add_argument("--benchmarks", default="benchmarks/results", metavar="DIR", help="the benchmark records")
    cl.add_argument("--csv", required=True, metavar="FILE.csv", help="the table (also written as FILE.md)")
    cl.set_defaults(func=_claims)

