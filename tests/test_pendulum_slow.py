"""The DDPG verification benchmark, short: the same code learns Pendulum-v1 within minutes."""

import importlib.util
from pathlib import Path

import pytest

BENCHMARK = Path(__file__).resolve().parents[1] / "benchmarks" / "ddpg_pendulum.py"


@pytest.mark.slow
def test_ddpg_learns_pendulum_in_a_few_thousand_steps():
    spec = importlib.util.spec_from_file_location("ddpg_pendulum", BENCHMARK)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    run = bench.run_seed(seed=1, steps=6000, eval_episodes=5, progress=False)
    # a random policy scores about -1200; the full benchmark (20k steps) must beat -200
    assert run["final_eval_mean"] > -400, run["eval_returns"]
