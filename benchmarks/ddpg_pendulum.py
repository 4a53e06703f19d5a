"""Verify the DDPG implementation on Gymnasium's Pendulum-v1, as the paper verified its own against CleanRL.

A tuned DDPG reaches about -150 mean return on Pendulum within 20k steps. This
runs the same code that trains the bubble agent (``bubblerep.agents``) for 3
seeds x 20k steps with CleanRL's DDPG settings (256-256 ReLU, lr 3e-4, tau
0.005, batch 256, noise 0.1 of the action half-range, policy delay 2) except
``learning_starts`` (1000 instead of 25 000, for the 20k-step budget), then
evaluates 10 noise-free episodes per seed. Target: every seed better than -200.

    python -m benchmarks.ddpg_pendulum            # writes benchmarks/results/ddpg_pendulum.json
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from bubblerep.agents.evaluate import evaluate
from bubblerep.agents.settings import DDPGSettings, TrainingSettings
from bubblerep.agents.train import train

ENV_ID = "Pendulum-v1"
TARGET = -200.0


def pendulum_settings(steps: int, seed: int, torch_threads: int) -> tuple[DDPGSettings, TrainingSettings]:
    agent = DDPGSettings(learning_rate=3e-4, gamma=0.99, batch_size=256, buffer_size=steps, tau=0.005,
                         exploration_noise=0.1, noise_space="normalized", policy_delay=2,
                         hidden_layers=(256, 256), activation="relu")
    training = TrainingSettings(total_env_steps=steps, num_envs=1, seed=seed, device="cpu",
                                torch_threads=torch_threads, learning_starts=1000)
    return agent, training


def run_seed(seed: int, steps: int, eval_episodes: int = 10, torch_threads: int = 1, progress: bool = True) -> dict:
    agent_settings, training = pendulum_settings(steps, seed, torch_threads)
    env = gym.make_vec(ENV_ID, num_envs=1, vectorization_mode="sync")
    start = time.perf_counter()
    result = train(env, agent_settings, training, progress=progress)
    seconds = time.perf_counter() - start
    returns = evaluate(result.agent.act, ENV_ID, eval_episodes, seed=10_000 + 100 * seed)
    log = result.log
    return {
        "seed": seed, "steps": steps, "final_eval_mean": float(returns.mean()), "final_eval_std": float(returns.std()),
        "eval_returns": returns.tolist(), "train_seconds": seconds,
        "learning_curve": {"episode_end_step": log.episode_end_step.values.tolist(),
                           "episode_return": log.episode_return.values.tolist()},
        "time_split": {k: float(log.attrs[f"fraction_{k}"]) for k in ("simulation", "updates", "other")},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--torch-threads", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "ddpg_pendulum.json")
    args = parser.parse_args()
    runs = []
    for seed in args.seeds:
        run = run_seed(seed, args.steps, torch_threads=args.torch_threads)
        runs.append(run)
        print(f"seed {seed}: final evaluation {run['final_eval_mean']:.1f} +- {run['final_eval_std']:.1f} "
              f"({run['train_seconds']:.0f} s)", flush=True)
    record = {
        "benchmark": "ddpg_pendulum", "env": ENV_ID, "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "torch": torch.__version__, "gymnasium": gym.__version__, "target": TARGET,
        "settings": pendulum_settings(args.steps, 0, args.torch_threads)[0].to_dict(),
        "torch_threads": args.torch_threads,
        "seeds": runs, "all_seeds_meet_target": all(r["final_eval_mean"] > TARGET for r in runs),
        "mean_final_eval": float(np.mean([r["final_eval_mean"] for r in runs])),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=1) + "\n")
    print(f"all seeds better than {TARGET}: {record['all_seeds_meet_target']}; wrote {args.out}")


if __name__ == "__main__":
    main()
