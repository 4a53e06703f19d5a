"""The 101 x 101 policy map with the portable forward pass against torch's, side by side (issue: within 1.10x).

The map (Fig. 5's policy panel): the committed case-study policy from every (x0, x_T) of the paper config's
101 x 101 grid, 20 steps, the paper config's physics and solver, one numba thread. Played twice per round,
in alternating order: through ``Policy.__call__`` (the portable pass: numba, one observation at a time, float64
in a fixed order) and through ``Policy.torch_actions`` (torch's batched float32 forward, what played before;
its leanest form: one batched call per step, ``no_grad``, one torch thread). The chaotic cells end
differently under the two, so each run's success and decisions are recorded beside its time.

    python -m benchmarks.policy_map              # writes benchmarks/results/policy_map.json
    python -m benchmarks.policy_map --points 41  # quicker
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch

from bubblerep.agents.policy import load_policy
from bubblerep.config import read_config, validate_config
from bubblerep.controllers import PolicyController
from bubblerep.experiments.evaluate.evaluation_map import evaluation_map
from bubblerep.experiments.publish.digests import cpu_identity

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATIO = 1.10


class TorchPolicy:
    """The same policy's torch forward pass, as a plain callable."""

    def __init__(self, policy):
        self.policy = policy

    def __call__(self, obs):
        return self.policy.torch_actions(obs)


def timed(policy_call, cfg, points):
    start = time.perf_counter()
    ds = evaluation_map(PolicyController(policy_call), cfg.system, cfg.solver, cfg.env, points, 20)
    seconds = time.perf_counter() - start
    return seconds, float((ds.steps.values > 0).mean()), int(np.abs(ds.steps.values).sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--points", type=int, default=101, help="cells per axis (paper 101)")
    parser.add_argument("--rounds", type=int, default=1, help="rounds, each timing both in alternating order")
    parser.add_argument("--policy", type=Path, default=ROOT / "models" / "case_study_policy.pt")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "policy_map.json")
    args = parser.parse_args()

    torch.set_num_threads(1)
    cfg = validate_config(read_config(ROOT / "config" / "config.yaml"))
    policy = load_policy(args.policy)
    ways = {"portable": policy, "torch": TorchPolicy(policy)}
    timed(policy, cfg, 3)  # compile (or load) the numba code of both paths' environment first
    runs = {name: [] for name in ways}
    for k in range(args.rounds):
        for name in (("portable", "torch") if k % 2 == 0 else ("torch", "portable")):
            seconds, success, steps = timed(ways[name], cfg, args.points)
            runs[name].append({"seconds": seconds, "success": success, "decisions": steps})
            print(f"round {k + 1}, {name}: {seconds:.1f} s, success {success:.1%}, {steps} decisions")
    portable = np.median([r["seconds"] for r in runs["portable"]])
    torch_s = np.median([r["seconds"] for r in runs["torch"]])
    record = {"benchmark": "policy_map", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
              "machine": {**cpu_identity(), "torch": torch.__version__, "torch_threads": torch.get_num_threads()},
              "points": args.points, "max_steps": 20, "runs": runs, "portable_s": float(portable),
              "torch_s": float(torch_s), "ratio": float(portable / torch_s), "target_ratio": TARGET_RATIO,
              "target_met": bool(portable / torch_s <= TARGET_RATIO)}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"portable / torch: {record['ratio']:.3f} (target <= {TARGET_RATIO}); wrote {args.out}")


if __name__ == "__main__":
    main()
