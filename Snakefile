# bubblerep: every figure of the paper from its config.
#   snakemake --cores 2 all                          the paper's settings (config/config.yaml)
#   snakemake --cores 2 fig2                         one figure (targets: fig1 ... fig7)
#   snakemake --cores 2 case_study_policy            the policy the evaluation stages use
#   snakemake --cores 2 learning_ablation            the learning study (README, Learning)
#   snakemake --cores 2 robustness                   the policies under domain randomisation
#   snakemake --cores 2 agents                       the agents study (docs: Which agent controls best)
#   snakemake --cores 2 chaos_figure                 the predictability horizon (docs: Chaos and reproducibility)
#   snakemake --cores 2 all --configfile config/quick.yaml   the same DAG in minutes
#   snakemake --cores 2 all publish                  then the run into docs/ and models/ (docs: The paper run)
from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

from bubblerep.config import replace_run_sets, validate_config

min_version("9.0")


configfile: "config/config.yaml"


# a --configfile's run sets replace the paper's whole (Snakemake would merge the runs: the paper's plus its own)
replace_run_sets(config, workflow.overwrite_configfiles)

# bubblerep's own check first: a bad key is one line naming it and what is allowed (the schema's
# message would print the whole schema); then the schema's, which also fills its defaults in
validate_config(config)
validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/physics.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/training.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/sweep_statistics.smk"
include: "workflow/rules/learning.smk"
include: "workflow/rules/evaluate.smk"
include: "workflow/rules/maps.smk"
include: "workflow/rules/robustness.smk"
include: "workflow/rules/agents.smk"
include: "workflow/rules/two_bubbles.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        rules.fig1.output,
        rules.linear_drift.output,
        rules.fig2.output,
        rules.fig3.input,
        rules.fig4.input,
        rules.sweep_summary.output,
        rules.case_study_policy.output,
        rules.fig5.output,
        rules.fig6.output,
        rules.push_scan_figure.output,
        rules.linear_vs_simulated.output,
        rules.controllers_table.output,
        rules.fig7.output,
        rules.velocity_summary.output,
        rules.chaos_figure.output,
        rules.robustness.output,
        rules.claims.output,


# publish: after all, everything docs/ and models/ take from the run (workflow/rules/publish.smk)
include: "workflow/rules/publish.smk"


# what Snakemake would report in 20 lines, or never: --cores 0, a target that is neither a rule nor a file's path
if workflow.resource_settings.cores == 0:
    raise WorkflowError("--cores must be at least 1 (with 0 no job can ever start)")
TARGET_RULES = sorted(r.name for r in workflow.rules if not r.has_wildcards())
for target in command_line_targets():
    if target not in TARGET_RULES and "/" not in target and "." not in target:
        raise WorkflowError(f"unknown target {target!r}; the targets: {', '.join(TARGET_RULES)} (or an output's path)")
