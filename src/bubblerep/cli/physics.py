"""The physics stages: ``linear-theory`` (Fig. 1 data), ``linear-drift`` (how far linear theory carries) and
``bifurcation`` (Fig. 2 data)."""

from __future__ import annotations

import argparse
import time

from ..params import ParameterError
from .common import add_config_args, load_config, write_dataset


def _linear_theory(args: argparse.Namespace) -> int:
    from ..experiments.physics.linear_theory import linear_theory_dataset

    raw, cfg = load_config(args)
    ds = linear_theory_dataset(cfg.system, cfg.linear_theory)
    print(f"wrote {write_dataset(ds, args.out, 'Linear theory of the dual-frequency standing wave (Fig. 1)', raw)}")
    return 0


def _linear_drift(args: argparse.Namespace) -> int:
    from ..experiments.physics.linear_drift import linear_drift_check

    raw, cfg = load_config(args)
    ds = linear_drift_check(cfg.system, cfg.solver, cfg.linear_theory, threads=args.threads)
    ratio = ds.simulated_over_linear
    for case in range(ds.case.size):
        r = ratio.isel(case=case).values
        print(f"{str(ds.component.values[case])} alone at {float(ds.pa.values[case]):g} bar: simulated / linear "
              f"drift {r.min():.3f} to {r.max():.3f} over x0 = {', '.join(f'{x:g}' for x in ds.x0.values)}")
    print(f"wrote {write_dataset(ds, args.out, 'The simulated drift against linear theory', raw)}")
    return 0


def _bifurcation(args: argparse.Namespace) -> int:
    from ..experiments.physics.bifurcation import run_bifurcation
    from ..physics.model import coefficients

    raw, cfg = load_config(args)
    if args.pa1 is None:
        raise ParameterError("--pa1 is required (one of bifurcation.pa1_bar)")
    coefficients(cfg.system, 0.0, args.pa1)  # validates the amplitude before any work
    start = time.perf_counter()
    ds = run_bifurcation(cfg.system, cfg.solver, cfg.bifurcation, args.pa1, threads=args.threads,
                         progress=not args.no_progress)
    print(f"{ds.x0.size * ds.pa0.size} runs of {cfg.bifurcation.transient_cycles + cfg.bifurcation.recorded_cycles} "
          f"cycles in {time.perf_counter() - start:.1f} s on {args.threads or 'all'} threads; "
          f"{ds.attrs['failed_runs']} failed")
    title = f"Bifurcation diagram of the mean position over PA0 at PA1 = {args.pa1:g} bar (Fig. 2)"
    print(f"wrote {write_dataset(ds, args.out, title, raw)}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    lin = stages.add_parser("linear-theory", help="Fig. 1 data: field profiles and linear drift (NetCDF)",
                            description="Linear theory of the two standing waves: pressure-amplitude profiles, "
                                        "antinodes, resonance radii, the drift velocity of each component.")
    add_config_args(lin)
    lin.add_argument("--out", required=True, metavar="FILE.nc", help="where to write the Fig. 1 data")
    lin.set_defaults(func=_linear_theory)

    drift = stages.add_parser(
        "linear-drift", help="how far linear theory carries: the simulated drift against it (NetCDF)",
        description="Each component alone at each amplitude of linear_theory.drift_pa0_bar / drift_pa1_bar, from "
                    "rest at each linear_theory.drift_x0_over_lambda: the drift over drift_measure_cycles cycles "
                    "after drift_settle_cycles, against the linear drift at the bubble's mean position over them.",
        epilog="example: bubblerep linear-drift --config config/config.yaml --out drift.nc")
    add_config_args(drift)
    drift.add_argument("--threads", type=int, help="CPU threads (default: all)")
    drift.add_argument("--out", required=True, metavar="FILE.nc", help="where to write the check's data")
    drift.set_defaults(func=_linear_drift)

    bif = stages.add_parser(
        "bifurcation", help="Fig. 2 data: mean positions over PA0 at one PA1 (NetCDF)",
        description="For each PA0 of bifurcation.pa0_* and each x0 of bifurcation.x0_over_lambda, start from "
                    "rest, discard bifurcation.transient_cycles cycles and record the per-cycle mean position "
                    "of the next bifurcation.recorded_cycles.",
        epilog="example: bubblerep bifurcation --config config/quick.yaml --pa1 0.1 --threads 2 --out b.nc")
    add_config_args(bif)
    bif.add_argument("--pa1", type=float, metavar="BAR", help="the fixed amplitude at f1, bar")
    bif.add_argument("--threads", type=int, help="CPU threads (default: all)")
    bif.add_argument("--no-progress", action="store_true", help="no progress bar")
    bif.add_argument("--out", required=True, metavar="FILE.nc", help="where to write the diagram's data")
    bif.set_defaults(func=_bifurcation)

