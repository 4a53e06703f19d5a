"""The ``bubblerep`` command: thin — parse, call the library, write.

Run ``bubblerep --help`` or ``bubblerep STAGE --help``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from . import __version__
from .params import InitialState, ParameterError, Solver, System


class _Parser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr, exit status 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _load_config(path: str | None) -> dict[str, Any]:
    if path is None:
        return {}
    import yaml

    file = Path(path)
    if not file.is_file():
        raise ParameterError(f"config file not found: {file}")
    config = yaml.safe_load(file.read_text()) or {}
    if not isinstance(config, dict):
        raise ParameterError(f"config file {file} must hold a mapping of sections")
    return config


def _simulate(args: argparse.Namespace) -> int:
    config = _load_config(args.config)
    system = System.from_dict(config)
    solver_cfg = dict(config.get("solver") or {})
    solver_cfg.update({k: v for k, v in (("atol", args.atol), ("rtol", args.rtol)) if v is not None})
    solver = Solver.from_dict(solver_cfg)
    pa0 = system.drive.pa0_bar if args.pa0 is None else args.pa0
    pa1 = system.drive.pa1_bar if args.pa1 is None else args.pa1
    system.coefficients(pa0, pa1)  # validates the amplitudes before any work
    initial = InitialState(x_over_lambda=args.x0)
    if args.cycles < 1:
        raise ParameterError(f"--cycles = {args.cycles} must be >= 1")

    if args.solver == "rkck":
        from .solvers.batch import solve_trajectory as integrate

        integrate(system, solver, initial, 0, pa0, pa1)  # compile (or load from cache) first
    else:
        from .physics.model import rhs_vector
        from .solvers.reference import solve_trajectory_lsoda as integrate

        rhs_vector(0.0, np.array([1.0, 0.0, 0.1, 0.0, 0.0]), system.coefficients(pa0, pa1))
    start = time.perf_counter()
    trajectory = integrate(system, solver, initial, args.cycles, pa0, pa1)
    wall_s = time.perf_counter() - start

    summary = {"solver": args.solver, "pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0, "cycles": args.cycles,
               **trajectory.summary(), "wall_s": wall_s}
    if args.out:
        from .io import provenance, write_netcdf

        ds = trajectory.to_dataset(first_cycle=0)
        ds["pa0_bar"] = ((), pa0, {"units": "bar", "long_name": "pressure amplitude at f0"})
        ds["pa1_bar"] = ((), pa1, {"units": "bar", "long_name": "pressure amplitude at f1"})
        ds["x0"] = ((), args.x0, {"units": "1", "long_name": "initial position x/lambda0"})
        run = {"pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0, "cycles": args.cycles, "solver": args.solver}
        ds.attrs.update(provenance("bubblerep simulate: one trajectory from rest",
                                   {**system.to_dict(), "solver": solver.to_dict(), "run": run}))
        summary["out"] = str(write_netcdf(ds, args.out))
    if args.json:
        print(json.dumps(summary))
    else:
        width = max(map(len, summary))
        for key, value in summary.items():
            print(f"{key:<{width}}  {value}")
    return 0 if trajectory.ok else 1


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="bubblerep",
        description="Reproduce 'Position control of an acoustic cavitation bubble by reinforcement learning'.",
    )
    parser.add_argument("--version", action="version", version=f"bubblerep {__version__}")
    stages = parser.add_subparsers(dest="stage", required=True, metavar="STAGE", parser_class=_Parser)

    sim = stages.add_parser(
        "simulate",
        help="integrate one trajectory from rest and report where it went",
        description="Integrate one bubble from rest (R = R0, both velocities 0) at acoustic phase 0 for "
                    "N cycles of f0 at fixed pressure amplitudes. Exit status 1 if the integration failed.",
        epilog="example: bubblerep simulate --pa0 0.5 --pa1 0.3 --x0 0.1 --cycles 50 --json",
    )
    sim.add_argument("--pa0", type=float, metavar="BAR", help="amplitude at f0 = 25 kHz, bar (>= 0)")
    sim.add_argument("--pa1", type=float, metavar="BAR", help="amplitude at f1 = 50 kHz, bar (>= 0)")
    sim.add_argument("--x0", type=float, required=True, metavar="X_OVER_LAMBDA",
                     help="initial position x/lambda0, in [0, 0.5]")
    sim.add_argument("--cycles", type=int, required=True, metavar="N", help="acoustic cycles of f0 (>= 1)")
    sim.add_argument("--solver", choices=("rkck", "lsoda"), default="rkck",
                     help="rkck: compiled adaptive RKCK45 (default); lsoda: SciPy solve_ivp, the paper's path")
    sim.add_argument("--atol", type=float, help="absolute tolerance (default 1e-10)")
    sim.add_argument("--rtol", type=float, help="relative tolerance (default 1e-10)")
    sim.add_argument("--config", metavar="FILE.yaml",
                     help="YAML with sections liquid, bubble, drive, model, solver (defaults: the paper's)")
    sim.add_argument("--json", action="store_true", help="print one JSON object")
    sim.add_argument("--out", metavar="FILE.nc", help="write the per-cycle trajectory as NetCDF")
    sim.set_defaults(func=_simulate)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, FileNotFoundError) as exc:
        print(f"bubblerep {args.stage}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
