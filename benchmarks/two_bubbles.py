"""Two bubbles against one, side by side in one run, one thread: the environment step, and one decision of the
direct search (its simulations) against one of a policy (its forward pass).

The paper: "The computation time of the direct search method scales unfavourably by the increasing complexity,
e.g., adding a secondary bubble compared to the network inference". Measured here, on the same machine in the same
run (ratios: the machines are shared):

* the env step: ``BubblePositionVectorEnv`` and ``TwoBubblePositionVectorEnv``, 16 environments each, the first
  step from fresh resets under the same amplitudes, same solver and tolerance (the goal: the pair's step at most
  3 x the single's);
* one decision of the direct search on an 11 x 11 grid (121 one-step simulations per state) for one bubble and
  for two, from the states the env's resets give; the two-bubble search with the 50 kHz wave's phase as a third
  control (``two_bubbles_study.search_phases`` phases: 121 x 4 simulations); and looking two steps ahead (up to 121^2
  simulations) on ``--lookahead-decisions`` states;
* one forward pass of a 256-256 tanh policy on one observation (the portable inference): the shipped case-study
  policy (3 inputs) and the same network with the two-bubble env's 6 inputs (untrained weights: the cost does not
  depend on them).

    python -m benchmarks.two_bubbles    # writes benchmarks/results/two_bubbles.json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

import numpy as np
import torch

from benchmarks.policy_inference import median_ms
from bubblerep.agents.inference import PortableActor
from bubblerep.agents.networks import Actor
from bubblerep.agents.policy import load_policy
from bubblerep.controllers.direct_search import DirectSearch
from bubblerep.controllers.two_bubble_search import TwoBubbleDirectSearch
from bubblerep.envs import config_objects, two_bubble_config_objects
from bubblerep.envs.two_bubble_env import TwoBubblePositionVectorEnv
from bubblerep.envs.vector_env import BubblePositionVectorEnv
from bubblerep.experiments.publish.digests import cpu_identity
from bubblerep.params import read_config

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"
TARGET_STEP_RATIO = 3.0
ACTIONS = np.array([[0.5, 0.5], [0.8, 0.2], [0.2, 0.8], [0.4, 0.0]])


def first_step_seconds(env, seeds, n) -> float:
    """The median wall time of the first step from a fresh reset, over ``seeds``, the actions fixed."""
    actions = np.resize(ACTIONS, (n, 2))
    times = []
    for seed in seeds:
        env.reset(seed=seed)
        start = time.perf_counter()
        env.step(actions)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _pair_objects(phase_control: bool):
    """The paper config's two-bubble objects with the 50 kHz phase as an action or not (the config's own choice
    aside, so that each row measures what it names)."""
    config = read_config(CONFIG)
    return two_bubble_config_objects({**config, "two_bubbles": {**(config.get("two_bubbles") or {}),
                                                                "phase_control": phase_control}})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", type=int, default=16, help="environments per batched step (default 16)")
    parser.add_argument("--repeats", type=int, default=5, help="fresh resets timed per env (default 5)")
    parser.add_argument("--decisions", type=int, default=8, help="states each search decides on (default 8)")
    parser.add_argument("--lookahead-decisions", type=int, default=1,
                        help="states the two-step search decides on (default 1: 14 641 simulations)")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "two_bubbles.json")
    args = parser.parse_args()
    torch.set_num_threads(1)
    system, solver, settings, randomization = config_objects(CONFIG)
    pair_objects = _pair_objects(phase_control=False)  # the amplitudes alone, as one bubble's search
    one = BubblePositionVectorEnv(args.envs, system, solver, settings, randomization=randomization)
    two = TwoBubblePositionVectorEnv(args.envs, *pair_objects)
    for env in (one, two):  # compile (or read numba's cache) first
        first_step_seconds(env, [0], args.envs)
    seeds = list(range(1, args.repeats + 1))
    step_one, step_two = first_step_seconds(one, seeds, args.envs), first_step_seconds(two, seeds, args.envs)

    n = args.decisions
    searches = {"one_bubble": DirectSearch(system, solver, 11, (settings.pa_min_bar, settings.pa_max_bar),
                                           settings.step_cycles, threads=1),
                "two_bubbles": TwoBubbleDirectSearch(*pair_objects, candidates=11, threads=1)}
    decision = {}
    for name, env in (("one_bubble", BubblePositionVectorEnv(n, system, solver, settings)),
                      ("two_bubbles", TwoBubblePositionVectorEnv(n, *pair_objects))):
        search = searches[name]
        obs, _ = env.reset(seed=100)
        search(obs[:1], {k: v[:1] for k, v in env.simulation_state().items()})  # compile first
        search.seconds, search.decisions = 0.0, 0
        search(obs, env.simulation_state())
        decision[name] = {"simulations_per_decision": int(search.grid.shape[0]),
                          "ms": 1e3 * search.seconds / search.decisions}
    phased = _pair_objects(phase_control=True)
    with_phase = TwoBubbleDirectSearch(*phased, candidates=11, threads=1)
    env = TwoBubblePositionVectorEnv(n, *phased)
    obs, _ = env.reset(seed=100)
    with_phase(obs, env.simulation_state())
    decision["two_bubbles_with_phase"] = {"simulations_per_decision": int(with_phase.grid.shape[0]),
                                          "ms": 1e3 * with_phase.seconds / with_phase.decisions}
    two_step = TwoBubbleDirectSearch(*pair_objects, candidates=11, lookahead=2, threads=1)
    env = TwoBubblePositionVectorEnv(args.lookahead_decisions, *pair_objects)
    obs, _ = env.reset(seed=100)
    two_step(obs, env.simulation_state())
    decision["two_bubbles_two_steps"] = {"simulations_per_decision": two_step.simulations / two_step.decisions,
                                         "ms": 1e3 * two_step.seconds / two_step.decisions}

    case_study = load_policy(ROOT / "models" / "case_study_policy.pt")
    obs3 = np.full((1, 3), 0.6, np.float32)
    torch.manual_seed(0)
    actor6 = Actor(6, 2, [256, 256], "tanh", np.zeros(2), np.ones(2))
    portable6 = PortableActor({k: v.numpy() for k, v in actor6.state_dict().items()}, "tanh", [0.0, 0.0], [1.0, 1.0])
    obs6 = np.full((1, 6), 0.6, np.float32)
    for _ in range(50):
        case_study(obs3)
        portable6(obs6)
    forward = {"one_bubble_ms": median_ms(lambda: case_study(obs3), 2000),
               "two_bubbles_ms": median_ms(lambda: portable6(obs6), 2000)}

    record = {
        "benchmark": "two_bubbles", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "machine": {**cpu_identity(), "torch": torch.__version__, "numba_threads": 1,
                    "load_average_1min": os.getloadavg()[0]},  # other work beside it: the ratios hold, not the times
        "solver": solver.to_dict(), "envs": args.envs, "repeats": args.repeats,
        "env_step_s": {"one_bubble": step_one, "two_bubbles": step_two},
        "env_step_ratio": step_two / step_one, "target_env_step_ratio": TARGET_STEP_RATIO,
        "target_met": step_two / step_one <= TARGET_STEP_RATIO,
        "decision": decision, "policy_forward": forward,
        "search_over_policy": {name: decision[name]["ms"] / forward["two_bubbles_ms" if "two" in name else
                                                                   "one_bubble_ms"] for name in decision},
        "decisions_timed": {"one_step": n, "two_steps": args.lookahead_decisions},
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"env step, {args.envs} envs: one bubble {1e3 * step_one:.1f} ms, two {1e3 * step_two:.1f} ms "
          f"({record['env_step_ratio']:.2f} x; goal <= {TARGET_STEP_RATIO:g} x)")
    for name, d in decision.items():
        print(f"search decision, {name}: {d['ms']:.0f} ms ({d['simulations_per_decision']:.0f} simulations), "
              f"{record['search_over_policy'][name]:.3g} x the policy's forward pass")
    print(f"policy forward: {forward['one_bubble_ms']:.4f} ms (3 inputs), {forward['two_bubbles_ms']:.4f} ms (6)")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
