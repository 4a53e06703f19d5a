# Velocity maps (Fig. 7): from each case-study point, one environment step at every (PA0, PA1)
# of the grid, on CPU threads or on a CUDA GPU (velocity_map.backend; auto picks). A CUDA job
# declares resources gpu=1, so a GPU machine or a cluster profile schedules it right.

from bubblerep.experiments.maps.velocity_map import resolve_backend

MAPS = f"{RESULTS}/velocity_maps"
MAP_BACKEND = resolve_backend(SETTINGS.velocity_map.backend)
N_POINTS = len(SETTINGS.evaluation.case_points_at_steps)


rule velocity_map:
    message:
        "Velocity map from point {wildcards.point}: one step at every (PA0, PA1) ({MAP_BACKEND})"
    input:
        rules.case_study.output,
    output:
        f"{MAPS}/point{{point}}.nc",
    log:
        logs("velocity_maps/point{point}"),
    benchmark:
        benchmarks("velocity_maps/point{point}")
    wildcard_constraints:
        point=r"\d+",
    threads: stage_threads(2)
    resources:
        gpu=1 if MAP_BACKEND == "cuda" else 0,
        mem_mb=MEM_MB["velocity_map"],
        runtime=RUNTIME_MIN["velocity_map"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "velocity_map"),
        source=stage_source("maps", "experiments.maps.velocity_map", "solvers.cuda"),
    shell:
        "{BUBBLEREP} velocity-map --case-study {input} --point {wildcards.point} --config-json {params.config:q} "
        "--backend {MAP_BACKEND} "
        "--threads {threads} --out {output} > {log} 2>&1"


rule velocity_ensemble:
    message:
        "Velocity maps at points 2 onward of the case-study ensemble's members: the optimum as a distribution"
    input:
        rules.case_study.output,
    output:
        f"{MAPS}/ensemble.nc",
    log:
        logs("velocity_maps/ensemble"),
    benchmark:
        benchmarks("velocity_maps/ensemble")
    threads: stage_threads(2)
    # longest first, as the training jobs (training_priority: expected core-minutes): its 30 core-minutes on one
    # thread started 23 minutes after its input, behind the four maps, and ran alone for the run's last 10
    priority: 30
    resources:
        gpu=1 if MAP_BACKEND == "cuda" else 0,
        mem_mb=MEM_MB["velocity_map"],
        runtime=RUNTIME_MIN["velocity_map"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "velocity_map"),
        source=stage_source("maps", "experiments.maps.velocity_map", "solvers.cuda"),
    shell:
        "{BUBBLEREP} velocity-ensemble --case-study {input} --config-json {params.config:q} --threads {threads} "
        "--no-progress --out {output} > {log} 2>&1"


rule velocity_summary:
    message:
        "The agent against the velocity maps' optimum, point by point"
    input:
        expand(rules.velocity_map.output, point=range(1, N_POINTS + 1)),
    output:
        csv=f"{MAPS}/summary.csv",
        md=f"{MAPS}/summary.md",
    log:
        logs("velocity_maps/summary"),
    benchmark:
        benchmarks("velocity_maps/summary")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        source=stage_source("maps", "experiments.maps.velocity_map"),
    shell:
        "{BUBBLEREP} velocity-summary --maps {input} --csv {output.csv} > {log} 2>&1"


use rule fig1 as fig7 with:
    message:
        "Fig. 7: the velocity maps at the case study's points"
    input:
        expand(rules.velocity_map.output, point=range(1, N_POINTS + 1)),
    output:
        figure_outputs("fig7_velocity_maps", "fig7", "Velocity maps"),
    log:
        logs("fig7"),
    benchmark:
        benchmarks("fig7")
    params:
        **figure_params("fig7", "plots.fig7"),


# The predictability horizon (docs "Chaos and reproducibility"): how one step grows a 1e-9 lambda0 shift,
# over the action box from rest and along the case study, and the two integrators from point 2.
rule chaos:
    message:
        "The predictability horizon: the growth of a tiny shift over one step, and the two integrators"
    input:
        case=rules.case_study.output,
        policy=CASE_POLICY,
    output:
        f"{RESULTS}/chaos/chaos.nc",
    log:
        logs("chaos/chaos"),
    benchmark:
        benchmarks("chaos/chaos")
    threads: stage_threads(2)
    resources:
        gpu=1 if MAP_BACKEND == "cuda" else 0,
        mem_mb=MEM_MB["velocity_map"],
        runtime=RUNTIME_MIN["velocity_map"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "velocity_map", "chaos"),
        source=stage_source("maps", "experiments.maps.chaos", "solvers.cuda", "agents.policy"),
    shell:
        "{BUBBLEREP} chaos --case-study {input.case} --policy {input.policy} --config-json {params.config:q} "
        "--backend {MAP_BACKEND} "
        "--threads {threads} --no-progress --out {output} > {log} 2>&1"


use rule fig1 as chaos_figure with:
    message:
        "Figure: the predictability horizon"
    input:
        rules.chaos.output,
    output:
        figure_outputs("chaos", "chaos", "Velocity maps"),
    log:
        logs("chaos_figure"),
    benchmark:
        benchmarks("chaos_figure")
    params:
        **figure_params("chaos", "plots.chaos"),


# the one-step velocity maps from rest at the case study's start, at each R0 of the training range
SEARCH_RADII = [f"{r:g}" for r in SETTINGS.robustness.search_radii_um]


rule radius_velocity_map:
    message:
        "Universal control at R0 = {wildcards.radius} um: one step from rest at every (PA0, PA1)"
    input:
        UNIVERSAL_POLICY,
    output:
        f"{UNIVERSAL_RESULTS}/velocity_{{radius}}um.nc",
    log:
        logs("universal/velocity_{radius}um"),
    benchmark:
        benchmarks("universal/velocity_{radius}um")
    wildcard_constraints:
        radius="|".join(map(re.escape, SEARCH_RADII)),
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["velocity_map"],
        runtime=RUNTIME_MIN["velocity_map"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "evaluation", "velocity_map"),
        source=stage_source("maps", "experiments.maps.velocity_map", "agents.policy"),
        x0=SETTINGS.evaluation.case_x0_over_lambda,
    shell:
        "{BUBBLEREP} velocity-map --from-rest {params.x0} --policy {input} --radius {wildcards.radius} "
        "--config-json {params.config:q} --threads {threads} --no-progress --out {output} > {log} 2>&1"
