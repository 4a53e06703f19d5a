# The learning ablation (docs/learning.md): its training jobs (rule train,
# study "ablation"), the exported policy played on the final grid and its speed of control (rules
# policy_grid, policy_speed), then the summary table and the learning-curve figure.
# Target: learning_ablation (not in `all`: it is the evidence for the recipe in `agent`/`training`).

ABLATION = SETTINGS.ablation


rule learning_ablation:
    message:
        "The learning study: its table and learning-curve figure"
    input:
        study_files("ablation", "log.nc") + study_files("ablation", "grid.nc") + study_files("ablation", "speed.nc"),
    output:
        csv=f"{RESULTS}/ablation/summary.csv",
        figure=figure_outputs("learning_ablation", "learning_ablation", "Training"),
    log:
        logs("learning_ablation"),
    benchmark:
        benchmarks("learning_ablation")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config("figures", "ablation"),
        source=stage_source("learning", "experiments.learning.ablation", "plots.learning_ablation"),
        stem=lambda wildcards, output: figure_stem(wildcards, output.figure),
        results=f"{RESULTS}/ablation",
    shell:
        "{BUBBLEREP} ablation-summary --config-json {params.config:q} --results {params.results} "
        "--csv {output.csv} --figure {params.stem} > {log} 2>&1"
