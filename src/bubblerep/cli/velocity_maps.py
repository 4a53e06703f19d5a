"""The velocity maps (Fig. 7): ``velocity-map`` per case-study point, ``velocity-summary``."""

from __future__ import annotations

import argparse

from ..params import ParameterError
from .common import add_config_args, load_config, write_dataset


def _velocity_map(args: argparse.Namespace) -> int:
    from ..experiments.evaluation import case_episode
    from ..experiments.velocity_map import velocity_map, velocity_summary
    from ..io import load_netcdf

    raw, cfg = load_config(args)
    settings = cfg.velocity_map if args.backend is None else type(cfg.velocity_map).from_dict(
        {**cfg.velocity_map.to_dict(), "backend": args.backend})
    case = load_netcdf(args.case_study)
    if not 1 <= args.point <= case.sizes["point"]:
        raise ParameterError(f"--point = {args.point} must be in [1, {case.sizes['point']}] (the case study's points)")
    point, episode = case.sel(point=args.point), case_episode(case)
    ds = velocity_map(cfg.system, cfg.solver, point.point_state.values, point.point_action.values,
                      episode.x_target, episode.step_cycles, settings,
                      threads=args.threads, progress=not args.no_progress)
    s = velocity_summary(ds)
    print(f"point {args.point}: {s.cells} cells on {s.backend} ({s.device}) in {s.compute_seconds:.1f} s; optimum "
          f"{list(s.optimum_pa_bar)} bar, agent {list(s.agent_pa_bar)} bar; velocity {s.optimum_velocity:.3e} vs "
          f"{s.agent_velocity:.3e} lambda0/cycle; {s.failed} failed")
    print(f"wrote {write_dataset(ds, args.out, f'Velocity map at case-study point {args.point} (Fig. 7)', raw)}")
    return 0


def _velocity_summary(args: argparse.Namespace) -> int:
    from ..experiments.velocity_map import point_summary
    from ..io import load_netcdf, write_text

    table = point_summary([load_netcdf(path) for path in args.maps])
    write_text(args.csv, table.to_csv(index=False, float_format="%.5g"))
    print(table.to_string(index=False))
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    vm = stages.add_parser(
        "velocity-map", help="Fig. 7 data: one-step velocity over a PA0 x PA1 grid from a case-study point",
        description="From the state of a case-study point (bubblerep evaluate case-study), integrate one "
                    "environment step at every (PA0, PA1) of the velocity_map grid, on the CPU threads or on a "
                    "CUDA GPU (velocity_map.backend); the agent's own action is simulated too.",
        epilog="example: bubblerep velocity-map --case-study case.nc --point 1 --threads 2 --out point1.nc")
    add_config_args(vm)
    vm.add_argument("--case-study", required=True, metavar="CASE.nc")
    vm.add_argument("--point", type=int, required=True, metavar="K", help="the point, 1-4")
    vm.add_argument("--threads", type=int, metavar="N", help="CPU threads (cpu backend)")
    vm.add_argument("--backend", choices=("auto", "cpu", "cuda"), help="override velocity_map.backend")
    vm.add_argument("--no-progress", action="store_true", help="no progress bar")
    vm.add_argument("--out", required=True, metavar="FILE.nc")
    vm.set_defaults(func=_velocity_map)
    vms = stages.add_parser("velocity-summary", help="per point: the agent against the optimum, robustness (CSV)")
    vms.add_argument("--maps", nargs="+", required=True, metavar="POINT.nc", help="the maps, point 1 first")
    vms.add_argument("--csv", required=True, metavar="FILE.csv")
    vms.set_defaults(func=_velocity_summary)

