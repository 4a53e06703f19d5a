"""The pipeline's own bookkeeping: which code a stage runs (``stage_sources``: the rules' code hashes), the
run's record (``run_record``), the stage times (``stage_times``) and how the run packed its jobs (``packing``).

Standard library only where Snakemake imports it while parsing the workflow (``stage_sources``).
"""
