"""``bubblerep agents``: the agents study (docs/results/agents.md), its screening scored by the plan's rule."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import Parser, add_config_args, load_config, write_dataset


def _screening(args: argparse.Namespace) -> int:
    from ..experiments.agents import screening
    from ..experiments.training.jobs import shipped_logs
    from ..io import write_text
    from ..params import ParameterError

    _, cfg = load_config(args)
    def seeds_in(folder: Path) -> dict:
        return shipped_logs(folder.parent, [folder.name])[folder.name]

    logs = {screening.RECIPE: seeds_in(Path(args.recipe))}
    for spec in args.variants:
        name, sep, folder = spec.partition("=")
        seeds = seeds_in(Path(folder) if sep else Path(args.study) / name)
        own = name in (args.not_candidates or ())  # the cross-check keeps every seed it has (agents.runs' own)
        logs[name] = {s: log for s, log in seeds.items() if own or not args.seeds or s in args.seeds}
    missing = [variant for variant, seeds in logs.items() if not seeds]
    if missing:
        raise ParameterError(f"no finished seed of {', '.join(missing)} (seedK/log.nc or seedK/episodes.nc under "
                             f"its folder: --study/RUN, RUN=DIR or --recipe)")
    stats = cfg.sweep_statistics
    table = screening.screening_table(logs, stats.confidence, stats.bootstrap_resamples, stats.bootstrap_seed)
    picked = screening.pick_variant(table, args.not_candidates or ())
    text = screening.table_markdown(table, picked) + "\n\n" + screening.runs_markdown(logs)
    if args.csv:
        write_text(args.csv, table.to_csv(index=False, float_format="%.6g"))
    if args.markdown:
        write_text(args.markdown, text + "\n")
    if args.figure:
        from ..plots.agents import plot
        from ..plots.style import save_figure

        for path in save_figure(plot(logs), args.figure, dpi=cfg.figures.dpi):
            print(f"wrote {path}")
    print(f"The screening; the plan's pick: {picked or 'none above the recipe (train the recipe longer)'}\n")
    print(text)
    return 0


def _select(args: argparse.Namespace) -> int:
    from ..agents.policy import load_policy
    from ..experiments.evaluate.ensemble import seed_ensembles, summarise
    from ..experiments.sweep.selection import ensemble_chosen
    from ..experiments.training.jobs import job_dir, shipped_logs
    from ..experiments.training.selection import install_policy
    from ..params import ParameterError
    from .common import env_settings, write_dataset

    raw, cfg = load_config(args)
    logs = shipped_logs(args.study, [args.run])[args.run]
    if not logs:
        raise ParameterError(f"no finished seed of {args.run} under {args.study}")
    files = {seed: job_dir(args.study, args.run, seed) / "policy.pt" for seed in logs}
    ds = seed_ensembles({seed: load_policy(path) for seed, path in files.items()}, cfg.system, cfg.solver,
                        env_settings(cfg, args.threads), cfg.evaluation)
    for seed in ds.seed.values:
        print(f"seed {seed}: selection {summarise(ds.sel(seed=seed).selection_cycles.values).text()}")
    write_dataset(ds, args.ensembles, f"The agents study's {args.run}: every seed as an ensemble", raw)
    source, selection = ensemble_chosen(logs, files, args.run, ds)
    install_policy(source, selection, args.out)
    return 0


def _policy_files(specs) -> dict[str, Path]:
    """``--policy NAME=FILE.pt`` (repeated) as name -> file."""
    from .common import named_files

    return named_files(specs, "--policy", "sac_seed1=docs/agents/runs/sac/seed1/policy.pt")


def _named_policies(specs, cfg) -> dict:
    """``--policy NAME=FILE.pt`` (repeated) as name -> (the loaded policy, the env settings it observes)."""
    from ..agents.policy import load_policy
    from .common import env_settings

    named = {}
    for name, path in _policy_files(specs).items():
        policy = load_policy(path)
        named[name] = (policy, policy.observation_settings(env_settings(cfg, None)))
    return named


def _goals(args: argparse.Namespace) -> int:
    from ..experiments.agents.goals import goals_markdown, goals_table, measure_goals
    from ..experiments.maps.velocity_map import velocity_summary
    from ..io import load_netcdf, write_text
    from ..params import ParameterError

    _, cfg = load_config(args)
    optimum_velocity = velocity_summary(load_netcdf(args.velocity_map)).optimum_velocity
    search_map = load_netcdf(args.search_map)
    shipped = next((name for name, path in _policy_files(args.policy).items()
                    if args.shipped and path.read_bytes() == args.shipped.read_bytes()), None)
    if args.shipped and shipped is None:
        raise ParameterError(f"--shipped {args.shipped}: no --policy has its bytes (it names one of them)")
    rows = {}
    for name, (policy, settings) in _named_policies(args.policy, cfg).items():
        rows[name] = measure_goals(policy, cfg.system, cfg.solver, settings, cfg.evaluation, search_map,
                                   optimum_velocity, grid_points=args.grid_points, grid_steps=args.grid_steps)
        print(f"{name}: {rows[name]}")
    text = goals_markdown(rows, shipped)
    if args.markdown:
        write_text(args.markdown, text + "\n")
    if args.csv:
        write_text(args.csv, goals_table(rows, shipped).to_csv(index=False))
    print(text)
    return 0


def _beside(args: argparse.Namespace) -> int:
    from ..experiments.agents.beside import case_studies
    from ..io import load_netcdf
    from ..plots.agents_beside import plot
    from ..plots.style import save_figure

    raw, cfg = load_config(args)
    case = case_studies(_named_policies(args.policy, cfg), cfg.system, cfg.solver, cfg.evaluation)
    print(f"wrote {write_dataset(case, args.out, 'The agents study: its pick beside the paper agent', raw)}")
    for name in case.policy.values:
        reached = case.cycles_to_target.sel(policy=name).values
        print(f"{name}: {int((reached >= 0).sum())} of {reached.size} arrive; point 1 action "
              f"{case.point1_action_bar.sel(policy=name).values.round(3).tolist()} bar")
    for path in save_figure(plot(case, load_netcdf(args.velocity_map)), args.figure, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _register_beside(actions) -> None:
    """The ``agents beside`` subcommand (Figs. 6-7 for the pick beside the paper's agent)."""
    beside = actions.add_parser(
        "beside", help="Figs. 6-7 for the pick beside the paper's agent: case-study ensembles, point-1 actions",
        description="Plays each policy on the case study as an ensemble (evaluation.case_ensemble_members starts, "
                    "case_ensemble_spacing_over_lambda apart, trajectories kept) and takes its first action at "
                    "Fig. 7's point 1 (the case study's start); writes them and the figure: the ensembles and "
                    "member 0's amplitudes, and the point-1 velocity map with every policy's action.",
        epilog="example: bubblerep agents beside --policy paper=models/case_study_policy.pt --policy "
               "sac=models/agents_policy.pt --velocity-map results/paper/velocity_maps/point1.nc "
               "--config config/config.yaml --out beside.nc --figure agents_beside")
    beside.add_argument("--policy", required=True, action="append", metavar="NAME=FILE.pt",
                        help="repeatable, in the figure's order")
    beside.add_argument("--velocity-map", required=True, metavar="FILE.nc", help="Fig. 7's point-1 velocity map")
    beside.add_argument("--out", required=True, metavar="FILE.nc", help="the ensembles and first actions")
    beside.add_argument("--figure", required=True, metavar="STEM", help="the figure (STEM.png, STEM.pdf)")
    add_config_args(beside)
    beside.set_defaults(func=_beside)


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    agents = stages.add_parser("agents", help="the agents study: which algorithm and recipe controls best",
                               description="The agents study (docs/results/agents.md): its variants' training runs "
                                           "scored by the plan's rule.")
    actions = agents.add_subparsers(dest="agents_stage", required=True, metavar="ACTION", parser_class=Parser)
    screen = actions.add_parser(
        "screening", help="the screening's table and the plan's pick, from the runs' training logs",
        description="Scores every seed of each variant (RUN/seedK/log.nc or the shipped episodes.nc under --study) "
                    "and of the recipe (seedK/ under --recipe) by M, the expected actions to the target on its "
                    "best 7 x 7 evaluation during training (an unreached pair counts eval_max_steps + 1); per "
                    "variant the mean M with its bootstrap interval, the worst seed and P(variant > recipe) = "
                    "P(M_variant < M_recipe) with its stratified interval (the sweep_statistics section's level, "
                    "resamples and seed); prints the table and the pick (the highest P, a tie to fewer minutes).",
        epilog="example: bubblerep agents screening --study docs/agents/runs --recipe docs/sweep/seeds/tanh_256_256 "
               "--variants td3 relu3=docs/sweep/seeds/relu_256_256_256 --config config/config.yaml")
    screen.add_argument("--study", required=True, metavar="DIR", help="the variants' runs (RUN/seedK/)")
    screen.add_argument("--recipe", required=True, metavar="DIR", help="the recipe's seeds (seedK/)")
    screen.add_argument("--variants", required=True, nargs="+", metavar="RUN[=DIR]",
                        help="the screened variants: RUN under --study, or RUN=DIR for one whose seeds are elsewhere "
                             "(the same jobs trained for another study)")
    screen.add_argument("--not-candidates", nargs="+", metavar="RUN",
                        help="variants scored but never picked (the cross-check, agents.cross_check)")
    screen.add_argument("--seeds", nargs="+", type=int, metavar="K",
                        help="score only these seeds of each candidate (the screening's; the recipe and the "
                             "--not-candidates keep all their own)")
    add_config_args(screen)
    screen.add_argument("--csv", type=Path, metavar="FILE.csv", help="the table's numbers")
    screen.add_argument("--markdown", type=Path, metavar="FILE.md", help="the page's table")
    screen.add_argument("--figure", metavar="STEM", help="the figure (STEM.png, STEM.pdf): M over steps and clock")
    screen.set_defaults(func=_screening)
    goals = actions.add_parser(
        "goals", help="the goals' measures of policies: grid, speed against the search, case ensemble, point 1",
        description="Plays each policy through the portable inference on the N x N grid (--grid-points, "
                    "--grid-steps; the pipeline: agents.eval_grid_points, eval_max_steps), on the "
                    "direct search's own map (--search-map: its cells and step limit; the mean of the policy's steps "
                    "over the search's on the cells both reach, and the cells only the search reaches), on the case "
                    "study as an ensemble (evaluation.case_ensemble_members starts, 1e-9 lambda0 apart) and at "
                    "Fig. 7's point 1 (its action's velocity over the optimum of --velocity-map, point 1's map).",
        epilog="example: bubblerep agents goals --policy recipe=models/case_study_policy.pt --search-map "
               "results/paper/evaluate/map_direct_search.nc --velocity-map results/paper/velocity_maps/point1.nc "
               "--config config/config.yaml")
    goals.add_argument("--policy", required=True, action="append", metavar="NAME=FILE.pt", help="repeatable")
    goals.add_argument("--search-map", required=True, metavar="FILE.nc", help="the direct search's evaluation map")
    goals.add_argument("--velocity-map", required=True, metavar="FILE.nc",
                       help="Fig. 7's point-1 velocity map (its optimum's velocity is the reference)")
    goals.add_argument("--grid-points", type=int, default=21, metavar="N", help="the grid: N x N pairs (21)")
    goals.add_argument("--grid-steps", type=int, default=15, metavar="N", help="its step limit (15)")
    add_config_args(goals)
    goals.add_argument("--shipped", type=Path, metavar="FILE.pt",
                       help="the shipped policy: the --policy with its bytes is marked (agents_policy's choice)")
    goals.add_argument("--markdown", type=Path, metavar="FILE.md", help="the page's table")
    goals.add_argument("--csv", type=Path, metavar="FILE.csv", help="the same as a table (the claims read it)")
    goals.set_defaults(func=_goals)
    _register_beside(actions)
    select = actions.add_parser(
        "select", help="the shipped seed of a run: the seed whose selection ensemble does best",
        description="Plays every seed's policy of --run (RUN/seedK/policy.pt under --study) as an ensemble on the "
                    "selection episode (evaluation.selection_*) and on the case study, writes them (--ensembles), "
                    "and installs the seed whose selection ensemble reaches most often, then the lowest median "
                    "cycles, then the best evaluation during training (the case-study policy's rule) as --out, "
                    "with the record of the choice beside it (FILE.json).",
        epilog="example: bubblerep agents select --study results/paper/agents --run relu3 --config "
               "config/config.yaml --ensembles seeds.nc --out agents_policy.pt")
    select.add_argument("--study", required=True, metavar="DIR", help="the study's runs (RUN/seedK/)")
    select.add_argument("--run", required=True, metavar="RUN", help="the chosen variant")
    add_config_args(select)
    select.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    select.add_argument("--ensembles", required=True, metavar="FILE.nc", help="every seed's ensembles")
    select.add_argument("--out", required=True, metavar="FILE.pt", help="the chosen policy; its record: FILE.json")
    select.set_defaults(func=_select)

