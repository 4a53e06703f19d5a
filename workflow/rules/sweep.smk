# The training sweep (paper Section 3.1): summary table, Fig. 3, Fig. 4, and the case-study
# policy every later stage uses. Targets: fig3, fig4, sweep_summary, case_study_policy.

SWEEP = SETTINGS.sweep
SWEEP_RESULTS = RESULTS + "/train"
COMMITTED_POLICY = os.path.join(workflow.basedir, "models", "case_study_policy.pt")
SWEEP_FIGURES = {"fig3": "fig3_episodic_return", "fig4": "fig4_episode_length"}
# the sweep section as far as the case-study policy depends on it: its own run, seeds, choice
CASE_STUDY_SECTION = canonical_json({"sweep": {
    "runs": {SWEEP.case_study: SWEEP.runs[SWEEP.case_study]}, "seeds": list(SWEEP.seeds_of(SWEEP.case_study)),
    "case_study": SWEEP.case_study, "case_study_policy": SWEEP.case_study_policy}})


rule sweep_summary:
    input:
        study_files("train", "log.nc"),
    output:
        csv=SWEEP_RESULTS + "/summary.csv",
        md=SWEEP_RESULTS + "/summary.md",
    log:
        LOGS + "/sweep_summary.log",
    benchmark:
        LOGS + "/sweep_summary.benchmark.tsv"
    threads: 1
    params:
        config=stage_config("figures", "sweep"),
        source=stage_source("sweep", "experiments.sweep"),
    shell:
        "{BUBBLEREP} sweep summary --config-json {params.config:q} --results {SWEEP_RESULTS} --csv {output.csv} "
        "> {log} 2>&1"


rule sweep_figure:
    input:
        study_files("train", "log.nc"),
    output:
        figure=[report(f"{FIGURES}/{{figure}}.png", caption=os.path.join(REPORT, "sweep_figure.rst"),
                       category="Training"), f"{FIGURES}/{{figure}}.pdf"],
    log:
        LOGS + "/{figure}.log",
    benchmark:
        LOGS + "/{figure}.benchmark.tsv"
    wildcard_constraints:
        figure="|".join(SWEEP_FIGURES.values()),
    threads: 1
    params:
        config=stage_config("figures", "sweep"),
        source=lambda w: stage_source("sweep", "experiments.sweep", "plots." + w.figure.split("_")[0]),
        stem=lambda wildcards, output: os.path.splitext(output.figure[0])[0],
        name=lambda w: w.figure.split("_")[0],
    shell:
        "{BUBBLEREP} sweep plot {params.name} --config-json {params.config:q} --results {SWEEP_RESULTS} "
        "--out {params.stem} > {log} 2>&1"


rule fig3:
    input:
        expand(rules.sweep_figure.output.figure, figure=SWEEP_FIGURES["fig3"]),


rule fig4:
    input:
        expand(rules.sweep_figure.output.figure, figure=SWEEP_FIGURES["fig4"]),


rule case_study_policy:
    input:
        (study_files("train", "log.nc", [SWEEP.case_study]) + study_files("train", "policy.pt", [SWEEP.case_study])
         if SWEEP.case_study_policy == "trained" else COMMITTED_POLICY),
    output:
        policy=RESULTS + "/case_study/policy.pt",
        selection=RESULTS + "/case_study/policy.json",
    log:
        LOGS + "/case_study_policy.log",
    benchmark:
        LOGS + "/case_study_policy.benchmark.tsv",
    threads: 1
    params:
        config=CASE_STUDY_SECTION,
        source=stage_source("sweep", "experiments.sweep"),
    shell:
        "{BUBBLEREP} sweep case-study --config-json {params.config:q} --results {SWEEP_RESULTS} "
        "--committed {COMMITTED_POLICY:q} --out {output.policy} > {log} 2>&1"
