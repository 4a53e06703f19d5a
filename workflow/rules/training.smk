# Training jobs: one per (study, run, seed), for the sweep (results/.../train/), the learning
# ablation (results/.../ablation/) and the robust policy (results/.../robustness/). A job's params hold its own resolved config, so editing or
# adding one run retrains that run only; a killed job resumes from its last checkpoint.

from bubblerep.experiments.runs import expected_core_minutes

# the sweep's runs trained once and shipped (sweep_statistics.runs_from: committed; docs "Sweep on many seeds")
COMMITTED_SEEDS = os.path.join(workflow.basedir, "docs", "sweep", "seeds")
STUDIES = {"train": SETTINGS.sweep, "ablation": SETTINGS.ablation, "robustness": SETTINGS.robustness}


# minutes of the stages that wait on a study's jobs (the paper run's stage times): the case-study seeds feed
# the evaluation maps, the case study, the four velocity maps and the robustness stage; the robust and the
# universal policy, the robustness stage
WAITING_MINUTES = {"case_study": 20, "robustness": 4}


def training_priority(w):
    """Longest path first: the job's expected core-minutes and the stages that wait on it, so that the largest
    jobs do not start last (the paper run at 81a3cc6 lost about 14 minutes so)."""
    job = STUDIES[w.study].run_config(results_only(config), w.run, int(w.seed))
    case_study = w.study == "train" and w.run == SETTINGS.sweep.case_study
    waiting = WAITING_MINUTES["case_study"] if case_study else WAITING_MINUTES.get(w.study, 0)
    return round(expected_core_minutes(job) + waiting)


def training_runtime(w):
    """Minutes a cluster grants one training job: three times its expected core-minutes (a CPU twice as slow
    as the model's, and a margin), plus ten for the start."""
    job = STUDIES[w.study].run_config(results_only(config), w.run, int(w.seed))
    return round(3 * expected_core_minutes(job)) + 10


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
        runtime=training_runtime,
    priority: training_priority
    params:
        config=lambda w: run_config(w.study, w.run, w.seed),
        source=stage_source("training", "agents.train", "agents.policy", "envs.vector_env"),
        checkpoint=lambda w: f"{RESULTS}/{w.study}/{w.run}/seed{w.seed}/checkpoint.pt",
    shell:
        "{BUBBLEREP} train --config-json {params.config:q} --log-out {output.log} --policy-out {output.policy} "
        "--checkpoint {params.checkpoint} --checkpoint-every {CHECKPOINT_EVERY} --resume-if-exists "
        "--threads {threads} > {log} 2>&1"

