"""A shipped policy's card: what it is, how it was trained, how it scored, and the config it was trained on.

The card is a JSON file beside the policy (``models/NAME.json`` beside ``models/NAME.pt``); its
``config`` is the resolved config of the training job, from which the env the policy was trained
on is built (docs, *Getting started*).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import xarray as xr

# what each action entry is, in order: the amplitudes, then (a two-bubble policy with phase control) the phase
ACTION_LABELS = ["PA0 (bar)", "PA1 (bar)", "phase of the 50 kHz wave (cycles of it)"]


def policy_card(policy_path: str | Path, log: xr.Dataset, grid: dict[str, Any] | None,
                written_by: str) -> dict[str, Any]:
    """The card of the policy file ``policy_path`` trained by the job that wrote ``log``.

    Args:
        policy_path: the exported policy (``bubblerep train --policy-out``).
        log: its training log (or its per-episode part): config, commit, seconds, episodes.
        grid: its ``evaluate policy-grid`` evaluation's points, max_steps, success_rate and mean_steps_to_target
            (the grid's summary), or None (then the card has no ``grid_evaluation``).
        written_by: the commit of the code writing the card.

    Returns:
        the card: policy file and digest, network (each action entry's meaning and bounds), observation layout,
        selection, training (steps, episodes, failures, seconds per phase, commit), the grid evaluation, the
        config, ``written_by``; for a recurrent model no file, digest nor network, but ``not_shipped`` saying why.
    """
    import torch

    spec = torch.load(policy_path, map_location="cpu", weights_only=True)
    if "step" in log.dims:  # the whole log; its per-episode part carries the two as attributes
        steps, failures = int(log.step[-1]), int(log.failures[-1])
    else:
        steps, failures = int(log.attrs["env_steps"]), int(log.attrs["failed_simulations"])
    seconds = {k.removeprefix("seconds_"): float(v) for k, v in log.attrs.items() if k.startswith("seconds_")}
    from .policy import RECURRENT_FORMAT

    config = json.loads(log.attrs["config"])
    if spec.get("format") == RECURRENT_FORMAT:  # scored by its log; the portable inference does not play it
        policy = {"policy": None, "not_shipped": "a recurrent SB3 model (an LSTM policy): the portable inference "
                                                 "does not play it, so its file stays with the run"}
    else:
        policy = {"policy": Path(policy_path).name,
                  "policy_sha256": hashlib.sha256(Path(policy_path).read_bytes()).hexdigest(),
                  "network": {"hidden_layers": spec["hidden_layers"], "activation": spec["activation"],
                              "action": ACTION_LABELS[:len(spec["action_low"])],
                              "action_low": spec["action_low"], "action_high": spec["action_high"]}}
    card = {
        **policy,
        "observation": _observation(config),
        "selection": spec["metadata"].get("selection"), "best_evaluation": spec["metadata"].get("best"),
        "training": {"env_steps": steps, "episodes": int(log.sizes["episode"]), "failed_simulations": failures,
                     "seconds": seconds, "git_commit": log.attrs.get("git_commit"),
                     "created": log.attrs.get("created")},
    }
    if grid is not None:
        card["grid_evaluation"] = {key: grid[key] for key in ("points", "max_steps", "success_rate",
                                                              "mean_steps_to_target")}
    return {**card, "config": config, "written_by": written_by}


def _observation(config: dict[str, Any]) -> list[str]:
    """What each observed value is: one bubble's layout, or for a policy of the two-bubble task (its config holds
    the ``two_bubbles`` section) that layout for bubble a, then for bubble b."""
    from ..envs.settings import EnvSettings

    layout = EnvSettings.from_dict(config.get("env")).observation_layout
    if "two_bubbles" not in config:
        return list(layout)
    return [f"bubble {name}: {entry}" for name in "ab" for entry in layout]


def robustness_scores(summary_csv: str | Path, policy: str) -> list[dict[str, Any]]:
    """One policy's rows of the robustness stage's summary, for its card.

    Args:
        summary_csv: the stage's ``summary.csv`` (policy, perturbation, level, success mean, min and max over
            the noise seeds, mean steps, noise seeds).
        policy: the policy's name there (``nominal``, ``robust``, ``universal``).

    Returns:
        one record per condition: perturbation, level, success_mean, success_min, success_max, mean_steps.

    Raises:
        ParameterError: the summary has no row of that policy.
    """
    import csv

    from ..params import ParameterError

    with Path(summary_csv).open() as f:
        rows = [r for r in csv.DictReader(f) if r["policy"] == policy]
    if not rows:
        raise ParameterError(f"{summary_csv} has no row of policy {policy!r}")
    keys = ("success_mean", "success_min", "success_max", "mean_steps")
    return [{"perturbation": r["perturbation"], "level": float(r["level"]), **{k: float(r[k]) for k in keys}}
            for r in rows]


def write_card(policy_path: str | Path, log: xr.Dataset, grid: dict[str, Any] | None, out: str | Path,
               robustness_csv: str | Path | None = None, robustness_policy: str = "universal") -> Path:
    """Ship a policy: copy it to ``out``'s name with ``.pt`` (where it is not there already) and write its card
    (:func:`policy_card`, by this checkout's commit) at ``out``.

    Args:
        policy_path: the exported policy.
        log: its training log.
        grid: its grid score (:func:`policy_card`), or None.
        out: the card (``models/NAME.json``); the policy goes beside it.
        robustness_csv: the robustness stage's summary, for the card's ``robustness_evaluation``, or None.
        robustness_policy: the policy's name in that summary.

    Returns:
        the card's path.
    """
    import shutil

    from ..io import git_commit, write_text

    out = Path(out)
    shipped = out.with_suffix(".pt")
    if Path(policy_path).resolve() != shipped.resolve():
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(policy_path, shipped)
    card = policy_card(shipped, log, grid, git_commit())
    if robustness_csv is not None:
        card["robustness_evaluation"] = robustness_scores(robustness_csv, robustness_policy)
    return write_text(out, json.dumps(card, indent=1) + "\n")
