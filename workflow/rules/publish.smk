# Publishing a finished run (target: publish, after all; docs "The paper run"): everything docs/, models/ and
# the README take from the run, written into this working directory's docs/ and models/ by `bubblerep publish`
# (the figures, tables and claims; the benchmark files and the stage-time tables, with the packing from the
# run's log, runs/{run_name}/run.log where run-record keeps it; the cards of the policies it trained), after
# the report (snakemake --report docs/report.html, on the config this run resolved), and last the manifest
# docs/published.json (the commit, every published file's SHA-256, and the run's provenance: its Snakemake
# records, config and targets, from which `bubblerep published-check` tells a later checkout's stale files).
# No output files: a target that runs each time it is asked for.

rule publish:
    message:
        "Publishing the run into docs/ and models/: figures, tables, claims, stage times, cards, the report"
    input:
        rules.all.input,
        # each seed of the case-study network scored on the 21 x 21 grid, for its card (all does not need them)
        study_files("train", "grid.nc", runs=[SWEEP.case_study]) if SWEEP.case_study_policy == "trained" else [],
    localrule: True
    params:
        config_file=f"{LOGS}/publish_config.yaml",
    log:
        logs("publish"),
    run:
        import yaml

        Path(params.config_file).write_text(yaml.safe_dump(dict(config), sort_keys=True))
        # the targets the run made, for its provenance: universal (not in all) where it ran in this folder
        made = "all publish" + (" universal" if Path(rules.radius_study.output.nc).is_file() else "")
        Path("docs").mkdir(exist_ok=True)  # the report comes first, into a fresh clone's docs/ too
        shell('"{sys.executable}" -m snakemake --snakefile {workflow.main_snakefile:q} --configfile '
              "{params.config_file:q} --report docs/report.html --nolock > {log} 2>&1")
        shell("{BUBBLEREP} publish --run {SETTINGS.run_name} --cores {workflow.cores} --also docs/report.html "
              "--config {params.config_file:q} --checkout {workflow.basedir:q} --targets {made} >> {log} 2>&1")
