"""A stage's code hash follows its imports: an edit reruns the stages that run the edited code, no others."""


import pytest
from conftest import append_edit

from bubblerep.bookkeeping.stage_sources import ROOT, import_closure, stage_files, stage_hash

# (command module, library modules) of some rules, as workflow/rules/*.smk name them
STAGES = {"bifurcation": ("physics", "experiments.physics.bifurcation"),
          "train": ("training", "agents.train", "agents.policy", "envs.vector_env"),
          "fig2": ("figures", "plots.fig2"), "evaluation_map": ("evaluate", "experiments.evaluate.evaluation"),
          "velocity_map": ("maps", "experiments.maps.velocity_map")}


def names(command, *modules):
    return {p.relative_to(ROOT).as_posix() for p in stage_files(command, *modules)}


def test_closures_hold_what_each_stage_runs_and_no_more():
    linear = names("physics", "experiments.physics.linear_theory")
    bifurcation = names("physics", "experiments.physics.bifurcation")
    training = names("training", "agents.train", "envs.vector_env")
    fig1 = names("figures", "plots.fig1")
    every = {"cli/__init__.py", "cli/common.py", "config.py", "params.py", "__init__.py"}  # what every rule runs
    assert all(every <= s for s in (linear, bifurcation, training, fig1))
    assert "cli/physics.py" in bifurcation and "cli/training.py" in training and "cli/figures.py" in fig1
    assert not any(f in s for s in (linear, training, fig1) for f in ("cli/app.py", "cli/evaluate.py"))
    assert {"solvers/rkck.py", "physics/model.py"} <= bifurcation & training
    assert "physics/linear.py" in linear and not any(f.startswith("solvers/") for f in linear | fig1)
    assert "agents/ddpg.py" in training and "agents/ddpg.py" not in bifurcation
    assert "plots/style.py" in fig1 and "io.py" in fig1 and not any(f.startswith("physics/") for f in fig1)
    # a stage's settings, not another's: config.py builds the sections by name, at run time
    assert "experiments/physics/settings.py" in bifurcation
    assert not any(f.startswith("experiments/") for f in training | fig1)
    assert not {"experiments/training/runs.py", "experiments/evaluate/settings.py"} & (linear | bifurcation)


def test_an_edit_reruns_exactly_the_stages_that_import_it(package):
    def hashes():
        return {stage: stage_hash(*spec, root=package) for stage, spec in STAGES.items()}

    before = hashes()
    append_edit(package / "agents" / "ddpg.py")
    after_agent = hashes()
    assert {k for k in before if after_agent[k] != before[k]} == {"train"}
    append_edit(package / "solvers" / "rkck.py")
    after_solver = hashes()
    assert {k for k in before if after_solver[k] != after_agent[k]} == {"bifurcation", "train", "evaluation_map",
                                                                         "velocity_map"}
    append_edit(package / "config.py")  # every rule runs the CLI's config parsing
    assert all(a != b for a, b in zip(hashes().values(), after_solver.values()))


@pytest.mark.parametrize("command", sorted({spec[0] for spec in STAGES.values()} | {"app"}))
def test_an_edit_of_one_command_module_changes_only_its_stages(package, command):
    before = {stage: stage_hash(*spec, root=package) for stage, spec in STAGES.items()}
    append_edit(package / "cli" / f"{command}.py")
    after = {stage: stage_hash(*spec, root=package) for stage, spec in STAGES.items()}
    assert {k for k in before if after[k] != before[k]} == {k for k, spec in STAGES.items() if spec[0] == command}


def test_an_edit_of_the_shared_cli_helpers_changes_every_stage(package):
    before = {stage: stage_hash(*spec, root=package) for stage, spec in STAGES.items()}
    append_edit(package / "cli" / "common.py")
    assert all(stage_hash(*spec, root=package) != before[stage] for stage, spec in STAGES.items())


def test_an_unknown_module_is_an_error():
    with pytest.raises(ValueError, match="not a module"):
        import_closure("bubblerep.nonexistent")
    with pytest.raises(ValueError, match="not a module"):
        stage_files("no_such_command")
