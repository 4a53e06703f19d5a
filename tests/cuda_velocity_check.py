"""A small velocity map on the CPU backend and on the CUDA backend, cell by cell; print a JSON verdict.

    NUMBA_ENABLE_CUDASIM=1 python tests/cuda_velocity_check.py --exact   # simulator: bit-for-bit
    python tests/cuda_velocity_check.py                                  # real GPU: to 1e-9 lambda0
"""

import argparse
import json
import sys
from dataclasses import replace

import numpy as np

from bubblerep.experiments.maps.settings import VelocityMapSettings
from bubblerep.experiments.maps.velocity_map import velocity_map
from bubblerep.params import Solver, System


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--exact", action="store_true", help="require identical results (simulator)")
    parser.add_argument("--points", type=int, default=4)
    parser.add_argument("--method", default="rkck45")
    args = parser.parse_args()
    # the regular regime: weak driving, from rest at 0.1 (amplitudes up to 0.3 bar)
    settings = VelocityMapSettings(pa0_points=args.points, pa1_points=args.points, pa_max_bar=0.3)
    state = np.array([1.0, 0.0, 0.1, 0.0, 0.0, 1e-4])
    maps = {backend: velocity_map(System(), Solver(method=args.method), state, np.array([0.2, 0.1]), 0.2, 5,
                                  replace(settings, backend=backend), threads=1) for backend in ("cpu", "cuda")}
    a, b = maps["cpu"].velocity.values, maps["cuda"].velocity.values
    report = {"max_abs_diff": float(np.max(np.abs(a - b))), "device": maps["cuda"].attrs["device"],
              "agent_equal": maps["cpu"].attrs["agent_velocity"] == maps["cuda"].attrs["agent_velocity"]}
    report["ok"] = bool(np.array_equal(a, b) and report["agent_equal"]) if args.exact else report["max_abs_diff"] < 1e-9
    print(json.dumps(report))
    return 0 if report["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
