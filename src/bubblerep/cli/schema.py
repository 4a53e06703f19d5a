"""``bubblerep schema``: the config's JSON schema, generated from the parameter classes."""

from __future__ import annotations

import argparse
from pathlib import Path


def _schema(args: argparse.Namespace) -> int:
    import yaml

    from ..config import json_schema

    text = yaml.safe_dump(json_schema(), sort_keys=False, width=100)
    if args.out:
        Path(args.out).write_text(text)
        print(f"wrote {args.out}")
    else:
        print(text, end="")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    schema = stages.add_parser("schema", help="print (or write) the config's JSON schema, as YAML",
                               description="The schema Snakemake validates the config with, generated from "
                                           "the parameter classes: bubblerep schema --out "
                                           "workflow/schemas/config.schema.yaml")
    schema.add_argument("--out", metavar="FILE.yaml", help="write here instead of printing")
    schema.set_defaults(func=_schema)
