"""The report stage (workflow/rules/report.smk): ``claims``, every claim of the paper against ours."""

from __future__ import annotations

import argparse
from pathlib import Path


def _claims(args: argparse.Namespace) -> int:
    from ..experiments.report.claims import evaluate_claims, markdown_table
    from ..io import write_text

    table = evaluate_claims(args.results, args.benchmarks, args.repository)
    write_text(args.csv, table.to_csv(index=False))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table))
    counts = table["verdict"].value_counts().to_dict()
    print(", ".join(f"{v}: {n}" for v, n in counts.items()))
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    claims = stages.add_parser("claims", help="every claim of the paper against ours: CSV and Markdown",
                           description="Reads the run's results (linear theory, bifurcation, evaluation, velocity "
                                       "maps, robustness), the benchmark records and the committed sweep on many "
                                       "seeds (docs/sweep/statistics); one row per claim: paper value, ours, "
                                       "criterion, verdict (reproduced / differs / unresolved / not computed).",
                           epilog="example: bubblerep claims --results results/paper --benchmarks benchmarks/results "
                                  "--csv results/paper/claims.csv")
    claims.add_argument("--results", required=True, metavar="DIR", help="a run's results folder")
    claims.add_argument("--benchmarks", default="benchmarks/results", metavar="DIR", help="the benchmark records")
    claims.add_argument("--repository", default=".", metavar="DIR",
                    help="the checkout whose docs/ holds the committed studies (default: here)")
    claims.add_argument("--csv", required=True, metavar="FILE.csv", help="the table (also written as FILE.md)")
    claims.set_defaults(func=_claims)
