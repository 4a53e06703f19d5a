"""``bubblerep two-bubbles``: the two-bubble task's fixed sample and the direct search played on it."""

from __future__ import annotations

import argparse

from ..params import ParameterError
from .common import Parser, add_config_args, add_selection_args, load_config, write_dataset


def _played(args: argparse.Namespace, controller_for, title: str) -> int:
    """Play ``controller_for(objects, study)`` on the configurations ``--configurations`` (and ``--part``) name,
    write the episodes with the controller's ``simulations_per_decision`` where it counts them, print the summary."""
    from ..envs import two_bubble_config_objects
    from ..experiments.two_bubbles.sample import configurations, play

    raw, cfg = load_config(args)
    objects = two_bubble_config_objects(raw)
    study = cfg.two_bubbles_study
    chosen = configurations(objects, study, args.configurations, getattr(args, "part", None))
    controller = controller_for(objects, study)
    result = play(objects, controller, chosen, study.search_max_steps, progress=not args.no_progress)
    if hasattr(controller, "simulations"):
        result.attrs.update(simulations_per_decision=controller.simulations / max(controller.decisions, 1),
                            search_candidates=controller.candidates, search_phases=controller.phases)
    result.attrs["configurations"] = args.configurations
    out = write_dataset(result, args.out, title, raw, seed=study.sample_seed)
    _summary(result)
    print(f"wrote {out}")
    return 0


def _search(args: argparse.Namespace) -> int:
    from ..controllers.two_bubble_search import TwoBubbleDirectSearch

    def search(objects, study):
        return TwoBubbleDirectSearch(*objects, candidates=args.candidates or study.search_candidates,
                                     phases=args.phases or study.search_phases, threads=args.threads)

    return _played(args, search, "bubblerep two-bubbles search: the direct search on the task's configurations")


def _play(args: argparse.Namespace) -> int:
    from ..agents.policy import load_policy
    from ..controllers.base import PolicyController
    from ..envs.two_bubble_env import pair_spaces

    policy = load_policy(args.policy)

    def checked(objects, study):
        observation, action = pair_spaces(objects[2], objects[3])
        if (policy.spec["obs_dim"], policy.spec["act_dim"]) != (observation.shape[0], action.shape[0]):
            raise ParameterError(f"{args.policy} maps {policy.spec['obs_dim']} observations to "
                                 f"{policy.spec['act_dim']} actions; the two-bubble task takes {observation.shape[0]} "
                                 f"and {action.shape[0]} (two_bubbles.phase_control = {objects[3].phase_control})")
        return PolicyController(policy)

    return _played(args, checked, "bubblerep two-bubbles play: a policy on the task's configurations")


def _select(args: argparse.Namespace) -> int:
    from ..experiments.training.selection import select_policy

    select_policy(args.log, args.committed, args.run, args.out)
    return 0


