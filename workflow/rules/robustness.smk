# Robust control (the journal version's domain randomisation): the robust policy's training job
# (rule train, study "robustness"), then the nominal (case-study) and the robust policy under each
# perturbation of the robustness section, its table and figure. Target: robustness (in all).

ROBUSTNESS = SETTINGS.robustness
ROBUST_RUN = ROBUSTNESS.robust_run
ROBUST_POLICY = study_files("robustness", "policy.pt", [ROBUST_RUN])[0]


rule robustness_stage:
    input:
        nominal=rules.case_study_policy.output.policy,
        robust=ROBUST_POLICY,
    output:
        nc=RESULTS + "/robustness/robustness.nc",
        csv=RESULTS + "/robustness/summary.csv",
    log:
        LOGS + "/robustness/robustness.log",
    benchmark:
        LOGS + "/robustness/robustness.benchmark.tsv",
    threads: 2
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "robustness"),
        source=stage_source("robustness", "experiments.robustness", "agents.policy"),
    shell:
        "{BUBBLEREP} robustness --nominal {input.nominal} --robust {input.robust} --config-json {params.config:q} "
        "--threads {threads} --out {output.nc} --csv {output.csv} > {log} 2>&1"


rule robustness:
    input:
        rules.robustness_stage.output.nc,
    output:
        figure_outputs("robustness", "robustness", "Robustness"),
    log:
        LOGS + "/robustness_figure.log",
    benchmark:
        LOGS + "/robustness_figure.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.robustness"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot robustness --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"
