# Physics stages: linear theory (Fig. 1 data), how far it carries (the drift check) and the bifurcation diagrams
# (Fig. 2 data).


rule linear_theory:
    message:
        "Linear theory: the two standing waves' field and drift (Fig. 1's data)"
    output:
        f"{RESULTS}/linear_theory.nc",
    log:
        logs("linear_theory"),
    benchmark:
        benchmarks("linear_theory")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "linear_theory"),
        source=stage_source("physics", "experiments.physics.linear_theory"),
    shell:
        "{BUBBLEREP} linear-theory --config-json {params.config:q} --out {output} > {log} 2>&1"


rule linear_drift:
    message:
        "The drift check: the simulated drift against linear theory, each component alone"
    output:
        f"{RESULTS}/linear_drift.nc",
    log:
        logs("linear_drift"),
    benchmark:
        benchmarks("linear_drift")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "linear_theory"),
        source=stage_source("physics", "experiments.physics.linear_drift"),
    shell:
        "{BUBBLEREP} linear-drift --config-json {params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule bifurcation:
    message:
        "Bifurcation diagram at PA1 = {wildcards.pa1} bar: every PA0 and start, transient then recorded cycles"
    output:
        f"{RESULTS}/bifurcation/pa1_{{pa1}}bar.nc",
    log:
        logs("bifurcation/pa1_{pa1}bar"),
    benchmark:
        benchmarks("bifurcation/pa1_{pa1}bar")
    wildcard_constraints:
        pa1=r"\d+\.\d{3}",
    threads: stage_threads()
    resources:
        mem_mb=MEM_MB["bifurcation"],
        runtime=RUNTIME_MIN["bifurcation"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "bifurcation"),
        source=stage_source("physics", "experiments.physics.bifurcation"),
    shell:
        "{BUBBLEREP} bifurcation --config-json {params.config:q} --pa1 {wildcards.pa1} "
        "--threads {threads} --out {output} > {log} 2>&1"
