# The agents study (docs/results/agents.md): its variants' training jobs (rule train, study "agents") on the
# screening's seeds, scored against the paper's recipe by the plan's rule. Target: agents (not in `all`: it is
# beyond the paper, and its runs are shipped under docs/agents/runs).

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
