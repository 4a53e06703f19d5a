# Helpers shared by the rules: the command, the config sections a rule depends on, source hashes.
import json
import os
import re
import sys
from pathlib import Path

from bubblerep.bookkeeping import stage_sources, stages
from bubblerep.config import PHYSICS_SECTIONS, resolved_sections, sections_json, validate_config
from bubblerep.params import canonical_json, results_only

# the bubblerep command of the interpreter running Snakemake (no activated environment needed)
BUBBLEREP = f'"{sys.executable}" -m bubblerep'

# ranges and cross-key rules of every section, checked before any job starts
SETTINGS = validate_config(config)
# each config writes under its own root, so a quick run never replaces the paper run
RESULTS, FIGURES, LOGS = (f"{top}/{SETTINGS.run_name}" for top in ("results", "figures", "logs"))


def stage_source(stage, *modules):
    """Hash of the code a stage's rule runs: the stage's command module (bubblerep/cli/STAGE.py, STAGE the rules
    file's name), cli/common.py and the library modules it names, with all they import
    (bubblerep/bookkeeping/stage_sources.py, stage_files; the stages: bubblerep/bookkeeping/stages.py)."""
    return stage_sources.stage_hash(stages.stage(stage).name, *modules)


CHECKPOINT_EVERY = SETTINGS.training.checkpoint_every_env_steps


# the config with every physics and stage section resolved (defaults filled in), the run sets as given
RESOLVED = {**config, **resolved_sections(SETTINGS)}


def stage_config(*sections):
    """Canonical JSON of the config sections a rule depends on, defaults filled in and execution keys
    left out: the rule's params and its CLI input."""
    return sections_json(results_only(RESOLVED), *sections)


def pa1_tag(value):
    return f"{value:.3f}"


# captions of the Snakemake report (snakemake --report report.html), one file per figure
REPORT = os.path.join(workflow.basedir, "workflow", "report")


def figure_outputs(stem, caption, category):
    """The PNG (in the report, with its caption file and category) and the PDF of a figure."""
    png = report(f"{FIGURES}/{stem}.png", caption=os.path.join(REPORT, f"{caption}.rst"), category=category)
    return [png, f"{FIGURES}/{stem}.pdf"]


def logs(name):
    """A job's log, LOGS/NAME.log: its output, with its progress bar."""
    return f"{LOGS}/{name}.log"


def benchmarks(name):
    """A job's benchmark record, LOGS/NAME.benchmark.tsv: wall and CPU time, peak memory (docs: stage times)."""
    return f"{LOGS}/{name}.benchmark.tsv"


def figure_stem(wildcards, output):
    """A figure's path without its extension: the plot command writes STEM.png and STEM.pdf."""
    return os.path.splitext(output[0])[0]


def figure_params(figure, module):
    """A figure rule's params: the plot command's figure, the figures section, the hash of its plot module."""
    return {"figure": figure, "config": stage_config("figures"), "source": stage_source("figures", module),
            "stem": figure_stem}


def stage_threads(wanted=None):
    """A parallel stage's threads: ``wanted`` (None: all the run's cores), but one where the run has two
    cores or fewer. There a two-thread job cannot start beside a one-thread training job (the last paper
    run: 11 core-minutes with no job) and keeps 1.4-1.7 of its two cores busy (16.6 core-minutes held
    idle); one-thread stages run two at a time and every core computes (docs/pipeline.md: Packing).
    The numbers do not depend on the threads: each trajectory is integrated by one thread."""
    cores = workflow.resource_settings.cores  # None under a cluster executor without --cores
    if cores is not None and cores <= 2:
        return 1
    return wanted or cores or 1


# resources: mem_mb of each kind of job: the Xeon paper run's measured peak (docs/paper_run_xeon/stage_times.md)
# plus a quarter, plus the Snakemake process that runs the job inside it on a cluster (SLURM counts the whole job:
# about 265 MB measured on the local cluster, a bifurcation job killed at 485 MB against its 300)
SNAKEMAKE_IN_JOB_MB = 300
MEM_MB = {kind: mb + SNAKEMAKE_IN_JOB_MB for kind, mb in
          {"train": 700, "evaluate": 650, "robustness": 650, "velocity_map": 500, "bifurcation": 300, "small": 500}.items()}
# resources: runtime (minutes) of each kind of job, what a cluster's scheduler enforces: the longest such job of
# the Xeon paper run (docs/paper_run_xeon/stage_times.md, two threads) at one thread on a CPU twice as slow, times
# three (the ensembles and the third policy came after that run); a training job's from its expected cost instead
RUNTIME_MIN = {"evaluate": 120, "robustness": 90, "velocity_map": 60, "bifurcation": 60, "small": 15}


# the Snakefile checks them at its end: Snakemake sets its own targets only after parsing
def command_line_targets():
    """The targets typed on Snakemake's command line; none where this is not that command (a job's own Snakemake
    on a cluster, an API call), or where its arguments do not parse."""
    from snakemake.cli import get_argument_parser

    program = Path(sys.argv[0])
    if "snakemake" not in program.parts and program.name != "snakemake" or "--target-jobs" in sys.argv:
        return []
    try:
        return list(get_argument_parser().parse_known_args(sys.argv[1:])[0].targets or [])
    except (SystemExit, Exception):  # an argument only Snakemake's own parse understands: no check
        return []
