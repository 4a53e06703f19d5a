"""What every command module shares: the parser class, the config arguments, provenance on write.

The pipeline hashes this module (its module-level imports) into every rule.
"""

from __future__ import annotations

import argparse
import json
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


def controller_map(cfg: Config, controller, points: int, max_steps: int, threads: int | None, env=None):
    """One controller from every (x0, x_T) of a points x points map, with the config's physics and agent, in the
    config's env section or ``env``."""
    from ..experiments.evaluation_map import evaluation_map

    return evaluation_map(controller, cfg.system, cfg.solver, env or env_settings(cfg, threads), points, max_steps,
                          gamma=cfg.agent.gamma, success_absorbing=cfg.agent.success_end == "absorbing")


def install_policy(source: Path, selection: dict[str, Any], out: str) -> None:
    """Copy the chosen policy file to ``out`` and write how it was chosen beside it (``out`` with .json)."""
    import shutil

    from ..io import atomic_path, write_text
    from ..params import ParameterError

    if not source.is_file():
        raise ParameterError(f"policy not found: {source}")
    with atomic_path(out, suffix=".pt") as tmp:
        shutil.copyfile(source, tmp)
    write_text(Path(out).with_suffix(".json"), json.dumps(selection, indent=1) + "\n")
    print(f"policy: {source} -> {out}")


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
    from ..experiments.sweep import pick_case_study_seed

    seed = pick_case_study_seed(logs)
    return policies[seed], {
        "source": "trained", "run": run, "seed": seed, "policy": str(policies[seed]),
        "rule": "the seed with the best evaluation during training (success, then fewer steps)",
        "best_evaluation": {s: {k.removeprefix("best_"): float(v) for k, v in log.attrs.items()
                                if k.startswith("best_")} for s, log in logs.items()}}


def ensemble_chosen(logs: dict[int, Any], policies: dict[int, Path], run: str, seeds) -> tuple[Path, dict[str, Any]]:
    """The case-study policy by its seeds' selection ensembles (:func:`~bubblerep.experiments.sweep.pick_by_ensemble`),
    and the record of that choice, with what the earlier rule (the best evaluation during training) would have
    chosen beside it."""
    import numpy as np

    from ..experiments.ensemble import summarise
    from ..experiments.sweep import pick_by_ensemble

    seed = pick_by_ensemble(logs, seeds)
    _, earlier = best_evaluated(logs, policies, run)
    ensembles = {int(s): summarise(seeds.selection_cycles.sel(seed=s).values) for s in seeds.seed.values}
    return policies[seed], {
        **earlier, "seed": seed, "policy": str(policies[seed]),
        "rule": (f"the seed whose ensemble ({seeds.sizes['member']} starts "
                 f"{seeds.attrs['ensemble_spacing_over_lambda']:g} lambda0 apart) from {seeds.attrs['selection_x0']:g} "
                 f"to {seeds.attrs['selection_x_target']:g} lambda0 reaches most often, then the lowest median "
                 f"cycles, then the best evaluation during training"),
        # cycles: null where the quantile's member did not reach (JSON has no infinity)
        "selection_ensemble": {s: {"reached": e.reached, **{key: value if np.isfinite(value) else None for key, value
                                                            in (("median_cycles", e.median), ("q1", e.q1),
                                                                ("q3", e.q3))}}
                               for s, e in ensembles.items()},
        "earlier_rule": {"rule": earlier["rule"], "seed": earlier["seed"]}}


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
    and card."""
    import shutil

    from ..agents.policy_card import policy_card
    from ..bookkeeping.run_record import machine_label
    from ..experiments.sweep_statistics import episode_log
    from ..io import atomic_path, git_commit, load_netcdf, write_netcdf, write_text

    log = load_netcdf(source / "log.nc")
    trained_on = log.attrs.setdefault("trained_on", machine_label())
    write_netcdf(episode_log(log), target / "episodes.nc", compress=True)
    if with_policy:
        with atomic_path(target / "policy.pt", suffix=".pt") as tmp:
            shutil.copyfile(source / "policy.pt", tmp)
        card = {**policy_card(target / "policy.pt", log, None, git_commit()), "trained_on": trained_on}
        write_text(target / "policy.json", json.dumps(card, indent=1) + "\n")
