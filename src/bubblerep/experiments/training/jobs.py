"""A training job's folder, ``ROOT/{run}/seed{seed}/`` (its ``log.nc``, ``policy.pt``, ``checkpoint.pt``, scores), and
shipping a finished job to commit (its per-episode log, and its policy with its card)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import xarray as xr


def job_dir(root: str | os.PathLike, run: str, seed: int | str) -> Path:
    """The folder of one training job: ``root/run/seed{seed}`` (the pipeline's rules, the CLI and publish alike).

    Args:
        root: the study's folder (``results/paper/train``, a shipped study's ``docs/sweep/seeds``).
        run: the run's name (or a Snakemake wildcard, ``"{run}"``).
        seed: its seed (or ``"{seed}"``).

    Returns:
        the job's folder.
    """
    return Path(root) / run / f"seed{seed}"


def episode_log(log: xr.Dataset) -> xr.Dataset:
    """The per-episode part of a training log (what the statistics read), its attributes kept.

    The per-step series (losses, throughput) are dropped, so that a shipped run is about a tenth of its log.

    Args:
        log: a whole training log.

    Returns:
        the ``episode`` variables, with the total steps and failed simulations kept as attributes
        ``env_steps`` and ``failed_simulations``.
    """
    steps = log.sizes.get("step", 0)
    out = log.drop_dims("step") if "step" in log.dims else log.copy()
    out.attrs.update({"env_steps": int(log.step[-1]) if steps else 0,
                      "failed_simulations": int(log.failures[-1]) if steps else 0})
    return out


def ship_finished(jobs) -> int:
    """Ship every finished training job of ``jobs`` not shipped yet (:func:`ship_job`).

    Args:
        jobs: (its results folder, where to ship it, whether with its policy and card) per job.

    Returns:
        how many were newly shipped.
    """
    shipped = 0
    for source, target, with_policy in jobs:
        if not ((source / "log.nc").is_file() and (source / "policy.pt").is_file()):
            continue  # not finished
        if (target / "episodes.nc").is_file():
            continue  # shipped already: a finished job's log does not change
        ship_job(source, target, with_policy)
        shipped += 1
        print(f"shipped {source} -> {target}")
    return shipped


def ship_job(source: Path, target: Path, with_policy: bool = True) -> None:
    """Ship a finished training job to commit: its per-episode log (``episodes.nc``, with ``trained_on``: the
    machines its log names, or for a log older than that record this one) and, with ``with_policy``, its policy
    and card (a recurrent model's card alone: the portable inference does not play it)."""
    import shutil

    from ...agents.policy_card import policy_card
    from ...bookkeeping.machine import machine_label
    from ...io import atomic_path, git_commit, load_netcdf, write_netcdf, write_text

    log = load_netcdf(source / "log.nc")
    trained_on = log.attrs.setdefault("trained_on", machine_label())
    write_netcdf(episode_log(log), target / "episodes.nc", compress=True)
    if with_policy:
        card = {**policy_card(source / "policy.pt", log, None, git_commit()), "trained_on": trained_on}
        if card["policy"] is not None:  # a recurrent model is not shipped: its card says so
            with atomic_path(target / "policy.pt", suffix=".pt") as tmp:
                shutil.copyfile(source / "policy.pt", tmp)
        write_text(target / "policy.json", json.dumps(card, indent=1) + "\n")


def shipped_logs(study: str | Path, variants) -> dict[str, dict[int, xr.Dataset]]:
    """The training logs of a study folder (``RUN/seedK/``: a job's ``log.nc``, or a shipped job's
    ``episodes.nc``), by run and seed.

    Args:
        study: the folder (``docs/universal/study``, ``results/paper/agents``).
        variants: the runs to read.

    Returns:
        run -> seed -> log (a run without a finished seed maps to {}).
    """
    from ...io import load_netcdf

    logs = {}
    for variant in variants:
        logs[variant] = {}
        for folder in sorted((Path(study) / variant).glob("seed*")):
            path = next((folder / name for name in ("log.nc", "episodes.nc") if (folder / name).is_file()), None)
            if path is not None:
                logs[variant][int(folder.name.removeprefix("seed"))] = load_netcdf(path)
    return logs


def run_minutes(log: xr.Dataset) -> float:
    """A training job's own clock: simulation, updates, evaluation and the rest, in minutes (one thread: its CPU
    time).

    Args:
        log: its training log (or the shipped per-episode part).

    Returns:
        minutes.
    """
    return sum(float(v) for k, v in log.attrs.items() if k.startswith("seconds_")) / 60

