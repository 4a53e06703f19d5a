"""``bubblerep ablation-summary``: the learning study's tables and figure."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import add_config_args, load_config


def _ablation_summary(args: argparse.Namespace) -> int:
    from ..experiments.learning.ablation import job_table, markdown_table, summary_table
    from ..experiments.training.jobs import job_dir
    from ..io import load_netcdf, write_text
    from ..plots.learning_ablation import plot
    from ..plots.style import save_figure

    raw, cfg = load_config(args)
    entries, logs = [], {}
    for run, seed in cfg.ablation.jobs():
        folder = job_dir(args.results, run, seed)
        log = load_netcdf(folder / "log.nc")
        entries.append((run, seed, log, load_netcdf(folder / "grid.nc"), load_netcdf(folder / "speed.nc")))
        logs.setdefault(run, []).append(log)
    jobs = job_table(entries)
    table = summary_table(jobs)
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_name("jobs.csv"), jobs.to_dataframe().to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table, cfg.ablation.runs))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    for path in save_figure(plot(logs), args.figure, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    abl = stages.add_parser(
        "ablation-summary", help="summarise the learning ablation: CSV tables and the learning-curve figure",
        description="Reads RESULTS/{run}/seed{seed}/log.nc, grid.nc and speed.nc for every job of the config's "
                    "ablation section; writes the per-run table (CSV, and as Markdown beside it), jobs.csv "
                    "and the figure.")
    add_config_args(abl)
    abl.add_argument("--results", required=True, metavar="DIR", help="the ablation's results folder")
    abl.add_argument("--csv", required=True, metavar="FILE.csv", help="per-run summary")
    abl.add_argument("--figure", required=True, metavar="STEM", help="figure path without extension")
    abl.set_defaults(func=_ablation_summary)

