"""``bubblerep simulate``: one bubble from rest, compiled or SciPy; or two coupled bubbles, compiled."""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

from ..params import Bubble, InitialState, ParameterError, Solver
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
    if len(args.x0) > 2 or len(args.r0_um or ()) not in (0, len(args.x0)):
        raise ParameterError(f"--x0 takes one or two positions and --r0-um as many radii (got {len(args.x0)} and "
                             f"{len(args.r0_um or ())})")
    radii = [Bubble.from_dict({**system.bubble.to_dict(), "equilibrium_radius_um": r}).equilibrium_radius_um
             for r in (args.r0_um or [system.bubble.equilibrium_radius_um] * len(args.x0))]
    initials = [InitialState(x_over_lambda=x) for x in args.x0]
    if args.cycles < 1:
        raise ParameterError(f"--cycles = {args.cycles} must be >= 1")
    if len(initials) == 2:
        if name == "lsoda":
            raise ParameterError("--solver lsoda integrates one bubble; two take rkck45 or dop853")
        return _simulate_pair(args, system, solver, initials, radii)
    system = dataclasses.replace(system, bubble=dataclasses.replace(system.bubble, equilibrium_radius_um=radii[0]))
    initial = initials[0]

    if name != "lsoda":
        from ..solvers.batch import solve_trajectory as integrate

        integrate(system, solver, initial, 0, pa0, pa1)  # compile (or load from cache) first
    else:
        from ..solvers.reference import solve_trajectory_lsoda as integrate

        rhs_vector(0.0, np.array([1.0, 0.0, 0.1, 0.0, 0.0]), coefficients(system, pa0, pa1))
    start = time.perf_counter()
    trajectory = integrate(system, solver, initial, args.cycles, pa0, pa1)
    wall_s = time.perf_counter() - start

    summary = {"solver": name, "pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0[0], "r0_um": radii[0],
               "cycles": args.cycles, **trajectory.summary(), "wall_s": wall_s}
    if args.out:
        from ..io import cf_attrs

        ds = trajectory.to_dataset(first_cycle=0)
        ds["pa0_bar"] = ((), pa0, cf_attrs("bar", "pressure amplitude at f0"))
        ds["pa1_bar"] = ((), pa1, cf_attrs("bar", "pressure amplitude at f1"))
        ds["x0"] = ((), args.x0[0], cf_attrs("1", "initial position x/lambda0"))
        run = {"pa0_bar": pa0, "pa1_bar": pa1, "x0": args.x0[0], "cycles": args.cycles, "solver": name}
        summary["out"] = str(write_dataset(ds, args.out, "bubblerep simulate: one trajectory from rest",
                                    {**system.to_dict(), "solver": solver.to_dict(), "run": run}))
    _report(summary, args.json)
    return 0 if trajectory.ok else 1


def _simulate_pair(args, system, solver, initials, radii) -> int:
    """Two bubbles from rest: :func:`~bubblerep.solvers.pair.solve_pair_batch` with a batch of one."""
    from ..solvers.pair import solve_pair_batch
    from ..solvers.status import Status

    y0 = np.concatenate([initial.dimensionless(system) for initial in initials])[None]
    coupled = not args.uncoupled
    solve_pair_batch(system, solver, args.pa0, args.pa1, y0, 0, radii_um=radii, coupled=coupled)  # compile first
    start = time.perf_counter()
    result = solve_pair_batch(system, solver, args.pa0, args.pa1, y0, args.cycles, radii_um=radii, coupled=coupled,
                              threads=1)
    wall_s = time.perf_counter() - start
    status = Status(int(result.status[0]))
    state = result.state[0]
    bubbles = [{"x0": initial.x_over_lambda, "r0_um": radius, "x_final": float(state[4 * m + 2]),
                "r_final": float(state[4 * m]), "r_min": _finite_extreme(np.min, result.r_min[0, :, m]),
                "r_max": _finite_extreme(np.max, result.r_max[0, :, m])}
               for m, (initial, radius) in enumerate(zip(initials, radii))]
    summary = {"solver": solver.method, "pa0_bar": args.pa0, "pa1_bar": args.pa1, "coupled": coupled,
               "cycles": args.cycles, "bubbles": bubbles, "separation_final": abs(float(state[6] - state[2])),
               "tau_final": float(result.tau[0]), "accepted_steps": int(result.accepted_steps[0]),
               "rejected_steps": int(result.rejected_steps[0]), "status": status.name, "wall_s": wall_s}
    if args.out:
        summary["out"] = str(_write_pair(args, system, solver, result, radii, coupled))
    _report(summary, args.json)
    return 0 if status == Status.OK else 1


