"""The DDPG verification benchmark, short: the same code learns Pendulum-v1 within minutes."""

import pytest

from benchmarks import ddpg_pendulum


@pytest.mark.slow
def test_ddpg_learns_pendulum_in_a_few_thousand_steps():
    run = ddpg_pendulum.run_seed(seed=1, steps=6000, eval_episodes=5, progress=False)
    # a random policy scores about -1200; the full benchmark (20k steps) must beat -200
    assert run["final_eval_mean"] > -400, run["eval_returns"]
