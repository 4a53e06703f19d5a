"""The physics stages: ``linear-theory`` (Fig. 1 data) and ``bifurcation`` (Fig. 2 data)."""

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

