"""``bubblerep sweep-statistics``: the sweep's findings on many seeds (tables, verdicts) and their figures."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..params import ParameterError
from .common import Parser, add_config_args, load_config, write_dataset

# the figures of `sweep-statistics plot`, named here so that building the parser imports no plotting (every
# bubblerep command builds it); plots.sweep_statistics.FIGURES holds their functions under the same names
FIGURES = {"fig3_seeds": "Fig. 3 on every seed: EMA episodic return, mean and interval per network",
           "fig4_seeds": "Fig. 4 on every seed: EMA episode length, mean and interval per network",
           "improvement": "the findings' comparisons: P(X > Y) with its interval, one row each, coloured by verdict"}


def _logs(raw, cfg, runs_dir: Path, name: str) -> dict:
    """run -> seed -> the job's training log (or its per-episode part), checked against today's config."""
    from ..experiments.sweep_statistics.summary import check_run_config
    from ..experiments.training.jobs import job_dir
    from ..io import load_netcdf
    from ..params import results_only

    out = {}
    for run in cfg.sweep.runs:
        for seed in cfg.sweep_statistics.seeds:
            path = job_dir(runs_dir, run, seed) / name
            log = load_netcdf(path)
            check_run_config(json.loads(log.attrs["config"]),
                             cfg.sweep.run_config(results_only(raw), run, seed), str(path))
            out.setdefault(run, {})[seed] = log
    return out


def _scores(cfg, scores_dir: Path) -> dict[int, tuple[float, float]]:
    """seed -> (final-grid success, case-study cycles or NaN) of the case-study network's policies."""
    from ..experiments.evaluate.control_speed import speed_summary
    from ..experiments.evaluate.evaluation_map import map_summary
    from ..io import load_netcdf

    out = {}
    for seed in cfg.sweep_statistics.seeds:
        grid = map_summary(load_netcdf(scores_dir / f"seed{seed}" / "grid.nc"))
        speed = speed_summary(load_netcdf(scores_dir / f"seed{seed}" / "speed.nc"))
        out[seed] = (grid.success_rate, speed.case_cycles)
    return out


def _summary(args: argparse.Namespace) -> int:
    from ..experiments.sweep_statistics.summary import markdown_tables, statistics_dataset, tables
    from ..io import repo_relative, write_text

    raw, cfg = load_config(args)
    st = cfg.sweep_statistics
    selection = json.loads(Path(args.selection).read_text())
    if "seed" not in selection:
        raise ParameterError(f"{args.selection} names no seed: the case-study policy's card (FILE.json beside "
                             "a committed policy) must state the seed it was trained on")
    selected = int(selection["seed"])
    if selected not in st.seeds:
        raise ParameterError(f"the case-study policy's seed {selected} is not among sweep_statistics.seeds "
                             f"{list(st.seeds)}")
    ds = statistics_dataset(_logs(raw, cfg, Path(args.runs), args.log_name), _scores(cfg, Path(args.scores)),
                            selected, alpha=cfg.figures.ema_alpha, confidence=st.confidence,
                            resamples=st.bootstrap_resamples, seed=st.bootstrap_seed, curve_points=st.curve_points)
    ds.attrs["runs_from"] = f"{st.runs_from}: {repo_relative(args.runs)}"  # no machine's path in a committed file
    print(f"wrote {write_dataset(ds, args.out, 'Training sweep on many seeds', raw)}")
    frames = tables(ds)
    for name, frame in frames.items():
        write_text(Path(args.out).with_name(f"{name}s.csv"), frame.to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.out).with_suffix(".md"), markdown_tables(frames))
    print(frames["finding"][["finding", "verdict", "first_seed_verdict", "seeds_to_resolve"]].to_string(index=False))
    return 0


