"""The exact results: digests (SHA-256 of the bits) of what must come out the same on every x86-64 CPU.

Each case recomputes one small, fixed piece of the pipeline from the committed policies and the paper
config's physics: the actions of every shipped policy on fixed observations (the portable
inference), the case-study policy's ensemble and its 21 x 21 grid, and the ODE-only stages (a direct
search map, a push scan, bifurcation end states) at small sizes. ``tests/data/digests.json`` holds
each case's digest with the CPU model and torch capability that produced it and every CPU that has
reproduced it since (``confirmed_on``); a test requires this machine to reproduce every one.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

DIGESTS_FORMAT = "bubblerep-digests-1"
POLICIES = ("case_study_policy", "case_study_seed1", "case_study_seed2", "robust_policy", "universal_policy")
OBSERVATIONS = 1000  # fixed observations per policy


def cpu_identity() -> dict[str, str]:
    """What this machine computes on.

    Returns:
        ``{"cpu_model": ..., "torch_capability": ...}``: ``/proc/cpuinfo``'s model name and
        ``torch.backends.cpu.get_cpu_capability()`` (the instruction set of torch's kernels).
    """
    from ...bookkeeping.machine import cpu_model, torch_capability

    return {"cpu_model": cpu_model(), "torch_capability": torch_capability()}


def array_digest(array) -> str:
    """The digest of an array.

    Args:
        array: any array.

    Returns:
        the SHA-256 (hex) of its dtype, shape and C-order bytes.
    """
    a = np.ascontiguousarray(array)
    h = hashlib.sha256(f"{a.dtype.str}{a.shape}".encode())
    h.update(a.tobytes())
    return h.hexdigest()


def fixed_observations(policy, n: int = OBSERVATIONS, seed: int = 0) -> np.ndarray:
    """``n`` observations as the policy's own env builds them: target, position and previous position uniform
    over the window widened by 0.02 λ0 on each side (clipped as the env clips), R0 over 54-66 µm where observed.

    Args:
        policy: a loaded policy (its training config gives the env section).
        n: how many.
        seed: the generator's seed (PCG64: the same draws on every platform).

    Returns:
        (n, obs_dim) float32.
    """
    from ...envs.settings import EnvSettings

    env = EnvSettings.from_dict(policy.config.get("env"))
    rng = np.random.default_rng(seed)
    lo, hi = env.x_min_over_lambda - 0.02, env.x_max_over_lambda + 0.02
    x_target, x, x_prev = rng.uniform(lo, hi, (3, n))
    radius = rng.uniform(54.0, 66.0, n)
    return env.observe(x_target, x, x_prev, radius)


def _resized(cfg, **sections):
    """``cfg`` with some keys of some sections replaced (small sizes), each section validated again."""
    from dataclasses import replace

    return replace(cfg, **{name: replace(getattr(cfg, name), **keys) for name, keys in sections.items()})


def _policy(models: Path, name: str):
    from ...agents.policy import load_policy

    return load_policy(models / f"{name}.pt")


def _actions(name: str) -> Callable[..., dict]:
    def case(cfg, models: Path) -> dict:
        policy = _policy(models, name)
        return {"actions": policy(fixed_observations(policy))}
    return case


def _case_study_ensemble(cfg, models: Path) -> dict:
    from ...controllers import PolicyController
    from ...envs.vector_env import BubblePositionVectorEnv
    from ..evaluate.ensemble import play_ensemble

    ev = cfg.evaluation
    env = BubblePositionVectorEnv(1, cfg.system, cfg.solver, cfg.env)
    e = play_ensemble(PolicyController(_policy(models, "case_study_policy")), env, ev.case_x0_over_lambda,
                      ev.case_x_target_over_lambda, ev.case_max_steps, ev.case_ensemble_members,
                      ev.case_ensemble_spacing_over_lambda)
    return {"cycles": e.cycles_to_target(cfg.env.step_cycles)}


def _grid(cfg, models: Path) -> dict:
    from ...agents.evaluate import evaluate_pairs, grid_pairs
    from ...controllers import PolicyController
    from ...envs.vector_env import BubblePositionVectorEnv

    env = BubblePositionVectorEnv(1, cfg.system, cfg.solver, cfg.env)
    x0, x_target = grid_pairs(cfg.env.x_min_over_lambda, cfg.env.x_max_over_lambda, 21)
    e = evaluate_pairs(PolicyController(_policy(models, "case_study_policy")), env, x0, x_target, 15)
    return {"steps": np.where(e.success, e.steps, -1)}


def _direct_search_map(cfg, models: Path) -> dict:
    from ...controllers import DirectSearch
    from ..evaluate.evaluation_map import evaluation_map

    search = DirectSearch(cfg.system, cfg.solver, 5, (cfg.env.pa_min_bar, cfg.env.pa_max_bar), cfg.env.step_cycles)
    ds = evaluation_map(search, cfg.system, cfg.solver, cfg.env, 3, 4)
    return {"steps": ds.steps.values, "final_distance": ds.final_distance.values}


def _push_scan(cfg, models: Path) -> dict:
    from ..evaluate.evaluation import push_scan

    cfg = _resized(cfg, evaluation={"push_pa_start_bar": 0.3, "push_pa_stop_bar": 0.5, "push_pa_steps": 3,
                                 "push_max_steps": 50, "case_ensemble_members": 2})
    ds = push_scan(cfg.system, cfg.solver, cfg.env, cfg.evaluation, cfg.constant_push)
    return {"cycles": ds.cycles.values, "final_distance": ds.final_distance.values}


def _bifurcation(cfg, models: Path) -> dict:
    from ..physics.bifurcation import run_bifurcation

    cfg = _resized(cfg, bifurcation={"pa0_start_bar": 0.2, "pa0_stop_bar": 0.6, "pa0_steps": 3,
                                  "x0_over_lambda": (0.1, 0.15), "transient_cycles": 64, "recorded_cycles": 8})
    ds = run_bifurcation(cfg.system, cfg.solver, cfg.bifurcation, 0.1, progress=False)
    return {"x_mean": ds.x_mean.values}


@dataclass(frozen=True)
class DigestCase:
    what: str                          # what is computed, in a line
    compute: Callable[..., dict]       # (the paper config, the models folder) -> named arrays
    slow: bool = False                 # minutes: the slow tier checks it


CASES = {
    **{f"actions/{name}": DigestCase(f"models/{name}.pt on {OBSERVATIONS} fixed observations (float32 actions)",
                                     _actions(name)) for name in POLICIES},
    "case_study_ensemble": DigestCase("the case-study policy's ensemble on the paper config (cycles per member)",
                                      _case_study_ensemble, slow=True),
    "grid_21": DigestCase("the case-study policy on the 21 x 21 grid, 15 steps (steps per cell, -1: not reached)",
                          _grid, slow=True),
    "direct_search_map": DigestCase("the direct search (5 x 5 candidates) on a 3 x 3 map, 4 steps", _direct_search_map),
    "push_scan": DigestCase("the push scan at 0.3, 0.4, 0.5 bar, 50 steps, both rules", _push_scan),
    "bifurcation": DigestCase("bifurcation end states: PA0 0.2, 0.4, 0.6 bar, x0 0.1, 0.15, 64 + 8 cycles",
                              _bifurcation),
}


def compute(name: str, cfg, models: Path) -> dict:
    """One case's digest and a summary of its values.

    Args:
        name: a key of :data:`CASES`.
        cfg: the paper config (``config/config.yaml``, validated): every case's physics, solver and env.
        models: the shipped policies' folder (``models/``).

    Returns:
        ``{"sha256": ..., "what": ..., "values": {array: its values as a list, where small}}``.
    """
    arrays = CASES[name].compute(cfg, Path(models))
    h = hashlib.sha256()
    for key in sorted(arrays):
        h.update(key.encode())
        h.update(array_digest(arrays[key]).encode())
    small = {key: np.asarray(value).tolist() for key, value in arrays.items() if np.asarray(value).size <= 64}
    return {"sha256": h.hexdigest(), "what": CASES[name].what, "values": small}


def read_digests(path: Path) -> dict:
    """The digests file.

    Args:
        path: ``tests/data/digests.json``.

    Returns:
        its contents: ``{"format": ..., "entries": {case: {"sha256", "what", "values", "produced_on",
        "confirmed_on"}}}``.

    Raises:
        ValueError: not a digests file.
    """
    data = json.loads(Path(path).read_text())
    if data.get("format") != DIGESTS_FORMAT:
        raise ValueError(f"{path} is not a {DIGESTS_FORMAT} file")
    return data


def write_entry(path: Path, name: str, computed: dict, identity: dict[str, str]) -> None:
    """Record a case: a new digest (produced here), or this CPU as confirming the committed one.

    Args:
        path: the digests file (created if missing).
        name: the case.
        computed: :func:`compute`'s result.
        identity: :func:`cpu_identity`.

    Raises:
        ValueError: the file holds another digest for ``name`` (a digest is never overwritten: a mismatch is found
            out, not recorded).
    """
    path = Path(path)
    data = read_digests(path) if path.is_file() else {"format": DIGESTS_FORMAT, "entries": {}}
    entry = data["entries"].get(name)
    if entry is None:
        data["entries"][name] = {**computed, "produced_on": identity, "confirmed_on": []}
    elif entry["sha256"] != computed["sha256"]:
        raise ValueError(f"{name}: this machine computes {computed['sha256'][:12]}, the file holds "
                         f"{entry['sha256'][:12]}; find out why before recording anything")
    elif identity != entry["produced_on"] and identity not in entry["confirmed_on"]:
        entry["confirmed_on"].append(identity)
    else:
        return
    path.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
