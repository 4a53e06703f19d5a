"""Training throughput: environment steps per second (single vs batched env) and the DDPG update cost.

* env steps/s of the single ``BubblePositionEnv`` (one ``step`` call per env step) and of the
  batched ``BubblePositionVectorEnv`` at N = 1, 8, 32 on 2 numba threads, all on the same
  random actions (uniform in [0, 1] bar);
* the time of one DDPG update (critic + actor, batch 256) for the paper's architectures;
* where a short training run spends its time: simulation, network updates, everything else.

    python -m benchmarks.training_throughput    # writes benchmarks/results/training_throughput.json
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch

from bubblerep.agents.ddpg import DDPG
from bubblerep.agents.settings import DDPGSettings, TrainingSettings
from bubblerep.agents.train import train
from bubblerep.envs import vector_from_config
from bubblerep.envs.bubble_env import BubblePositionEnv

ARCHITECTURES = [((64, 64), "relu"), ((128, 128), "relu"), ((256, 256), "relu"), ((128, 128, 128), "relu"),
                 ((256, 256), "tanh")]
TARGET_BATCH_SPEEDUP = 1.8


def single_env_rate(env_steps: int) -> float:
    env = BubblePositionEnv()
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    start = time.perf_counter()
    for _ in range(env_steps):
        _, _, terminated, truncated, _ = env.step(rng.uniform(0, 1, 2).astype(np.float32))
        if terminated or truncated:
            env.reset()
    return env_steps / (time.perf_counter() - start)


def vector_env_rate(n: int, env_steps: int, threads: int) -> float:
    env = vector_from_config(n, {"env": {"threads": threads}})
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    env.step(rng.uniform(0, 1, (n, 2)).astype(np.float32))  # compile/load the parallel driver
    iterations = max(1, env_steps // n)
    start = time.perf_counter()
    for _ in range(iterations):
        env.step(rng.uniform(0, 1, (n, 2)).astype(np.float32))
    return iterations * n / (time.perf_counter() - start)


def update_ms(hidden, activation, torch_threads: int, repeats: int = 60) -> float:
    torch.set_num_threads(torch_threads)
    agent = DDPG(DDPGSettings(hidden_layers=hidden, activation=activation, policy_delay=1), 3, 2, [0, 0], [1, 1],
                 torch.device("cpu"))
    batch = (torch.rand(256, 3), torch.rand(256, 2), torch.rand(256), torch.rand(256, 3), torch.zeros(256))
    for _ in range(5):
        agent.update(batch)
    start = time.perf_counter()
    for _ in range(repeats):
        agent.update(batch)
    return 1e3 * (time.perf_counter() - start) / repeats


def training_split(n: int, steps: int) -> dict:
    env = vector_from_config(n, {"env": {"threads": 2}})
    settings = TrainingSettings(total_env_steps=steps, num_envs=n, device="cpu", torch_threads=2,
                                learning_starts=256)
    start = time.perf_counter()
    log = train(env, DDPGSettings(hidden_layers=(256, 256)), settings, progress=False).log
    wall = time.perf_counter() - start
    return {"num_envs": n, "env_steps": steps, "wall_s": wall, "env_steps_per_s": steps / wall,
            **{f"fraction_{k}": float(log.attrs[f"fraction_{k}"]) for k in ("simulation", "updates", "other")}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env-steps", type=int, default=256, help="environment steps per measurement")
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "training_throughput.json")
    args = parser.parse_args()

    rates = {"single_env": single_env_rate(args.env_steps)}
    for n in (1, 8, 32):
        rates[f"vector_n{n}"] = vector_env_rate(n, args.env_steps, threads=2)
    rates["single_env_again"] = single_env_rate(args.env_steps)  # drift check on a shared machine
    for name, rate in rates.items():
        print(f"{name:>17}: {rate:7.1f} env steps/s", flush=True)
    speedup = rates["vector_n32"] / rates["vector_n1"]
    updates = [{"hidden_layers": list(h), "activation": a,
                "ms_per_update_1_thread": update_ms(h, a, 1), "ms_per_update_2_threads": update_ms(h, a, 2)}
               for h, a in ARCHITECTURES]
    for u in updates:
        print(f"update {u['hidden_layers']} {u['activation']}: {u['ms_per_update_1_thread']:.2f} ms (1 thread), "
              f"{u['ms_per_update_2_threads']:.2f} ms (2 threads)", flush=True)
    split = [training_split(n, 1024) for n in (1, 8)]
    for s in split:
        print(f"training N={s['num_envs']}: {s['env_steps_per_s']:.0f} env steps/s; simulation "
              f"{s['fraction_simulation']:.0%}, updates {s['fraction_updates']:.0%}, other {s['fraction_other']:.0%}")
    record = {"benchmark": "training_throughput", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
              "env_steps_per_s": rates, "batched_n32_vs_n1": speedup, "target_batched_n32_vs_n1": TARGET_BATCH_SPEEDUP,
              "target_met": speedup >= TARGET_BATCH_SPEEDUP, "updates": updates, "training_split": split}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=1) + "\n")
    print(f"N=32 vs N=1: {speedup:.2f}x (target {TARGET_BATCH_SPEEDUP}x); wrote {args.out}")


if __name__ == "__main__":
    main()
