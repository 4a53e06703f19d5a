"""Today's code computes what the code that trained the shipped runs computed, bit for bit (the slow tier).

The many-seed sweep's shipped runs (docs/sweep/seeds) were trained at :data:`BASELINE`; they stay valid
while training, evaluation and the physics compute the same bits. Both trees run the same short jobs on
this machine (training rounds differently on another CPU, so the comparison is made here, not against
stored digests): a training run (with evaluation, a checkpoint and a resume, and one under domain
randomisation), a policy grid, the direct search's map, the push scan, the case study, a velocity map and a bifurcation
diagram; every variable of every output must be equal, bit for bit, and so must the policies' weights.

Except where the policy's forward pass computes a variable: since the baseline, a finished policy acts through
the portable pass (numba, one observation at a time, float64 in a fixed order) instead of torch's batched float32
kernels, so its actions are torch's to within 1e-6 bar, not torch's bits (the training, its periodic evaluation
included, still runs torch: its variables stay bit-equal). Those outputs are compared within 1e-6 instead, and
the new path is checked on its own terms: the same job under other torch kernels gives its bits again.
"""

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import torch

from bubblerep.io import load_netcdf

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "8b661817d9efc99609df247da706a3a4688bae20"  # trained docs/sweep/seeds
pytestmark = pytest.mark.slow

CONFIG = {"solver": {"method": "dop853"}, "env": {"success_reward": 100.0, "failure_penalty": -100.0},
          "agent": {"hidden_layers": [16, 16], "batch_size": 32, "fused_adam": True},
          "training": {"total_env_steps": 160, "num_envs": 2, "learning_starts": 48, "eval_every_env_steps": 64,
                       "eval_grid_points": 2, "eval_max_steps": 3, "policy_selection": "best"},
          "bifurcation": {"pa0_steps": 3, "x0_over_lambda": [0.1, 0.15], "transient_cycles": 4, "recorded_cycles": 2},
          "evaluation": {"map_points": 3, "max_steps": 3, "search_candidates": 2, "search_map_points": 3,
                         "case_max_steps": 3, "push_pa_start_bar": 0.14, "push_pa_stop_bar": 0.2, "push_pa_steps": 2,
                         "push_max_steps": 2},
          "velocity_map": {"pa0_points": 3, "pa1_points": 2}}
RANDOMISED = {**CONFIG, "randomization": {"radius_relative_spread": 0.05, "amplitude_error": 0.1,
                                          "position_noise_over_lambda": 0.002}}
# outputs the policy's forward pass computes (the policy grid, the case study, the velocity map at the agent's action)
FORWARD_PASS = ("grid.nc", "case_study.nc", "velocity.nc")
FORWARD_PASS_TOLERANCE = 1e-6  # bar, and lambda0 for the positions that follow within this tiny config's 3 steps
# what the baseline did not write: the case study's ensembles (member 0 is checked against the single run elsewhere)
NEW_VARIABLES = {"case_study.nc": {"member", "member_start", "ensemble_cycle", "ensemble_cycles", "ensemble_failed",
                                   "ensemble_x_mean", "case_step", "step_state", "step_action", "member_point_state",
                                   "member_point_action"}}
NEW_ATTRS = {"case_study.nc": {"ensemble_members", "ensemble_spacing_over_lambda"},
             "push_scan.nc": {"ensemble_spacing_over_lambda"}}
# the push scan's new variable: its fastest pushes' ensembles (ODE only, exact; the baseline has no such variable)
NEW_VARIABLES["push_scan.nc"] = {"member", "fastest_ensemble_cycles"}
# what differs between two runs of the same code: the clock, the commit, the creation time, the paths in titles
VOLATILE = ("seconds_", "fraction_", "git_commit", "created", "source", "trained_on", "steps_per_second",
            "seconds_per_decision", "seconds", "title", "compute_seconds")


def _baseline_tree(tmp: Path) -> Path:
    if subprocess.run(["git", "cat-file", "-e", f"{BASELINE}^{{commit}}"], cwd=ROOT).returncode:
        pytest.skip(f"the baseline commit {BASELINE[:7]} is not in this clone's history")
    archive = subprocess.run(["git", "archive", BASELINE, "src"], cwd=ROOT, capture_output=True, check=True)
    subprocess.run(["tar", "-x", "-C", str(tmp)], input=archive.stdout, check=True)
    return tmp / "src"


GRID_COMMAND = ["evaluate", "policy-grid"]


def _jobs(out: Path, config: Path, randomised: Path):
    """The short jobs, as bubblerep arguments."""
    common = ["--config", str(config)]
    return [
        ["train", *common, "--total-env-steps", "96", "--log-out", str(out / "half.nc"), "--checkpoint",
         str(out / "ckpt.pt"), "--checkpoint-every", "64", "--no-progress"],
        ["train", *common, "--log-out", str(out / "log.nc"), "--policy-out", str(out / "policy.pt"), "--resume",
         str(out / "ckpt.pt"), "--checkpoint", str(out / "ckpt.pt"), "--no-progress"],
        ["train", "--config", str(randomised), "--log-out", str(out / "robust.nc"), "--policy-out",
         str(out / "robust.pt"), "--no-progress"],
        [*GRID_COMMAND, "--policy", str(out / "policy.pt"), *common, "--points", "3", "--max-steps", "3",
         "--out", str(out / "grid.nc")],
        ["evaluate", "map", "--controller", "direct_search", *common, "--out", str(out / "map_direct_search.nc")],
        ["evaluate", "push-scan", *common, "--out", str(out / "push_scan.nc")],
        ["evaluate", "case-study", "--policy", str(out / "policy.pt"), "--push-scan", str(out / "push_scan.nc"),
         *common, "--out", str(out / "case_study.nc")],
        ["velocity-map", *common, "--case-study", str(out / "case_study.nc"), "--point", "1", "--backend", "cpu",
         "--no-progress", "--out", str(out / "velocity.nc")],
        ["bifurcation", *common, "--pa1", "0.1", "--no-progress", "--out", str(out / "bifurcation.nc")],
    ]


