"""The ``bubblerep`` parser, gathered from the command modules, and its entry point ``main``.

Each module of this package declares one stage's subcommands (``register``), named as the stage's rules
file (``workflow/rules/maps.smk``: ``cli/maps.py``); ``bookkeeping``, ``digests``, ``schema`` and
``simulate`` are the commands no rule runs. The
pipeline hashes a rule's own command module and ``common``, not this one, so an edit
here or in another stage's module reruns nothing that does not run it.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .. import __version__
from ..params import ParameterError
from . import (
    agents,
    bookkeeping,
    digests,
    evaluate,
    figures,
    learning,
    maps,
    physics,
    publish,
    report,
    robustness,
    schema,
    simulate,
    sweep,
    sweep_statistics,
    training,
    two_bubbles,
)
from .common import Parser

EXAMPLES = """examples:
  bubblerep simulate --x0 0.1 --pa0 0.8 --pa1 0.0 --cycles 50
      where one 50-cycle step at (0.8, 0) bar takes the bubble from 0.1 lambda0
  bubblerep policy act --policy models/case_study_policy.pt --obs 0.8 0.4 0.4
      the shipped policy's amplitudes (bar) for one observation
  bubblerep evaluate case-study --help
      one stage's options
documentation: docs/index.md, or the site (`mkdocs build --strict`, then open site/index.html);
every command's --help: docs/reference/cli.md"""

# the order of `bubblerep --help`: the pipeline's stages as they run
COMMAND_MODULES = (simulate, physics, figures, training, learning, evaluate, maps, sweep, sweep_statistics, robustness,
                   agents, two_bubbles, report, publish, bookkeeping, digests, schema)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="bubblerep",
        description="Reproduce 'Position control of an acoustic cavitation bubble by reinforcement learning'\n"
                    "(Klapcsik, Gyires-Toth, Rossello, Hegedus; doi:10.1016/j.ultsonch.2025.107290).\n"
                    "Each stage of the pipeline is one command here; `snakemake --cores 2 all` runs them all.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"bubblerep {__version__}")
    stages = parser.add_subparsers(dest="stage", required=True, metavar="STAGE", parser_class=Parser)
    for module in COMMAND_MODULES:
        module.register(stages)
    return parser


def command_name(args: argparse.Namespace) -> str:
    """The command as typed, stage and action: ``policy act``, ``plot fig2``, ``sweep summary``."""
    actions = [str(v) for k, v in vars(args).items() if (k.endswith("_stage") or k == "figure") and v]
    return " ".join([args.stage, *actions[:1]])


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ParameterError, FileNotFoundError) as exc:
        print(f"bubblerep {command_name(args)}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
