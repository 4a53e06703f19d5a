"""The maps stage (workflow/rules/maps.smk): ``velocity-map``, ``velocity-ensemble`` and ``velocity-summary``
(Fig. 7), and ``chaos`` (the predictability horizon: how one step grows a 1e-9 λ0 shift, and the two integrators)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..params import ParameterError
from .common import add_config_args, load_config, write_dataset


def _case_point(args, cfg):
    """(state, the agent's action, target, cycles per step, title) at a case-study point."""
    from ..experiments.evaluate.evaluation import case_episode
    from ..io import load_netcdf

    case = load_netcdf(args.case_study)
    if args.point is None or not 1 <= args.point <= case.sizes["point"]:
        raise ParameterError(f"--point = {args.point} must be in [1, {case.sizes['point']}] (the case study's points)")
    point, episode = case.sel(point=args.point), case_episode(case)
    return (point.point_state.values, point.point_action.values, episode.x_target, episode.step_cycles,
            f"point {args.point}", f"Velocity map at case-study point {args.point} (Fig. 7)")


def _from_rest(args, cfg):
    """(state, the policy's action, target, cycles per step, title) from rest at --from-rest, toward the case
    study's target."""
    import numpy as np

    from ..agents.policy import load_policy

    if not args.policy:
        raise ParameterError("--from-rest needs --policy: the policy whose action at rest is the agent's")
    policy, x0 = load_policy(args.policy), args.from_rest
    target, radius = cfg.evaluation.case_x_target_over_lambda, cfg.system.bubble.equilibrium_radius_um
    obs = policy.observation_settings(cfg.env).observe(target, x0, x0, radius)
    state = np.array([1.0, 0.0, x0, 0.0, 0.0, cfg.solver.h_init_cycles])
    return (state, policy(obs), target, cfg.env.step_cycles, f"R0 = {radius:g} um from rest",
            f"Velocity map from rest at {x0:g} lambda0, R0 = {radius:g} um")


def _velocity_map(args: argparse.Namespace) -> int:
    from ..config import validate_config
    from ..experiments.maps.velocity_map import velocity_map, velocity_summary

    raw, cfg = load_config(args)
    if args.radius is not None:
        raw = {**raw, "bubble": {**(raw.get("bubble") or {}), "equilibrium_radius_um": args.radius}}
        cfg = validate_config(raw)
    settings = cfg.velocity_map if args.backend is None else type(cfg.velocity_map).from_dict(
        {**cfg.velocity_map.to_dict(), "backend": args.backend})
    state, action, target, cycles, where, title = (_case_point if args.case_study else _from_rest)(args, cfg)
    ds = velocity_map(cfg.system, cfg.solver, state, action, target, cycles, settings, threads=args.threads,
                      progress=not args.no_progress)
    if not args.case_study:
        ds.attrs["radius_um"] = cfg.system.bubble.equilibrium_radius_um
    s = velocity_summary(ds)
    print(f"{where}: {s.cells} cells on {s.backend} ({s.device}) in {s.compute_seconds:.1f} s; optimum "
          f"{list(s.optimum_pa_bar)} bar, agent {list(s.agent_pa_bar)} bar; velocity {s.optimum_velocity:.3e} vs "
          f"{s.agent_velocity:.3e} lambda0/cycle; {s.failed} failed")
    print(f"wrote {write_dataset(ds, args.out, title, raw)}")
    return 0


def _velocity_ensemble(args: argparse.Namespace) -> int:
    import numpy as np

    from ..experiments.evaluate.ensemble import summarise
    from ..experiments.maps.velocity_map import ensemble_velocity_maps
    from ..io import load_netcdf

    raw, cfg = load_config(args)
    ds = ensemble_velocity_maps(cfg.system, cfg.solver, load_netcdf(args.case_study), cfg.velocity_map,
                                threads=args.threads, progress=not args.no_progress)
    for point in ds.point.values:
        at = ds.sel(point=point)
        optimum = np.median(at.optimum_pa_bar.values, axis=0)
        ratio = summarise(100 * at.agent_over_optimum.values)
        print(f"point {point}, {at.sizes['member']} members: median optimum ({optimum[0]:.2f}, {optimum[1]:.2f}) bar, "
              f"agent / optimum median {ratio.median:.0f} % (quartiles {ratio.q1:.0f}-{ratio.q3:.0f})")
    print(f"wrote {write_dataset(ds, args.out, 'Velocity maps at the case-study ensemble members points', raw)}")
    return 0


def _velocity_summary(args: argparse.Namespace) -> int:
    import json

    import pandas as pd

    from ..experiments.maps.velocity_map import point_markdown, point_summary
    from ..io import load_netcdf, write_text

    maps = [load_netcdf(path) for path in args.maps]
    table = point_summary(maps)
    write_text(args.csv, table.to_csv(index=False, float_format="%.5g"))
    print(table.to_string(index=False))
    # the page's table from the CSV as written, with the neighbourhood the maps were computed with
    neighbourhood_bar = json.loads(maps[0].attrs["config"])["velocity_map"]["neighbourhood_bar"]
    md = write_text(Path(args.csv).with_suffix(".md"), point_markdown(pd.read_csv(args.csv), neighbourhood_bar))
    print(f"wrote {md}")
    return 0


def _chaos(args: argparse.Namespace) -> int:
    import numpy as np

    from ..experiments.maps.chaos import chaos_study, grid_growth, other_integrator
    from ..experiments.maps.velocity_map import resolve_backend
    from ..io import load_netcdf

    raw, cfg = load_config(args)
    backend = resolve_backend(args.backend or cfg.velocity_map.backend)
    grid = None
    if args.policy:
        from ..agents.policy import load_policy
        from ..controllers import PolicyController

        grid = grid_growth(PolicyController(load_policy(args.policy)), cfg.system, cfg.solver, cfg.env, cfg.chaos,
                           threads=args.threads)
    ds = chaos_study(cfg.system, other_integrator(cfg.solver), load_netcdf(args.case_study), cfg.chaos,
                     cfg.env.step_cycles, grid=grid, threads=args.threads, backend=backend,
                     progress=not args.no_progress)
    for x0 in ds.x0.values:
        share = float(ds.chaotic.sel(x0=x0).mean())
        print(f"from rest at {x0:g} lambda0: growth median {float(ds.growth.sel(x0=x0).median()):.3g}, max "
              f"{float(ds.growth.sel(x0=x0).max()):.3g}; {share:.1%} of the action box chaotic "
              f"(growth >= {cfg.chaos.chaotic_growth:g})")
    for name in ds.controller.values:
        along = ds.trajectory_growth.sel(controller=name).values
        along = along[np.isfinite(along)]
        print(f"{name}, along the case study: {np.mean(along >= cfg.chaos.chaotic_growth):.0%} of {along.size} steps "
              f"chaotic, growth up to {along.max():.3g}")
    if grid is not None:
        taken = grid[np.isfinite(grid)]
        episodes = np.mean((grid >= cfg.chaos.chaotic_growth).any(axis=1))
        print(f"the policy on the {cfg.chaos.grid_points}^2 grid: {np.mean(taken >= cfg.chaos.chaotic_growth):.1%} of "
              f"its {taken.size} steps chaotic, {episodes:.1%} of its episodes have one")
    for start in ds.start.values:
        print(f"the integrators from {start}: {float(ds.integrators_disagree.sel(start=start)):.1%} of the cells end "
              f"more than {cfg.chaos.disagreement_over_lambda:g} lambda0 apart")
    title = "Predictability horizon: growth of a position shift over one step"
    print(f"wrote {write_dataset(ds, args.out, title, raw)}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    vm = stages.add_parser(
        "velocity-map", help="Fig. 7 data: one-step velocity over a PA0 x PA1 grid from a case-study point",
        description="From the state of a case-study point (bubblerep evaluate case-study), or from rest at a "
                    "position with a policy's action there (--from-rest, --policy), integrate one environment "
                    "step at every (PA0, PA1) of the velocity_map grid, on the CPU threads or on a CUDA GPU "
                    "(velocity_map.backend); the agent's own action is simulated too.",
        epilog="example: bubblerep velocity-map --case-study case.nc --point 1 --threads 2 --out point1.nc; "
               "bubblerep velocity-map --from-rest 0.05 --policy models/universal_policy.pt --radius 66 --out r66.nc")
    add_config_args(vm)
    start = vm.add_mutually_exclusive_group(required=True)
    start.add_argument("--case-study", metavar="CASE.nc", help="the case study's output (with --point)")
    start.add_argument("--from-rest", type=float, metavar="X0", help="start at rest at x0/lambda0 (with --policy)")
    vm.add_argument("--point", type=int, metavar="K", help="the case-study point, 1-4")
    vm.add_argument("--policy", metavar="FILE.pt", help="with --from-rest: the policy whose action is the agent's")
    vm.add_argument("--radius", type=float, metavar="UM", help="the bubble's R0, um (default: the config's)")
    vm.add_argument("--threads", type=int, metavar="N", help="CPU threads (cpu backend)")
    vm.add_argument("--backend", choices=("auto", "cpu", "cuda"), help="override velocity_map.backend")
    vm.add_argument("--no-progress", action="store_true", help="no progress bar")
    vm.add_argument("--out", required=True, metavar="FILE.nc")
    vm.set_defaults(func=_velocity_map)
    vme = stages.add_parser(
        "velocity-ensemble", help="Fig. 7's points 2 onward at each case-study ensemble member's state: coarse maps",
        description="At the states of the first velocity_map.ensemble_members members of the case-study ensemble, "
                    "at every point after the first (the common start), one velocity map of "
                    "velocity_map.ensemble_points per axis: its optimum and the agent's action against it (NetCDF).",
        epilog="example: bubblerep velocity-ensemble --case-study case.nc --config config/quick.yaml --threads 2 "
               "--out ensemble.nc")
    add_config_args(vme)
    vme.add_argument("--case-study", required=True, metavar="CASE.nc", help="the case study's output")
    vme.add_argument("--threads", type=int, metavar="N", help="CPU threads (cpu backend)")
    vme.add_argument("--no-progress", action="store_true", help="no progress bar")
    vme.add_argument("--out", required=True, metavar="FILE.nc")
    vme.set_defaults(func=_velocity_ensemble)
    vms = stages.add_parser("velocity-summary",
                            help="per point: the agent against the optimum, robustness (CSV, and its table: .md)")
    vms.add_argument("--maps", nargs="+", required=True, metavar="POINT.nc", help="the maps, point 1 first")
    vms.add_argument("--csv", required=True, metavar="FILE.csv", help="the table; the page's Markdown: FILE.md")
    vms.set_defaults(func=_velocity_summary)

    chaos = stages.add_parser(
        "chaos", help="the predictability horizon: how one step grows a tiny position shift, over the action box",
        description="From rest at each chaos.x0_over_lambda, at every (PA0, PA1) of a chaos.pa_points grid, one "
                    "step from x0 and from x0 + chaos.shift_over_lambda: the growth of the shift (a finite-time "
                    "Lyapunov view). Also the growth at each step of every controller's unperturbed case-study "
                    "run, and the config's and the other integrator's end positions from point 2 (NetCDF).",
        epilog="example: bubblerep chaos --case-study case.nc --config config/quick.yaml --threads 2 --out chaos.nc")
    add_config_args(chaos)
    chaos.add_argument("--case-study", required=True, metavar="CASE.nc", help="the case study's output")
    chaos.add_argument("--policy", metavar="FILE.pt", help="the case-study policy: the growth at its every step on the "
                                                        "chaos.grid_points grid")
    chaos.add_argument("--threads", type=int, metavar="N", help="CPU threads")
    chaos.add_argument("--backend", choices=("auto", "cpu", "cuda"), help="override velocity_map.backend")
    chaos.add_argument("--no-progress", action="store_true", help="no progress bar")
    chaos.add_argument("--out", required=True, metavar="FILE.nc")
    chaos.set_defaults(func=_chaos)
