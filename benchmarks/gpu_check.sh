#!/usr/bin/env bash
# On a machine with a CUDA GPU: the CUDA tests, then the velocity-map and solver benchmarks, then a
# short table. Under 5 minutes on a data-centre GPU. Run from the repository root:
#   bash benchmarks/gpu_check.sh
set -euo pipefail
PY=${PYTHON:-.venv/bin/python}
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader || true
$PY -m pytest -q -m gpu tests/test_cuda.py
$PY -m benchmarks.velocity_map --methods rkck45 dop853
$PY -m benchmarks.solver --repeats 3 --out benchmarks/results/solver_gpu_machine.json
$PY - <<'PYEOF'
import json
r = json.load(open("benchmarks/results/velocity_map.json"))
print(f"| device | grid | CPU 2 threads (s) | CUDA (s) | paper GTX 1070 (s) |")
print(f"|---|---|---|---|---|")
for m, e in r["methods"].items():
    print(f"| {r['cuda_device']} ({m}) | {r['grid'][0]}x{r['grid'][1]} | {e['cpu_2threads_s']:.1f} | {e['cuda_s']} | 4-5 |")
PYEOF
