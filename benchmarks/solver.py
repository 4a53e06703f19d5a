"""Solver benchmark: the RKCK core against SciPy's LSODA paths, side by side, plus batch thread scaling.

One environment step (50 acoustic cycles from rest) at atol = rtol = 1e-10 for
each (PA0, PA1) in {(0.2, 0), (0.5, 0.3), (1.0, 0.8)} bar and x0 in {0.05,
0.15}, timed with

* the RKCK45 core (``solve_trajectory``, compiled, one thread),
* ``scipy.integrate.solve_ivp(method="LSODA")``, the paper's method,
* ``scipy.integrate.odeint`` (ODEPACK LSODA with its loop in Fortran),

all three on the same numba-compiled right-hand side. The methods are
interleaved in every repeat so machine noise hits them alike; the record keeps
ratios. Then the CPU batch driver on 1 and 2 threads, and on a GPU if present.

    python -m benchmarks.solver                # writes benchmarks/results/solver.json
    python -m benchmarks.solver --repeats 3    # quicker, noisier
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import numba
import numpy as np
import scipy

from bubblerep import __version__
from bubblerep.params import InitialState, Solver, System
from bubblerep.physics.model import coefficients, rhs_vector
from bubblerep.solvers.batch import solve_batch, solve_trajectory
from bubblerep.solvers.cuda import cuda_available
from bubblerep.solvers.reference import final_state_odeint, solve_trajectory_lsoda

AMPLITUDES_BAR = [(0.2, 0.0), (0.5, 0.3), (1.0, 0.8)]
POSITIONS = [0.05, 0.15]
STEP_CYCLES = 50
TARGETS = {"rkck_vs_lsoda": 30.0, "rkck_vs_odeint": 5.0, "two_thread_scaling": 1.8}


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return time.perf_counter() - start, value


def bench_case(system, solver, pa0, pa1, x0, repeats):
    initial = InitialState(x_over_lambda=x0)
    times = {"rkck": [], "lsoda": [], "odeint": []}
    for _ in range(repeats):
        dt, rk = timed(lambda: solve_trajectory(system, solver, initial, STEP_CYCLES, pa0, pa1))
        times["rkck"].append(dt)
        dt, ref = timed(lambda: solve_trajectory_lsoda(system, solver, initial, STEP_CYCLES, pa0, pa1))
        times["lsoda"].append(dt)
        dt, (ode_state, ode_nfe) = timed(
            lambda: final_state_odeint(system, solver, initial, STEP_CYCLES, pa0, pa1))
        times["odeint"].append(dt)
    med = {k: statistics.median(v) for k, v in times.items()}
    return {
        "pa0_bar": pa0, "pa1_bar": pa1, "x0": x0,
        "seconds": med,
        "rkck_vs_lsoda": med["lsoda"] / med["rkck"],
        "rkck_vs_odeint": med["odeint"] / med["rkck"],
        "rkck_accepted_steps_per_cycle": rk.accepted_steps / STEP_CYCLES,
        "rkck_rejected_steps": rk.rejected_steps,
        "rkck_ns_per_rhs": 1e9 * med["rkck"] / rk.rhs_evaluations,
        "rhs_evaluations": {"rkck": rk.rhs_evaluations, "lsoda": ref.rhs_evaluations, "odeint": ode_nfe},
        "x_final": {"rkck": rk.x_final, "lsoda": ref.x_final, "odeint": float(ode_state[2])},
    }


def batch_inputs(n):
    rng = np.random.default_rng(0)
    pa0 = rng.uniform(0.0, 1.0, n)
    pa1 = rng.uniform(0.0, 1.0, n)
    x0 = rng.uniform(0.05, 0.25, n)
    y0 = np.stack([np.ones(n), np.zeros(n), x0, np.zeros(n)], axis=1)
    return pa0, pa1, y0


def bench_threads(system, solver, n, repeats):
    """Environment steps (50 cycles each) per second on 1 and 2 threads.

    Each repeat times 1 then 2 threads back to back; the scaling is the median of those
    pairwise ratios, which drifts of a shared machine affect least (min and max kept too).
    """
    pa0, pa1, y0 = batch_inputs(n)
    rates = {1: [], 2: []}
    for _ in range(repeats):
        for threads in (1, 2):
            dt, _ = timed(lambda t=threads: solve_batch(system, solver, pa0, pa1, y0, STEP_CYCLES, 0, threads=t))
            rates[threads].append(n / dt)
    ratios = [b / a for a, b in zip(rates[1], rates[2])]
    return {"trajectories": n, "repeats": repeats,
            "steps_per_s": {str(t): statistics.median(r) for t, r in rates.items()},
            "two_thread_scaling": statistics.median(ratios),
            "two_thread_scaling_range": [min(ratios), max(ratios)]}


def bench_gpu(system, solver, n):
    pa0, pa1, y0 = batch_inputs(n)
    solve_batch(system, solver, pa0[:64], pa1[:64], y0[:64], 1, 0, backend="cuda")  # compile
    dt, result = timed(lambda: solve_batch(system, solver, pa0, pa1, y0, STEP_CYCLES, 0, backend="cuda"))
    return {"trajectories": n, "seconds": dt, "steps_per_s": n / dt, "failed": result.n_failed}


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def markdown_table(record) -> str:
    rows = ["| PA0, PA1 (bar) | x0 | RKCK (ms) | solve_ivp LSODA (ms) | odeint (ms) | vs LSODA | vs odeint "
            "| steps/cycle | ns/RHS |",
            "|---|---|---|---|---|---|---|---|---|"]
    for c in record["cases"]:
        s = c["seconds"]
        rows.append(f"| {c['pa0_bar']}, {c['pa1_bar']} | {c['x0']} | {1e3 * s['rkck']:.2f} | "
                    f"{1e3 * s['lsoda']:.0f} | {1e3 * s['odeint']:.1f} | {c['rkck_vs_lsoda']:.0f}x | "
                    f"{c['rkck_vs_odeint']:.1f}x | {c['rkck_accepted_steps_per_cycle']:.0f} | "
                    f"{c['rkck_ns_per_rhs']:.0f} |")
    t = record["threads"]
    rows.append("")
    rows.append(f"Batch of {t['trajectories']} random environment steps: "
                f"{t['steps_per_s']['1']:.0f} steps/s on 1 thread, {t['steps_per_s']['2']:.0f} on 2 "
                f"(median pairwise scaling {t['two_thread_scaling']:.2f}x, range "
                f"{t['two_thread_scaling_range'][0]:.2f}-{t['two_thread_scaling_range'][1]:.2f}x over "
                f"{t['repeats']} repeats).")
    return "\n".join(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=7, help="timed repeats per case (median kept)")
    parser.add_argument("--batch", type=int, default=256, help="trajectories in the thread-scaling batch")
    parser.add_argument("--gpu-batch", type=int, default=65536, help="trajectories in the GPU batch")
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "solver.json")
    args = parser.parse_args()

    system, solver = System(), Solver()
    # compile (or load from numba's cache) everything before timing
    solve_trajectory(system, solver, InitialState(), 1, 0.1, 0.1)
    solve_batch(system, solver, 0.1, 0.1, InitialState().dimensionless(system)[None], 1, threads=2)
    rhs_vector(0.0, np.array([1.0, 0.0, 0.1, 0.0, 0.0]), coefficients(system, 0.1, 0.1))

    cases = []
    for pa0, pa1 in AMPLITUDES_BAR:
        for x0 in POSITIONS:
            case = bench_case(system, solver, pa0, pa1, x0, args.repeats)
            cases.append(case)
            print(f"PA=({pa0}, {pa1}) x0={x0}: RKCK {1e3 * case['seconds']['rkck']:.2f} ms, "
                  f"{case['rkck_vs_lsoda']:.0f}x vs solve_ivp LSODA, {case['rkck_vs_odeint']:.1f}x vs odeint",
                  flush=True)
    threads = bench_threads(system, solver, args.batch, max(5, args.repeats))
    print(f"batch of {args.batch}: 2-thread scaling {threads['two_thread_scaling']:.2f}x", flush=True)

    summary = {key: {"min": min(c[key] for c in cases),
                     "geometric_mean": float(np.exp(np.mean([np.log(c[key]) for c in cases])))}
               for key in ("rkck_vs_lsoda", "rkck_vs_odeint")}
    summary["two_thread_scaling"] = threads["two_thread_scaling"]
    met = {key: (summary[key]["min"] if isinstance(summary[key], dict) else summary[key]) >= target
           for key, target in TARGETS.items()}
    record = {
        "benchmark": "solver", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "machine": {"processor": cpu_model(), "cpus": numba.config.NUMBA_NUM_THREADS,
                    "python": platform.python_version()},
        "versions": {"bubblerep": __version__, "numba": numba.__version__, "numpy": np.__version__,
                     "scipy": scipy.__version__},
        "settings": {"atol": solver.atol, "rtol": solver.rtol, "cycles_per_step": STEP_CYCLES,
                     "repeats": args.repeats},
        "cases": cases, "threads": threads, "summary": summary, "targets": TARGETS, "targets_met": met,
    }
    if cuda_available():
        record["gpu"] = bench_gpu(system, solver, args.gpu_batch)
        print(f"GPU: {record['gpu']['steps_per_s']:.0f} environment steps/s", flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=2) + "\n")
    print(markdown_table(record))
    print(f"targets met: {met}\nwrote {args.out}")


if __name__ == "__main__":
    main()
