"""NetCDF in and out: provenance attributes and atomic writes."""

from __future__ import annotations

import contextlib
import datetime as _dt
import hashlib
import importlib.metadata
import os
import subprocess
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import xarray as xr

from .params import canonical_json


def cf_attrs(units: str, long_name: str, **extra: Any) -> dict[str, Any]:
    """The CF attributes of a variable: ``units`` and ``long_name`` (and any others)."""
    return {"units": units, "long_name": long_name, **extra}


def config_hash(config: Mapping[str, Any]) -> str:
    """Short SHA-256 of the canonical JSON of a config."""
    return hashlib.sha256(canonical_json(config).encode()).hexdigest()[:16]


# what a run computes with: a commit that touches none of these (results, documentation, tests, a stopped run's
# saved state) changes no result, so provenance and a run's record name the last commit that touched one
CODE_PATHS = ("src", "workflow", "Snakefile", "config", "profiles", "benchmarks", "pyproject.toml", "constraints.txt")
_NOT_CODE = ("benchmarks/results",)  # the benchmarks' committed records


def git_commit() -> str:
    """Commit of the code that runs: the last commit that changed a file of :data:`CODE_PATHS` (a commit of
    results, documentation or tests alone changes none), suffix ``-dirty`` where such a file has local changes,
    or ``unknown`` outside a git checkout."""
    here = Path(__file__).resolve().parent
    code = ["--", *(f":(top){path}" for path in CODE_PATHS), *(f":(top,exclude){path}" for path in _NOT_CODE)]

    def git(*args):
        return subprocess.run(["git", *args], cwd=here, capture_output=True, text=True, timeout=10,
                              check=True).stdout.strip()

    try:
        # a shallow clone may not hold the commit that changed the code last: then HEAD
        commit = git("log", "-1", "--format=%H", "HEAD", *code) or git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no", *code)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return f"{commit}-dirty" if dirty else commit


def repo_relative(path: str | os.PathLike) -> str:
    """``path`` as committed provenance names it: relative to the repository's root where it lies inside it
    (never this machine's absolute path), else relative to the working directory, else its name alone.

    Args:
        path: a file or folder.

    Returns:
        the POSIX path.
    """
    here = Path(path).resolve()
    for root in (Path(__file__).resolve().parents[2], Path.cwd()):  # src/bubblerep/io.py: the checkout's root
        if here.is_relative_to(root):
            return here.relative_to(root).as_posix()
    return here.name


def provenance(title: str, config: Mapping[str, Any], seed: int | None = None) -> dict[str, Any]:
    """Global attributes every bubblerep NetCDF file carries (NetCDF attributes cannot be None)."""
    return {
        "title": title,
        # the installed version (bubblerep.__version__ at install): importing the package here would make
        # io, which the solvers use, import the package whose __init__ registers the envs that use the solvers
        "source": f"bubblerep {importlib.metadata.version('bubblerep')}",
        "git_commit": git_commit(),
        "config": canonical_json(config),
        "config_hash": config_hash(config),
        "seed": "none" if seed is None else int(seed),
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "Conventions": "CF-1.10",
    }


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, suffix: str = ".tmp") -> Iterator[Path]:
    """Yield a temporary path in ``path``'s folder; on success it is renamed to ``path``.

    The file gets the permissions a plain ``open`` would give (0666 less the umask), not
    ``mkstemp``'s private 0600, so results stay readable on a shared machine.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike, compress: bool = False) -> Path:
    """Write ``ds`` to ``path`` atomically; ``compress``: zlib on every variable (files that are committed)."""
    encoding = {name: {"zlib": True, "complevel": 4} for name in ds.variables} if compress else None
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
    return Path(path)


def write_text(path: str | os.PathLike, text: str) -> Path:
    """Write a text file atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def load_netcdf(path: str | os.PathLike) -> xr.Dataset:
    """Load a file fully into memory and close it (so it can be rewritten right away)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such NetCDF file: {path}")
    return xr.load_dataset(path, engine="netcdf4")
