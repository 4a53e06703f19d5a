# Two coupled bubbles (docs/model.md, bubblerep/TwoBubblePosition-v0): the task's fixed sample of (start, target)
# configurations and the direct search played on it, the reference a learned controller is judged against; the
# drift against the separation (the coupling's check against linear theory, its figure).
# Target: two_bubbles (not in `all`: beyond the paper).


TWO_BUBBLES = SETTINGS.two_bubbles_study
PAIR_RESULTS = f"{RESULTS}/two_bubbles"


CONFIGURATIONS = "sample|slice"  # the fixed sample; the success map's slice


rule two_bubbles_search_part:
    message:
        "Two bubbles: the direct search on part {wildcards.part} of the {wildcards.configurations}"
    output:
        f"{PAIR_RESULTS}/{{configurations}}_search/part{{part}}.nc",
    log:
        logs("two_bubbles/{configurations}_search_part{part}"),
    benchmark:
        benchmarks("two_bubbles/{configurations}_search_part{part}")
    wildcard_constraints:
        configurations=CONFIGURATIONS,
        part=r"\d+",
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "two_bubbles", "two_bubbles_study"),
        source=stage_source("two_bubbles", "experiments.two_bubbles.sample", "controllers"),
    shell:
        "{BUBBLEREP} two-bubbles search --config-json {params.config:q} --configurations {wildcards.configurations} "
        "--part {wildcards.part} "
        "--threads {threads} --no-progress --out {output} > {log} 2>&1"


rule two_bubbles_ladder:
    message:
        "Two bubbles: a coarser direct search ({wildcards.candidates} x {wildcards.candidates} x "
        "{wildcards.phases}) on the sample"
    output:
        f"{PAIR_RESULTS}/ladder/sample_search_{{candidates}}x{{candidates}}x{{phases}}.nc",
    log:
        logs("two_bubbles/ladder_{candidates}x{phases}"),
    benchmark:
        benchmarks("two_bubbles/ladder_{candidates}x{phases}")
    wildcard_constraints:
        candidates=r"\d+",
        phases=r"\d+",
    threads: stage_threads(2)
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "two_bubbles", "two_bubbles_study"),
        source=stage_source("two_bubbles", "experiments.two_bubbles.sample", "controllers"),
    shell:
        "{BUBBLEREP} two-bubbles search --config-json {params.config:q} --configurations sample "
        "--candidates {wildcards.candidates} --phases {wildcards.phases} "
        "--threads {threads} --no-progress --out {output} > {log} 2>&1"


LADDER = [os.path.join(workflow.basedir, "docs", "two_bubbles", "ladder", f"sample_search_{c}x{c}x{p}.nc")
          if TWO_BUBBLES.search == "committed" else f"{PAIR_RESULTS}/ladder/sample_search_{c}x{c}x{p}.nc"
          for c, p in TWO_BUBBLES.ladder()]  # the coarser searches: replayed, or committed with the reference
PAIR_BENCHMARK = os.path.join(workflow.basedir, "benchmarks", "results", "two_bubbles.json")


rule two_bubbles_search:
    message:
        "Two bubbles: the direct search's parts on the {wildcards.configurations} as one file"
    input:
        lambda w: expand(rules.two_bubbles_search_part.output, configurations=w.configurations,
                         part=range(TWO_BUBBLES.parts(w.configurations))),
    output:
        f"{PAIR_RESULTS}/{{configurations}}_search.nc",
    log:
        logs("two_bubbles/{configurations}_search"),
    wildcard_constraints:
        configurations=CONFIGURATIONS,
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        source=stage_source("two_bubbles", "experiments.two_bubbles.sample"),
    shell:
        "{BUBBLEREP} two-bubbles merge --parts {input} --out {output} > {log} 2>&1"


rule two_bubbles_drift:
    message:
        "Two bubbles: the drift against the separation, simulated and from linear theory"
    output:
        nc=f"{RESULTS}/two_bubbles/drift.nc",
        figure=figure_outputs("two_bubble_drift", "two_bubble_drift", "Two bubbles"),
    log:
        logs("two_bubbles/drift"),
    benchmark:
        benchmarks("two_bubbles/drift")
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "two_bubbles", "two_bubbles_study", "figures"),
        source=stage_source("two_bubbles", "experiments.two_bubbles.drift", "plots.two_bubble_drift"),
        stem=lambda wildcards, output: figure_stem(wildcards, output.figure),
    shell:
        "{BUBBLEREP} two-bubbles drift --config-json {params.config:q} --out {output.nc} --figure {params.stem} "
        "> {log} 2>&1"


