# The learning ablation (README "Making the agent learn"): its training jobs (rule train,
# study "ablation"), the exported policy played on the final grid, then the summary table and
# the learning-curve figure.
# Target: learning_ablation (not in `all`: it is the evidence for the recipe in `agent`/`training`).

ABLATION = SETTINGS.ablation


rule ablation_grid:
    input:
        RESULTS + "/ablation/{run}/seed{seed}/policy.pt",
    output:
        RESULTS + "/ablation/{run}/seed{seed}/grid.nc",
    log:
        LOGS + "/ablation/{run}/seed{seed}_grid.log",
    benchmark:
        LOGS + "/ablation/{run}/seed{seed}_grid.benchmark.tsv",
    wildcard_constraints:
        seed=r"\d+",
    threads: 1
    params:
        config=lambda w: run_config("ablation", w.run, w.seed),
        source=stage_source("training", "experiments.evaluation_map", "controllers", "agents.policy"),
        points=ABLATION.eval_grid_points,
        max_steps=ABLATION.eval_max_steps,
    shell:
        "{BUBBLEREP} policy grid --policy {input} --config-json {params.config:q} --points {params.points} "
        "--max-steps {params.max_steps} --threads {threads} --out {output} > {log} 2>&1"


def speed_config(w):
    """A job's resolved config with the evaluation section (the case study, the map's step limit)."""
    return canonical_json({**json.loads(run_config("ablation", w.run, w.seed)),
                           **json.loads(stage_config("evaluation"))})


rule ablation_speed:
    input:
        policy=RESULTS + "/ablation/{run}/seed{seed}/policy.pt",
        reference=RESULTS + "/evaluate/map_direct_search.nc",
    output:
        RESULTS + "/ablation/{run}/seed{seed}/speed.nc",
    log:
        LOGS + "/ablation/{run}/seed{seed}_speed.log",
    benchmark:
        LOGS + "/ablation/{run}/seed{seed}_speed.benchmark.tsv",
    wildcard_constraints:
        seed=r"\d+",
    threads: 1
    params:
        config=speed_config,
        source=stage_source("training", "experiments.control_speed", "agents.policy"),
    shell:
        "{BUBBLEREP} policy speed --policy {input.policy} --reference {input.reference} --config-json "
        "{params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule learning_ablation:
    input:
        study_files("ablation", "log.nc") + study_files("ablation", "grid.nc") + study_files("ablation", "speed.nc"),
    output:
        csv=RESULTS + "/ablation/summary.csv",
        figure=figure_outputs("learning_ablation", "learning_ablation", "Training"),
    log:
        LOGS + "/learning_ablation.log",
    benchmark:
        LOGS + "/learning_ablation.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures", "ablation"),
        source=stage_source("ablation", "experiments.ablation", "plots.learning_ablation"),
        stem=lambda wildcards, output: os.path.splitext(output.figure[0])[0],
        results=RESULTS + "/ablation",
    shell:
        "{BUBBLEREP} ablation-summary --config-json {params.config:q} --results {params.results} "
        "--csv {output.csv} --figure {params.stem} > {log} 2>&1"
