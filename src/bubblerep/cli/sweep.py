"""The sweep stage (workflow/rules/sweep.smk), ``bubblerep sweep``: the training sweep's table, Figs. 3-4, the
case-study network's seeds as ensembles and the case-study policy chosen by them."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..config import Config
from ..params import ParameterError
from .common import Parser, add_config_args, env_settings, load_config, write_dataset


def _sweep_logs(cfg: Config, results: str, runs=None) -> dict[str, list]:
    """run -> its seeds' training logs, read from RESULTS/{run}/seed{seed}/log.nc."""
    from ..experiments.training.jobs import job_dir
    from ..io import load_netcdf

    return {run: [load_netcdf(job_dir(results, run, seed) / "log.nc") for seed in cfg.sweep.seeds_of(run)]
            for run in (runs or cfg.sweep.runs)}


def _sweep_summary(args: argparse.Namespace) -> int:
    from ..experiments.sweep.summary import markdown_table, summary_table
    from ..io import write_text

    raw, cfg = load_config(args)
    table = summary_table(_sweep_logs(cfg, args.results), cfg.figures.ema_alpha)
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    return 0


def _sweep_figure(args: argparse.Namespace) -> int:
    from ..experiments.sweep.summary import best_runs, summary_table
    from ..plots.style import save_figure

    raw, cfg = load_config(args)
    logs = _sweep_logs(cfg, args.results)
    if args.figure == "fig3":
        from ..plots.fig3 import plot

        fig = plot(logs, cfg.figures.ema_alpha)
    else:
        from ..plots.fig4 import plot

        best = best_runs(summary_table(logs, cfg.figures.ema_alpha), by=cfg.figures.fig4_best_by)
        print(f"three best runs by {cfg.figures.fig4_best_by}: {', '.join(best)}")
        episode_limit = json.loads(logs[best[0]][0].attrs["config"])["env"]["max_episode_steps"]
        fig = plot({run: logs[run] for run in best}, cfg.figures.ema_alpha, episode_limit, cfg.figures.fig4_best_by)
    for path in save_figure(fig, args.out, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _sweep_case_study(args: argparse.Namespace) -> int:
    from ..experiments.sweep.selection import ensemble_chosen
    from ..experiments.training.jobs import job_dir
    from ..experiments.training.selection import committed_policy, install_policy

    raw, cfg = load_config(args)
    sweep = cfg.sweep
    if sweep.case_study_policy == "committed":
        source, selection = committed_policy(args.committed)
    else:
        seeds = sweep.seeds_of(sweep.case_study)
        logs = dict(zip(seeds, _sweep_logs(cfg, args.results, [sweep.case_study])[sweep.case_study]))
        policies = {s: job_dir(args.results, sweep.case_study, s) / "policy.pt" for s in seeds}
        if not args.seeds:
            raise ParameterError("a trained case-study policy is chosen on its seeds' ensembles: give --seeds "
                                 "(bubblerep sweep seeds)")
        from ..io import load_netcdf

        source, selection = ensemble_chosen(logs, policies, sweep.case_study, load_netcdf(args.seeds))
    install_policy(source, selection, args.out)
    return 0


def _sweep_seeds(args: argparse.Namespace) -> int:
    from ..agents.policy import load_policy
    from ..experiments.evaluate.ensemble import seed_ensembles, summarise

    raw, cfg = load_config(args)
    if len(args.policies) != len(args.seeds):
        raise ParameterError(f"--policies gives {len(args.policies)} files, --seeds {len(args.seeds)} seeds")
    policies = {seed: load_policy(path) for seed, path in zip(args.seeds, args.policies)}
    ds = seed_ensembles(policies, cfg.system, cfg.solver, env_settings(cfg, args.threads), cfg.evaluation)
    for seed in ds.seed.values:
        at = ds.sel(seed=seed)
        print(f"seed {seed}: selection {summarise(at.selection_cycles.values).text()}; case study "
              f"{summarise(at.ensemble_cycles.values).text()}")
    print(f"wrote {write_dataset(ds, args.out, 'The case-study network, every seed as an ensemble', raw)}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    sweep = stages.add_parser(
        "sweep", help="the training sweep (Figs. 3-4): summary table, figures, the case-study policy",
        description="Reads RESULTS/{run}/seed{seed}/log.nc for every job of the config's sweep section.")
    sweep_stages = sweep.add_subparsers(dest="sweep_stage", required=True, metavar="ACTION", parser_class=Parser)
    summ = sweep_stages.add_parser(
        "summary", help="per run: final EMA return and length, late success, cost, the paper's finding",
        epilog="example: bubblerep sweep summary --config config/config.yaml --results results/paper/train "
               "--csv summary.csv")
    summ.set_defaults(func=_sweep_summary)
    summ.add_argument("--csv", required=True, metavar="FILE.csv", help="the table (also written as FILE.md)")
    figs = sweep_stages.add_parser(
        "plot", help="fig3 (EMA return, ReLU and Tanh panels) or fig4 (EMA length of the three best runs)")
    figs.add_argument("figure", choices=("fig3", "fig4"))
    figs.add_argument("--out", required=True, metavar="STEM", help="output path without extension")
    figs.set_defaults(func=_sweep_figure)
    seeds = sweep_stages.add_parser(
        "seeds", help="each seed's policy as an ensemble: on the selection episode and on the case study",
        description="Plays each policy from evaluation.case_ensemble_members starts "
                    "(evaluation.case_ensemble_spacing_over_lambda apart) on the selection episode "
                    "(evaluation.selection_*, the case-study policy's choice) and on the case study (the claims).",
        epilog="example: bubblerep sweep seeds --policies models/case_study_seed1.pt models/case_study_seed2.pt "
               "--seeds 1 2 --config config/config.yaml --out seeds.nc")
    seeds.add_argument("--policies", nargs="+", required=True, metavar="FILE.pt")
    seeds.add_argument("--seeds", nargs="+", required=True, type=int, metavar="K", help="each policy's seed")
    seeds.add_argument("--threads", type=int, metavar="N", help="numba threads")
    seeds.add_argument("--out", required=True, metavar="FILE.nc")
    add_config_args(seeds)
    seeds.set_defaults(func=_sweep_seeds)
    case = sweep_stages.add_parser(
        "case-study", help="the policy every later stage uses (sweep.case_study, sweep.case_study_policy)",
        description="trained: copies the case-study run's policy from the seed whose ensemble on the selection "
                    "episode (evaluation.selection_*; --seeds, from bubblerep sweep seeds) reaches most often, "
                    "then fastest, then by the best evaluation during training; committed: copies --committed. "
                    "Writes OUT and OUT.json (what was chosen, why, and what the earlier rule would have chosen).")
    case.add_argument("--committed", default="models/case_study_policy.pt", metavar="FILE.pt",
                      help="the shipped policy (default models/case_study_policy.pt)")
    case.add_argument("--seeds", metavar="SEEDS.nc", help="the seeds' ensembles (trained)")
    case.add_argument("--out", required=True, metavar="FILE.pt")
    case.set_defaults(func=_sweep_case_study)
    for sub in (summ, figs, case):
        add_config_args(sub)
        sub.add_argument("--results", required=True, metavar="DIR", help="the sweep's results folder")

