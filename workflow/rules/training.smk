# Training jobs: one per (study, run, seed), for the sweep (results/.../train/), the learning
# ablation (results/.../ablation/) and the robust policy (results/.../robustness/). A job's params hold its own resolved config, so editing or
# adding one run retrains that run only; a killed job resumes from its last checkpoint.

# the sweep's runs trained once and shipped (sweep_statistics.runs_from: committed; docs "Sweep on many seeds")
COMMITTED_SEEDS = os.path.join(workflow.basedir, "docs", "sweep", "seeds")
STUDIES = {"train": SETTINGS.sweep, "ablation": SETTINGS.ablation, "robustness": SETTINGS.robustness}


def training_priority(w):
    """The case-study seeds first (every evaluation and velocity-map stage waits on them), then the robust
    policy (the robustness stage waits on it), then the rest of the sweep."""
    if w.study == "train" and w.run == SETTINGS.sweep.case_study:
        return 3
    return 2 if w.study == "robustness" else 1


def run_config(study, run, seed):
    """The resolved config of one training job, execution keys left out."""
    return canonical_json(results_only(STUDIES[study].run_config(results_only(config), run, int(seed))))


def study_files(study, name, runs=None):
    """RESULTS/{study}/{run}/seed{seed}/{name} of every job of a study (or of the given runs)."""
    runset = STUDIES[study]
    return [f"{RESULTS}/{study}/{run}/seed{seed}/{name}" for run in (runs or runset.runs) for seed in runset.seeds_of(run)]


rule train:
    output:
        log=RESULTS + "/{study}/{run}/seed{seed}/log.nc",
        policy=RESULTS + "/{study}/{run}/seed{seed}/policy.pt",
    log:
        LOGS + "/{study}/{run}/seed{seed}.log",
    benchmark:
        LOGS + "/{study}/{run}/seed{seed}.benchmark.tsv"
    wildcard_constraints:
        study="|".join(STUDIES),
        seed=r"\d+",
    threads: 1
    priority: training_priority
    params:
        config=lambda w: run_config(w.study, w.run, w.seed),
        source=stage_source("training", "agents.train", "agents.policy", "envs.vector_env"),
        checkpoint=lambda w: f"{RESULTS}/{w.study}/{w.run}/seed{w.seed}/checkpoint.pt",
    shell:
        "{BUBBLEREP} train --config-json {params.config:q} --log-out {output.log} --policy-out {output.policy} "
        "--checkpoint {params.checkpoint} --checkpoint-every {CHECKPOINT_EVERY} --resume-if-exists "
        "--threads {threads} > {log} 2>&1"


def policy_file(w):
    """The policy a score rule plays: the job's own, or for the sweep's committed runs the shipped one."""
    if w.study == "train" and SETTINGS.sweep_statistics.runs_from == "committed":
        return f"{COMMITTED_SEEDS}/{w.run}/seed{w.seed}/policy.pt"
    return f"{RESULTS}/{w.study}/{w.run}/seed{w.seed}/policy.pt"


# the exported policy of a job, scored: the final grid (the run set's eval_grid_points, eval_max_steps)
# and the speed of control (steps over the direct search's, the case study's cycles)
rule policy_grid:
    input:
        policy_file,
    output:
        RESULTS + "/{study}/{run}/seed{seed}/grid.nc",
    log:
        LOGS + "/{study}/{run}/seed{seed}_grid.log",
    benchmark:
        LOGS + "/{study}/{run}/seed{seed}_grid.benchmark.tsv",
    wildcard_constraints:
        study="ablation|train",
        seed=r"\d+",
    threads: 1
    params:
        config=lambda w: run_config(w.study, w.run, w.seed),
        source=stage_source("training", "experiments.evaluation_map", "controllers", "agents.policy"),
        points=lambda w: STUDIES[w.study].eval_grid_points,
        max_steps=lambda w: STUDIES[w.study].eval_max_steps,
    shell:
        "{BUBBLEREP} policy grid --policy {input} --config-json {params.config:q} --points {params.points} "
        "--max-steps {params.max_steps} --threads {threads} --out {output} > {log} 2>&1"


def speed_config(w):
    """A job's resolved config with the evaluation section (the case study, the map's step limit)."""
    return canonical_json({**json.loads(run_config(w.study, w.run, w.seed)), **json.loads(stage_config("evaluation"))})


rule policy_speed:
    input:
        policy=policy_file,
        reference=RESULTS + "/evaluate/map_direct_search.nc",
    output:
        RESULTS + "/{study}/{run}/seed{seed}/speed.nc",
    log:
        LOGS + "/{study}/{run}/seed{seed}_speed.log",
    benchmark:
        LOGS + "/{study}/{run}/seed{seed}_speed.benchmark.tsv",
    wildcard_constraints:
        study="ablation|train",
        seed=r"\d+",
    threads: 1
    params:
        config=speed_config,
        source=stage_source("training", "experiments.control_speed", "agents.policy"),
    shell:
        "{BUBBLEREP} policy speed --policy {input.policy} --reference {input.reference} --config-json "
        "{params.config:q} --threads {threads} --out {output} > {log} 2>&1"
