# Velocity maps (Fig. 7): from each case-study point, one environment step at every (PA0, PA1)
# of the grid, on CPU threads or on a CUDA GPU (velocity_map.backend; auto picks). A CUDA job
# declares resources gpu=1, so a GPU machine or a cluster profile schedules it right.

from bubblerep.experiments.velocity_map import resolve_backend

MAPS = RESULTS + "/velocity_maps"
MAP_BACKEND = resolve_backend(SETTINGS.velocity_map.backend)
N_POINTS = len(SETTINGS.evaluation.case_points_at_steps)


rule velocity_map:
    input:
        rules.case_study.output,
    output:
        MAPS + "/point{point}.nc",
    log:
        LOGS + "/velocity_maps/point{point}.log",
    benchmark:
        LOGS + "/velocity_maps/point{point}.benchmark.tsv"
    wildcard_constraints:
        point=r"\d+",
    threads: 2
    resources:
        gpu=1 if MAP_BACKEND == "cuda" else 0,
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "velocity_map"),
        source=stage_source("velocity_maps", "experiments.velocity_map", "solvers.cuda"),
    shell:
        "{BUBBLEREP} velocity-map --case-study {input} --point {wildcards.point} --config-json {params.config:q} "
        "--backend {MAP_BACKEND} "
        "--threads {threads} --out {output} > {log} 2>&1"


rule velocity_summary:
    input:
        expand(rules.velocity_map.output, point=range(1, N_POINTS + 1)),
    output:
        MAPS + "/summary.csv",
    log:
        LOGS + "/velocity_maps/summary.log",
    benchmark:
        LOGS + "/velocity_maps/summary.benchmark.tsv",
    threads: 1
    params:
        source=stage_source("velocity_maps", "experiments.velocity_map"),
    shell:
        "{BUBBLEREP} velocity-summary --maps {input} --csv {output} > {log} 2>&1"


rule fig7:
    input:
        expand(rules.velocity_map.output, point=range(1, N_POINTS + 1)),
    output:
        figure_outputs("fig7_velocity_maps", "fig7", "Velocity maps"),
    log:
        LOGS + "/fig7.log",
    benchmark:
        LOGS + "/fig7.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.fig7"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot fig7 --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"