def _plot(args: argparse.Namespace) -> int:
    from ..io import load_netcdf
    from ..plots import sweep_statistics as plots
    from ..plots.style import save_figure

    raw, cfg = load_config(args)
    ds = load_netcdf(args.input)
    st = cfg.sweep_statistics
    fig = plots.FIGURES[args.figure](ds, confidence=st.confidence, resamples=st.bootstrap_resamples,
                                     seed=st.bootstrap_seed)
    for path in save_figure(fig, args.out, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _ship(args: argparse.Namespace) -> int:
    """Copy every finished job's per-episode log (and the case-study network's policies with their cards)."""
    from ..experiments.training.jobs import job_dir, ship_finished

    raw, cfg = load_config(args)
    jobs = [(job_dir(args.runs, run, seed), job_dir(args.out, run, seed), run == cfg.sweep.case_study)
            for run in cfg.sweep.runs for seed in cfg.sweep_statistics.seeds]
    print(f"{ship_finished(jobs)} finished jobs newly shipped to {args.out}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    stat = stages.add_parser(
        "sweep-statistics", help="the sweep's findings on many seeds: intervals, P(X > Y), verdicts, banded figures",
        description="Every sweep network on every seed of sweep_statistics.seeds: per network the mean over seeds "
                    "with a bootstrap interval, per finding the probability of improvement with its interval, and "
                    "a verdict from the interval (reproduced, contradicted, unresolved).")
    actions = stat.add_subparsers(dest="statistics_stage", required=True, metavar="ACTION", parser_class=Parser)
    summ = actions.add_parser(
        "summary", help="the tables and the dataset the figures read",
        description="Reads RUNS/{run}/seed{seed}/LOG_NAME for every sweep run and statistics seed (each checked "
                    "against this config), and SCORES/seed{seed}/grid.nc and speed.nc of the case-study "
                    "network; writes OUT (NetCDF), networks.csv, comparisons.csv, findings.csv, headlines.csv "
                    "beside it and OUT.md.",
        epilog="example: bubblerep sweep-statistics summary --config config/config.yaml --runs docs/sweep/seeds "
               "--log-name episodes.nc --scores results/paper/sweep_statistics --selection "
               "results/paper/case_study/policy.json --out statistics.nc")
    add_config_args(summ)
    summ.add_argument("--runs", required=True, metavar="DIR", help="folder of {run}/seed{seed}/ training outputs")
    summ.add_argument("--log-name", default="log.nc", metavar="NAME",
                      help="the training log's file name in each job folder (default log.nc; the committed runs: "
                           "episodes.nc)")
    summ.add_argument("--scores", required=True, metavar="DIR", help="folder of seed{seed}/grid.nc and speed.nc")
    summ.add_argument("--selection", required=True, metavar="FILE.json",
                      help="the case-study policy's selection (which seed the later stages use)")
    summ.add_argument("--out", required=True, metavar="FILE.nc")
    summ.set_defaults(func=_summary)
    ship = actions.add_parser(
        "ship", help="copy the finished jobs' per-episode logs (and the case-study network's policies) to commit",
        description="For every sweep run and statistics seed whose job finished under RUNS (log.nc and "
                    "policy.pt there): OUT/{run}/seed{seed}/episodes.nc, the log's per-episode part "
                    "(compressed); for the case-study network also policy.pt and its card policy.json. "
                    "runs_from: committed reads them back.",
        epilog="example: bubblerep sweep-statistics ship --config config/config.yaml --runs results/paper/train "
               "--out docs/sweep/seeds")
    add_config_args(ship)
    ship.add_argument("--runs", required=True, metavar="DIR", help="the sweep's results folder")
    ship.add_argument("--out", required=True, metavar="DIR", help="where the shipped runs go")
    ship.set_defaults(func=_ship)
    plot = actions.add_parser("plot", help=f"a figure from the summary's dataset: {', '.join(FIGURES)}")
    plot.add_argument("figure", choices=tuple(FIGURES), help="; ".join(f"{k}: {v}" for k, v in FIGURES.items()))
    add_config_args(plot)
    plot.add_argument("--input", required=True, metavar="FILE.nc", help="the summary's dataset")
    plot.add_argument("--out", required=True, metavar="STEM", help="output path without extension")
    plot.set_defaults(func=_plot)
