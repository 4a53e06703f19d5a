"""The pipeline's stages, one row each: its rules file, its command module, its code, its figures.

A stage is named by its rules file ``workflow/rules/NAME.smk``; its subcommands are declared in
``bubblerep/cli/NAME.py`` and its code lives in ``bubblerep/experiments/NAME/`` (the figures stage's in
``bubblerep/plots/``). The rows are in the stages' import order: a stage's package may import the
packages of the stages above it, never of those below (``tests/test_repo.py`` holds the order, and
``tests/test_stages.py`` holds this table against the rules' ``stage_source`` calls). The development
page's stage table is :func:`stage_markdown`. Standard library only: Snakemake imports this while
parsing the workflow.
"""

from __future__ import annotations

from typing import NamedTuple

from .. import markdown


class Stage(NamedTuple):
    """One stage of the pipeline."""

    name: str                   # workflow/rules/NAME.smk, bubblerep/cli/NAME.py, bubblerep/experiments/NAME/
    does: str                   # what it computes, in a line
    modules: tuple[str, ...]    # the library modules its rules name in stage_source (dotted, without bubblerep.)
    figures: tuple[str, ...]    # the plot modules its rules render (plots.*)
    has_package: bool = True    # whether experiments/NAME/ exists (the figures stage's code is plots/)


STAGES = (
    Stage("physics", "linear theory (Fig. 1's data), the simulated drift against it, bifurcation diagrams (Fig. 2's)",
          ("experiments.physics.linear_theory", "experiments.physics.linear_drift", "experiments.physics.bifurcation"),
          ()),
    Stage("figures", "Figs. 1-2 rendered (every stage renders its own figures through `bubblerep plot`)",
          (), ("plots.fig1", "plots.fig2"), has_package=False),
    Stage("training", "every training job (sweep, ablation, robustness, agents, two bubbles), the direct search's "
          "demonstrations, the randomised runs' policies",
          ("agents.train", "agents.sb3_train", "agents.policy", "envs.vector_env", "envs.two_bubble_env",
           "experiments.training.selection", "experiments.training.demonstrations", "controllers"), ()),
    Stage("evaluate", "the controllers' map and case study (Figs. 5-6), their table, a policy file scored",
          ("experiments.evaluate.evaluation", "experiments.evaluate.evaluation_map", "experiments.evaluate.comparison",
           "experiments.evaluate.linear_comparison", "experiments.evaluate.control_speed", "controllers",
           "agents.policy"),
          ("plots.fig5", "plots.fig6", "plots.push_scan", "plots.linear_vs_simulated")),
    Stage("maps", "the velocity maps (Fig. 7), the predictability horizon, the maps at each R0",
          ("experiments.maps.velocity_map", "experiments.maps.chaos", "solvers.cuda", "agents.policy"),
          ("plots.fig7", "plots.chaos")),
    Stage("sweep", "the paper's networks (Figs. 3-4), the case-study network's seeds, the case-study policy",
          ("experiments.sweep.summary", "experiments.sweep.selection", "experiments.evaluate.ensemble"),
          ("plots.fig3", "plots.fig4")),
    Stage("sweep_statistics", "the six training findings on many seeds, with intervals",
          ("experiments.sweep_statistics.summary",), ("plots.sweep_statistics",)),
    Stage("learning", "the learning ablation behind the training recipe",
          ("experiments.learning.ablation",), ("plots.learning_ablation",)),
    Stage("robustness", "the policies under perturbations; universal control at each R0",
          ("experiments.robustness.perturbed", "experiments.robustness.radius_study", "agents.policy"),
          ("plots.robustness", "plots.universal", "plots.universal_velocity", "plots.universal_budget")),
    Stage("agents", "the agents study: the variants of the recipe screened against it, the plan's pick, its seeds "
          "on the goals and its shipped seed",
          ("experiments.agents.screening", "experiments.agents.goals", "experiments.agents.beside",
           "experiments.evaluate.ensemble", "experiments.sweep.selection"), ("plots.agents", "plots.agents_beside")),
    Stage("two_bubbles", "two coupled bubbles: the task's fixed sample, the direct search and the learned policy "
          "on it, the drift against the separation",
          ("experiments.two_bubbles.sample", "experiments.two_bubbles.drift", "experiments.two_bubbles.compare",
           "controllers", "experiments.training.selection", "agents.policy"),
          ("plots.two_bubble_drift", "plots.two_bubble_control")),
    Stage("report", "the claims table: every claim of the paper against ours",
          ("experiments.report.claims",), ()),
    Stage("publish", "a finished run into docs/ and models/, with its manifest", (), ()),
)


def stage(name: str) -> Stage:
    """The stage named ``name`` (its rules file's stem).

    Args:
        name: a stage's name.

    Returns:
        its row.

    Raises:
        KeyError: no stage has that name.
    """
    for row in STAGES:
        if row.name == name:
            return row
    raise KeyError(f"no stage {name!r}; stages: {', '.join(s.name for s in STAGES)}")


def stage_markdown() -> str:
    """The development page's stage table: rules file, command module, code, figures, one stage a row.

    Returns:
        the Markdown table.
    """
    def code(items):
        return ", ".join(f"`{item}`" for item in items) or "–"

    rows = [(f"`workflow/rules/{row.name}.smk`", f"`cli/{row.name}.py`",
             f"{'`experiments/' + row.name + '/`' if row.has_package else '`plots/`'}: {code(row.modules)}",
             code(row.figures), row.does) for row in STAGES]
    return markdown.table(["stage (rules file)", "command module", "code", "figures", "what it computes"], rows)
