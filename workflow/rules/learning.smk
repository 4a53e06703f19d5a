# The learning ablation (README "Learning"): one training job per (run, seed), the exported
# policy played on the final grid, then the summary table and the learning-curve figure.
# Target: learning_ablation (not in `all`: it is the evidence for the recipe in `agent`/`training`).

ABLATION = SETTINGS.ablation


def run_config(run, seed):
    """The resolved config of one ablation job, execution keys left out."""
    return canonical_json(results_only(ABLATION.run_config(results_only(config), run, int(seed))))


rule ablation_train:
    output:
        log=RESULTS + "/ablation/{run}/seed{seed}/log.nc",
        policy=RESULTS + "/ablation/{run}/seed{seed}/policy.pt",
    log:
        LOGS + "/ablation/{run}/seed{seed}.log",
    wildcard_constraints:
        seed=r"\d+",
    threads: 1
    params:
        config=lambda w: run_config(w.run, w.seed),
        source=stage_source("agents.train", "agents.policy", "envs.vector_env"),
        checkpoint=lambda w: f"{RESULTS}/ablation/{w.run}/seed{w.seed}/checkpoint.pt",
    shell:
        "{BUBBLEREP} train --config-json {params.config:q} --log-out {output.log} --policy-out {output.policy} "
        "--checkpoint {params.checkpoint} --checkpoint-every {CHECKPOINT_EVERY} --resume-if-exists "
        "--threads {threads} --no-progress > {log} 2>&1"


rule ablation_grid:
    input:
        rules.ablation_train.output.policy,
    output:
        RESULTS + "/ablation/{run}/seed{seed}/grid.nc",
    log:
        LOGS + "/ablation/{run}/seed{seed}_grid.log",
    wildcard_constraints:
        seed=r"\d+",
    threads: 1
    params:
        config=lambda w: run_config(w.run, w.seed),
        source=stage_source("experiments.policy_grid", "agents.policy"),
        points=ABLATION.eval_grid_points,
        max_steps=ABLATION.eval_max_steps,
    shell:
        "{BUBBLEREP} policy grid --policy {input} --config-json {params.config:q} --points {params.points} "
        "--max-steps {params.max_steps} --threads {threads} --out {output} > {log} 2>&1"


rule learning_ablation:
    input:
        [f"{RESULTS}/ablation/{run}/seed{seed}/{name}" for run, seed in ABLATION.jobs() for name in ("log.nc", "grid.nc")],
    output:
        csv=RESULTS + "/ablation/summary.csv",
        figure=figure_outputs("learning_ablation"),
    log:
        LOGS + "/learning_ablation.log",
    threads: 1
    params:
        config=stage_config("figures", "ablation"),
        source=stage_source("experiments.ablation", "plots.learning_ablation"),
        stem=lambda wildcards, output: os.path.splitext(output.figure[0])[0],
        results=RESULTS + "/ablation",
    shell:
        "{BUBBLEREP} ablation-summary --config-json {params.config:q} --results {params.results} "
        "--csv {output.csv} --figure {params.stem} > {log} 2>&1"
