"""How much of a job's CPU time Snakemake's benchmark file misses, against the job's own count.

Snakemake samples a job's CPU time (``snakemake/benchmark.py``: every 0.5 s for the first 30 samples, then every
30 s) and writes the last sample, so the CPU a job spends after it is in no file. The packing of the paper run
(``bubblerep.bookkeeping.packing``) sums those files; this measures the gap. A throwaway workflow runs jobs that
each burn a set CPU time (a busy loop on ``time.process_time``) one after another (``--cores 1``), each job
printing its own CPU time (``os.times``: user + system); beside it, the benchmark file's ``cpu_time``.

    python -m benchmarks.snakemake_cpu_count    # writes benchmarks/results/snakemake_cpu_count.json
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bubblerep.experiments.publish.digests import cpu_identity

ROOT = Path(__file__).resolve().parents[1]
BURN = ("import os, sys, time\nt = time.process_time()\nwhile time.process_time() - t < float(sys.argv[1]): pass\n"
        "c = os.times()\nprint(c.user + c.system)\n")  # the job: burn argv[1] CPU seconds, print its own CPU time
SNAKEFILE = '''
rule all:
    input: expand("cpu_{{s}}.txt", s={seconds})

rule burn:
    output: "cpu_{{s}}.txt"
    benchmark: "bench_{{s}}.tsv"
    shell: "{python} burn.py {{wildcards.s}} > {{output}}"
'''


def measure(seconds: list[int]) -> list[dict]:
    """Each job's own CPU time and its benchmark file's, in seconds."""
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        (work / "burn.py").write_text(BURN)
        (work / "Snakefile").write_text(SNAKEFILE.format(seconds=seconds, python=sys.executable))
        snakemake = shutil.which("snakemake", path=str(Path(sys.executable).parent)) or "snakemake"
        subprocess.run([snakemake, "--cores", "1", "--quiet", "all"], cwd=work, check=True, capture_output=True)
        rows = []
        for s in seconds:
            own = float((work / f"cpu_{s}.txt").read_text())
            with open(work / f"bench_{s}.tsv") as f:
                bench = next(csv.DictReader(f, delimiter="\t"))
            file_cpu = float(bench["cpu_time"])
            rows.append({"burn_s": s, "own_cpu_s": round(own, 2), "benchmark_cpu_s": file_cpu,
                         "missed_s": round(own - file_cpu, 2), "wall_s": float(bench["s"])})
        return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=int, nargs="+", default=[8, 20, 40, 70],
                        help="the CPU seconds each job burns (default: 8 20 40 70)")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "snakemake_cpu_count.json")
    args = parser.parse_args()
    import snakemake
    from snakemake import benchmark

    rows = measure(args.seconds)
    # the sampler's schedule (ScheduledPeriodicTimer): the short interval while it has sampled no more than
    # BENCHMARK_INTERVAL times, then BENCHMARK_INTERVAL
    sampling = {"first_interval_s": benchmark.BENCHMARK_INTERVAL_SHORT, "first_samples": benchmark.BENCHMARK_INTERVAL,
                "interval_s": benchmark.BENCHMARK_INTERVAL}
    record = {"benchmark": "snakemake_cpu_count", "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
              "machine": cpu_identity(), "snakemake": snakemake.__version__, "sampling": sampling, "jobs": rows,
              "missed_share": round(sum(r["missed_s"] for r in rows) / sum(r["own_cpu_s"] for r in rows), 4)}
    args.out.write_text(json.dumps(record, indent=1) + "\n")
    for r in rows:
        print(f"burn {r['burn_s']:>3} s: own {r['own_cpu_s']:7.2f} s, benchmark file {r['benchmark_cpu_s']:7.2f} s, "
              f"missed {r['missed_s']:6.2f} s")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
