"""``bubblerep robustness``: the nominal and the robust policy under each perturbation (NetCDF, CSV)."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import add_config_args, env_settings, load_config, write_dataset


def _robustness(args: argparse.Namespace) -> int:
    from ..agents.policy import load_policy
    from ..experiments.robustness import robustness, summary_table
    from ..io import write_text

    raw, cfg = load_config(args)
    policies = {"nominal": load_policy(args.nominal), "robust": load_policy(args.robust)}
    training = cfg.robustness.training_ranges(raw)
    ds = robustness(policies, cfg.system, cfg.solver, env_settings(cfg, args.threads), cfg.robustness, training,
                    threads=args.threads)
    table = summary_table(ds)
    write_text(args.csv, table.to_csv(index=False, float_format="%.4g"))
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(f"wrote {write_dataset(ds, args.out, 'Robustness of the nominal and the robust policy', raw)}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    rob = stages.add_parser(
        "robustness", help="the nominal and the robust policy under each perturbation of the robustness section",
        description="Plays both policies deterministically on the robustness section's grid of (x0, x_T) under "
                    "every condition: the bubble's radius per level, the amplitude error and the position noise "
                    "per level and noise seed, all together at the robust run's training ranges; writes success "
                    "and mean steps per condition (NetCDF) and their summary per level (CSV).",
        epilog="example: bubblerep robustness --nominal models/case_study_policy.pt --robust "
               "models/robust_policy.pt --config config/config.yaml --threads 2 --out rob.nc --csv rob.csv")
    rob.add_argument("--nominal", required=True, metavar="FILE.pt", help="the policy trained on the exact model")
    rob.add_argument("--robust", required=True, metavar="FILE.pt", help="the policy trained with randomisation")
    add_config_args(rob)
    rob.add_argument("--threads", type=int, metavar="N", help="numba threads (env.threads)")
    rob.add_argument("--out", required=True, metavar="FILE.nc")
    rob.add_argument("--csv", required=True, metavar="FILE.csv", type=Path)
    rob.set_defaults(func=_robustness)
