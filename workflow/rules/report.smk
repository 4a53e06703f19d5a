# The claims table: every quantitative or qualitative claim of the paper against this run's results.

from bubblerep.experiments.report.claims import CLAIMS

BENCHMARKS = os.path.join(workflow.basedir, "benchmarks", "results")
REPOSITORY = workflow.basedir  # its docs/ holds the committed studies the claims read (the sweep on many seeds)
# the committed files the claims read (the studies published from their own runs, the benchmark records): inputs,
# so that a new one makes the table stale (bubblerep published-check); one not committed yet is a row not computed
COMMITTED_SOURCES = [os.path.join(REPOSITORY, source)
                     for source in sorted({c.source for c in CLAIMS if c.source.startswith(("benchmarks/", "docs/"))})
                     if os.path.exists(os.path.join(REPOSITORY, source))]


rule claims:
    message:
        "The claims table: every claim of the paper against this run's results"
    input:
        sorted({f"{RESULTS}/{c.source}" for c in CLAIMS if not c.source.startswith(("benchmarks/", "docs/"))}),
        committed=COMMITTED_SOURCES,
    output:
        csv=report(f"{RESULTS}/claims.csv", caption=os.path.join(REPORT, "claims.rst"), category="Claims"),
        md=f"{RESULTS}/claims.md",
    log:
        logs("claims"),
    benchmark:
        benchmarks("claims")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        source=stage_source("report", "experiments.report.claims"),
    shell:
        "{BUBBLEREP} claims --results {RESULTS} --benchmarks {BENCHMARKS:q} --repository {REPOSITORY:q} "
        "--csv {output.csv} > {log} 2>&1"
