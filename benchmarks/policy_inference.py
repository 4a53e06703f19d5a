"""Policy inference on the CPU: one observation (one thread), and the whole 101 x 101 map's at once.

The paper reports 1.2 ms per decision for its 256-256-Tanh policy on a GPU, host-device transfer
included. Timed here: ``Policy.__call__`` (the portable pass: numba, one observation at a time, float64 in a
fixed order), the call every controller makes, on the committed case-study policy; beside it, in the same run,
``Policy.torch_actions`` (torch's batched float32 forward, ``no_grad``, one thread: what played before); the
median of many repeats.

    python -m benchmarks.policy_inference    # writes benchmarks/results/policy_inference.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np
import torch

from bubblerep.agents.evaluate import grid_pairs
from bubblerep.agents.policy import load_policy
from bubblerep.experiments.publish.digests import cpu_identity

ROOT = Path(__file__).resolve().parents[1]
TARGET_SINGLE_MS = 0.1


def median_ms(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", type=Path, default=ROOT / "models" / "case_study_policy.pt")
    parser.add_argument("--repeats", type=int, default=2000)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "policy_inference.json")
    args = parser.parse_args()

    torch.set_num_threads(1)
    policy = load_policy(args.policy)
    x0, xt = grid_pairs(0.05, 0.25, 101)
    batch = np.stack([4 * xt, 4 * x0, 4 * x0], axis=1).astype(np.float32)  # the map's first observations
    single = batch[:1]
    for _ in range(50):
        for call in (policy, policy.torch_actions):
            call(single)
            call(batch)
    record = {
        "benchmark": "policy_inference", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "machine": {**cpu_identity(), "torch": torch.__version__, "torch_threads": torch.get_num_threads()},
        "policy": {"file": str(args.policy.relative_to(ROOT)) if args.policy.is_relative_to(ROOT) else str(args.policy),
                   "hidden_layers": policy.spec["hidden_layers"], "activation": policy.spec["activation"]},
        "single_obs_ms": median_ms(lambda: policy(single), args.repeats),
        "batch_obs": int(batch.shape[0]),
        "batch_obs_ms": median_ms(lambda: policy(batch), max(20, args.repeats // 50)),
        "torch_single_obs_ms": median_ms(lambda: policy.torch_actions(single), args.repeats),
        "torch_batch_obs_ms": median_ms(lambda: policy.torch_actions(batch), max(20, args.repeats // 50)),
        "paper_gpu_ms": 1.2,
        "target_single_obs_ms": TARGET_SINGLE_MS,
    }
    record["batch_us_per_obs"] = 1e3 * record["batch_obs_ms"] / record["batch_obs"]
    record["target_met"] = record["single_obs_ms"] <= TARGET_SINGLE_MS
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"one observation: {record['single_obs_ms']:.4f} ms (target <= {TARGET_SINGLE_MS} ms; paper, GPU: 1.2 ms); "
          f"{record['batch_obs']} at once: {record['batch_obs_ms']:.2f} ms ({record['batch_us_per_obs']:.2f} us each); "
          f"torch: {record['torch_single_obs_ms']:.4f} ms and {record['torch_batch_obs_ms']:.2f} ms")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
