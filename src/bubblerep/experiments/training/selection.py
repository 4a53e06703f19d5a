"""Which trained policy a stage plays: the shipped one, or the seed whose evaluation during training was best;
and installing the choice with its record beside it."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr


def pick_best_evaluated_seed(logs: Mapping[int, xr.Dataset]) -> int:
    """The seed whose best evaluation during training was best: highest success, then fewest steps.

    Only the training-time evaluation grid is used, never the later evaluation map.

    Args:
        logs: seed -> the case-study network's training log.

    Returns:
        the chosen seed.
    """
    def key(seed):
        attrs = logs[seed].attrs
        return (-float(attrs.get("best_success", -np.inf)), float(attrs.get("best_mean_steps", np.inf)), seed)

    return min(logs, key=key)


def committed_policy(path: str) -> tuple[Path, dict[str, Any]]:
    """A shipped policy file, and the record of that choice (with the seed it was trained on, read from its
    card FILE.json where it has one)."""
    selection: dict[str, Any] = {"source": "committed", "policy": path}
    card = Path(path).with_suffix(".json")
    if card.is_file():
        seed = json.loads(card.read_text()).get("config", {}).get("training", {}).get("seed")
        if seed is not None:
            selection["seed"] = int(seed)
    return Path(path), selection


def best_evaluated(logs: dict[int, Any], policies: dict[int, Path], run: str) -> tuple[Path, dict[str, Any]]:
    """The policy of the seed whose best evaluation during training was best, and the record of that choice."""
    seed = pick_best_evaluated_seed(logs)
    return policies[seed], {
        "source": "trained", "run": run, "seed": seed, "policy": str(policies[seed]),
        "rule": "the seed with the best evaluation during training (success, then fewer steps)",
        "best_evaluation": {s: {k.removeprefix("best_"): float(v) for k, v in log.attrs.items()
                                if k.startswith("best_")} for s, log in logs.items()}}


def select_policy(log_paths, committed: str | None, run: str, out: str) -> None:
    """``bubblerep policy select``: the best-evaluated seed of a run (each seed's ``policy.pt`` beside its log),
    or a shipped policy, installed at ``out`` with the record of the choice.

    Args:
        log_paths: the seeds' training logs (not read with ``committed``).
        committed: a shipped policy file instead, or None.
        run: the run's name, for the record.
        out: the chosen policy's path (the record: ``out`` with .json).
    """
    from ...io import load_netcdf

    if committed:
        source, selection = committed_policy(committed)
    else:
        logs = {json.loads(log.attrs["config"])["training"]["seed"]: log for log in map(load_netcdf, log_paths)}
        policies = {seed: Path(path).with_name("policy.pt") for seed, path in zip(logs, log_paths)}
        source, selection = best_evaluated(logs, policies, run)
    install_policy(source, selection, out)


def install_policy(source: Path, selection: dict[str, Any], out: str) -> None:
    """Copy the chosen policy file to ``out`` and write how it was chosen beside it (``out`` with .json)."""
    import shutil

    from ...io import atomic_path, write_text
    from ...params import ParameterError

    if not source.is_file():
        raise ParameterError(f"policy not found: {source}")
    with atomic_path(out, suffix=".pt") as tmp:
        shutil.copyfile(source, tmp)
    write_text(Path(out).with_suffix(".json"), json.dumps(selection, indent=1) + "\n")
    print(f"policy: {source} -> {out}")
