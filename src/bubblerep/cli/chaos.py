"""``bubblerep chaos``: the predictability horizon (how one step grows a 1e-9 λ0 shift) and the two integrators."""

from __future__ import annotations

import argparse

from .common import add_config_args, load_config, write_dataset


def _chaos(args: argparse.Namespace) -> int:
    import numpy as np

    from ..experiments.chaos import chaos_study, grid_growth, other_integrator
    from ..experiments.velocity_map import resolve_backend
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
    ch = stages.add_parser(
        "chaos", help="the predictability horizon: how one step grows a tiny position shift, over the action box",
        description="From rest at each chaos.x0_over_lambda, at every (PA0, PA1) of a chaos.pa_points grid, one "
                    "step from x0 and from x0 + chaos.shift_over_lambda: the growth of the shift (a finite-time "
                    "Lyapunov view). Also the growth at each step of every controller's unperturbed case-study "
                    "run, and the config's and the other integrator's end positions from point 2 (NetCDF).",
        epilog="example: bubblerep chaos --case-study case.nc --config config/quick.yaml --threads 2 --out chaos.nc")
    add_config_args(ch)
    ch.add_argument("--case-study", required=True, metavar="CASE.nc", help="the case study's output")
    ch.add_argument("--policy", metavar="FILE.pt", help="the case-study policy: the growth at its every step on the "
                                                        "chaos.grid_points grid")
    ch.add_argument("--threads", type=int, metavar="N", help="CPU threads")
    ch.add_argument("--backend", choices=("auto", "cpu", "cuda"), help="override velocity_map.backend")
    ch.add_argument("--no-progress", action="store_true", help="no progress bar")
    ch.add_argument("--out", required=True, metavar="FILE.nc")
    ch.set_defaults(func=_chaos)