def _run_all(src: Path, out: Path, config: Path, randomised: Path) -> None:
    out.mkdir()
    env = {**os.environ, "PYTHONPATH": str(src)}
    where = subprocess.run([sys.executable, "-c", "import bubblerep; print(bubblerep.__file__)"], env=env,
                           capture_output=True, text=True, check=True).stdout
    assert Path(where.strip()).is_relative_to(src), where  # the tree under test, not the installed one
    for args in _jobs(out, config, randomised):
        if args[:2] == GRID_COMMAND and not (src / "bubblerep" / "cli" / "maps.py").is_file():
            args = ["policy", "grid", *args[2:]]  # the baseline's name of the command, before the stages' house
        proc = subprocess.run([sys.executable, "-m", "bubblerep", *args], capture_output=True, text=True, env=env,
                              timeout=600)
        assert proc.returncode == 0, (src, args[:2], proc.stderr[-2000:])


def _recorded_config(config) -> str:
    """A recorded job config as today's code resolves it: a key added since, at its default, changes nothing a run
    computes (the rule the shipped runs are checked by, ``check_run_config``)."""
    from bubblerep.experiments.training.runs import resolved_job_config
    from bubblerep.params import canonical_json

    config = json.loads(config) if isinstance(config, str) else config
    return canonical_json(resolved_job_config(config) if "training" in config else config)


def _same_values(file: str, name: str, x, y) -> None:
    if x.dtype.kind not in "fc":
        assert np.array_equal(x, y), (file, name)
    elif file in FORWARD_PASS:
        assert np.array_equal(np.isnan(x), np.isnan(y)), (file, name)
        assert np.allclose(x, y, rtol=0, atol=FORWARD_PASS_TOLERANCE, equal_nan=True), (
            file, name, float(np.nanmax(np.abs(x - y))))
    else:
        assert np.array_equal(x, y, equal_nan=True), (file, name)


def _same_netcdf(a: Path, b: Path) -> None:
    da, db = load_netcdf(a), load_netcdf(b)
    new = NEW_VARIABLES.get(a.name, set())
    assert sorted(da.variables) == sorted(set(db.variables) - new), a.name
    for name in da.variables:
        if name.startswith(VOLATILE):
            continue
        _same_values(a.name, name, da[name].values, db[name].values)
    attrs = [k for k in da.attrs if not k.startswith(VOLATILE)]
    assert sorted(attrs) == sorted(k for k in db.attrs if not k.startswith(VOLATILE)
                                   and k not in NEW_ATTRS.get(a.name, set())), a.name
    for key in attrs:
        if key == "config":
            assert _recorded_config(da.attrs[key]) == _recorded_config(db.attrs[key]), a.name
        elif key == "config_hash":  # the recorded config's text's hash: compared as the config, resolved
            continue
        elif a.name in FORWARD_PASS and np.asarray(da.attrs[key]).dtype.kind == "f":
            _same_values(a.name, key, np.asarray(da.attrs[key]), np.asarray(db.attrs[key]))
        else:
            assert str(da.attrs[key]) == str(db.attrs[key]), (a.name, key)


def _same_policy(a: Path, b: Path) -> None:
    pa, pb = (torch.load(p, map_location="cpu", weights_only=True) for p in (a, b))
    assert pa["state_dict"].keys() == pb["state_dict"].keys()
    for key, tensor in pa["state_dict"].items():
        assert torch.equal(tensor, pb["state_dict"][key]), (a.name, key)
    ma, mb = ({**p["metadata"], "config": _recorded_config(p["metadata"]["config"])} for p in (pa, pb))
    assert json.dumps(ma, sort_keys=True, default=str) == json.dumps(mb, sort_keys=True, default=str)


def test_todays_code_computes_what_the_baseline_computed(tmp_path):
    import yaml

    baseline = _baseline_tree(tmp_path)
    config, randomised = tmp_path / "config.yaml", tmp_path / "randomised.yaml"
    config.write_text(yaml.safe_dump(CONFIG))
    randomised.write_text(yaml.safe_dump(RANDOMISED))
    with ThreadPoolExecutor(2) as pool:  # the two trees side by side, one core each: their jobs are independent
        runs = [pool.submit(_run_all, src, tmp_path / name, config, randomised)
                for src, name in ((baseline, "before"), (ROOT / "src", "after"))]
        for run in runs:
            run.result()
    for path in sorted((tmp_path / "before").glob("*.nc")):
        _same_netcdf(path, tmp_path / "after" / path.name)
    for name in ("policy.pt", "robust.pt"):
        _same_policy(tmp_path / "before" / name, tmp_path / "after" / name)
    # the forward pass's own bits: the policy grid again under torch's plainest kernels and MKL's compatible branch
    again = tmp_path / "again"
    again.mkdir()
    grid = next(args for args in _jobs(tmp_path / "after", config, randomised)
                if args[:2] == GRID_COMMAND)
    grid[grid.index("--out") + 1] = str(again / "grid.nc")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "ATEN_CPU_CAPABILITY": "default", "MKL_CBWR": "COMPATIBLE"}
    proc = subprocess.run([sys.executable, "-m", "bubblerep", *grid], capture_output=True, text=True, env=env,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    mine, other = load_netcdf(tmp_path / "after" / "grid.nc"), load_netcdf(again / "grid.nc")
    for name in mine.data_vars:
        if not name.startswith(VOLATILE):
            assert np.array_equal(mine[name].values, other[name].values, equal_nan=True), name