def _compare(args: argparse.Namespace) -> int:
    import csv
    import io
    import json
    from pathlib import Path

    from ..envs.two_bubble_settings import TwoBubbleTask
    from ..experiments.two_bubbles.compare import (
        case_configuration,
        check_same_plays,
        comparison,
        cost_and_success,
        matching_search_row,
    )
    from ..io import load_netcdf, write_text
    from ..plots.style import save_figure
    from ..plots.two_bubble_control import plot

    raw, cfg = load_config(args)
    plays = {"search": load_netcdf(args.sample_search), "policy": load_netcdf(args.sample_play)}
    slices = {"search": load_netcdf(args.slice_search), "policy": load_netcdf(args.slice_play)}
    rows = [{"configurations_set": name, **comparison(pair["search"], pair["policy"])}
            for name, pair in (("sample", plays), ("slice", slices))]
    ladder = [load_netcdf(path) for path in args.ladder]
    for coarser in ladder:
        check_same_plays(coarser, plays["policy"])
    benchmark = json.loads(Path(args.benchmark).read_text())
    matching = matching_search_row([plays["search"], *ladder], plays["policy"], benchmark)
    rows = [{**row, **{k: (v if row["configurations_set"] == "sample" else "") for k, v in matching.items()}}
            for row in rows]
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    print(f"wrote {write_text(args.out, text.getvalue())}")
    for row in rows:
        print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()))
    case = case_configuration(plays["search"], plays["policy"])
    tolerance = TwoBubbleTask.from_dict(raw.get("two_bubbles")).success_tolerance_over_lambda
    costs = cost_and_success([plays["search"], *ladder], plays["policy"], benchmark)
    figure = plot(plays, slices, case, cfg.env.step_cycles, tolerance, costs)
    for path in save_figure(figure, args.figure, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _table(args: argparse.Namespace) -> int:
    from ..experiments.two_bubbles.compare import check_same_task, directions_markdown, plays_markdown
    from ..io import load_netcdf, write_text
    from .common import named_files

    plays = {name: load_netcdf(path) for name, path in
             named_files(args.play, "--play", "search=docs/two_bubbles/sample_search.nc").items()}
    first = next(iter(plays.values()))
    for played in plays.values():
        check_same_task(first, played)
        if played.sizes["config"] != first.sizes["config"]:
            raise ParameterError("--play: every play must be of the same configurations")
    text = directions_markdown(plays) if args.by_direction else plays_markdown(plays)
    print(text, end="")
    if args.out:
        print(f"wrote {write_text(args.out, text)}")
    return 0


def _merge(args: argparse.Namespace) -> int:
    from ..experiments.two_bubbles.sample import merged_parts
    from ..io import load_netcdf, write_netcdf

    result = merged_parts([load_netcdf(path) for path in args.parts])
    _summary(result)
    print(f"wrote {write_netcdf(result, args.out)}")
    return 0


def _summary(result) -> None:
    """One line: the configurations reached, touched, the steps, a decision's cost, the coupling's share."""
    from ..experiments.two_bubbles.sample import COUPLING_MATTERS

    reached = result.success.values
    steps = result.steps_to_target.values[reached]
    mean_steps = f"{steps.mean():.2f}" if steps.size else "none reached"
    print(f"{int(reached.sum())} of {reached.size} configurations reached ({100 * reached.mean():.1f} %), "
          f"{int(result.touching.sum())} touched; steps to target: mean {mean_steps}; "
          f"{1e3 * result.attrs['decision_seconds']:.0f} ms a decision; the coupling is over "
          f"{COUPLING_MATTERS:g} of a bubble's displacement in {100 * result.attrs['coupling_matters_share']:.0f} % "
          f"of the steps")


def _drift(args: argparse.Namespace) -> int:
    from ..envs import two_bubble_config_objects
    from ..experiments.two_bubbles.drift import drift_study
    from ..plots.style import save_figure
    from ..plots.two_bubble_drift import plot

    raw, cfg = load_config(args)
    system, solver, _, task = two_bubble_config_objects(raw)
    drift = drift_study(system, solver, task, cfg.two_bubbles_study)
    out = write_dataset(drift, args.out, "bubblerep two-bubbles drift: the drift against the separation", raw)
    print(f"wrote {out}")
    for path in save_figure(plot(drift), args.figure, dpi=cfg.figures.dpi):
        print(f"wrote {path}")
    return 0


def _add_episode_args(parser) -> None:
    """The config, the configurations played (and a part of them), the output and the progress bar."""
    add_config_args(parser)
    parser.add_argument("--configurations", choices=("sample", "slice"), default="sample",
                        help="the fixed sample (default) or the success map's slice (two_bubbles_study.map_*)")
    parser.add_argument("--part", type=int, metavar="K", help="only part K (0-based): two_bubbles_study.search_chunk "
                        "configurations from K x search_chunk (a resumable job each)")
    parser.add_argument("--out", required=True, metavar="FILE.nc", help="the episodes")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def _add_compare(actions) -> None:
    """The ``compare`` subcommand's parser (its own: the policy against the search takes many files)."""
    compare = actions.add_parser(
        "compare", help="the policy against the search: the goals' measures and the control figure",
        description="Reads the search's and the policy's plays of the fixed sample and of the success map's slice; "
                    "writes per set the configurations each reaches, the policy's share of the search's, its steps "
                    "over the search's (mean over the configurations both reach), the decisions' cost and the "
                    "coupling's share of the search's steps, and on the sample the cheapest search (of the "
                    "reference and --ladder) that reaches as many as the policy, with its decision cost against "
                    "the policy's from --benchmark (CSV); and the figure: the case study (the sample's "
                    "configuration both reach that takes the search most steps), the two success maps, and each "
                    "controller's success on the sample against its decision cost.",
        epilog="example: bubblerep two-bubbles compare --config config/config.yaml --sample-search s.nc "
               "--sample-play p.nc --slice-search ss.nc --slice-play sp.nc --ladder s5x5x2.nc "
               "--benchmark benchmarks/results/two_bubbles.json --out comparison.csv --figure control")
    add_config_args(compare)
    for name, played in (("sample-search", "the search on the sample"), ("sample-play", "the policy on the sample"),
                         ("slice-search", "the search on the slice"), ("slice-play", "the policy on the slice")):
        compare.add_argument(f"--{name}", required=True, metavar="FILE.nc", help=f"{played}: its episodes")
    compare.add_argument("--ladder", nargs="*", default=[], metavar="FILE.nc",
                         help="coarser searches on the sample (two-bubbles search --candidates --phases): the "
                              "cheapest that reaches as many as the policy is the one costed")
    compare.add_argument("--benchmark", required=True, metavar="FILE.json",
                         help="the two-bubble benchmark's record (benchmarks/results/two_bubbles.json): the "
                              "decisions' costs side by side")
    compare.add_argument("--out", required=True, metavar="FILE.csv", help="the measures, one row a set")
    compare.add_argument("--figure", required=True, metavar="STEM", help="the figure (STEM.png, STEM.pdf)")
    compare.set_defaults(func=_compare)


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    pair = stages.add_parser("two-bubbles", help="two coupled bubbles: the task's sample and its direct search",
                             description="The two-bubble task (bubblerep/TwoBubblePosition-v0, the two_bubbles "
                                         "section): its fixed sample of configurations and the controllers on it.")
    actions = pair.add_subparsers(dest="two_bubbles_stage", required=True, metavar="ACTION", parser_class=Parser)
    search = actions.add_parser(
        "search", help="the direct search on the fixed sample (or the map's slice): its success, steps and cost",
        description="Draws the fixed sample (two_bubbles_study.sample_size configurations from sample_seed, as the "
                    "environment draws them), or the success map's slice, and plays each as one episode of at most "
                    "search_max_steps steps, the direct search deciding each step (a search_candidates^2 amplitude "
                    "grid, with two_bubbles.phase_control at search_phases phases, one step ahead, the "
                    "environment's reward). Writes per configuration its outcome and steps, per step the positions "
                    "and actions, per cycle the mean positions.",
        epilog="example: bubblerep two-bubbles search --config config/config.yaml --part 0 --out part0.nc --threads 2")
    _add_episode_args(search)
    search.add_argument("--threads", type=int, default=1, metavar="N", help="numba threads (default 1)")
    search.add_argument("--candidates", type=int, metavar="C", help="grid points per amplitude (default: "
                        "two_bubbles_study.search_candidates; a coarser search of two_bubbles_study.ladder_*)")
    search.add_argument("--phases", type=int, metavar="P", help="phases (default: two_bubbles_study.search_phases)")
    search.set_defaults(func=_search)
    played = actions.add_parser(
        "play", help="a policy on the fixed sample (or the map's slice): its success, steps and cost",
        description="Plays a trained policy (bubblerep train --two-bubbles: 6 observations, 2 actions, or 3 with "
                    "two_bubbles.phase_control) on the search's configurations, each one episode of at most "
                    "two_bubbles_study.search_max_steps steps; writes what two-bubbles search writes.",
        epilog="example: bubblerep two-bubbles play --config config/config.yaml --policy models/two_bubble_policy.pt "
               "--out sample_play.nc")
    _add_episode_args(played)
    played.add_argument("--policy", required=True, metavar="FILE.pt", help="the policy")
    played.set_defaults(func=_play)
    select = actions.add_parser(
        "select", help="the two-bubble policy: a run's best-evaluated seed, or the shipped one",
        description="As bubblerep policy select, for the two_bubbles stage: copies the policy of the seed whose best "
                    "evaluation during training (on the validation sample) was best, or --committed, to OUT, and "
                    "writes OUT.json (what was chosen, why).",
        epilog="example: bubblerep two-bubbles select --run recipe --committed models/two_bubble_policy.pt "
               "--out policy.pt")
    add_selection_args(select)
    select.set_defaults(func=_select)
    table = actions.add_parser(
        "table", help="plays of one set side by side as a markdown table (the results page's blocks)",
        description="One row a play (two-bubbles search, play or merge output) of the same configurations: reached, "
                    "touching, mean steps, decisions, simulations and milliseconds a decision, the coupling's share; "
                    "with --by-direction, one row a way the targets lie from the starts (both to the left, both to "
                    "the right, one each way) and one column a play: the configurations each reaches.",
        epilog="example: bubblerep two-bubbles table --play search=docs/two_bubbles/sample_search.nc "
               "--play policy=sample_play.nc")
    table.add_argument("--play", required=True, action="append", metavar="NAME=FILE.nc", help="repeatable, in order")
    table.add_argument("--by-direction", action="store_true",
                       help="the configurations reached by the way the targets lie from the starts")
    table.add_argument("--out", metavar="FILE.md", help="also write the table here")
    table.set_defaults(func=_table)
    merge = actions.add_parser(
        "merge", help="the search's parts (two-bubbles search --part) as one file",
        description="Concatenates the parts of the sample played separately, in the order given, and recomputes "
                    "the whole's decisions, mean decision cost, coupling share and success rate.",
        epilog="example: bubblerep two-bubbles merge --parts part0.nc part1.nc --out search.nc")
    merge.add_argument("--parts", nargs="+", required=True, metavar="FILE.nc", help="the parts, in order")
    merge.add_argument("--out", required=True, metavar="FILE.nc", help="the whole sample's episodes")
    merge.set_defaults(func=_merge)
    _add_compare(actions)
    drift = actions.add_parser(
        "drift", help="the drift against the separation at weak driving: simulated, linear theory, primary beside",
        description="At each of two_bubbles_study.drift_separations_over_lambda and each weak driving "
                    "(drift_pa0_bar, drift_pa1_bar), two bubbles of two_bubbles.radii_um about "
                    "drift_centre_over_lambda: the coupling's drift of "
                    "their distance simulated (coupled minus uncoupled, cycles 150-450) and from linear theory, and "
                    "the primary forces' drift of it; the dataset and its figure.",
        epilog="example: bubblerep two-bubbles drift --config config/config.yaml --out drift.nc --figure drift")
    add_config_args(drift)
    drift.add_argument("--out", required=True, metavar="FILE.nc", help="the drift study")
    drift.add_argument("--figure", required=True, metavar="STEM", help="the figure (STEM.png, STEM.pdf)")
    drift.set_defaults(func=_drift)
