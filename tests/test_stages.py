"""One name per stage, from the rules file to the module: the stage table (bubblerep/bookkeeping/stages.py)
against the rules, the command modules and the package tree; and each stage's hash covers its own code."""

import argparse
import re

import pytest
from conftest import append_edit

from bubblerep.bookkeeping.stage_sources import ROOT, stage_hash
from bubblerep.bookkeeping.stages import STAGES, stage, stage_markdown

REPO = ROOT.parents[1]
RULES = REPO / "workflow" / "rules"
STAGE_SOURCE = re.compile(r"stage_source\(((?:\s*\"[^\"]*\",?)+)")
FIGURE_PARAMS = re.compile(r"figure_params\(\"[^\"]+\", \"(plots\.[a-z_0-9]+)\"\)")
COMMAND = re.compile(r"\{BUBBLEREP\} ([a-z][a-z-]*)")


def rules_files():
    return sorted(p for p in RULES.glob("*.smk") if p.stem != "common")


def calls(text):
    """Each stage_source call's literal arguments."""
    return [re.findall(r"\"([^\"]*)\"", m.group(1)) for m in STAGE_SOURCE.finditer(text)]


def test_every_rules_file_is_a_stage_with_its_command_module_and_package():
    assert [p.stem for p in rules_files()] == sorted(s.name for s in STAGES)
    for row in STAGES:
        assert (ROOT / "cli" / f"{row.name}.py").is_file(), row.name
        package = ROOT / "experiments" / row.name
        assert (package / "__init__.py").is_file() == row.has_package, row.name


def test_every_stage_package_init_imports_nothing():
    import ast

    for init in (ROOT / "experiments").glob("*/__init__.py"):
        body = ast.parse(init.read_text()).body
        assert all(isinstance(node, ast.Expr) for node in body), init  # a docstring, no import


@pytest.mark.parametrize("path", rules_files(), ids=lambda p: p.stem)
def test_a_rules_file_hashes_its_own_stage_and_the_table_names_its_modules(path):
    text, row = path.read_text(), stage(path.stem)
    arguments = calls(text)
    assert all(args[0] == row.name for args in arguments), arguments
    named = {m for args in arguments for m in args[1:]}
    assert {m for m in named if not m.startswith("plots.")} == set(row.modules)
    figures = {m for m in named if m.startswith("plots.")} | set(FIGURE_PARAMS.findall(text))
    assert figures <= set(row.figures)
    for module in set(row.figures) - figures:  # chosen by a wildcard (the sweep's fig3, fig4): named by its stem
        assert module.removeprefix("plots.") in text, module


def _subcommands(module) -> set[str]:
    parser = argparse.ArgumentParser()
    module.register(parser.add_subparsers())
    return set(parser._subparsers._group_actions[0].choices)


@pytest.mark.parametrize("path", rules_files(), ids=lambda p: p.stem)
def test_a_rules_file_runs_its_own_stage_command_or_the_plot_command(path):
    import importlib

    own = _subcommands(importlib.import_module(f"bubblerep.cli.{path.stem}"))
    used = set(COMMAND.findall(path.read_text()))
    assert used <= own | {"plot"}, used - own


def test_the_development_page_shows_the_stage_table():
    text = (REPO / "docs" / "development.md").read_text()
    begin, end = "<!-- stages: begin -->\n", "<!-- stages: end -->"
    assert text.split(begin, 1)[1].split(end, 1)[0] == stage_markdown()


def _hashes(root):
    return {row.name: stage_hash(row.name, *row.modules, *row.figures, root=root) for row in STAGES}


# an edit of one stage's module -> the stages whose hash changes: that stage and those that import it
EDITS = {
    "experiments/physics/settings.py": {"physics"},
    # the universal velocity figure and the agents study's point-1 panel read the maps' summary
    "experiments/maps/settings.py": {"maps", "robustness", "agents"},
    "experiments/training/runs.py": {"sweep_statistics", "robustness"},  # run sets; last publish's docstring edit
    "experiments/evaluate/ensemble.py": {"evaluate", "maps", "sweep", "sweep_statistics", "learning", "robustness",
                                         "agents", "report"},
    "experiments/report/claims.py": {"report"},
    "plots/fig7.py": {"maps", "robustness", "agents"},  # the universal velocity figure, agents_beside draw as Fig. 7
    "cli/maps.py": {"maps"},
    "config.py": {row.name for row in STAGES},  # every command parses its config
}


@pytest.mark.parametrize("edited", sorted(EDITS))
def test_an_edit_of_one_stage_changes_that_stage_and_those_that_import_it_only(package, edited):
    before = _hashes(package)
    append_edit(package / edited)
    after = _hashes(package)
    assert {name for name in before if after[name] != before[name]} == EDITS[edited]
