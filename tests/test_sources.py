"""A stage's code hash follows its imports: an edit reruns the stages that run the edited code, no others."""

import shutil

import pytest

from bubblerep.sources import ROOT, import_closure, source_hash

CLI = ("bubblerep.cli",)


def names(*modules):
    return {p.relative_to(ROOT).as_posix() for p in import_closure("bubblerep.cli", *modules, shallow=CLI)}


def test_closures_hold_what_each_stage_runs_and_no_more():
    linear, bifurcation = names("bubblerep.experiments.linear_theory"), names("bubblerep.experiments.bifurcation")
    training, fig1 = names("bubblerep.agents.train", "bubblerep.envs.vector_env"), names("bubblerep.plots.fig1")
    every = {"cli.py", "config.py", "params.py", "__init__.py"}  # what every rule runs
    assert all(every <= s for s in (linear, bifurcation, training, fig1))
    assert {"solvers/rkck.py", "physics/model.py"} <= bifurcation & training
    assert "physics/linear.py" in linear and not any(f.startswith("solvers/") for f in linear | fig1)
    assert "agents/ddpg.py" in training and "agents/ddpg.py" not in bifurcation
    assert "plots/style.py" in fig1 and "io.py" in fig1 and not any(f.startswith("physics/") for f in fig1)


def test_an_edit_reruns_exactly_the_stages_that_import_it(tmp_path):
    root = tmp_path / "bubblerep"
    shutil.copytree(ROOT, root, ignore=shutil.ignore_patterns("__pycache__"))

    def hashes():
        return {stage: source_hash("bubblerep.cli", f"bubblerep.{stage}", shallow=CLI, root=root)
                for stage in ("experiments.bifurcation", "agents.train", "plots.fig2")}

    before = hashes()
    with open(root / "agents" / "ddpg.py", "a") as f:
        f.write("\n# an edit\n")
    after_agent = hashes()
    assert after_agent["agents.train"] != before["agents.train"]
    assert {k: v for k, v in after_agent.items() if k != "agents.train"} == \
        {k: v for k, v in before.items() if k != "agents.train"}
    with open(root / "solvers" / "rkck.py", "a") as f:
        f.write("\n# an edit\n")
    after_solver = hashes()
    assert after_solver["experiments.bifurcation"] != after_agent["experiments.bifurcation"]
    assert after_solver["plots.fig2"] == before["plots.fig2"]
    with open(root / "config.py", "a") as f:  # every rule runs the CLI's config parsing
        f.write("\n# an edit\n")
    assert all(a != b for a, b in zip(hashes().values(), after_solver.values()))


def test_an_unknown_module_is_an_error():
    with pytest.raises(ValueError, match="not a module"):
        import_closure("bubblerep.nonexistent")
