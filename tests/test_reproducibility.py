"""The exact half of chaos and reproducibility: a policy's action is the same bits whatever the batch, its place in
it, torch's kernels and the CPU; the committed digests are reproduced on this machine."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from bubblerep.agents.inference import PortableActor
from bubblerep.agents.policy import load_policy
from bubblerep.experiments.publish.digests import (
    CASES,
    POLICIES,
    array_digest,
    compute,
    cpu_identity,
    fixed_observations,
    read_digests,
    write_entry,
)

ROOT = Path(__file__).resolve().parents[1]
DIGESTS = ROOT / "tests" / "data" / "digests.json"
BATCH_SIZES = (1, 7, 441, 10201)


def _sequential_reference(state_dict, activation, low, high, obs):
    """The forward pass in pure Python floats (IEEE doubles, one rounding per operation, no fused multiply-add), in
    the order the portable pass promises: each output from its bias, adding w_ji x_i for i = 0, 1, ..."""
    layers = sorted({int(key.split(".")[1]) for key in state_dict})
    x = [float(v) for v in obs]
    for n, k in enumerate(layers):
        w, b = state_dict[f"net.{k}.weight"].double().tolist(), state_dict[f"net.{k}.bias"].double().tolist()
        y = []
        for j in range(len(b)):
            acc = b[j]
            for i in range(len(x)):
                acc = acc + w[j][i] * x[i]
            y.append(acc)
        if n < len(layers) - 1:
            y = [max(v, 0.0) if activation == "relu" else math.tanh(v) for v in y]
        x = y
    return [((float(np.float32(h)) - float(np.float32(lo))) / 2.0) * math.tanh(u)
            + ((float(np.float32(h)) + float(np.float32(lo))) / 2.0) for u, lo, h in zip(x, low, high)]


@pytest.mark.parametrize("activation", ["tanh", "relu"])
def test_the_portable_pass_is_the_fixed_order_sum_bit_for_bit(activation):
    from bubblerep.agents.networks import Actor

    torch.manual_seed(0)
    actor = Actor(3, 2, [9, 5], activation, [0.0, 0.0], [1.0, 1.0])
    sd = {k: v for k, v in actor.state_dict().items() if k.startswith("net.")}
    portable = PortableActor(sd, activation, [0.0, 0.0], [1.0, 1.0])
    obs = np.random.default_rng(1).uniform(0.2, 1.0, (50, 3)).astype(np.float32)
    ours = portable(obs)
    reference = np.array([_sequential_reference(sd, activation, [0.0, 0.0], [1.0, 1.0], o) for o in obs], np.float32)
    assert np.array_equal(ours, reference)


@pytest.fixture(scope="module")
def shipped():
    return {name: load_policy(ROOT / "models" / f"{name}.pt") for name in POLICIES}


def test_every_shipped_policy_is_batch_and_position_invariant(shipped):
    rng = np.random.default_rng(7)
    for name, policy in shipped.items():
        obs = fixed_observations(policy)
        alone = np.concatenate([policy(o[None]) for o in obs])
        assert np.array_equal(policy(obs[0]), alone[0]), name  # a 1-D observation: the same bits
        filler = fixed_observations(policy, max(BATCH_SIZES), seed=99)
        for size in BATCH_SIZES:
            for start in range(0, len(obs), size):
                chunk = obs[start:start + size]
                batch = filler[:size].copy()
                where = rng.choice(size, len(chunk), replace=False)
                batch[where] = chunk
                assert np.array_equal(policy(batch)[where], alone[start:start + size]), (name, size, start)


def test_the_portable_actions_are_torchs_within_1e_6(shipped):
    for name, policy in shipped.items():
        obs = fixed_observations(policy)
        assert np.abs(policy(obs) - policy.torch_actions(obs)).max() <= 1e-6, name


def _kernel_settings():
    """Torch's kernel choices to run under: every ATen level this CPU has, and MKL's compatible branch."""
    flags = Path("/proc/cpuinfo").read_text() if Path("/proc/cpuinfo").is_file() else ""
    levels = ["default", "avx2"] + (["avx512"] if "avx512f" in flags else [])
    return [{"ATEN_CPU_CAPABILITY": level} for level in levels] + [{"MKL_CBWR": "COMPATIBLE"}]


def test_the_actions_digest_is_the_same_under_every_torch_kernel_choice(shipped):
    script = ("import json, sys\nfrom pathlib import Path\nfrom bubblerep.agents.policy import load_policy\n"
              "from bubblerep.experiments.publish.digests import POLICIES, array_digest, fixed_observations\n"
              "root = Path(sys.argv[1])\nout = {}\nfor name in POLICIES:\n"
              "    p = load_policy(root / 'models' / f'{name}.pt')\n"
              "    out[name] = array_digest(p(fixed_observations(p)))\nprint(json.dumps(out))\n")
    here = {name: array_digest(p(fixed_observations(p))) for name, p in shipped.items()}
    for setting in _kernel_settings():
        env = {k: v for k, v in os.environ.items() if k not in ("ATEN_CPU_CAPABILITY", "MKL_CBWR")}
        proc = subprocess.run([sys.executable, "-c", script, str(ROOT)], env={**env, **setting}, capture_output=True,
                              text=True, timeout=300)
        assert proc.returncode == 0, proc.stderr[-2000:]
        assert json.loads(proc.stdout.strip().splitlines()[-1]) == here, setting


def _check(names):
    """Each case recomputed here equals its committed digest; a CPU not yet listed is added as confirming."""
    from bubblerep.config import read_config, validate_config

    cfg = validate_config(read_config(ROOT / "config" / "config.yaml"))
    entries = read_digests(DIGESTS)["entries"]
    identity = cpu_identity()
    for name in names:
        assert name in entries, f"{name} has no committed digest: bubblerep digests record"
        computed = compute(name, cfg, ROOT / "models")
        assert computed["sha256"] == entries[name]["sha256"], (
            f"{name}: {computed['sha256'][:12]} here ({identity}) against {entries[name]['sha256'][:12]} from "
            f"{entries[name]['produced_on']}: find out why (docs: Chaos and reproducibility)")
        write_entry(DIGESTS, name, computed, identity)


def test_the_committed_digests_are_reproduced_here():
    _check([name for name, case in CASES.items() if not case.slow])


@pytest.mark.slow
def test_the_committed_trajectory_digests_are_reproduced_here():
    _check([name for name, case in CASES.items() if case.slow])


def test_every_digest_records_the_cpu_that_produced_it():
    entries = read_digests(DIGESTS)["entries"]
    assert set(entries) == set(CASES)
    for name, entry in entries.items():
        assert set(entry["produced_on"]) == {"cpu_model", "torch_capability"}, name
        assert all(set(c) == {"cpu_model", "torch_capability"} for c in entry["confirmed_on"]), name


def test_a_digest_that_differs_is_never_overwritten(tmp_path):
    path = tmp_path / "digests.json"
    identity = {"cpu_model": "test", "torch_capability": "AVX2"}
    write_entry(path, "x", {"sha256": "a" * 64, "what": "", "values": {}}, identity)
    with pytest.raises(ValueError, match="find out why"):
        write_entry(path, "x", {"sha256": "b" * 64, "what": "", "values": {}}, identity)
    other = {"cpu_model": "another", "torch_capability": "AVX512"}
    write_entry(path, "x", {"sha256": "a" * 64, "what": "", "values": {}}, other)
    entry = json.loads(path.read_text())["entries"]["x"]
    assert entry["produced_on"] == identity and entry["confirmed_on"] == [other]


def test_array_digests_see_dtype_shape_and_bits():
    a = np.arange(6, dtype=np.float32)
    assert array_digest(a) != array_digest(a.astype(np.float64))
    assert array_digest(a) != array_digest(a.reshape(2, 3))
    b = a.copy()
    b[3] = np.nextafter(b[3], np.float32(10))
    assert array_digest(a) != array_digest(b)
