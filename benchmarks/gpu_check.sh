#!/usr/bin/env bash
# On a machine with a CUDA GPU: the CUDA tests, the velocity map on CUDA (added to the committed
# record), the solver benchmark (its own record), then a
# short table. Under 5 minutes on a data-centre GPU. Run from the repository root:
#   bash benchmarks/gpu_check.sh
set -euo pipefail
PY=${PYTHON:-.venv/bin/python}
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader || true
$PY -m pytest -q -m gpu tests/test_cuda.py
$PY -m benchmarks.velocity_map --cuda-only --methods rkck45 dop853
$PY -m benchmarks.solver --repeats 3 --out benchmarks/results/solver_gpu_machine.json
$PY - <<'PYEOF'
import json
r = json.load(open("benchmarks/results/velocity_map.json"))
print("| method | grid | CPU 2 threads (s, dev machine) | CUDA (s) | device | paper GTX 1070 (s) |")
print("|---|---|---|---|---|---|")
for m, e in r["methods"].items():
    cpu = e.get("cpu_2threads_s")
    print(f"| {m} | {r['grid'][0]}x{r['grid'][1]} | {cpu if cpu is None else round(cpu, 1)} "
          f"| {e.get('cuda_s')} | {r['cuda_device']} | 4-5 |")
PYEOF
