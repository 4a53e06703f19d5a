# Figures: one rule per figure, NetCDF in, PNG and PDF out (targets fig1, fig2).


rule fig1:
    input:
        rules.linear_theory.output,
    output:
        figure_outputs("fig1_linear_theory", "fig1", "Physics"),
    log:
        LOGS + "/fig1.log",
    benchmark:
        LOGS + "/fig1.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.fig1"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot fig1 --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"


rule fig2:
    input:
        expand(rules.bifurcation.output[0], pa1=[pa1_tag(v) for v in SETTINGS.bifurcation.pa1_bar]),
    output:
        figure_outputs("fig2_bifurcation", "fig2", "Physics"),
    log:
        LOGS + "/fig2.log",
    benchmark:
        LOGS + "/fig2.benchmark.tsv",
    threads: 1
    params:
        config=stage_config("figures"),
        source=stage_source("figures", "plots.fig2"),
        stem=lambda wildcards, output: os.path.splitext(output[0])[0],
    shell:
        "{BUBBLEREP} plot fig2 --input {input} --out {params.stem} --config-json {params.config:q} > {log} 2>&1"
