# The agents study (docs/results/agents.md): its variants' training jobs (rule train, study "agents") on the
# screening's seeds, scored against the paper's recipe by the plan's rule (target agents); then the chosen
# variant's (agents.chosen) every seed on the goals and its shipped seed (target agents_goals). Neither is in
# `all`: the study is beyond the paper, and its runs are shipped under docs/agents/runs.

AGENTS = SETTINGS.agents
# the recipe's seeds: the five-seed study's shipped tanh_256_256 runs (the plan's baseline, not trained again)
RECIPE_SEEDS = os.path.join(workflow.basedir, "docs", "sweep", "seeds", "tanh_256_256")


rule agents:
    message:
        "The agents study's screening: every variant's seeds against the recipe's, and the plan's pick"
    input:
        study_files("agents", "log.nc"),
    output:
        csv=f"{RESULTS}/agents/screening.csv",
        markdown=f"{RESULTS}/agents/screening.md",
        figure=figure_outputs("agents", "agents", "Agents"),
    log:
        logs("agents/screening"),
    benchmark:
        benchmarks("agents/screening")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config("sweep_statistics", "figures"),
        source=stage_source("agents", "experiments.agents.screening", "plots.agents"),
        stem=lambda wildcards, output: figure_stem(wildcards, output.figure),
        variants=" ".join(AGENTS.runs),
        seeds=" ".join(map(str, AGENTS.seeds)),
        not_candidates=f"--not-candidates {AGENTS.cross_check}" if AGENTS.cross_check else "",
    shell:
        "{BUBBLEREP} agents screening --study {RESULTS}/agents --recipe {RECIPE_SEEDS:q} "
        "--variants {params.variants} --seeds {params.seeds} {params.not_candidates} --config-json {params.config:q} "
        "--csv {output.csv} --markdown {output.markdown} --figure {params.stem} > {log} 2>&1"


def chosen_jobs(w):
    """The chosen variant's every seed (log, policy); without agents.chosen, a one-line error (only where asked)."""
    if not AGENTS.chosen:
        raise WorkflowError("agents.chosen is not set: the screening's pick names it (snakemake agents, "
                            "docs/results/agents.md)")
    return study_files("agents", "log.nc", [AGENTS.chosen]) + study_files("agents", "policy.pt", [AGENTS.chosen])


rule agents_policy:
    message:
        "The agents study's shipped seed of {AGENTS.chosen}: the seed whose selection ensemble does best"
    input:
        chosen_jobs,
    output:
        policy=f"{RESULTS}/agents/policy.pt",
        selection=f"{RESULTS}/agents/policy.json",
        ensembles=f"{RESULTS}/agents/chosen_seeds.nc",
    log:
        logs("agents/policy"),
    benchmark:
        benchmarks("agents/policy")
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation"),
        source=stage_source("agents", "experiments.evaluate.ensemble", "experiments.sweep.selection"),
    shell:
        "{BUBBLEREP} agents select --study {RESULTS}/agents --run {AGENTS.chosen} --config-json {params.config:q} "
        "--threads {threads} --ensembles {output.ensembles} --out {output.policy} > {log} 2>&1"


def goals_policies(w=None):
    """NAME=FILE of every policy the goals play: the chosen variant's seeds, and the paper's case-study policy."""
    chosen = {f"{AGENTS.chosen}_seed{seed}": f"{job_dir(f'{RESULTS}/agents', AGENTS.chosen, seed).as_posix()}/policy.pt"
              for seed in AGENTS.seeds_of(AGENTS.chosen)} if AGENTS.chosen else {}
    return {"recipe": rules.case_study_policy.output.policy, **chosen}


rule agents_goals:
    message:
        "The agents study's goals: the chosen variant's every seed and the case-study policy, through the portable "
        "inference"
    input:
        chosen=chosen_jobs,
        policies=list(goals_policies().values()),
        search_map=expand(rules.evaluation_map.output, controller="direct_search"),
        point1=expand(rules.velocity_map.output, point=1),
        shipped=rules.agents_policy.output.policy,
    output:
        markdown=f"{RESULTS}/agents/goals.md",
        csv=f"{RESULTS}/agents/goals.csv",
    log:
        logs("agents/goals"),
    benchmark:
        benchmarks("agents/goals")
    threads: 1
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation"),
        source=stage_source("agents", "experiments.agents.goals"),
        policies=" ".join(f"--policy {name}={path}" for name, path in goals_policies().items()),
        grid=f"--grid-points {AGENTS.eval_grid_points} --grid-steps {AGENTS.eval_max_steps}",
    shell:
        "{BUBBLEREP} agents goals {params.policies} {params.grid} --search-map {input.search_map} --velocity-map "
        "{input.point1} --shipped {input.shipped} --config-json {params.config:q} --markdown {output.markdown} "
        "--csv {output.csv} > {log} 2>&1"



rule agents_beside:
    message:
        "The agents study's pick beside the paper's agent: Figs. 6-7 redrawn (case-study ensembles, point 1)"
    input:
        paper=rules.case_study_policy.output.policy,
        shipped=rules.agents_policy.output.policy,
        point1=expand(rules.velocity_map.output, point=1),
    output:
        nc=f"{RESULTS}/agents/beside.nc",
        figure=figure_outputs("agents_beside", "agents_beside", "Agents"),
    log:
        logs("agents/beside"),
    benchmark:
        benchmarks("agents/beside")
    threads: 1
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation", "figures"),
        source=stage_source("agents", "experiments.agents.beside", "plots.agents_beside"),
        stem=lambda wildcards, output: figure_stem(wildcards, output.figure),
    shell:
        "{BUBBLEREP} agents beside --policy paper={input.paper} --policy {AGENTS.chosen}={input.shipped} "
        "--velocity-map {input.point1} --config-json {params.config:q} --out {output.nc} --figure {params.stem} "
        "> {log} 2>&1"
