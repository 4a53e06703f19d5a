# Evaluation (paper Section 4): the controllers on the (x0, x_T) map (Fig. 5), the case study
# 0.05 -> 0.25 (Fig. 6, and the states of Fig. 7's points), the constant-push scan, the comparison
# table, linear theory against the simulation; and any training job's policy scored (policy_grid,
# policy_speed). The controllers' rules read exactly the case-study policy file (rule
# case_study_policy), so retraining another run of the sweep reruns nothing here.

EVALUATE = f"{RESULTS}/evaluate"
CASE_POLICY = rules.case_study_policy.output.policy
CONTROLLERS = ("policy", "constant_push", "linear_feedback", "direct_search")


rule push_scan:
    message:
        "Constant push on the case study: cycles to the target at every amplitude, both readings"
    output:
        f"{EVALUATE}/push_scan.nc",
    log:
        logs("evaluate/push_scan"),
    benchmark:
        benchmarks("evaluate/push_scan")
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation", "constant_push"),
        source=stage_source("evaluate", "experiments.evaluate.evaluation"),
    shell:
        "{BUBBLEREP} evaluate push-scan --config-json {params.config:q} --threads {threads} --out {output} > {log} 2>&1"


def controller_inputs(w):
    """What a controller reads besides the config, by its option's name: the policy, or the push scan."""
    return {"policy": {"policy": CASE_POLICY}, "constant_push": {"push_scan": rules.push_scan.output[0]}}.get(
        w.controller, {})


def input_options(w, input):
    """The named inputs as command-line options: ``push_scan`` -> ``--push-scan FILE``."""
    return " ".join(f"--{name.replace('_', '-')} {path}" for name, path in input.items())


rule evaluation_map:
    message:
        "Evaluation map of the {wildcards.controller} controller: one episode from every (x0, x_T)"
    input:
        unpack(controller_inputs),
    output:
        f"{EVALUATE}/map_{{controller}}.nc",
    log:
        logs("evaluate/map_{controller}"),
    benchmark:
        benchmarks("evaluate/map_{controller}")
    wildcard_constraints:
        controller="|".join(CONTROLLERS),
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=lambda w: stage_config(*PHYSICS_SECTIONS, "solver", "env", "agent", "evaluation",
                                      *(["constant_push"] if w.controller == "constant_push" else [])),
        source=stage_source("evaluate", "experiments.evaluate.evaluation", "experiments.evaluate.evaluation_map"),
        inputs=input_options,
    shell:
        "{BUBBLEREP} evaluate map --controller {wildcards.controller} {params.inputs} --config-json "
        "{params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule case_study:
    message:
        "The case study 0.05 -> 0.25: every controller, and Fig. 7's points"
    input:
        policy=CASE_POLICY,
        push=rules.push_scan.output,
    output:
        f"{EVALUATE}/case_study.nc",
    log:
        logs("evaluate/case_study"),
    benchmark:
        benchmarks("evaluate/case_study")
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation", "constant_push"),
        source=stage_source("evaluate", "experiments.evaluate.evaluation"),
    shell:
        "{BUBBLEREP} evaluate case-study --policy {input.policy} --push-scan {input.push} --config-json "
        "{params.config:q} --threads {threads} --out {output} > {log} 2>&1"


rule controllers_table:
    message:
        "The controllers compared: the maps, the case study, the speed of control"
    input:
        maps=expand(rules.evaluation_map.output, controller=CONTROLLERS),
        case=rules.case_study.output,
    output:
        csv=f"{EVALUATE}/controllers.csv",
        md=f"{EVALUATE}/controllers.md",
    log:
        logs("evaluate/controllers_table"),
    benchmark:
        benchmarks("evaluate/controllers_table")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        source=stage_source("evaluate", "experiments.evaluate.comparison"),
    shell:
        "{BUBBLEREP} evaluate table --maps {input.maps} --case-study {input.case} --csv {output.csv} > {log} 2>&1"


rule linear_comparison:
    message:
        "Linear theory against the simulation: the constant push's time, predicted and simulated"
    input:
        scan=rules.push_scan.output,
        push_map=expand(rules.evaluation_map.output, controller="constant_push"),
        policy_map=expand(rules.evaluation_map.output, controller="policy"),
        case=rules.case_study.output,
    output:
        f"{EVALUATE}/linear_vs_simulated.nc",
    log:
        logs("evaluate/linear_comparison"),
    benchmark:
        benchmarks("evaluate/linear_comparison")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config(*PHYSICS_SECTIONS),
        source=stage_source("evaluate", "experiments.evaluate.linear_comparison"),
    shell:
        "{BUBBLEREP} evaluate linear-comparison --push-scan {input.scan} --push-map {input.push_map} "
        "--policy-map {input.policy_map} --case-study {input.case} --config-json {params.config:q} "
        "--out {output} > {log} 2>&1"


