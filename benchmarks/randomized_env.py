"""The randomised environment's step against today's, side by side (goal: at most 10 % more per step).

Three batched environments of N = 8 (one numba thread, as in training) step the same random
actions, interleaved in every repeat (median of 7): randomisation off; the observation noise
and the camera offset only (the bookkeeping alone: the bubble's motion is unchanged); all
perturbations at the robust policy's training ranges (the radius and the amplitude error
also change what is integrated, so part of that difference is physics, not overhead).

    python -m benchmarks.randomized_env    # writes benchmarks/results/randomized_env.json
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from bubblerep.envs import vector_from_config
from bubblerep.experiments.robustness.settings import Robustness

VARIANTS = {
    "off": {},
    "observation_only": {"position_noise_over_lambda": 0.002, "position_offset_over_lambda": 0.002},
    "training_ranges": dict(Robustness.DEFAULT_RUNS["robust"]["randomization"]),
}
GOAL_RATIO = 1.10


def step_seconds(env, actions: np.ndarray) -> float:
    """Wall seconds per vector step over ``actions`` (steps, n, 2), from the same reset each time."""
    env.reset(seed=0, options={"x0": np.linspace(0.06, 0.24, env.num_envs), "x_target": 0.15})
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    return (time.perf_counter() - start) / len(actions)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--steps", type=int, default=10, help="vector steps per measurement (< 12: no autoreset)")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--out", default=str(Path(__file__).parent / "results" / "randomized_env.json"))
    args = parser.parse_args()

    envs = {name: vector_from_config(args.envs, {"env": {"threads": 1}, "randomization": levels})
            for name, levels in VARIANTS.items()}
    actions = np.random.default_rng(0).uniform(0, 1, (args.steps, args.envs, 2)).astype(np.float32)
    for env in envs.values():
        step_seconds(env, actions[:1])  # compile or load the driver
    times = {name: [] for name in envs}
    for _ in range(args.repeats):
        for name, env in envs.items():
            times[name].append(step_seconds(env, actions))
    ms = {name: 1e3 * float(np.median(t)) for name, t in times.items()}
    ratios = {name: ms[name] / ms["off"] for name in envs if name != "off"}
    record = {"envs": args.envs, "steps": args.steps, "repeats": args.repeats, "ms_per_vector_step": ms,
              "ratio_to_off": ratios, "goal_ratio": GOAL_RATIO,
              "goal_met": {name: ratio <= GOAL_RATIO for name, ratio in ratios.items()},
              "levels": VARIANTS, "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    Path(args.out).write_text(json.dumps(record, indent=1) + "\n")
    for name in envs:
        extra = f"  ({ratios[name]:.3f}x off)" if name in ratios else ""
        print(f"{name:18s} {ms[name]:8.2f} ms per step of {args.envs}{extra}")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
