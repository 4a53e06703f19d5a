"""The repository's promises: CI runs the README's test command verbatim."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ci_runs_the_readme_test_command_then_the_slow_tier():
    commands = [line for line in (ROOT / ".ci" / "run").read_text().splitlines() if line and not line.startswith("#")]
    fast, slow = commands[-2:]
    assert fast.startswith("python3 -m venv .venv") and fast.endswith("-m pytest")
    readme = (ROOT / "README.md").read_text()
    assert fast in readme and slow == ".venv/bin/python -m pytest -m slow" and slow in readme


def test_the_tree_is_ruff_clean():
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "ruff", "check", str(ROOT)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:]


def test_the_version_is_written_once():
    import tomllib

    import bubblerep

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert "version" not in project and "version" in project["dynamic"]
    assert bubblerep.__version__


# ARCHITECTURE's picture, bottom to top; io is a utility every layer may use
LAYERS = ["units", "params", "sources", "io", "progress", "stage_times", "run_record", "physics", "solvers", "envs",
          "agents", "controllers", "experiments", "plots", "config", "cli", "__main__"]
# entry points that turn a config mapping into objects (the one permitted way up)
ENTRY_POINTS = {("envs", "config")}


def test_no_import_goes_up_a_layer():
    import ast

    src = ROOT / "src" / "bubblerep"

    def layer(module_path: str) -> str:
        return module_path.split(".")[0]

    wrong = []
    for file in src.rglob("*.py"):
        rel = file.relative_to(src).with_suffix("")
        if rel.parts == ("__init__",):
            continue  # the package's own init registers the environments
        here = rel.parts[0]
        package = list(rel.parts[:-1])
        for node in ast.walk(ast.parse(file.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                base = package[: len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("bubblerep."):
                target = node.module.removeprefix("bubblerep.")
            else:
                continue
            if not target:
                continue
            there = layer(target)
            if there in LAYERS and LAYERS.index(there) > LAYERS.index(here) and (here, there) not in ENTRY_POINTS:
                wrong.append(f"{rel} imports {target}")
    assert not wrong, wrong



def _readme_block(name: str) -> str:
    text = (ROOT / "README.md").read_text()
    begin, end = f"<!-- {name}: begin -->\n", f"<!-- {name}: end -->"
    assert begin in text and end in text, f"README lacks the {name} block"
    return text.split(begin, 1)[1].split(end, 1)[0]


def test_the_readme_embeds_the_committed_claims_table():
    assert _readme_block("claims") == (ROOT / "docs" / "claims.md").read_text()


def test_the_readme_embeds_the_committed_sweep_table():
    assert _readme_block("sweep") == (ROOT / "docs" / "sweep" / "summary.md").read_text()


def test_the_readme_embeds_the_committed_controllers_table():
    assert _readme_block("controllers") == (ROOT / "docs" / "evaluate" / "controllers.md").read_text()


def test_the_readme_stage_times_are_generated_from_the_committed_benchmark_files():
    from bubblerep.stage_times import read_benchmarks, stage_table

    assert _readme_block("stage-times") == stage_table(read_benchmarks(ROOT / "docs" / "stage_times"))
