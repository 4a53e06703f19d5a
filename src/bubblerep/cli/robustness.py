"""``bubblerep robustness``: the policies under each perturbation (NetCDF, CSV); ``bubblerep radius-study``:
the direct search and the policies at each bubble size (universal control)."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import Parser, add_config_args, env_settings, load_config, write_dataset


def _robustness(args: argparse.Namespace) -> int:
    import pandas as pd

    from ..agents.policy import load_policy
    from ..experiments.robustness.perturbed import robustness, summary_markdown, summary_table
    from ..io import write_text
    from ..params import ParameterError

    raw, cfg = load_config(args)
    named = {"nominal": args.nominal, "robust": args.robust, "universal": args.universal}
    policies = {name: load_policy(path) for name, path in named.items() if path}
    for name, policy in _named_policies(args.policy).items():
        if name in policies:
            raise ParameterError(f"--policy {name}=...: the name {name!r} is taken by --{name}")
        policies[name] = policy
    if not policies:
        raise ParameterError("no policy to play: give --nominal, --robust, --universal or --policy NAME=FILE.pt")
    training = cfg.robustness.training_ranges(raw)
    ds = robustness(policies, cfg.system, cfg.solver, env_settings(cfg, args.threads), cfg.robustness, training,
                    threads=args.threads, progress=not args.no_progress)
    table = summary_table(ds)
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    # the page's table from the CSV as written, so that the committed summary.md is the committed CSV's
    write_text(Path(args.csv).with_suffix(".md"), summary_markdown(pd.read_csv(args.csv),
                                                                   cfg.system.bubble.equilibrium_radius_um))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(f"wrote {write_dataset(ds, args.out, 'Robustness of the policies', raw)}")
    return 0


def _named_policies(specs) -> dict:
    """NAME=FILE.pt arguments -> name -> policy."""
    from ..agents.policy import load_policy
    from .common import named_files

    return {name: load_policy(path)
            for name, path in named_files(specs, "--policy", "universal=models/universal_policy.pt").items()}


def _radius_map(args: argparse.Namespace) -> int:
    from ..experiments.robustness.radius_study import radius_maps

    raw, cfg = load_config(args)
    ds = radius_maps(_named_policies(args.policy), cfg.system, cfg.solver, env_settings(cfg, args.threads),
                     cfg.evaluation, args.radius, cfg.robustness.search_max_steps, threads=args.threads)
    for name in ds.controller.values:
        one = ds.sel(controller=name)
        print(f"R0 = {args.radius:g} um, {name}: success {float(one.success_rate):.3f}, "
              f"mean steps {float(one.mean_steps):.2f}")
    print(f"wrote {write_dataset(ds, args.out, f'The direct search and the policies at R0 = {args.radius:g} um', raw)}")
    return 0


def _radius_summary(args: argparse.Namespace) -> int:
    from ..experiments.robustness.radius_study import radius_table, universal_dataset, universal_markdown
    from ..io import load_netcdf, write_text

    raw, cfg = load_config(args)
    maps = [load_netcdf(path) for path in args.maps]
    table = radius_table(maps)
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    ds = universal_dataset(load_netcdf(args.robustness), maps)
    print(f"wrote {write_dataset(ds, args.out, 'Universal control: the policies and the direct search per R0', raw)}")
    # the page's tables from the dataset as written, so that the committed .md is the committed file's
    print(f"wrote {write_text(Path(args.csv).with_suffix('.md'), universal_markdown(load_netcdf(args.out)))}")
    return 0


def _universal_study(args: argparse.Namespace) -> int:
    from ..experiments.robustness import universal_study as study
    from ..experiments.training.jobs import shipped_logs

    screening = study.screening_table(shipped_logs(args.study, [study.RECIPE, *args.screening]))
    picked = study.pick_variant(screening)
    print(f"The screening (52 500-60 000 steps), each run, then each variant; the plan's pick: {picked}\n")
    print(study.seeds_markdown(shipped_logs(args.study, [study.RECIPE, *args.screening])) + "\n")
    print(study.table_markdown(screening, picked))
    if args.full:
        full_logs = shipped_logs(args.study, [study.RECIPE, args.full])
        full = study.screening_table(full_logs, steps=study.FULL_STEPS)
        print("\nThe full budget: each seed, then the variant (112 500-120 000 steps)\n")
        print(study.full_budget_markdown(full_logs[args.full]) + "\n")
        print(study.table_markdown(full))
    return 0


def _register_radius_study(stages) -> None:
    study = stages.add_parser("radius-study", help="the direct search and the policies at each bubble size",
                              description="Universal control (the paper's outlook): at each R0 the direct search "
                                          "on its own map and every policy on the same cells (map), then the "
                                          "table and the figure's dataset with the robustness stage (summary).")
    actions = study.add_subparsers(dest="radius_action", required=True, metavar="ACTION", parser_class=Parser)
    one = actions.add_parser("map", help="the direct search's map at one R0, every policy on its cells",
                             epilog="example: bubblerep radius-study map --radius 66 --policy "
                                    "universal=models/universal_policy.pt --config config/config.yaml --out r66.nc")
    one.add_argument("--radius", required=True, type=float, metavar="UM", help="the bubble's R0, um")
    one.add_argument("--policy", action="append", metavar="NAME=FILE.pt",
                     help="a policy to play on the same cells (repeatable); none: the direct search alone")
    add_config_args(one)
    one.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    one.add_argument("--out", required=True, metavar="FILE.nc")
    one.set_defaults(func=_radius_map)
    summary = actions.add_parser("summary", help="the maps' table, and the figure's dataset",
                                 epilog="example: bubblerep radius-study summary --maps r*.nc --robustness rob.nc "
                                        "--config config/config.yaml --csv radius.csv --out universal.nc")
    summary.add_argument("--maps", required=True, nargs="+", metavar="FILE.nc", help="radius-study map outputs")
    summary.add_argument("--robustness", required=True, metavar="FILE.nc", help="the robustness stage's dataset")
    add_config_args(summary)
    summary.add_argument("--csv", required=True, metavar="FILE.csv", type=Path,
                         help="per R0 and controller: success, steps; the page's tables: FILE.md")
    summary.add_argument("--out", required=True, metavar="FILE.nc")
    summary.set_defaults(func=_radius_summary)
    study = stages.add_parser(
        "universal-study", help="the universal study's tables from its shipped logs (the plan's scores and pick)",
        description="Scores each shipped run of the universal study (RUN/seedK/episodes.nc under --study) by the "
                    "plan's rule: the mean success on its training evaluations at the three sizes over the last "
                    "four up to the screening budget (and at 112 500-120 000 steps for --full), per variant the "
                    "mean over seeds with its bootstrap interval and P(variant > the recipe); prints the "
                    "universal page's tables and the pick.",
        epilog="example: bubblerep universal-study --study docs/universal/study --screening universal_centred "
               "universal_relu3 universal_relu3_centred --full universal_relu3_centred_120k")
    study.add_argument("--study", required=True, metavar="DIR", help="the study's shipped runs")
    study.add_argument("--screening", required=True, nargs="+", metavar="RUN", help="the screened variants")
    study.add_argument("--full", metavar="RUN", help="the pick's full-budget run")
    study.set_defaults(func=_universal_study)


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    rob = stages.add_parser(
        "robustness", help="the nominal, the robust (and the universal) policy under each perturbation",
        description="Plays the policies deterministically on the robustness section's grid of (x0, x_T) under "
                    "every condition: the bubble's radius per level, the amplitude error and the position noise "
                    "per level and noise seed, all together at the robust and at the universal run's training "
                    "ranges; writes success "
                    "and mean steps per condition (NetCDF), their summary per level (CSV) and the documentation's "
                    "table of it (the CSV's name with .md).",
        epilog="example: bubblerep robustness --nominal models/case_study_policy.pt --robust "
               "models/robust_policy.pt --config config/config.yaml --threads 2 --out rob.nc --csv rob.csv")
    rob.add_argument("--no-progress", action="store_true", help="no progress bar")
    rob.add_argument("--nominal", metavar="FILE.pt", help="the policy trained on the exact model")
    rob.add_argument("--robust", metavar="FILE.pt", help="the policy trained with randomisation")
    rob.add_argument("--universal", metavar="FILE.pt", help="the policy that observes R0")
    rob.add_argument("--policy", action="append", metavar="NAME=FILE.pt",
                     help="any other policy, under its own name (repeatable), e.g. previous=old_policy.pt; "
                          "at least one policy in all")
    add_config_args(rob)
    rob.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    rob.add_argument("--out", required=True, metavar="FILE.nc")
    rob.add_argument("--csv", required=True, metavar="FILE.csv", type=Path,
                     help="the summary per level; its table: FILE.md")
    rob.set_defaults(func=_robustness)
    _register_radius_study(stages)
