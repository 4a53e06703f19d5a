"""What a DDPG update and an environment step cost, and which settings move it (learning issue, cost item).

Side by side, interleaved over repeats (medians; ratios against the default in the same run):

* one update of the case-study networks (256-256 Tanh, batch 256, actor step every call) with
  Adam as torch builds it by default, with ``foreach=True``, with ``fused=True``, on 2 torch
  threads, and under ``torch.compile`` where it compiles;
* the simulation of one environment step from the batched environment at N = 1 and N = 8 on
  one numba thread (per environment step).

    python -m benchmarks.training_cost    # writes benchmarks/results/training_cost.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np
import torch

from bubblerep.agents.ddpg import DDPG
from bubblerep.agents.settings import DDPGSettings
from bubblerep.envs import vector_from_config

OPTIMIZERS = {"default": {}, "foreach": {"foreach": True}, "fused": {"fused": True}}


def make_agent(optimizer: dict) -> DDPG:
    torch.manual_seed(0)
    agent = DDPG(DDPGSettings(hidden_layers=(256, 256), activation="tanh", policy_delay=1), 3, 2, [0, 0], [1, 1],
                 torch.device("cpu"))
    agent.actor_opt = torch.optim.Adam(agent.actor.parameters(), lr=agent.settings.learning_rate, **optimizer)
    agent.critic_opt = torch.optim.Adam(agent.critics.parameters(), lr=agent.settings.learning_rate, **optimizer)
    return agent


def batch(n: int = 256):
    g = torch.Generator().manual_seed(1)
    return (torch.rand(n, 3, generator=g), torch.rand(n, 2, generator=g), torch.rand(n, generator=g),
            torch.rand(n, 3, generator=g), torch.zeros(n))


def ms_per_call(fn, calls: int) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        fn()
    return 1e3 * (time.perf_counter() - start) / calls


def update_variants() -> dict:
    b = batch()
    variants = {name: (make_agent(opt), 1) for name, opt in OPTIMIZERS.items()}
    variants["default_2_threads"] = (make_agent({}), 2)
    compiled = make_agent({})
    try:
        compiled.update = torch.compile(compiled.update)
        torch.set_num_threads(1)
        compiled.update(b)
        variants["torch_compile"] = (compiled, 1)
        compile_error = None
    except Exception as err:  # noqa: BLE001 (no compiler on this machine is a result, not a crash)
        compile_error = f"{type(err).__name__}: {str(err).splitlines()[0][:200]}"
    return variants, compile_error


def sim_ms_per_env_step(n: int, calls: int) -> float:
    env = vector_from_config(n, {"env": {"threads": 1}})
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    env.step(rng.uniform(0, 1, (n, 2)).astype(np.float32))
    return ms_per_call(lambda: env.step(rng.uniform(0, 1, (n, 2)).astype(np.float32)), calls) / n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--calls", type=int, default=40, help="updates per timing")
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "training_cost.json")
    args = parser.parse_args()

    variants, compile_error = update_variants()
    b = batch()
    times = {name: [] for name in variants}
    sims = {1: [], 8: []}
    for _ in range(args.repeats):
        for name, (agent, threads) in variants.items():
            torch.set_num_threads(threads)
            agent.update(b)
            times[name].append(ms_per_call(lambda a=agent: a.update(b), args.calls))
        for n in sims:
            sims[n].append(sim_ms_per_env_step(n, max(2, 64 // n)))
    torch.set_num_threads(1)
    median = {name: statistics.median(v) for name, v in times.items()}
    record = {
        "benchmark": "training_cost", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "torch": torch.__version__, "repeats": args.repeats,
        "update_ms": median, "update_ms_all": times,
        "update_vs_default": {name: median["default"] / m for name, m in median.items()},
        "torch_compile_error": compile_error,
        "simulation_ms_per_env_step": {f"n{n}": statistics.median(v) for n, v in sims.items()},
    }
    for name, m in median.items():
        print(f"update {name:>18}: {m:6.2f} ms  ({record['update_vs_default'][name]:.2f}x default)")
    if compile_error:
        print(f"torch.compile: {compile_error}")
    for n, v in record["simulation_ms_per_env_step"].items():
        print(f"simulation per env step, batched {n}: {v:.2f} ms")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
