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
    message:
        "Training {wildcards.study}/{wildcards.run}, seed {wildcards.seed} (DDPG; resumes from its checkpoint)"
    output:
        log=f"{RESULTS}/{{study}}/{{run}}/seed{{seed}}/log.nc",
        policy=f"{RESULTS}/{{study}}/{{run}}/seed{{seed}}/policy.pt",
    log:
        logs("{study}/{run}/seed{seed}"),
    benchmark:
        benchmarks("{study}/{run}/seed{seed}")
    wildcard_constraints:
        study="|".join(STUDIES),
        seed=r"\d+",
    threads: 1
    resources:
        mem_mb=MEM_MB["train"],
    priority: training_priority
    params:
        config=lambda w: run_config(w.study, w.run, w.seed),
        source=stage_source("training", "agents.train", "agents.policy", "envs.vector_env"),
        checkpoint=lambda w: f"{RESULTS}/{w.study}/{w.run}/seed{w.seed}/checkpoint.pt",
    shell:
        "{BUBBLEREP} train --config-json {params.config:q} --log-out {output.log} --policy-out {output.policy} "
        "--checkpoint {params.checkpoint} --checkpoint-every {CHECKPOINT_EVERY} --resume-if-exists "
        "--threads {threads} > {log} 2>&1"

