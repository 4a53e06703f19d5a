# Robust control (the journal version's domain randomisation): the robust policy's training job
# (rule train, study "robustness"), then the nominal (case-study) and the robust policy under each
# perturbation of the robustness section, its table and figure. Target: robustness (in all).

ROBUSTNESS = SETTINGS.robustness
ROBUST_RUN = ROBUSTNESS.robust_run
ROBUST_POLICY = study_files("robustness", "policy.pt", [ROBUST_RUN])[0]


rule robustness_stage:
    message:
        "Robustness: the nominal and the robust policy under every perturbation"
    input:
        nominal=rules.case_study_policy.output.policy,
        robust=ROBUST_POLICY,
    output:
        nc=f"{RESULTS}/robustness/robustness.nc",
        csv=f"{RESULTS}/robustness/summary.csv",
    log:
        logs("robustness/robustness"),
    benchmark:
        benchmarks("robustness/robustness")
    threads: 2
    resources:
        mem_mb=MEM_MB["robustness"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "robustness"),
        source=stage_source("robustness", "experiments.robustness", "agents.policy"),
    shell:
        "{BUBBLEREP} robustness --nominal {input.nominal} --robust {input.robust} --config-json {params.config:q} "
        "--threads {threads} --out {output.nc} --csv {output.csv} > {log} 2>&1"


use rule fig1 as robustness with:
    message:
        "Figure: success under each perturbation, both policies"
    input:
        rules.robustness_stage.output.nc,
    output:
        figure_outputs("robustness", "robustness", "Robustness"),
    log:
        logs("robustness_figure"),
    benchmark:
        benchmarks("robustness_figure")
    params:
        **figure_params("robustness", "plots.robustness"),
