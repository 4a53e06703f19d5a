# Two coupled bubbles (docs/model.md, bubblerep/TwoBubblePosition-v0): the task's fixed sample of (start, target)
# configurations and the direct search played on it, the reference a learned controller is judged against; the
# drift against the separation (the coupling's check against linear theory, its figure).
# Target: two_bubbles (not in `all`: beyond the paper).


rule two_bubbles_search:
    message:
        "Two bubbles: the direct search on the fixed sample"
    output:
        f"{RESULTS}/two_bubbles/search.nc",
    log:
        logs("two_bubbles/search"),
    benchmark:
        benchmarks("two_bubbles/search")
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "two_bubbles", "two_bubbles_study"),
        source=stage_source("two_bubbles", "experiments.two_bubbles.sample", "controllers"),
    shell:
        "{BUBBLEREP} two-bubbles search --config-json {params.config:q} --threads {threads} --no-progress "
        "--out {output} > {log} 2>&1"


rule two_bubbles_drift:
    message:
        "Two bubbles: the drift against the separation, simulated and from linear theory"
    output:
        nc=f"{RESULTS}/two_bubbles/drift.nc",
        figure=figure_outputs("two_bubble_drift", "two_bubble_drift", "Two bubbles"),
    log:
        logs("two_bubbles/drift"),
    benchmark:
        benchmarks("two_bubbles/drift")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "two_bubbles", "two_bubbles_study", "figures"),
        source=stage_source("two_bubbles", "experiments.two_bubbles.drift", "plots.two_bubble_drift"),
        stem=lambda wildcards, output: figure_stem(wildcards, output.figure),
    shell:
        "{BUBBLEREP} two-bubbles drift --config-json {params.config:q} --out {output.nc} --figure {params.stem} "
        "> {log} 2>&1"


rule two_bubbles:
    input:
        rules.two_bubbles_search.output,
        rules.two_bubbles_drift.output,