use rule fig1 as linear_vs_simulated with:
    message:
        "Figure: the constant push's time, linear theory against the simulation"
    input:
        rules.linear_comparison.output,
    output:
        figure_outputs("linear_vs_simulated", "linear_vs_simulated", "Evaluation"),
    log:
        logs("linear_vs_simulated"),
    benchmark:
        benchmarks("linear_vs_simulated")
    params:
        **figure_params("linear_vs_simulated", "plots.linear_vs_simulated"),


use rule fig1 as fig5 with:
    message:
        "Fig. 5: steps to the target over (x0, x_T), every controller"
    input:
        expand(rules.evaluation_map.output, controller=CONTROLLERS),
    output:
        figure_outputs("fig5_evaluation_map", "fig5", "Evaluation"),
    log:
        logs("fig5"),
    benchmark:
        benchmarks("fig5")
    params:
        **figure_params("fig5", "plots.fig5"),


use rule fig1 as fig6 with:
    message:
        "Fig. 6: the case study"
    input:
        rules.case_study.output,
    output:
        figure_outputs("fig6_case_study", "fig6", "Evaluation"),
    log:
        logs("fig6"),
    benchmark:
        benchmarks("fig6")
    params:
        **figure_params("fig6", "plots.fig6"),


use rule fig1 as push_scan_figure with:
    message:
        "Figure: the constant push, cycles against amplitude"
    input:
        rules.push_scan.output,
    output:
        figure_outputs("push_scan", "push_scan", "Evaluation"),
    log:
        logs("push_scan_figure"),
    benchmark:
        benchmarks("push_scan_figure")
    params:
        **figure_params("push_scan", "plots.push_scan"),


def policy_file(w):
    """The policy a score rule plays: the job's own, or for the sweep's shipped runs the shipped one."""
    if w.study == "train" and SETTINGS.sweep_statistics.runs_from == "committed":
        return f"{job_dir(COMMITTED_SEEDS, w.run, w.seed).as_posix()}/policy.pt"
    return f"{job_dir(f'{RESULTS}/{w.study}', w.run, w.seed).as_posix()}/policy.pt"


# a training job's exported policy, scored: the final grid (its run set's eval_grid_points, eval_max_steps)
# and the speed of control (steps over the direct search's, the case study's cycles)
rule policy_grid:
    message:
        "Final grid of {wildcards.study}/{wildcards.run}, seed {wildcards.seed}: the policy from every (x0, x_T)"
    input:
        policy_file,
    output:
        f"{JOB_DIR}/grid.nc",
    log:
        logs("{study}/{run}/seed{seed}_grid"),
    benchmark:
        benchmarks("{study}/{run}/seed{seed}_grid")
    wildcard_constraints:
        study="ablation|train",
        seed=r"\d+",
    threads: 1
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=lambda w: run_config(w.study, w.run, w.seed),
        source=stage_source("evaluate", "experiments.evaluate.evaluation_map", "controllers", "agents.policy"),
        points=lambda w: STUDIES[w.study].eval_grid_points,
        max_steps=lambda w: STUDIES[w.study].eval_max_steps,
    shell:
        "{BUBBLEREP} evaluate policy-grid --policy {input} --config-json {params.config:q} --points {params.points} "
        "--max-steps {params.max_steps} --threads {threads} --out {output} > {log} 2>&1"


def speed_config(w):
    """A job's resolved config with the evaluation section (the case study, the map's step limit)."""
    return canonical_json({**json.loads(run_config(w.study, w.run, w.seed)), **json.loads(stage_config("evaluation"))})


rule policy_speed:
    message:
        "Speed of control of {wildcards.study}/{wildcards.run}, seed {wildcards.seed}: against the direct search"
    input:
        policy=policy_file,
        reference=expand(rules.evaluation_map.output, controller="direct_search"),
    output:
        f"{JOB_DIR}/speed.nc",
    log:
        logs("{study}/{run}/seed{seed}_speed"),
    benchmark:
        benchmarks("{study}/{run}/seed{seed}_speed")
    wildcard_constraints:
        study="ablation|train",
        seed=r"\d+",
    threads: 1
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=speed_config,
        source=stage_source("evaluate", "experiments.evaluate.control_speed", "agents.policy"),
    shell:
        "{BUBBLEREP} evaluate policy-speed --policy {input.policy} --reference {input.reference} --config-json "
        "{params.config:q} --threads {threads} --out {output} > {log} 2>&1"
