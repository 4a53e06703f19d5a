"""``bubblerep reference``: the documentation's generated pages: the configuration, the command line, the env."""

from __future__ import annotations

import argparse


def env_markdown() -> str:
    """The environment's specification page: the env class's docstring, which is the specification."""
    import inspect

    from ..envs.bubble_env import BubblePositionEnv

    doc = inspect.getdoc(BubblePositionEnv)
    summary, body = doc.split("\n", 1)
    return (f"# The environment: `bubblerep/BubblePosition-v0`\n\n*{summary}*\n\nThe docstring of "
            f"`bubblerep.envs.bubble_env.BubblePositionEnv`, written here by `bubblerep reference` (a test keeps "
            f"it current).\n{body.replace(':class:', '').replace(':func:', '')}\n")


def _reference(args: argparse.Namespace) -> int:
    from ..config import read_config, schema_markdown
    from ..io import write_text
    from .app import cli_markdown

    print(f"wrote {write_text(args.config_md, schema_markdown(read_config(args.paper_config)))}")
    print(f"wrote {write_text(args.cli_md, cli_markdown())}")
    print(f"wrote {write_text(args.env_md, env_markdown())}")
    return 0


def register(stages) -> None:
    """Add this module's subcommands to the ``bubblerep`` parser's ``stages``."""
    ref = stages.add_parser(
        "reference", help="write the documentation's configuration and command-line reference pages",
        description="The configuration reference from the parameter classes (with the paper config's values where "
                    "they differ from the defaults) and every command's --help.",
        epilog="example: bubblerep reference --paper-config config/config.yaml --config-md "
               "docs/reference/configuration.md --cli-md docs/reference/cli.md")
    ref.add_argument("--paper-config", default="config/config.yaml", metavar="FILE.yaml",
                     help="the paper config (default config/config.yaml)")
    ref.add_argument("--config-md", default="docs/reference/configuration.md", metavar="FILE.md",
                     help="the configuration page (default docs/reference/configuration.md)")
    ref.add_argument("--cli-md", default="docs/reference/cli.md", metavar="FILE.md",
                     help="the command-line page (default docs/reference/cli.md)")
    ref.add_argument("--env-md", default="docs/reference/environment.md", metavar="FILE.md",
                     help="the environment's specification page (default docs/reference/environment.md)")
    ref.set_defaults(func=_reference)
