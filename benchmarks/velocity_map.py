"""Velocity map benchmark: one 256 x 256 map from the point-1 state on the CPU backend and on CUDA.

Point 1 is the case study's start: the bubble at rest at x/lambda0 = 0.05, phase 0. Timed:
the CPU backend on 1 thread (a half-resolution grid, a quarter of the cells, scaled, by default) and on 2 threads
(the whole grid), and, where a CUDA GPU is present, the CUDA backend after a warm-up compile
(``solve_batch`` synchronises before it returns). Both integrator cores with ``--methods``.

    python -m benchmarks.velocity_map           # writes benchmarks/results/velocity_map.json
    python -m benchmarks.velocity_map --grid 64 # quicker
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from dataclasses import replace
from pathlib import Path

import numba
import numpy as np

from bubblerep.experiments.maps.settings import VelocityMapSettings
from bubblerep.experiments.maps.velocity_map import velocity_map
from bubblerep.params import Solver, System
from bubblerep.solvers.cuda import cuda_available, device_name

ROOT = Path(__file__).resolve().parents[1]
STEP_CYCLES = 50
POINT_1 = np.array([1.0, 0.0, 0.05, 0.0, 0.0, Solver().h_init_cycles])  # rest at 0.05, phase 0
TARGETS_S = {"cpu_2threads_s": 180.0, "cuda_s": 0.25}


def timed_map(settings, method, threads=None):
    start = time.perf_counter()
    ds = velocity_map(System(), Solver(method=method), POINT_1, np.array([1.0, 0.0]), 0.25, STEP_CYCLES, settings,
                      threads=threads)
    return time.perf_counter() - start, ds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grid", type=int, default=256, help="cells per axis (paper 256)")
    parser.add_argument("--one-thread-full", action="store_true",
                        help="time the whole grid on 1 thread (default: a half-resolution grid over the same "
                             "amplitude range, a quarter of the cells, scaled)")
    parser.add_argument("--methods", nargs="+", default=["rkck45"], choices=["rkck45", "dop853"])
    parser.add_argument("--cuda-only", action="store_true",
                        help="time CUDA only and add it to the existing record (its CPU figures stay those of "
                             "the machine that wrote them): what benchmarks/gpu_check.sh runs")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "velocity_map.json")
    args = parser.parse_args()

    full = VelocityMapSettings(pa0_points=args.grid, pa1_points=args.grid, backend="cpu")
    if args.cuda_only:
        record = json.loads(args.out.read_text()) if args.out.is_file() else {"methods": {}}
        if not cuda_available():
            raise SystemExit("--cuda-only needs a CUDA GPU")
        gpu = replace(full, backend="cuda")
        for method in args.methods:
            timed_map(replace(gpu, pa0_points=8, pa1_points=8), method)  # compile
            seconds, _ = timed_map(gpu, method)
            record["methods"].setdefault(method, {}).update(
                {"cuda_s": seconds, "cuda_cell_cycles_per_s": args.grid**2 * STEP_CYCLES / seconds})
            print(f"{method}: CUDA {seconds:.3f} s", flush=True)
        record.update({"cuda_s": record["methods"][args.methods[0]]["cuda_s"], "cuda_device": device_name(),
                       "cuda_created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())})
        record["targets_met"] = {k: (record.get(k) is not None and record[k] <= v) for k, v in TARGETS_S.items()}
        args.out.write_text(json.dumps(record, indent=2) + "\n")
        print(f"wrote {args.out}")
        return
    half = args.grid if args.one_thread_full else max(2, args.grid // 2)  # the same amplitude range and mix
    part = replace(full, pa0_points=half, pa1_points=half)
    timed_map(replace(full, pa0_points=2, pa1_points=2), "rkck45", threads=2)  # compile / load the cache
    record = {
        "benchmark": "velocity_map", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "machine": {"processor": platform.processor() or platform.machine(), "cpus": numba.config.NUMBA_NUM_THREADS},
        "grid": [args.grid, args.grid], "cells": args.grid**2, "step_cycles": STEP_CYCLES,
        "state": "point 1: rest at x/lambda0 = 0.05, phase 0", "paper_gpu_s": [4.0, 5.0],
        "paper_gpu": "GeForce GTX 1070", "targets_s": TARGETS_S, "methods": {},
    }
    for method in args.methods:
        one_s, _ = timed_map(part, method, threads=1)
        two_s, ds = timed_map(full, method, threads=2)
        cells_part = half * half
        entry = {"cpu_1thread_s": one_s * args.grid**2 / cells_part, "cpu_1thread_measured_cells": cells_part,
                 "cpu_1thread_scaled": cells_part != args.grid**2, "cpu_2threads_s": two_s,
                 "failed_cells": int(ds.attrs["failed"])}
        entry["cpu_2threads_cell_cycles_per_s"] = args.grid**2 * STEP_CYCLES / two_s
        entry["two_thread_scaling"] = entry["cpu_1thread_s"] / two_s
        if cuda_available():
            gpu = replace(full, backend="cuda")
            timed_map(replace(gpu, pa0_points=8, pa1_points=8), method)  # compile
            entry["cuda_s"], _ = timed_map(gpu, method)
            entry["cuda_cell_cycles_per_s"] = args.grid**2 * STEP_CYCLES / entry["cuda_s"]
        else:
            entry["cuda_s"] = None
        record["methods"][method] = entry
        print(f"{method}: 1 thread {entry['cpu_1thread_s']:.1f} s (from {cells_part} cells), 2 threads "
              f"{two_s:.1f} s, CUDA {entry['cuda_s']}", flush=True)
    main_entry = record["methods"][args.methods[0]]
    record.update({k: main_entry[k] for k in ("cpu_1thread_s", "cpu_2threads_s", "cuda_s")})
    record["cuda_device"] = device_name() if cuda_available() else None
    record["targets_met"] = {k: (record[k] is not None and record[k] <= v) for k, v in TARGETS_S.items()}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=2) + "\n")
    print(f"targets met: {record['targets_met']}\nwrote {args.out}")


if __name__ == "__main__":
    main()
