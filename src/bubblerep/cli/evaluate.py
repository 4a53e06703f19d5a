"""The evaluate stage (workflow/rules/evaluate.smk), ``bubblerep evaluate``: the controllers on the map (Fig. 5), the
case study (Fig. 6), the table, linear theory against the simulation, and a policy file scored (``policy-grid``,
``policy-speed``)."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ..config import Config
from ..params import ParameterError
from .common import Parser, add_config_args, env_settings, load_config, write_dataset


def _evaluation_controller(args: argparse.Namespace, cfg: Config, name: str):
    from ..agents.policy import load_policy
    from ..experiments.evaluate.evaluation import make_controller, push_scan_summary
    from ..io import load_netcdf

    policy = load_policy(args.policy) if name == "policy" else None
    push = None
    if name == "constant_push":
        if not args.push_scan:
            raise ParameterError("the constant push takes its amplitude from --push-scan "
                                 "(see bubblerep evaluate push-scan)")
        scan = push_scan_summary(load_netcdf(args.push_scan))
        if scan.configured_rule != cfg.constant_push.rule:
            raise ParameterError(f"{args.push_scan} chose its amplitude for constant_push.rule = "
                                 f"{scan.configured_rule}, the config asks {cfg.constant_push.rule}")
        push = scan.push_amplitude_bar
    return make_controller(name, cfg.system, cfg.solver, env_settings(cfg, args.threads), cfg.evaluation,
                           policy=policy, push_amplitude_bar=push, push=cfg.constant_push, threads=args.threads)


def _evaluate_map(args: argparse.Namespace) -> int:
    from ..experiments.evaluate.evaluation_map import agent_returns, evaluation_map, map_summary

    raw, cfg = load_config(args)
    ev = cfg.evaluation
    points = ev.search_map_points if args.controller == "direct_search" else ev.map_points
    ds = evaluation_map(_evaluation_controller(args, cfg, args.controller), cfg.system, cfg.solver,
                        env_settings(cfg, args.threads), points, ev.max_steps, **agent_returns(cfg.agent))
    s = map_summary(ds)
    print(f"{args.controller}: {points}x{points} map, success {s.success_rate:.3f}, within 15 steps "
          f"{s.success_within_15_steps:.3f}, {s.seconds:.0f} s, {1e3 * s.seconds_per_decision:.3f} ms per decision")
    print(f"wrote {write_dataset(ds, args.out, f'Evaluation map of the {args.controller} controller (Fig. 5)', raw)}")
    return 0


def _evaluate_push_scan(args: argparse.Namespace) -> int:
    from ..experiments.evaluate.evaluation import push_scan

    raw, cfg = load_config(args)
    ds = push_scan(cfg.system, cfg.solver, env_settings(cfg, args.threads), cfg.evaluation, cfg.constant_push)
    for rule, amplitude, cycles in zip(ds.rule.values, ds.fastest_amplitude_bar.values, ds.fastest_cycles.values):
        print(f"fastest constant push, {rule}: " + (f"{amplitude:g} bar, {cycles} cycles" if cycles > 0
                                                     else "none arrives"))
    print(f"wrote {write_dataset(ds, args.out, 'Constant push: cycles to the target against amplitude', raw)}")
    return 0


def _evaluate_case_study(args: argparse.Namespace) -> int:
    from ..experiments.evaluate.evaluation import CONTROLLERS, case_study

    raw, cfg = load_config(args)
    controllers = {name: _evaluation_controller(args, cfg, name) for name in CONTROLLERS}
    ds = case_study(controllers, cfg.system, cfg.solver, env_settings(cfg, args.threads), cfg.evaluation)
    for name, cycles in zip(ds.controller.values, ds.cycles_needed.values):
        print(f"{name}: {cycles} cycles")
    print(f"wrote {write_dataset(ds, args.out, 'Case-study trajectories (Fig. 6) and the points of Fig. 7', raw)}")
    return 0


def _evaluate_linear_comparison(args: argparse.Namespace) -> int:
    import numpy as np

    from ..experiments.evaluate.linear_comparison import linear_comparison, linear_summary
    from ..io import load_netcdf

    raw, cfg = load_config(args)
    scan, push_map, policy_map, case = (load_netcdf(p) for p in (args.push_scan, args.push_map, args.policy_map,
                                                                  args.case_study))
    ds = linear_comparison(cfg.system, scan, push_map, policy_map, case)
    for rule in ds.rule.values:
        at = ds.sel(rule=rule).dropna("amplitude", subset=["case_simulated_cycles"])
        if at.sizes["amplitude"]:
            fastest = at.isel(amplitude=int(np.argmin(at.case_simulated_cycles.values)))
            print(f"case study, {rule}: simulated {float(fastest.case_simulated_cycles):.0f} cycles at "
                  f"{float(fastest.amplitude):g} bar, linear theory {float(fastest.case_linear_cycles):.0f}")
        else:
            print(f"case study, {rule}: no simulated push arrives")
    s = linear_summary(ds)
    print(f"map ({s.map_rule}, {s.map_amplitude_bar:g} bar): {s.map_cells_compared} cells both arrive, median "
          f"simulated / linear {s.map_median_simulated_over_linear:.2f}")
    print(f"wrote {write_dataset(ds, args.out, 'Linear theory against the simulated constant push', raw)}")
    return 0


def _evaluate_table(args: argparse.Namespace) -> int:
    from ..experiments.evaluate.comparison import comparison_table, markdown_table
    from ..io import load_netcdf, write_text

    maps = [load_netcdf(path) for path in args.maps]
    table = comparison_table(maps, load_netcdf(args.case_study))
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    write_text(Path(args.csv).with_suffix(".md"), markdown_table(table))
    print(table.to_string(index=False))
    return 0


def _policy_grid(args: argparse.Namespace) -> int:
    from ..agents.policy import load_policy
    from ..controllers import PolicyController
    from ..experiments.evaluate.evaluation_map import agent_returns, evaluation_map, map_summary

    raw, cfg = load_config(args)
    for name in ("points", "max_steps"):
        if getattr(args, name) < 1:
            raise ParameterError(f"--{name.replace('_', '-')} = {getattr(args, name)} must be >= 1")
    policy = load_policy(args.policy)  # played in the env that builds its own observation (a universal one: R0)
    env = policy.observation_settings(env_settings(cfg, args.threads))
    ds = evaluation_map(PolicyController(policy), cfg.system, cfg.solver, env, args.points, args.max_steps,
                        **agent_returns(cfg.agent))
    s = map_summary(ds)
    print(f"{args.points}x{args.points} pairs in {s.seconds:.1f} s: success {s.success_rate:.3f}, mean steps to "
          f"target {s.mean_steps_to_target:.2f}, {s.failed_simulations} failed simulations")
    print(f"wrote {write_dataset(ds, args.out, f'Policy {args.policy} on an x0 x x_T grid', raw)}")
    return 0


def _policy_speed(args: argparse.Namespace) -> int:
    from ..agents.policy import load_policy
    from ..experiments.evaluate.control_speed import control_speed, speed_summary
    from ..io import load_netcdf

    raw, cfg = load_config(args)
    policy = load_policy(args.policy)
    ds = control_speed(policy, cfg.system, cfg.solver, policy.observation_settings(env_settings(cfg, args.threads)),
                       cfg.evaluation, load_netcdf(args.reference))
    s = speed_summary(ds)
    case = f"{s.case_cycles:.0f} cycles" if np.isfinite(s.case_cycles) else "not reached"
    print(f"steps over the {s.reference}'s: {s.mean_steps_over_reference:.2f} on the {s.cells_both_reach} cells "
          f"both reach; case study {s.x0:g} -> {s.x_target:g}: {case}")
    print(f"wrote {write_dataset(ds, args.out, f'Speed of control of {args.policy}', raw)}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    ev = stages.add_parser("evaluate", help="the controllers: evaluation map (Fig. 5), case study (Fig. 6), table",
                           description="Controllers: policy (the trained actor), constant_push (the paper's naive "
                                       "approach), linear_feedback (linear theory), direct_search (one-step "
                                       "simulated search). Settings: config section evaluation.")
    ev_stages = ev.add_subparsers(dest="evaluate_stage", required=True, metavar="ACTION", parser_class=Parser)
    ev_map = ev_stages.add_parser(
        "map", help="one controller from every (x0, x_T) of the map, all cells batched (NetCDF)",
        epilog="example: bubblerep evaluate map --controller policy --policy models/case_study_policy.pt "
               "--config config/quick.yaml --out map.nc")
    ev_map.add_argument("--controller", required=True,
                        choices=("policy", "constant_push", "linear_feedback", "direct_search"))
    ev_map.add_argument("--out", required=True, metavar="FILE.nc")
    ev_map.set_defaults(func=_evaluate_map)
    ev_scan = ev_stages.add_parser("push-scan", help="constant push on the case study: cycles against amplitude")
    ev_scan.add_argument("--out", required=True, metavar="FILE.nc")
    ev_scan.set_defaults(func=_evaluate_push_scan)
    ev_case = ev_stages.add_parser("case-study", help="every controller from the case study's start to its target, "
                                                      "and the states of Fig. 7's points on the policy's run")
    ev_case.add_argument("--out", required=True, metavar="FILE.nc")
    ev_case.set_defaults(func=_evaluate_case_study)
    for sub in (ev_map, ev_scan, ev_case):
        add_config_args(sub)
        sub.add_argument("--policy", metavar="FILE.pt", help="the trained policy (controller policy)")
        sub.add_argument("--push-scan", metavar="FILE.nc", help="the push scan (its fastest amplitude)")
        sub.add_argument("--threads", type=int, metavar="N", help="numba threads")
    ev_lin = ev_stages.add_parser(
        "linear-comparison", help="the constant push's time by linear theory beside the simulated one and the agent's",
        description="Integrates dx/dt = u(x), the linear drift (Fig. 1) at the push's amplitudes, for the case "
                    "study (every amplitude and rule of the push scan) and for every cell of the constant-push "
                    "map; writes it beside the simulated push and the trained agent (NetCDF).",
        epilog="example: bubblerep evaluate linear-comparison --push-scan push_scan.nc --push-map "
               "map_constant_push.nc --policy-map map_policy.nc --case-study case_study.nc --out lin.nc")
    inputs = (("--push-scan", "the push scan"), ("--push-map", "the constant-push map"),
                   ("--policy-map", "the policy's map"), ("--case-study", "the case study"))
    for flag, what in inputs:
        ev_lin.add_argument(flag, required=True, metavar="FILE.nc", help=what)
    add_config_args(ev_lin)
    ev_lin.add_argument("--out", required=True, metavar="FILE.nc")
    ev_lin.set_defaults(func=_evaluate_linear_comparison)
    grid = ev_stages.add_parser(
        "policy-grid", help="play the policy deterministically from every (x0, x_T) of a grid",
        description="One episode from rest per pair of an N x N grid over the env window, all pairs batched; "
                    "writes success, steps and cycles to the target, final distance and failures (NetCDF).",
        epilog="example: bubblerep evaluate policy-grid --policy p.pt --config config/config.yaml --points 21 "
               "--max-steps 15 --out grid.nc")
    grid.add_argument("--policy", required=True, metavar="FILE.pt", help="an exported policy (models/*.pt)")
    add_config_args(grid)
    grid.add_argument("--points", type=int, default=21, metavar="N", help="grid points per axis (default 21)")
    grid.add_argument("--max-steps", type=int, default=15, metavar="M", help="actions per episode (default 15)")
    grid.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    grid.add_argument("--out", required=True, metavar="FILE.nc", help="the grid's results (NetCDF)")
    grid.set_defaults(func=_policy_grid)
    speed = ev_stages.add_parser(
        "policy-speed",
        help="how fast the policy controls: steps over the direct search's, and the case study's cycles",
        description="Plays the policy on the reference map's cells with its step limit (the direct search's "
                    "evaluation map) and on the case study (evaluation.case_*); writes the per-cell ratio of "
                    "steps, its mean over the cells both reach, and the case study's cycles (NetCDF).",
        epilog="example: bubblerep evaluate policy-speed --policy p.pt --reference results/paper/evaluate/"
               "map_direct_search.nc --config config/config.yaml --out speed.nc")
    speed.add_argument("--policy", required=True, metavar="FILE.pt", help="an exported policy (models/*.pt)")
    speed.add_argument("--reference", required=True, metavar="MAP.nc", help="the direct search's evaluation map")
    add_config_args(speed)
    speed.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    speed.add_argument("--out", required=True, metavar="FILE.nc", help="the speed of control (NetCDF)")
    speed.set_defaults(func=_policy_speed)
    ev_table = ev_stages.add_parser("table", help="per controller: success, steps, cycles, failures, cost (CSV, MD)")
    ev_table.add_argument("--maps", nargs="+", required=True, metavar="MAP.nc")
    ev_table.add_argument("--case-study", required=True, metavar="CASE.nc")
    ev_table.add_argument("--csv", required=True, metavar="FILE.csv")
    ev_table.set_defaults(func=_evaluate_table)

