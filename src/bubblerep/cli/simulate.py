"""``bubblerep simulate``: one trajectory from rest, compiled or SciPy."""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from ..params import InitialState, ParameterError, Solver
from .common import add_config_args, load_config, write_dataset

METHODS = tuple(Solver.__dataclass_fields__["method"].metadata["choices"])  # the compiled cores


def _simulate(args: argparse.Namespace) -> int:
    from ..physics.model import coefficients, rhs_vector

    raw, cfg = load_config(args)
    system = cfg.system
    method = args.solver if args.solver in METHODS else None
    solver = Solver.from_dict({**cfg.solver.to_dict(), **{k: v for k, v in (
        ("atol", args.atol), ("rtol", args.rtol), ("method", method)) if v is not None}})
    name = "lsoda" if args.solver == "lsoda" else solver.method
    pa0, pa1 = args.pa0, args.pa1
    coefficients(system, pa0, pa1)  # validates the amplitudes before any work
    initial = InitialState(x_over_lambda=args.x0)
    if args.cycles < 1:
        raise ParameterError(f"--cycles = {args.cycles} must be >= 1")

    if name != "lsoda":
        from ..solvers.batch import solve_trajectory as integrate

        integrate(system, solver, initial, 0, pa0, pa1)  # compile (or load from cache) first
    else:
        from ..solvers.reference import solve_trajectory_lsoda as integrate

        rhs_vector(0.0, np.array([1.0, 0.0, 0.1, 0.0, 0.0]), coefficients(system, pa0, pa1))
    start = time.perf_counter()
    trajectory = integrate(system, solver, initial, args.cycles, pa0, pa1)
    wall_s = time.perf_counter() - start

    summary = {"solver": name, "pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0, "cycles": args.cycles,
               **trajectory.summary(), "wall_s": wall_s}
    if args.out:
        from ..io import cf_attrs

        ds = trajectory.to_dataset(first_cycle=0)
        ds["pa0_bar"] = ((), pa0, cf_attrs("bar", "pressure amplitude at f0"))
        ds["pa1_bar"] = ((), pa1, cf_attrs("bar", "pressure amplitude at f1"))
        ds["x0"] = ((), args.x0, cf_attrs("1", "initial position x/lambda0"))
        run = {"pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0, "cycles": args.cycles, "solver": name}
        summary["out"] = str(write_dataset(ds, args.out, "bubblerep simulate: one trajectory from rest",
                                    {**system.to_dict(), "solver": solver.to_dict(), "run": run}))
    if args.json:
        print(json.dumps(summary))
    else:
        width = max(map(len, summary))
        for key, value in summary.items():
            print(f"{key:<{width}}  {value}")
    return 0 if trajectory.ok else 1


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    sim = stages.add_parser(
        "simulate",
        help="integrate one trajectory from rest and report where it went",
        description="Integrate one bubble from rest (R = R0, both velocities 0) at acoustic phase 0 for "
                    "N cycles of f0 at fixed pressure amplitudes. Exit status 1 if the integration failed.",
        epilog="example: bubblerep simulate --pa0 0.5 --pa1 0.3 --x0 0.1 --cycles 50 --json",
    )
    sim.add_argument("--pa0", type=float, default=0.0, metavar="BAR", help="amplitude at f0, bar (>= 0; default 0)")
    sim.add_argument("--pa1", type=float, default=0.0, metavar="BAR", help="amplitude at f1, bar (>= 0; default 0)")
    sim.add_argument("--x0", type=float, required=True, metavar="X_OVER_LAMBDA",
                     help="initial position x/lambda0, in [0, 0.5]")
    sim.add_argument("--cycles", type=int, required=True, metavar="N", help="acoustic cycles of f0 (>= 1)")
    sim.add_argument("--solver", choices=(*METHODS, "lsoda"),
                     help="rkck45: compiled adaptive Cash-Karp 4(5), the pair of the paper's GPU direct search; "
                          "dop853: compiled Dormand-Prince 8(5,3), the paper config's; lsoda: SciPy solve_ivp, "
                          "the paper's environment solver (default: the config's solver.method; rkck45 "
                          "without a config)")
    sim.add_argument("--atol", type=float, help="absolute tolerance (default 1e-10)")
    sim.add_argument("--rtol", type=float, help="relative tolerance (default 1e-10)")
    add_config_args(sim)
    sim.add_argument("--json", action="store_true", help="print one JSON object")
    sim.add_argument("--out", metavar="FILE.nc", help="write the per-cycle trajectory as NetCDF")
    sim.set_defaults(func=_simulate)

