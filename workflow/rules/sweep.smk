# The training sweep (paper Section 3.1): summary table, Fig. 3, Fig. 4, and the case-study
# policy every later stage uses. Targets: fig3, fig4, sweep_summary, case_study_policy.

from snakemake.exceptions import WorkflowError

SWEEP = SETTINGS.sweep
SWEEP_RESULTS = f"{RESULTS}/train"
COMMITTED_POLICY = os.path.join(workflow.basedir, "models", "case_study_policy.pt")
SWEEP_FIGURES = {"fig3": "fig3_episodic_return", "fig4": "fig4_episode_length"}
# the sweep section as far as the case-study policy depends on it: its own run, seeds, choice
CASE_STUDY_SECTION = canonical_json({"sweep": {
    "runs": {SWEEP.case_study: SWEEP.runs[SWEEP.case_study]}, "seeds": list(SWEEP.seeds_of(SWEEP.case_study)),
    "case_study": SWEEP.case_study, "case_study_policy": SWEEP.case_study_policy}})


rule sweep_summary:
    message:
        "The sweep's table: per network the final EMA return and length, late success, cost, the finding"
    input:
        study_files("train", "log.nc"),
    output:
        csv=f"{SWEEP_RESULTS}/summary.csv",
        md=f"{SWEEP_RESULTS}/summary.md",
    log:
        logs("sweep_summary"),
    benchmark:
        benchmarks("sweep_summary")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config("figures", "sweep"),
        source=stage_source("sweep", "experiments.sweep.summary"),
        results=SWEEP_RESULTS,
    shell:
        "{BUBBLEREP} sweep summary --config-json {params.config:q} --results {params.results} --csv {output.csv} "
        "> {log} 2>&1"


rule sweep_figure:
    message:
        "Figure {wildcards.figure}: the sweep's learning curves, one seed per network as the paper drew them"
    input:
        study_files("train", "log.nc"),
    output:
        figure=[report(f"{FIGURES}/{{figure}}.png", caption=os.path.join(REPORT, "sweep_figure.rst"),
                       category="Training"), f"{FIGURES}/{{figure}}.pdf"],
    log:
        logs("{figure}"),
    benchmark:
        benchmarks("{figure}")
    wildcard_constraints:
        figure="|".join(SWEEP_FIGURES.values()),
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config("figures", "sweep"),
        source=lambda w: stage_source("sweep", "experiments.sweep.summary", f"plots.{w.figure.split('_')[0]}"),
        stem=figure_stem,
        name=lambda w: w.figure.split("_")[0],
        results=SWEEP_RESULTS,
    shell:
        "{BUBBLEREP} sweep plot {params.name} --config-json {params.config:q} --results {params.results} "
        "--out {params.stem} > {log} 2>&1"


rule fig3:
    input:
        expand(rules.sweep_figure.output.figure, figure=SWEEP_FIGURES["fig3"]),


rule fig4:
    input:
        expand(rules.sweep_figure.output.figure, figure=SWEEP_FIGURES["fig4"]),


def seed_policies():
    """The case-study network's policy of every seed: the sweep's, or with the shipped policy the shipped seeds'."""
    if SWEEP.case_study_policy == "trained":
        return study_files("train", "policy.pt", [SWEEP.case_study])
    shipped = [os.path.join(workflow.basedir, "models", f"case_study_seed{seed}.pt")
               for seed in SWEEP.seeds_of(SWEEP.case_study)]
    missing = [path for path in shipped if not os.path.isfile(path)]
    if missing:
        raise WorkflowError(f"sweep.case_study_policy: committed needs each seed's shipped policy; missing {missing}")
    return shipped


rule case_study_seeds:
    message:
        "Every seed of {SWEEP.case_study} as an ensemble: on the selection episode and on the case study"
    input:
        seed_policies(),
    output:
        f"{RESULTS}/evaluate/case_study_seeds.nc",
    log:
        logs("evaluate/case_study_seeds"),
    benchmark:
        benchmarks("evaluate/case_study_seeds")
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation"),
        source=stage_source("sweep", "experiments.evaluate.ensemble"),
        seeds=" ".join(str(seed) for seed in SWEEP.seeds_of(SWEEP.case_study)),
    shell:
        "{BUBBLEREP} sweep seeds --policies {input} --seeds {params.seeds} --config-json {params.config:q} "
        "--threads {threads} --out {output} > {log} 2>&1"


rule case_study_policy:
    message:
        "The case-study policy: the seed of {SWEEP.case_study} whose selection ensemble does best, or the shipped one"
    input:
        (study_files("train", "log.nc", [SWEEP.case_study]) + study_files("train", "policy.pt", [SWEEP.case_study])
         + rules.case_study_seeds.output if SWEEP.case_study_policy == "trained" else COMMITTED_POLICY),
    output:
        policy=f"{RESULTS}/case_study/policy.pt",
        selection=f"{RESULTS}/case_study/policy.json",
    log:
        logs("case_study_policy"),
    benchmark:
        benchmarks("case_study_policy")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=CASE_STUDY_SECTION,
        source=stage_source("sweep", "experiments.sweep.selection"),
        results=SWEEP_RESULTS,
    shell:
        "{BUBBLEREP} sweep case-study --config-json {params.config:q} --results {params.results} "
        "--committed {COMMITTED_POLICY:q} --seeds {rules.case_study_seeds.output} --out {output.policy} > {log} 2>&1"
