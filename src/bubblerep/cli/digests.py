"""``bubblerep digests``: the exact results' digests, checked against the committed file or recorded in it."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..params import ParameterError


def _digests(args: argparse.Namespace) -> int:
    from ..config import read_config, validate_config
    from ..experiments.publish.digests import CASES, compute, cpu_identity, read_digests, write_entry

    root, path = Path(args.root), Path(args.file)
    cfg = validate_config(read_config(root / "config" / "config.yaml"))
    names = [name for name in CASES if args.slow or not CASES[name].slow]
    identity = cpu_identity()
    print(f"this machine: {identity['cpu_model']}, torch {identity['torch_capability']}")
    committed = read_digests(path)["entries"] if path.is_file() else {}
    mismatched = []
    for name in names:
        computed = compute(name, cfg, root / "models")
        held = committed.get(name, {}).get("sha256")
        state = "new" if held is None else ("reproduced" if held == computed["sha256"] else "DIFFERS")
        print(f"{name}: {computed['sha256'][:16]} {state}")
        if state == "DIFFERS":
            mismatched.append(name)
        elif args.action == "record":
            write_entry(path, name, computed, identity)
    if mismatched:
        raise ParameterError(f"{len(mismatched)} digests differ on this machine ({', '.join(mismatched)}): find "
                             f"out why before recording anything (docs: Chaos and reproducibility)")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    dg = stages.add_parser(
        "digests", help="the exact results' digests: check this machine against the committed file, or record",
        description="Recomputes the exact cases (the shipped policies' actions on fixed observations, the ODE-only "
                    "stages at small sizes; with --slow the case-study ensemble and the 21 x 21 grid) and compares "
                    "their SHA-256 with FILE. record adds a missing case, or this CPU as confirming a reproduced one; "
                    "a digest that differs is never overwritten (exit 2).",
        epilog="example: bubblerep digests check --slow")
    dg.add_argument("action", choices=("check", "record"))
    dg.add_argument("--file", default="tests/data/digests.json", metavar="FILE.json")
    dg.add_argument("--root", default=".", metavar="DIR", help="the repository (its models/ and config/config.yaml)")
    dg.add_argument("--slow", action="store_true", help="also the cases that take minutes")
    dg.set_defaults(func=_digests)
