# The claims table: every quantitative or qualitative claim of the paper against this run's results.

from bubblerep.experiments.claims import CLAIMS

BENCHMARKS = os.path.join(workflow.basedir, "benchmarks", "results")


rule claims:
    input:
        sorted({RESULTS + "/" + c.source for c in CLAIMS if not c.source.startswith("benchmarks/")}),
    output:
        csv=report(RESULTS + "/claims.csv", caption=os.path.join(REPORT, "claims.rst"), category="Claims"),
        md=RESULTS + "/claims.md",
    log:
        LOGS + "/claims.log",
    benchmark:
        LOGS + "/claims.benchmark.tsv"
    threads: 1
    params:
        source=stage_source("report", "experiments.claims"),
    shell:
        "{BUBBLEREP} claims --results {RESULTS} --benchmarks {BENCHMARKS:q} --csv {output.csv} > {log} 2>&1"
