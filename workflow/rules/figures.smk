# Figures: NetCDF in, PNG and PDF out, one rule per figure, all of one shape: `fig1` below is that shape,
# and every other `bubblerep plot` figure is `use rule fig1 as ... with:` its own input, output and params.

PLOT = "{BUBBLEREP} plot {params.figure} --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"


rule fig1:
    message:
        "Fig. 1: the linear theory"
    input:
        rules.linear_theory.output,
    output:
        figure_outputs("fig1_linear_theory", "fig1", "Physics"),
    log:
        logs("fig1"),
    benchmark:
        benchmarks("fig1")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        **figure_params("fig1", "plots.fig1"),
    shell:
        PLOT


use rule fig1 as fig2 with:
    message:
        "Fig. 2: the bifurcation diagrams"
    input:
        expand(rules.bifurcation.output[0], pa1=[pa1_tag(v) for v in SETTINGS.bifurcation.pa1_bar]),
    output:
        figure_outputs("fig2_bifurcation", "fig2", "Physics"),
    log:
        logs("fig2"),
    benchmark:
        benchmarks("fig2")
    params:
        **figure_params("fig2", "plots.fig2"),
