"""Solver benchmark: both compiled cores against SciPy's LSODA paths, side by side, plus thread scaling.

One environment step (50 acoustic cycles from rest) at atol = rtol = 1e-10 for
each (PA0, PA1) in {(0.2, 0), (0.5, 0.3), (1.0, 0.8)} bar and x0 in {0.05,
0.15}, timed with

* the RKCK45 core and the DOP853 core (``solve_trajectory``, compiled, one thread),
* ``scipy.integrate.solve_ivp(method="LSODA")``, the paper's method, and
* ``scipy.integrate.odeint`` (ODEPACK LSODA with its loop in Fortran),

the baselines in their leanest form: the RHS a careful user would write, one
``numba.njit`` function of ``(t, y)`` with the coefficients frozen in, returning a
fresh 4-array (no integral component, no ``args``, no dense output), and the
plain calls ``solve_ivp(f, (0, 50), y0, method="LSODA", atol=1e-10, rtol=1e-10)``
and ``odeint(f, y0, [0, 50], tfirst=True, atol=1e-10, rtol=1e-10)``. The methods
are interleaved in every repeat so machine noise hits them alike; the record
keeps ratios. Then the CPU batch driver on 1 and 2 threads, and on a GPU if present.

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
from scipy.integrate import odeint, solve_ivp

from bubblerep import __version__
from bubblerep.params import InitialState, Solver, System
from bubblerep.physics.model import coefficients, rhs
from bubblerep.solvers.batch import solve_batch, solve_trajectory
from bubblerep.solvers.cuda import cuda_available

AMPLITUDES_BAR = [(0.2, 0.0), (0.5, 0.3), (1.0, 0.8)]
POSITIONS = [0.05, 0.15]
STEP_CYCLES = 50
CORES = ("rkck45", "dop853")
BASELINES = ("lsoda", "odeint")
# geometric means over the cases, except the per-case floor of dop853_vs_rkck45
TARGETS = {"dop853_vs_rkck45": 2.0, "dop853_vs_lsoda": 30.0, "dop853_vs_odeint": 15.0, "two_thread_scaling": 1.8}


def lean_rhs(c: np.ndarray):
    """The baseline RHS: ``f(t, y)`` compiled with the coefficient vector ``c`` frozen in."""
    c = c.copy()

    @numba.njit
    def f(t, y):
        d = rhs(t, y[0], y[1], y[2], y[3], c)
        out = np.empty(4)
        out[0], out[1], out[2], out[3] = d[0], d[1], d[2], d[3]
        return out

    return f


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return time.perf_counter() - start, value


def bench_case(system, pa0, pa1, x0, repeats):
    initial = InitialState(x_over_lambda=x0)
    solvers = {m: Solver(method=m) for m in CORES}
    tol = {"atol": solvers["rkck45"].atol, "rtol": solvers["rkck45"].rtol}
    f = lean_rhs(coefficients(system, pa0, pa1))
    y0 = initial.dimensionless(system)
    f(0.0, y0)  # compile outside the timing
    runs = {
        **{m: (lambda m=m: solve_trajectory(system, solvers[m], initial, STEP_CYCLES, pa0, pa1)) for m in CORES},
        "lsoda": lambda: solve_ivp(f, (0.0, STEP_CYCLES), y0, method="LSODA", **tol),
        "odeint": lambda: odeint(f, y0, [0.0, STEP_CYCLES], tfirst=True, mxstep=10**8, full_output=True, **tol),
    }
    times = {name: [] for name in runs}
    results = {}
    for _ in range(repeats):
        for name, run in runs.items():
            times[name].append(timed(run)[0])
    for name, run in runs.items():
        results[name] = run()
    med = {k: statistics.median(v) for k, v in times.items()}
    (ode_y, ode_info), ivp = results["odeint"], results["lsoda"]
    evaluations = {**{m: results[m].rhs_evaluations for m in CORES}, "lsoda": int(ivp.nfev),
                   "odeint": int(ode_info["nfe"][-1])}
    case = {
        "pa0_bar": pa0, "pa1_bar": pa1, "x0": x0,
        "seconds": med,
        "accepted_steps_per_cycle": {m: results[m].accepted_steps / STEP_CYCLES for m in CORES},
        "rejected_steps": {m: results[m].rejected_steps for m in CORES},
        "rhs_evaluations_per_cycle": {k: v / STEP_CYCLES for k, v in evaluations.items()},
        "ns_per_rhs": {k: 1e9 * med[k] / v for k, v in evaluations.items()},
        "x_final": {**{m: results[m].x_final for m in CORES}, "lsoda": float(ivp.y[2, -1]),
                    "odeint": float(ode_y[-1, 2])},
        "dop853_vs_rkck45": med["rkck45"] / med["dop853"],
    }
    for core in CORES:
        for base in BASELINES:
            case[f"{core}_vs_{base}"] = med[base] / med[core]
    case["x_dop853_minus_rkck45"] = case["x_final"]["dop853"] - case["x_final"]["rkck45"]
    return case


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
    rows = ["| PA0, PA1 (bar) | x0 | RKCK45 (ms) | DOP853 (ms) | DOP853 vs RKCK45 | solve_ivp LSODA (ms) "
            "| odeint (ms) | DOP853 vs LSODA | DOP853 vs odeint | RKCK45 vs LSODA | RKCK45 vs odeint "
            "| steps/cycle RKCK45, DOP853 | RHS/cycle RKCK45, DOP853 |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in record["cases"]:
        s, n, e = c["seconds"], c["accepted_steps_per_cycle"], c["rhs_evaluations_per_cycle"]
        rows.append(f"| {c['pa0_bar']}, {c['pa1_bar']} | {c['x0']} | {1e3 * s['rkck45']:.2f} | "
                    f"{1e3 * s['dop853']:.2f} | {c['dop853_vs_rkck45']:.2f}x | {1e3 * s['lsoda']:.0f} | "
                    f"{1e3 * s['odeint']:.1f} | {c['dop853_vs_lsoda']:.0f}x | {c['dop853_vs_odeint']:.1f}x | "
                    f"{c['rkck45_vs_lsoda']:.0f}x | {c['rkck45_vs_odeint']:.1f}x | {n['rkck45']:.0f}, "
                    f"{n['dop853']:.0f} | {e['rkck45']:.0f}, {e['dop853']:.0f} |")
    g = {key: value["geometric_mean"] for key, value in record["summary"].items() if isinstance(value, dict)}
    rows.append(f"| **geometric mean** | | | | **{g['dop853_vs_rkck45']:.2f}x** | | | **{g['dop853_vs_lsoda']:.0f}x** "
                f"| **{g['dop853_vs_odeint']:.1f}x** | {g['rkck45_vs_lsoda']:.0f}x | {g['rkck45_vs_odeint']:.1f}x "
                "| | |")
    t = record["threads"]
    rows.append("")
    rows.append(f"Batch of {t['trajectories']} random environment steps (RKCK45): "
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
    for method in CORES:
        solve_trajectory(system, Solver(method=method), InitialState(), 1, 0.1, 0.1)
    solve_batch(system, solver, 0.1, 0.1, InitialState().dimensionless(system)[None], 1, threads=2)

    cases = []
    for pa0, pa1 in AMPLITUDES_BAR:
        for x0 in POSITIONS:
            case = bench_case(system, pa0, pa1, x0, args.repeats)
            cases.append(case)
            print(f"PA=({pa0}, {pa1}) x0={x0}: RKCK45 {1e3 * case['seconds']['rkck45']:.2f} ms, DOP853 "
                  f"{1e3 * case['seconds']['dop853']:.2f} ms ({case['dop853_vs_rkck45']:.2f}x), "
                  f"{case['dop853_vs_lsoda']:.0f}x vs solve_ivp LSODA, {case['dop853_vs_odeint']:.1f}x vs odeint",
                  flush=True)
    threads = bench_threads(system, solver, args.batch, max(5, args.repeats))
    print(f"batch of {args.batch}: 2-thread scaling {threads['two_thread_scaling']:.2f}x", flush=True)

    ratio_keys = ["dop853_vs_rkck45", *(f"{c}_vs_{b}" for c in CORES for b in BASELINES)]
    summary = {key: {"min": min(c[key] for c in cases),
                     "geometric_mean": float(np.exp(np.mean([np.log(c[key]) for c in cases])))}
               for key in ratio_keys}
    summary["two_thread_scaling"] = threads["two_thread_scaling"]
    met = {"dop853_vs_rkck45 (every case)": summary["dop853_vs_rkck45"]["min"] >= TARGETS["dop853_vs_rkck45"],
           **{key: summary[key]["geometric_mean"] >= TARGETS[key] for key in ("dop853_vs_lsoda", "dop853_vs_odeint")},
           "two_thread_scaling": summary["two_thread_scaling"] >= TARGETS["two_thread_scaling"]}
    record = {
        "benchmark": "solver", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "machine": {"processor": cpu_model(), "cpus": numba.config.NUMBA_NUM_THREADS,
                    "python": platform.python_version()},
        "versions": {"bubblerep": __version__, "numba": numba.__version__, "numpy": np.__version__,
                     "scipy": scipy.__version__},
        "settings": {"atol": solver.atol, "rtol": solver.rtol, "cycles_per_step": STEP_CYCLES,
                     "repeats": args.repeats,
                     "baseline_rhs": "numba.njit f(t, y) -> fresh 4-array, coefficients frozen in; "
                                     "solve_ivp(f, (0, 50), y0, method='LSODA', atol, rtol) and "
                                     "odeint(f, y0, [0, 50], tfirst=True, atol, rtol, mxstep=1e8)"},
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
