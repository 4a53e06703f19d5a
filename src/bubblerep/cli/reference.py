"""``bubblerep-reference``: writes the documentation's generated pages (the configuration, the command line,
the env).

It stands beside the ``bubblerep`` app, not inside it: it reads the app's parser to print every command's
``--help``, so the app cannot also import it as one of its commands (that was an import cycle).
Run it as ``bubblerep-reference`` or ``python -m bubblerep.cli.reference``.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Iterator, Mapping, Sequence
from typing import Any


def _range_cell(prop: Mapping[str, Any]) -> str:
    item = prop.get("items", prop)
    if "enum" in item:
        return " \\| ".join(f"`{v}`" for v in item["enum"])
    bounds = []
    for key, sign in (("minimum", "≥"), ("exclusiveMinimum", ">"), ("maximum", "≤"), ("exclusiveMaximum", "<")):
        if key in item:
            bounds.append(f"{sign} {item[key]:g}" if isinstance(item[key], float) else f"{sign} {item[key]}")
    return ", ".join(bounds)


def schema_markdown(paper: Mapping[str, Any] | None = None) -> str:
    """The configuration reference (docs/reference/configuration.md): per section, every key with its type,
    default, allowed values and meaning, from :func:`json_schema`, and where ``paper`` (the paper config's
    mapping) sets another value, that value (``bubblerep-reference`` writes it)."""
    import json

    from .. import markdown
    from ..config import json_schema

    schema, paper = json_schema(), paper or {}
    lines = ["# Configuration reference", "",
             "Generated from the parameter classes by `bubblerep-reference` (a test keeps it current); the same "
             "ranges validate every config before a job starts. A key left out takes the default below, the "
             "package default; `config/config.yaml` holds the paper's settings and differs from it where its "
             "comments say (the solver, the reward, the optimizer, the sweep). Units are in the key names "
             "(`_bar`, `_um`, `_khz`, `_over_lambda`: in λ0, `_cycles`: acoustic cycles of f0). The column *paper "
             "config* shows `config/config.yaml`'s value where it is not the default; the run sets (`runs`) are "
             "described in that file's comments and on the results pages.", ""]
    for name, section in schema["properties"].items():
        if name == "run_name":
            lines += ["## run_name", "", f"{section['description']}; default `{section['default']}`.", ""]
            continue
        lines += [f"## {name}", "", section.get("description", "").replace("``", "`"), ""]
        rows = []
        for key, prop in section["properties"].items():
            kind = prop.get("type", "")
            if kind == "array":
                kind = f"list of {prop.get('items', {}).get('type', '')}"
            default = prop.get("default", "")
            default = f"`{json.dumps(default)}`" if default != "" else ""
            meaning = prop.get("description", "").replace("|", "\\|")
            ours = (paper.get(name) or {}).get(key, prop.get("default"))
            ours = f"`{json.dumps(ours)}`" if ours != prop.get("default") and not isinstance(ours, dict) else ""
            rows.append((f"`{key}`", kind, default, ours, _range_cell(prop), meaning))
        lines.append(markdown.table(["key", "type", "default", "paper config", "allowed", "meaning"], rows))
    return "\n".join(lines)


def env_markdown(two_bubbles: bool = False) -> str:
    """An environment's specification page: the env class's docstring, which is the specification.

    Args:
        two_bubbles: the two-bubble env's page (``bubblerep/TwoBubblePosition-v0``) instead of the single bubble's.

    Returns:
        the page's Markdown.
    """
    import inspect

    from ..envs import ENV_ID, TWO_BUBBLE_ENV_ID
    from ..envs.bubble_env import BubblePositionEnv
    from ..envs.two_bubble_env import TwoBubblePositionEnv

    cls, env_id = (TwoBubblePositionEnv, TWO_BUBBLE_ENV_ID) if two_bubbles else (BubblePositionEnv, ENV_ID)
    summary, body = inspect.getdoc(cls).split("\n", 1)
    title = "The two-bubble environment" if two_bubbles else "The environment"
    return (f"# {title}: `{env_id}`\n\n*{summary}*\n\nThe docstring of "
            f"`{cls.__module__}.{cls.__name__}`, written here by `bubblerep-reference` (a test keeps "
            f"it current).\n{body.replace(':class:', '').replace(':func:', '')}\n")


def _parsers(parser: argparse.ArgumentParser, depth: int = 0) -> Iterator[tuple[int, argparse.ArgumentParser]]:
    """``parser`` and every subcommand's parser below it, depth first, with their depths."""
    yield depth, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _parsers(sub, depth + 1)


def cli_markdown(parser: argparse.ArgumentParser | None = None) -> str:
    """The command-line reference (docs/reference/cli.md): every subcommand's ``--help``, as the parser prints it.

    Args:
        parser: the root parser (default: the ``bubblerep`` app's).

    Returns:
        the page's Markdown.
    """
    if parser is None:
        from .app import build_parser

        parser = build_parser()
    previous = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "88"  # the help's line width, whatever the terminal: what the site's code blocks show
    try:
        lines = ["# Command-line reference", "",
                 "Every `bubblerep` command's `--help`, generated by `bubblerep-reference` (a test keeps it current). "
                 "Each Snakemake rule calls one of them, so every stage also runs by hand.", ""]
        for depth, sub in _parsers(parser):
            lines += [f"{'#' * min(depth + 2, 4)} `{sub.prog}`", "", "```text", sub.format_help().rstrip(),
                      "```", ""]
    finally:
        if previous is None:
            os.environ.pop("COLUMNS")
        else:
            os.environ["COLUMNS"] = previous
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    """The ``bubblerep-reference`` parser.

    Returns:
        the parser.
    """
    from .common import Parser

    parser = Parser(
        prog="bubblerep-reference", description="Write the documentation's generated pages: the configuration "
        "reference from the parameter classes (with the paper config's values where they differ from the defaults), "
        "every bubblerep command's --help, and the two environments' specifications.",
        epilog="example: bubblerep-reference   (after a change of a parameter class, a command's options or the "
               "env's docstring; tests/test_repo.py fails until the pages are current)")
    parser.add_argument("--paper-config", default="config/config.yaml", metavar="FILE.yaml",
                        help="the paper config (default config/config.yaml)")
    parser.add_argument("--config-md", default="docs/reference/configuration.md", metavar="FILE.md",
                        help="the configuration page (default docs/reference/configuration.md)")
    parser.add_argument("--cli-md", default="docs/reference/cli.md", metavar="FILE.md",
                        help="the command-line page (default docs/reference/cli.md)")
    parser.add_argument("--env-md", default="docs/reference/environment.md", metavar="FILE.md",
                        help="the environment's specification page (default docs/reference/environment.md)")
    parser.add_argument("--two-bubble-env-md", default="docs/reference/two-bubble-environment.md", metavar="FILE.md",
                        help="the two-bubble environment's page (default docs/reference/two-bubble-environment.md)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Write the four pages.

    Args:
        argv: the arguments (default ``sys.argv[1:]``).

    Returns:
        the exit status.
    """
    from ..config import read_config
    from ..io import write_text

    args = build_parser().parse_args(argv)
    print(f"wrote {write_text(args.config_md, schema_markdown(read_config(args.paper_config)))}")
    print(f"wrote {write_text(args.cli_md, cli_markdown())}")
    print(f"wrote {write_text(args.env_md, env_markdown())}")
    print(f"wrote {write_text(args.two_bubble_env_md, env_markdown(two_bubbles=True))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
