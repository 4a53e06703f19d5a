# Physics stages: linear theory (Fig. 1 data) and the bifurcation diagrams (Fig. 2 data).


rule linear_theory:
    output:
        RESULTS + "/linear_theory.nc",
    log:
        LOGS + "/linear_theory.log",
    benchmark:
        LOGS + "/linear_theory.benchmark.tsv",
    threads: 1
    params:
        config=stage_config(*PHYSICS_SECTIONS, "linear_theory"),
        source=stage_source("physics", "experiments.linear_theory"),
    shell:
        "{BUBBLEREP} linear-theory --config-json {params.config:q} --out {output} > {log} 2>&1"


rule bifurcation:
    output:
        RESULTS + "/bifurcation/pa1_{pa1}bar.nc",
    log:
        LOGS + "/bifurcation/pa1_{pa1}bar.log",
    benchmark:
        LOGS + "/bifurcation/pa1_{pa1}bar.benchmark.tsv",
    wildcard_constraints:
        pa1=r"\d+\.\d{3}",
    threads: workflow.cores
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "bifurcation"),
        source=stage_source("physics", "experiments.bifurcation"),
    shell:
        "{BUBBLEREP} bifurcation --config-json {params.config:q} --pa1 {wildcards.pa1} "
        "--threads {threads} --out {output} > {log} 2>&1"
