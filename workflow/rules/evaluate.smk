# Evaluation (paper Section 4): the controllers on the (x0, x_T) map (Fig. 5), the case study
# 0.05 -> 0.25 (Fig. 6, and the states of Fig. 7's points), the constant-push scan, and the
# comparison table. Every rule reads exactly the case-study policy file (rule case_study_policy),
# so retraining another run of the sweep reruns nothing here.

EVALUATE = RESULTS + "/evaluate"
CASE_POLICY = rules.case_study_policy.output.policy
CONTROLLERS = ("policy", "constant_push", "linear_feedback", "direct_search")


def controller_inputs(controller):
    """What a controller needs besides the config: the policy, or the push scan's fastest amplitude."""
    return {"policy": [CASE_POLICY], "constant_push": [EVALUATE + "/push_scan.nc"]}.get(controller, [])


def controller_args(inputs):
    names = {str(f): ("--policy" if str(f).endswith(".pt") else "--push-scan") for f in inputs}
    return " ".join(f"{flag} {path}" for path, flag in names.items())


rule push_scan:
    output:
        EVALUATE + "/push_scan.nc",
    log:
        LOGS + "/evaluate/push_scan.log",
    benchmark:
        LOGS + "/evaluate/push_scan.benchmark.tsv"
    threads: 2
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation", "constant_push"),
        source=stage_source("evaluate", "experiments.evaluation"),
    shell:
        "{BUBBLEREP} evaluate push-scan --config-json {params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule evaluation_map:
    input:
        lambda w: controller_inputs(w.controller),
    output:
        EVALUATE + "/map_{controller}.nc",
    log:
        LOGS + "/evaluate/map_{controller}.log",
    benchmark:
        LOGS + "/evaluate/map_{controller}.benchmark.tsv"
    wildcard_constraints:
        controller="|".join(CONTROLLERS),
    threads: 2
    params:
        config=lambda w: stage_config(*PHYSICS_SECTIONS, "solver", "env", "agent", "evaluation",
                                      *(["constant_push"] if w.controller == "constant_push" else [])),
        source=stage_source("evaluate", "experiments.evaluation", "experiments.evaluation_map"),
        inputs=lambda w, input: controller_args(input),
    shell:
        "{BUBBLEREP} evaluate map --controller {wildcards.controller} {params.inputs} --config-json "
        "{params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule case_study:
    input:
        policy=CASE_POLICY,
        push=rules.push_scan.output,
    output:
        EVALUATE + "/case_study.nc",
    log:
        LOGS + "/evaluate/case_study.log",
    benchmark:
        LOGS + "/evaluate/case_study.benchmark.tsv"
    threads: 2
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation", "constant_push"),
        source=stage_source("evaluate", "experiments.evaluation"),
    shell:
        "{BUBBLEREP} evaluate case-study --policy {input.policy} --push-scan {input.push} --config-json "
        "{params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule controllers_table:
    input:
        maps=expand(rules.evaluation_map.output, controller=CONTROLLERS),
        case=rules.case_study.output,
    output:
        csv=EVALUATE + "/controllers.csv",
        md=EVALUATE + "/controllers.md",
    log:
        LOGS + "/evaluate/controllers_table.log",
    benchmark:
        LOGS + "/evaluate/controllers_table.benchmark.tsv",
    threads: 1
    params:
        source=stage_source("evaluate", "experiments.comparison"),
    shell:
        "{BUBBLEREP} evaluate table --maps {input.maps} --case-study {input.case} --csv {output.csv} > {log} 2>&1"


rule linear_comparison:
    input:
        scan=rules.push_scan.output,
        push_map=EVALUATE + "/map_constant_push.nc",
        policy_map=EVALUATE + "/map_policy.nc",
        case=rules.case_study.output,
    output:
        EVALUATE + "/linear_vs_simulated.nc",
    log:
        LOGS + "/evaluate/linear_comparison.log",
    benchmark:
        LOGS + "/evaluate/linear_comparison.benchmark.tsv"
    threads: 1
    params:
        config=stage_config(*PHYSICS_SECTIONS),
        source=stage_source("evaluate", "experiments.linear_comparison"),
    shell:
        "{BUBBLEREP} evaluate linear-comparison --push-scan {input.scan} --push-map {input.push_map} "
        "--policy-map {input.policy_map} --case-study {input.case} --config-json {params.config:q} "
        "--out {output} > {log} 2>&1"


rule linear_vs_simulated:
    input:
        rules.linear_comparison.output,
    output:
        figure_outputs("linear_vs_simulated", "linear_vs_simulated", "Evaluation"),
    log:
        LOGS + "/linear_vs_simulated.log",
    benchmark:
        LOGS + "/linear_vs_simulated.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.linear_vs_simulated"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot linear_vs_simulated --input {input} --out {params.stem} --config-json {params.config:q} "
        "> {log} 2>&1"


rule fig5:
    input:
        expand(rules.evaluation_map.output, controller=CONTROLLERS),
    output:
        figure_outputs("fig5_evaluation_map", "fig5", "Evaluation"),
    log:
        LOGS + "/fig5.log",
    benchmark:
        LOGS + "/fig5.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.fig5"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot fig5 --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"


rule fig6:
    input:
        rules.case_study.output,
    output:
        figure_outputs("fig6_case_study", "fig6", "Evaluation"),
    log:
        LOGS + "/fig6.log",
    benchmark:
        LOGS + "/fig6.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.fig6"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot fig6 --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"


rule push_scan_figure:
    input:
        rules.push_scan.output,
    output:
        figure_outputs("push_scan", "push_scan", "Evaluation"),
    log:
        LOGS + "/push_scan_figure.log",
    benchmark:
        LOGS + "/push_scan_figure.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.push_scan"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot push_scan --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"
