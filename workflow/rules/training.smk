# Training jobs: one per (study, run, seed), for the sweep (results/.../train/), the learning
# ablation (results/.../ablation/), the robust and universal policies (results/.../robustness/), the agents
# study (results/.../agents/) and the two-bubble controllers (results/.../two_bubbles/, on the pair's env). A job's params hold its own resolved config, so editing or adding one run
# retrains that run only; a killed job resumes from its last checkpoint. Then each randomised run's policy
# chosen among its seeds.

from bubblerep.experiments.training.jobs import job_dir
from bubblerep.experiments.training.runs import expected_core_minutes

# the sweep's runs trained once and shipped (sweep_statistics.runs_from: committed; docs "Sweep on many seeds")
COMMITTED_SEEDS = os.path.join(workflow.basedir, "docs", "sweep", "seeds")
STUDIES = {"train": SETTINGS.sweep, "ablation": SETTINGS.ablation, "robustness": SETTINGS.robustness,
           "agents": SETTINGS.agents, "two_bubbles": SETTINGS.two_bubbles_study}
PAIR_STUDIES = ("two_bubbles",)  # trained on bubblerep/TwoBubblePosition-v0 (bubblerep train --two-bubbles)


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
    return [f"{job_dir(f'{RESULTS}/{study}', run, seed).as_posix()}/{name}" for run in (runs or runset.runs)
            for seed in runset.seeds_of(run)]


# a job's folder, the wildcards' pattern (bubblerep.experiments.training.jobs.job_dir: the CLI and publish use it too)
JOB_DIR = job_dir(f"{RESULTS}/{{study}}", "{run}", "{seed}").as_posix()


def demonstrations_input(w):
    """A job's demonstrations (its run's, one file for every seed), where its config asks for them."""
    job = STUDIES[w.study].run_config(results_only(config), w.run, int(w.seed))
    if job.get("training", {}).get("demonstrations", "none") == "none":
        return []
    return [f"{RESULTS}/{w.study}/{w.run}/demonstrations.nc"]


rule demonstrations:
    message:
        "The direct search's demonstrations for {wildcards.study}/{wildcards.run}"
    output:
        f"{RESULTS}/{{study}}/{{run}}/demonstrations.nc",
    log:
        logs("{study}/{run}/demonstrations"),
    benchmark:
        benchmarks("{study}/{run}/demonstrations")
    wildcard_constraints:
        study="|".join(STUDIES),
    threads: 2
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"] * 4,
    params:
        # the run's own physics, env and demonstration keys (its first seed's config: they do not depend on the seed)
        config=lambda w: run_config(w.study, w.run, STUDIES[w.study].seeds_of(w.run)[0]),
        source=stage_source("training", "experiments.training.demonstrations", "controllers"),
    shell:
        "{BUBBLEREP} demonstrations --config-json {params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule train:
    message:
        "Training {wildcards.study}/{wildcards.run}, seed {wildcards.seed} (resumes from its checkpoint)"
    input:
        demonstrations=demonstrations_input,
    output:
        log=f"{JOB_DIR}/log.nc",
        policy=f"{JOB_DIR}/policy.pt",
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
        source=stage_source("training", "agents.train", "agents.sb3_train", "agents.policy", "envs.vector_env",
                            "envs.two_bubble_env"),
        checkpoint=lambda w: f"{job_dir(f'{RESULTS}/{w.study}', w.run, w.seed).as_posix()}/checkpoint.pt",
        demonstrations=lambda w, input: f"--demonstrations {input.demonstrations}" if input.demonstrations else "",
        pair=lambda w: "--two-bubbles" if w.study in PAIR_STUDIES else "",
    shell:
        "{BUBBLEREP} train --config-json {params.config:q} {params.pair} {params.demonstrations} "
        "--log-out {output.log} "
        "--policy-out {output.policy} "
        "--checkpoint {params.checkpoint} --checkpoint-every {CHECKPOINT_EVERY} --resume-if-exists "
        "--threads {threads} > {log} 2>&1"


# the policies trained under randomisation (robustness.smk plays them): each run's best-evaluated seed, or the
# shipped policy
UNIVERSAL_RESULTS = f"{RESULTS}/universal"
# name -> (its run, trained or committed: models/{name}_policy.pt)
RANDOMISED = {"robust": (SETTINGS.robustness.robust_run, SETTINGS.robustness.robust_policy),
              "universal": (SETTINGS.robustness.universal_run, SETTINGS.robustness.universal_policy)}


def randomised_run_logs(name):
    """The training logs of the run behind the robust or the universal policy (one per seed)."""
    return study_files("robustness", "log.nc", [RANDOMISED[name][0]])


def committed_model(name):
    return os.path.join(workflow.basedir, "models", f"{name}_policy.pt")


def randomised_policy_inputs(w):
    run, source = RANDOMISED[w.name]
    if source == "committed":
        return [committed_model(w.name)]
    return randomised_run_logs(w.name) + study_files("robustness", "policy.pt", [run])


def randomised_policy_source(w):
    if RANDOMISED[w.name][1] == "committed":
        return f"--committed {committed_model(w.name)}"
    return "--log " + " ".join(randomised_run_logs(w.name))


rule randomised_policy:
    message:
        "The {wildcards.name} policy: the best-evaluated seed of its run, or the shipped one"
    input:
        randomised_policy_inputs,
    output:
        policy=f"{RESULTS}/{{name}}/policy.pt",
        selection=f"{RESULTS}/{{name}}/policy.json",
    log:
        logs("{name}/policy"),
    benchmark:
        benchmarks("{name}/policy")
    wildcard_constraints:
        name="|".join(RANDOMISED),
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        run=lambda w: RANDOMISED[w.name][0],
        chosen_from=randomised_policy_source,
        source=stage_source("training", "experiments.training.selection"),
    shell:
        "{BUBBLEREP} policy select --run {params.run} {params.chosen_from} --out {output.policy} > {log} 2>&1"


ROBUST_POLICY = expand(rules.randomised_policy.output.policy, name="robust")[0]
UNIVERSAL_POLICY = expand(rules.randomised_policy.output.policy, name="universal")[0]