def _finite_extreme(fn, values):
    values = values[np.isfinite(values)]
    return float(fn(values)) if values.size else None


def _write_pair(args, system, solver, result, radii, coupled):
    import xarray as xr

    from ..io import cf_attrs
    from ..solvers.status import STATUS_FLAG_ATTRS

    dims = ("cycle", "bubble")
    ds = xr.Dataset(
        {"x_mean": (dims, result.x_mean[0], cf_attrs("1", "cycle-mean bubble position x/lambda0")),
         "r_min": (dims, result.r_min[0], cf_attrs("1", "minimum radius R/R0 of each bubble in the cycle")),
         "r_max": (dims, result.r_max[0], cf_attrs("1", "maximum radius R/R0 of each bubble in the cycle")),
         "r0_um": ("bubble", np.asarray(radii, float), cf_attrs("um", "equilibrium radius")),
         "x0": ("bubble", np.asarray(args.x0, float), cf_attrs("1", "initial position x/lambda0")),
         "pa0_bar": ((), args.pa0, cf_attrs("bar", "pressure amplitude at f0")),
         "pa1_bar": ((), args.pa1, cf_attrs("bar", "pressure amplitude at f1")),
         "status": ((), np.int8(result.status[0]), {"long_name": "integration status", **STATUS_FLAG_ATTRS})},
        coords={"cycle": ("cycle", np.arange(args.cycles), cf_attrs("1", "acoustic cycle of f0 (0 = start)")),
                "bubble": ("bubble", ["a", "b"], {"long_name": "bubble"})})
    run = {"pa0_bar": args.pa0, "pa1_bar": args.pa1, "x0": list(args.x0), "r0_um": list(radii), "coupled": coupled,
           "cycles": args.cycles, "solver": solver.method}
    return write_dataset(ds, args.out, "bubblerep simulate: two coupled bubbles from rest",
                         {**system.to_dict(), "solver": solver.to_dict(), "run": run})


def _report(summary: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary))
        return
    width = max(map(len, summary))
    for key, value in summary.items():
        print(f"{key:<{width}}  {value}")


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    sim = stages.add_parser(
        "simulate",
        help="integrate one trajectory from rest and report where it went",
        description="Integrate one bubble from rest (R = R0, both velocities 0) at acoustic phase 0 for "
                    "N cycles of f0 at fixed pressure amplitudes; with two positions, two bubbles coupled "
                    "through the pressure each radiates (docs/model.md). Exit status 1 if the integration "
                    "failed (or the two bubbles touched).",
        epilog="examples: bubblerep simulate --pa0 0.5 --pa1 0.3 --x0 0.1 --cycles 50 --json\n"
               "          bubblerep simulate --pa0 0.3 --x0 0.10 0.14 --r0-um 60 80 --cycles 100",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sim.add_argument("--pa0", type=float, default=0.0, metavar="BAR", help="amplitude at f0, bar (>= 0; default 0)")
    sim.add_argument("--pa1", type=float, default=0.0, metavar="BAR", help="amplitude at f1, bar (>= 0; default 0)")
    sim.add_argument("--x0", type=float, nargs="+", required=True, metavar="X_OVER_LAMBDA",
                     help="initial position x/lambda0, in [0, 0.5]; two positions: two bubbles")
    sim.add_argument("--r0-um", type=float, nargs="+", metavar="UM",
                     help="equilibrium radius of each bubble, um (default: the config's bubble.equilibrium_radius_um)")
    sim.add_argument("--uncoupled", action="store_true",
                     help="two bubbles side by side without their coupling (each then moves as one bubble alone)")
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