COMMITTED_PAIR_POLICY = os.path.join(workflow.basedir, "models", "two_bubble_policy.pt")


def pair_search(configurations):
    """The direct search's play of a set: replayed here, or the committed reference (no core-hours)."""
    if TWO_BUBBLES.search == "committed":
        return os.path.join(workflow.basedir, "docs", "two_bubbles", f"{configurations}_search.nc")
    return expand(rules.two_bubbles_search.output, configurations=configurations)[0]


def pair_policy_inputs(w):
    """The shipped policy, or the chosen run's logs and policies (one per seed)."""
    if TWO_BUBBLES.policy == "committed":
        return [COMMITTED_PAIR_POLICY]
    return [*study_files("two_bubbles", "log.nc", [TWO_BUBBLES.chosen]),
            *study_files("two_bubbles", "policy.pt", [TWO_BUBBLES.chosen])]


rule two_bubbles_policy:
    message:
        "Two bubbles: the policy of {TWO_BUBBLES.chosen}'s best-evaluated seed, or the shipped one"
    input:
        pair_policy_inputs,
    output:
        policy=f"{PAIR_RESULTS}/policy.pt",
        selection=f"{PAIR_RESULTS}/policy.json",
    log:
        logs("two_bubbles/policy"),
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        chosen_from=lambda w: (f"--committed {COMMITTED_PAIR_POLICY}" if TWO_BUBBLES.policy == "committed" else
                               "--log " + " ".join(study_files("two_bubbles", "log.nc", [TWO_BUBBLES.chosen]))),
        source=stage_source("two_bubbles", "experiments.training.selection"),
    shell:
        "{BUBBLEREP} two-bubbles select --run {TWO_BUBBLES.chosen} {params.chosen_from} --out {output.policy} "
        "> {log} 2>&1"


rule two_bubbles_play:
    message:
        "Two bubbles: the policy on the {wildcards.configurations}"
    input:
        policy=rules.two_bubbles_policy.output.policy,
    output:
        f"{PAIR_RESULTS}/{{configurations}}_play.nc",
    log:
        logs("two_bubbles/{configurations}_play"),
    benchmark:
        benchmarks("two_bubbles/{configurations}_play")
    wildcard_constraints:
        configurations=CONFIGURATIONS,
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["evaluate"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "two_bubbles", "two_bubbles_study"),
        source=stage_source("two_bubbles", "experiments.two_bubbles.sample", "controllers", "agents.policy"),
    shell:
        "{BUBBLEREP} two-bubbles play --config-json {params.config:q} --configurations {wildcards.configurations} "
        "--policy {input.policy} --no-progress "
        "--out {output} > {log} 2>&1"


rule two_bubbles_compare:
    message:
        "Two bubbles: the policy against the direct search, the control figure"
    input:
        sample_search=pair_search("sample"),
        sample_play=expand(rules.two_bubbles_play.output, configurations="sample"),
        slice_search=pair_search("slice"),
        slice_play=expand(rules.two_bubbles_play.output, configurations="slice"),
        ladder=LADDER,
        benchmark=PAIR_BENCHMARK,
    output:
        csv=f"{PAIR_RESULTS}/comparison.csv",
        figure=figure_outputs("two_bubble_control", "two_bubble_control", "Two bubbles"),
    log:
        logs("two_bubbles/compare"),
    threads: 1
    resources:
        mem_mb=MEM_MB["small"],
        runtime=RUNTIME_MIN["small"],
    params:
        config=stage_config(*PHYSICS_SECTIONS, "solver", "env", "two_bubbles", "figures"),
        source=stage_source("two_bubbles", "experiments.two_bubbles.compare", "plots.two_bubble_control"),
        stem=lambda wildcards, output: figure_stem(wildcards, output.figure),
    shell:
        "{BUBBLEREP} two-bubbles compare --config-json {params.config:q} --sample-search {input.sample_search} "
        "--sample-play {input.sample_play} --slice-search {input.slice_search} --slice-play {input.slice_play} "
        "--ladder {input.ladder} --benchmark {input.benchmark} --out {output.csv} --figure {params.stem} "
        "> {log} 2>&1"


rule two_bubbles:
    input:
        rules.two_bubbles_compare.output,
        pair_search("sample"),
        pair_search("slice"),
        LADDER,
        expand(rules.two_bubbles_play.output, configurations=("sample", "slice")),
        rules.two_bubbles_drift.output,
