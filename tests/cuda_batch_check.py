"""Compare the CUDA kernel with the CPU batch driver on a small batch; print a JSON verdict.

Run by the tests in a subprocess (``NUMBA_ENABLE_CUDASIM=1`` is read at numba's
import, so it cannot be switched on inside a pytest run that already imported numba):

    NUMBA_ENABLE_CUDASIM=1 python tests/cuda_batch_check.py --exact   # simulator: bit-for-bit
    python tests/cuda_batch_check.py --method dop853                  # real GPU: to 1e-9
"""

import argparse
import json
import sys
from dataclasses import fields, replace

import numpy as np

from bubblerep.params import Solver, System
from bubblerep.solvers.batch import solve_batch


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--exact", action="store_true", help="require identical results (simulator)")
    parser.add_argument("--cycles", type=int, default=3)
    parser.add_argument("--method", default="rkck45", help="solver.method (default rkck45)")
    parser.add_argument("--radii", action="store_true",
                        help="one equilibrium radius per row (domain randomisation); the CPU side is then each "
                             "row alone with a System of that radius")
    args = parser.parse_args()

    system, solver = System(), Solver(method=args.method)
    x0 = np.array([0.05, 0.1, 0.15, 0.2, 0.12])
    y0 = np.stack([np.ones_like(x0), np.zeros_like(x0), x0, np.zeros_like(x0)], axis=1)
    y0[4, 0] = np.nan  # one failing row: its status must come back, its neighbours undisturbed
    pa0 = np.array([0.2, 0.5, 0.3, 0.4, 0.3])
    pa1 = np.array([0.0, 0.3, 0.1, 0.2, 0.1])
    if args.radii:
        radii = np.array([54.0, 57.0, 60.0, 63.0, 66.0])
        singles = [solve_batch(System.from_dict({"bubble": {"equilibrium_radius_um": r}}), solver, pa0[i], pa1[i],
                               y0[i:i + 1], args.cycles, 2, threads=1) for i, r in enumerate(radii)]
        cpu = replace(singles[0], **{f.name: np.concatenate([getattr(one, f.name) for one in singles])
                                     for f in fields(singles[0]) if f.name != "stages"})
        gpu = solve_batch(system, solver, pa0, pa1, y0, args.cycles, 2, backend="cuda", radius_um=radii)
    else:
        cpu = solve_batch(system, solver, pa0, pa1, y0, args.cycles, 2, threads=1)
        gpu = solve_batch(system, solver, pa0, pa1, y0, args.cycles, 2, backend="cuda")

    report = {"status_equal": bool(np.array_equal(cpu.status, gpu.status))}
    for name in ("state", "x_mean", "r_min", "r_max"):
        a, b = getattr(cpu, name), getattr(gpu, name)
        report[f"{name}_max_abs_diff"] = float(np.nanmax(np.abs(a - b))) if np.isfinite(a).any() else 0.0
        report[f"{name}_nan_equal"] = bool(np.array_equal(np.isnan(a), np.isnan(b)))
    report["steps_cpu"] = cpu.accepted_steps.tolist()
    report["steps_gpu"] = gpu.accepted_steps.tolist()
    if args.exact:
        ok = all(np.array_equal(getattr(cpu, n), getattr(gpu, n), equal_nan=True)
                 for n in ("state", "x_mean", "r_min", "r_max", "accepted_steps", "rejected_steps", "status"))
    else:
        ok = (report["status_equal"] and report["state_max_abs_diff"] < 1e-9
              and report["x_mean_max_abs_diff"] < 1e-9 and report["x_mean_nan_equal"])
    report["ok"] = bool(ok)
    print(json.dumps(report))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
