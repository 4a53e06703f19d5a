# Robust control (the journal version's domain randomisation) and universal control (the paper's
# outlook): the robust and the universal policy's training jobs (rule train, study "robustness"; the
# universal one observes R0), each run's best-evaluated seed chosen or the shipped policy taken (rule
# randomised_policy, robustness.{robust,universal}_policy), then the nominal (case-study), the robust
# and the universal policy under each perturbation of the robustness section, its table and figure.
# Target: robustness (in all). Then, per R0, the direct search on its own map and the policies on its
# cells, their table and the universal figure. Target: universal (not in all: docs "Universal control").

ROBUSTNESS = SETTINGS.robustness
UNIVERSAL_LOGS = randomised_run_logs("universal")
# the budget figure's logs: the universal run's, or with the shipped policy the seeds' per-episode parts shipped
# beside it (bubblerep policy episodes), so that the committed policy's figures need no training
UNIVERSAL_BUDGET_LOGS = (UNIVERSAL_LOGS if ROBUSTNESS.universal_policy == "trained" else
                         [os.path.join(workflow.basedir, "models", "universal_training", os.path.basename(
                             os.path.dirname(log)) + ".nc") for log in UNIVERSAL_LOGS])




rule robustness_stage:
    message:
        "Robustness: the nominal, the robust and the universal policy under every perturbation"
    input:
        nominal=rules.case_study_policy.output.policy,
        robust=ROBUST_POLICY,
        universal=UNIVERSAL_POLICY,
    output:
        nc=f"{RESULTS}/robustness/robustness.nc",
        csv=f"{RESULTS}/robustness/summary.csv",
        md=f"{RESULTS}/robustness/summary.md",
    log:
        logs("robustness/robustness"),
    benchmark:
        benchmarks("robustness/robustness")
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["robustness"],
        runtime=RUNTIME_MIN["robustness"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "robustness"),
        source=stage_source("robustness", "experiments.robustness.perturbed", "agents.policy"),
    shell:
        "{BUBBLEREP} robustness --nominal {input.nominal} --robust {input.robust} --universal {input.universal} "
        "--config-json {params.config:q} "
        "--threads {threads} --out {output.nc} --csv {output.csv} > {log} 2>&1"


use rule fig1 as robustness with:
    message:
        "Figure: success under each perturbation, the three policies"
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


# the radius study: R0 as the figures name it (54, 57.5) -> the policies that play there
RADII = {f"{r:g}": r for r in sorted({*ROBUSTNESS.search_radii_um, *ROBUSTNESS.wide_radii_um})}


def radius_policies(w):
    """The policies on the direct search's map at R0: all three in the training range, the universal one beyond."""
    names = ("nominal", "robust", "universal") if RADII[w.radius] in ROBUSTNESS.search_radii_um else ("universal",)
    files = {"nominal": rules.case_study_policy.output.policy, "robust": ROBUST_POLICY,
             "universal": UNIVERSAL_POLICY}
    return {name: files[name] for name in names}


rule radius_map:
    message:
        "Universal control at R0 = {wildcards.radius} um: the direct search on its map, the policies on its cells"
    input:
        unpack(radius_policies),
    output:
        f"{UNIVERSAL_RESULTS}/radius_{{radius}}um.nc",
    log:
        logs("universal/radius_{radius}um"),
    benchmark:
        benchmarks("universal/radius_{radius}um")
    wildcard_constraints:
        radius="|".join(map(re.escape, RADII)),
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["evaluate"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation", "robustness"),
        source=stage_source("robustness", "experiments.robustness.radius_study", "agents.policy"),
        policies=lambda w, input: " ".join(f"--policy {name}={path}" for name, path in input.items()),
    shell:
        "{BUBBLEREP} radius-study map --radius {wildcards.radius} {params.policies} --config-json {params.config:q} "
        "--threads {threads} --out {output} > {log} 2>&1"


rule radius_study:
    message:
        "Universal control: the table per R0 and the figure's dataset"
    input:
        maps=expand(rules.radius_map.output, radius=RADII),
        robustness=rules.robustness_stage.output.nc,
    output:
        nc=f"{UNIVERSAL_RESULTS}/universal.nc",
        csv=f"{UNIVERSAL_RESULTS}/radius_study.csv",
        md=f"{UNIVERSAL_RESULTS}/radius_study.md",
    log:
        logs("universal/radius_study"),
    benchmark:
        benchmarks("universal/radius_study")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config("robustness"),
        source=stage_source("robustness", "experiments.robustness.radius_study"),
    shell:
        "{BUBBLEREP} radius-study summary --maps {input.maps} --robustness {input.robustness} "
        "--config-json {params.config:q} --csv {output.csv} --out {output.nc} > {log} 2>&1"


use rule fig1 as universal_figure with:
    message:
        "Figure: universal control, success against R0, the policies and the direct search"
    input:
        rules.radius_study.output.nc,
    output:
        figure_outputs("universal", "universal", "Robustness"),
    log:
        logs("universal_figure"),
    benchmark:
        benchmarks("universal_figure")
    params:
        **figure_params("universal", "plots.universal"),


use rule fig1 as universal_velocity_figure with:
    message:
        "Figure: universal control, the one-step velocity maps from rest at each R0"
    input:
        expand(rules.radius_velocity_map.output, radius=SEARCH_RADII),
    output:
        figure_outputs("universal_velocity", "universal_velocity", "Robustness"),
    log:
        logs("universal_velocity_figure"),
    benchmark:
        benchmarks("universal_velocity_figure")
    params:
        **figure_params("universal_velocity", "plots.universal_velocity"),


use rule fig1 as universal_budget_figure with:
    message:
        "Figure: universal control's budget, success at each R0 against training steps"
    input:
        UNIVERSAL_BUDGET_LOGS,
    output:
        figure_outputs("universal_budget", "universal_budget", "Robustness"),
    log:
        logs("universal_budget_figure"),
    benchmark:
        benchmarks("universal_budget_figure")
    params:
        **figure_params("universal_budget", "plots.universal_budget"),


rule universal:
    input:
        rules.radius_study.output,
        rules.universal_figure.output,
        rules.universal_velocity_figure.output,
        rules.universal_budget_figure.output,
