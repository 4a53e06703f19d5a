"""The CUDA kernel: under the simulator on any machine, on a real GPU where there is one."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from bubblerep.solvers.cuda import cuda_available

CHECK = Path(__file__).with_name("cuda_batch_check.py")
VELOCITY_CHECK = Path(__file__).with_name("cuda_velocity_check.py")


def run_check(*args, simulator: bool, script: Path = CHECK):
    env = dict(os.environ)
    env.pop("NUMBA_ENABLE_CUDASIM", None)
    if simulator:
        env["NUMBA_ENABLE_CUDASIM"] = "1"
    proc = subprocess.run([sys.executable, str(script), *args], capture_output=True, text=True, env=env,
                          timeout=600)
    assert proc.stdout.strip(), proc.stderr
    return proc.returncode, json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("method", ["rkck45", "dop853"])
def test_kernel_under_simulator_equals_cpu_driver(method):
    rc, report = run_check("--exact", "--method", method, simulator=True)
    assert rc == 0 and report["ok"], report
    assert report["status_equal"]


def test_per_row_radii_under_simulator_equal_single_runs_at_those_radii():
    rc, report = run_check("--exact", "--radii", simulator=True)
    assert rc == 0 and report["ok"], report


@pytest.mark.gpu
@pytest.mark.skipif(not cuda_available(), reason="no CUDA GPU")
@pytest.mark.parametrize("method", ["rkck45", "dop853"])
def test_kernel_on_gpu_matches_cpu_driver(method):
    rc, report = run_check("--cycles", "20", "--method", method, simulator=False)
    assert rc == 0 and report["ok"], report


def test_velocity_map_cuda_backend_under_simulator_equals_cpu():
    rc, report = run_check("--exact", simulator=True, script=VELOCITY_CHECK)
    assert rc == 0 and report["ok"], report


@pytest.mark.gpu
@pytest.mark.skipif(not cuda_available(), reason="no CUDA GPU")
def test_velocity_map_on_gpu_matches_cpu():
    rc, report = run_check("--points", "16", simulator=False, script=VELOCITY_CHECK)
    assert rc == 0 and report["ok"], report
