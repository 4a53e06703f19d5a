# The sweep on many seeds (docs "Sweep on many seeds"): every sweep network on every seed of
# sweep_statistics.seeds (rule train; a seed the sweep also trains is the same job), the case-study
# network's policies scored (rules policy_grid, policy_speed), then the verdicts and three figures.
# runs_from: committed reads the shipped runs under docs/sweep/seeds instead of training.
# Targets: sweep_statistics (not in `all`: 40 training jobs, about 410 core-minutes).

STATISTICS = SETTINGS.sweep_statistics
STATISTICS_RESULTS = f"{RESULTS}/sweep_statistics"
STATISTICS_FIGURES = ("fig3_seeds", "fig4_seeds", "improvement")


def statistics_runs():
    """The folder of the jobs' outputs and the training log's name in it."""
    if STATISTICS.runs_from == "committed":
        return COMMITTED_SEEDS, "episodes.nc"
    return SWEEP_RESULTS, "log.nc"


def statistics_inputs(wildcards):
    folder, log_name = statistics_runs()
    def job_file(root, run, seed, name):
        return f"{job_dir(root, run, seed).as_posix()}/{name}"

    case = (SWEEP_RESULTS, SWEEP.case_study)
    return {"logs": [job_file(folder, run, seed, log_name) for run in SWEEP.runs for seed in STATISTICS.seeds],
            "grids": [job_file(*case, seed, "grid.nc") for seed in STATISTICS.seeds],
            "speeds": [job_file(*case, seed, "speed.nc") for seed in STATISTICS.seeds],
            "selection": rules.case_study_policy.output.selection}


rule sweep_statistics_summary:
    message:
        "The sweep on many seeds: intervals, probabilities of improvement, verdicts"
    input:
        unpack(statistics_inputs),
    output:
        dataset=f"{STATISTICS_RESULTS}/statistics.nc",
        tables=[f"{STATISTICS_RESULTS}/{name}s.csv" for name in ("network", "comparison", "finding", "headline")],
        markdown=f"{STATISTICS_RESULTS}/statistics.md",
    log:
        logs("sweep_statistics"),
    benchmark:
        benchmarks("sweep_statistics")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "randomization", "agent", "training", "figures",
                            "sweep", "sweep_statistics"),
        source=stage_source("sweep_statistics", "experiments.sweep_statistics.summary"),
        runs=lambda w: statistics_runs()[0],
        log_name=lambda w: statistics_runs()[1],
        scores=f"{SWEEP_RESULTS}/{SWEEP.case_study}",
    shell:
        "{BUBBLEREP} sweep-statistics summary --config-json {params.config:q} --runs {params.runs:q} "
        "--log-name {params.log_name} --scores {params.scores} --selection {input.selection} "
        "--out {output.dataset} > {log} 2>&1"


rule sweep_statistics_figure:
    message:
        "Figure {wildcards.figure}: the sweep on many seeds"
    input:
        rules.sweep_statistics_summary.output.dataset,
    output:
        figure=[report(f"{FIGURES}/{{figure}}.png", caption=os.path.join(REPORT, "sweep_statistics.rst"),
                       category="Training"), f"{FIGURES}/{{figure}}.pdf"],
    log:
        logs("{figure}"),
    benchmark:
        benchmarks("{figure}")
    wildcard_constraints:
        figure="|".join(STATISTICS_FIGURES),
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config("figures", "sweep_statistics"),
        source=stage_source("sweep_statistics", "plots.sweep_statistics"),
        stem=figure_stem,
    shell:
        "{BUBBLEREP} sweep-statistics plot {wildcards.figure} --config-json {params.config:q} --input {input} "
        "--out {params.stem} > {log} 2>&1"


rule sweep_statistics:
    input:
        rules.sweep_statistics_summary.output,
        expand(rules.sweep_statistics_figure.output.figure, figure=STATISTICS_FIGURES),
