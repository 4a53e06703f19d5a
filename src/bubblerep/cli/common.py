"""What every command module shares: the parser class, the config arguments, the ``--threads`` override,
provenance on write. Parsing and writing only: what a stage computes or chooses lives in its stage.

The pipeline hashes this module (its module-level imports) into every rule.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..config import Config, read_config, validate_config


class Parser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr, exit status 2 (with the parser's ``hint``, where it has one)."""

    hint = ""

    def error(self, message: str):
        hint = f"; {self.hint}" if self.hint else ""
        self.exit(2, f"{self.prog}: error: {message}{hint} (see --help)\n")


def add_config_args(parser: argparse.ArgumentParser) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--config", metavar="FILE.yaml",
                       help="config file (config/config.yaml: the paper's settings); missing keys take the package "
                            "defaults (docs: Configuration reference)")
    group.add_argument("--config-json", metavar="JSON", help="the same as JSON text (what the Snakemake rules pass)")


def load_config(args: argparse.Namespace) -> tuple[dict[str, Any], Config]:
    raw = read_config(args.config, args.config_json)
    return raw, validate_config(raw)


def add_selection_args(parser) -> None:
    """A policy's choice among a run's seeds: their logs or a shipped file, the run's name, the output."""
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--log", nargs="+", metavar="FILE.nc", help="the seeds' training logs")
    source.add_argument("--committed", metavar="FILE.pt", help="a shipped policy instead (models/*.pt)")
    parser.add_argument("--run", default="", metavar="NAME", help="the run's name, for the record")
    parser.add_argument("--out", required=True, metavar="FILE.pt", help="the chosen policy; the record: FILE.json")


def write_dataset(ds, out: str, title: str, raw_config: dict[str, Any], seed: int | None = None) -> Path:
    """Add the provenance attributes and write atomically."""
    from ..io import provenance, write_netcdf

    ds.attrs.update(provenance(title, raw_config, seed=seed))
    return write_netcdf(ds, out)


def env_settings(cfg: Config, threads: int | None):
    """The env section, with ``--threads`` (numba threads: how it runs, not what it computes) applied."""
    if threads is None:
        return cfg.env
    return type(cfg.env).from_dict({**cfg.env.to_dict(), "threads": threads})


def named_files(specs, flag: str, example: str) -> dict[str, Path]:
    """Repeated ``FLAG NAME=FILE`` arguments as name -> file, in the order given.

    Args:
        specs: the flag's values (None or empty: none given).
        flag: the flag, for the error (``--policy``).
        example: one good value, for the error (``universal=models/universal_policy.pt``).

    Returns:
        name -> path.

    Raises:
        ParameterError: a value without its name or its file.
    """
    from ..params import ParameterError

    files = {}
    for spec in specs or ():
        name, sep, path = spec.partition("=")
        if not sep or not name or not path:
            raise ParameterError(f"{flag} {spec!r}: expected NAME=FILE, e.g. {example}")
        files[name] = Path(path)
    return files

