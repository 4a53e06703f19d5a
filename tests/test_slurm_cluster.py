"""The SLURM profile against a real SLURM (slurmctld, slurmd and munged on this machine, brought up by
profiles/slurm/local-cluster.sh): the tiny config's DAG runs as SLURM jobs, and its outputs equal the local
run's, bit for bit (the same CPU runs both), but for what differs between any two runs (the clock, the
creation time, the commit).

In the slow tier (CI runs it; about 7 minutes there beside the tiny local run it shares) and a tier of its own
(``pytest -m cluster``). Skipped, with the reason, where the cluster cannot be brought up: it needs root (apt-get,
munged) and the Debian packages (installed by the script where they are missing)."""

import os
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from test_bit_identity import VOLATILE
from test_pipeline import TINY

from bubblerep.io import load_netcdf

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "profiles" / "slurm" / "local-cluster.sh"
pytestmark = [pytest.mark.slow, pytest.mark.cluster,
              pytest.mark.skipif(os.geteuid() != 0 or not shutil.which("apt-get"),
                                 reason="the local SLURM cluster needs root and apt-get (packages, munged)")]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    env = {**os.environ, "BUBBLEREP_SLURM_DIR": str(tmp_path_factory.mktemp("slurm-state"))}
    up = subprocess.run([str(SCRIPT), "up"], env=env, capture_output=True, text=True, timeout=600)
    if up.returncode in (3, 4):  # the script's own codes: not root, or apt-get could not install the packages
        pytest.skip((up.stderr.strip() or f"local-cluster.sh up: exit {up.returncode}").splitlines()[-1])
    assert up.returncode == 0, up.stdout + up.stderr
    env["SLURM_CONF"] = str(Path(env["BUBBLEREP_SLURM_DIR"]) / "slurm.conf")
    pids = [int((Path(env["BUBBLEREP_SLURM_DIR"]) / f"{d}.pid").read_text()) for d in ("slurmctld", "slurmd")]
    yield env
    down = subprocess.run([str(SCRIPT), "down"], env=env, capture_output=True, text=True, timeout=120)
    assert down.returncode == 0, down.stdout + down.stderr
    for pid in pids:  # stopped by their process ids, and gone
        assert not Path(f"/proc/{pid}").exists()


def watch_queue(env, seen: set, stop: threading.Event) -> None:
    """The job ids squeue lists while the run goes on (a job that ends between two looks is in the job log)."""
    while not stop.is_set():
        out = subprocess.run(["squeue", "-h", "-o", "%i %T"], env=env, capture_output=True, text=True).stdout
        seen.update(line.split()[0] for line in out.splitlines() if line.strip())
        stop.wait(1.0)


def same_netcdf(a: Path, b: Path) -> list[str]:
    da, db = load_netcdf(a), load_netcdf(b)
    names = [v for v in {*da.variables, *db.variables} if not any(k in v for k in VOLATILE)]
    return [f"{a.name}:{v}" for v in sorted(names)
            if v not in da.variables or v not in db.variables
            or not np.array_equal(da[v].values, db[v].values, equal_nan=da[v].dtype.kind == "f")]


def same_policy(a: Path, b: Path) -> list[str]:
    pa, pb = (torch.load(p, map_location="cpu", weights_only=False) for p in (a, b))
    return [f"{a.name}:{k}" for k in pa["state_dict"] if not torch.equal(pa["state_dict"][k], pb["state_dict"][k])]


def test_the_tiny_dag_runs_as_slurm_jobs_and_equals_the_local_run(cluster, tiny_run, tmp_path):
    local, remote = tiny_run, tmp_path / "slurm"  # the local run: the session's tiny run (conftest.py)
    remote.mkdir()
    (remote / "config.yaml").write_text(yaml.safe_dump(TINY))
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(remote),
           "--configfile", str(remote / "config.yaml"), "--profile", str(ROOT / "profiles" / "slurm"), "all"]
    seen, stop = set(), threading.Event()
    watcher = threading.Thread(target=watch_queue, args=(cluster, seen, stop))
    watcher.start()
    try:
        run = subprocess.run(cmd, cwd=remote, env=cluster, capture_output=True, text=True, timeout=1800)
    finally:
        stop.set()
        watcher.join()
    log = run.stdout + run.stderr
    assert run.returncode == 0, log[-4000:]

    submitted = re.findall(r"SLURM jobid (\d+)", log)
    done = int(re.findall(r"(\d+) of \d+ steps \(100%\) done", log)[-1])
    assert len(submitted) == done - 1  # every job but the target rule `all`, which runs locally
    finished = (Path(cluster["BUBBLEREP_SLURM_DIR"]) / "jobcomp.log").read_text()
    states = dict(re.findall(r"JobId=(\d+) .*?JobState=(\w+)", finished))
    assert all(states.get(job) == "COMPLETED" for job in submitted), states  # the scheduler's own record
    assert seen & set(submitted), "squeue listed none of the jobs while they ran"

    differ, compared = [], 0
    for b in sorted((remote / "results").rglob("*")):  # what `all` made (the local run made more targets)
        a = local / b.relative_to(remote)
        assert a.exists(), f"the local run lacks {b.relative_to(remote)}"
        compared += b.suffix == ".nc" or b.name == "policy.pt"
        if a.suffix == ".nc":
            differ += same_netcdf(a, b)
        elif a.name == "policy.pt":  # the exported policies (a training checkpoint is the job's own state)
            differ += same_policy(a, b)
    assert compared > 10 and differ == []


def test_a_job_over_its_memory_fails_with_slurms_reason_not_a_hang(cluster, tmp_path):
    (tmp_path / "Snakefile").write_text(
        'rule big:\n    output: "big.txt"\n    resources: mem_mb=50, runtime=2\n'
        '    shell: "python3 -c \'import time; a = bytearray(400 * 2**20); time.sleep(30)\' && touch {output}"\n')
    run = subprocess.run([sys.executable, "-m", "snakemake", "--profile", str(ROOT / "profiles" / "slurm"),
                          "big.txt"], cwd=tmp_path, env=cluster, capture_output=True, text=True, timeout=900)
    assert run.returncode != 0 and not (tmp_path / "big.txt").exists()
    slurm_logs = "".join(p.read_text() for p in (tmp_path / "logs" / "slurm").rglob("*.log"))
    assert "exceeded memory limit" in slurm_logs, slurm_logs[-2000:]
