"""The repository's promises: CI runs the README's test command verbatim."""

import json
import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ci_runs_the_readme_test_command_then_the_slow_tier():
    commands = [line for line in (ROOT / ".ci" / "run").read_text().splitlines() if line and not line.startswith("#")]
    # the fast tier first, the slow tier last (between them only the install of the site check's browser)
    fast, slow = next(c for c in commands if c.startswith("python3 -m venv")), commands[-1]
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


# the layers of src/bubblerep, bottom to top (docs, Development: Layout); io is a utility every layer may use
LAYERS = ["units", "markdown", "params", "io", "progress", "bookkeeping", "physics", "solvers",
          "envs", "agents", "controllers", "experiments", "plots", "config", "cli", "__main__"]
# the stages' packages under experiments/, in their import order (bubblerep/bookkeeping/stages.py)


def _stage_rank(module: str) -> int:
    """The position of a module's stage in the stage table (experiments.STAGE.x), -1 outside a stage package."""
    from bubblerep.bookkeeping.stages import STAGES

    order = [s.name for s in STAGES if s.has_package]
    parts = module.split(".")
    return order.index(parts[1]) if len(parts) > 2 and parts[1] in order else -1


def test_no_import_goes_up_a_layer_nor_to_a_later_stage():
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
            if there in LAYERS and LAYERS.index(there) > LAYERS.index(here):
                wrong.append(f"{rel} imports {target}")
            elif here == there == "experiments" and _stage_rank(target) > _stage_rank(".".join(rel.parts)):
                wrong.append(f"{rel} imports {target}, a stage below its own")
    assert not wrong, wrong



def test_the_imports_have_no_cycle():
    from bubblerep.bookkeeping.stage_sources import import_cycles, import_graph

    graph = import_graph()
    assert {"bubblerep.cli.reference", "bubblerep.io"} <= graph.keys()  # the graph covers the package
    assert import_cycles(graph) == []


def test_the_cycle_check_finds_a_cycle_through_a_function_level_import():
    from bubblerep.bookkeeping.stage_sources import import_cycles

    graph = {"bubblerep": {"bubblerep.envs"}, "bubblerep.envs": {"bubblerep.io"}, "bubblerep.io": {"bubblerep"},
             "bubblerep.units": set()}
    assert import_cycles(graph) == [["bubblerep", "bubblerep.envs", "bubblerep.io"]]


def test_the_package_root_holds_only_the_shared_modules_and_no_module_is_over_500_lines():
    src = ROOT / "src" / "bubblerep"
    assert {p.stem for p in src.glob("*.py")} == {"__init__", "__main__", "config", "params", "io", "units", "markdown",
                                                   "progress"}
    long = {str(p.relative_to(src)): n for p in src.rglob("*.py") if (n := len(p.read_text().splitlines())) > 500}
    assert not long, long


DOCS = ROOT / "docs"


def _page_block(page: str, name: str) -> str:
    """The text between ``<!-- name: begin -->`` and ``<!-- name: end -->`` of a documentation page."""
    text = (DOCS / page).read_text()
    begin, end = f"<!-- {name}: begin -->\n", f"<!-- {name}: end -->"
    assert begin in text and end in text, f"{page} lacks the {name} block"
    return text.split(begin, 1)[1].split(end, 1)[0]


def test_the_paper_run_page_embeds_the_committed_currency_table():
    assert _page_block("results/paper-run.md", "published-check") == (DOCS / "published_check.md").read_text()


def test_the_claims_page_embeds_the_committed_claims_table():
    assert _page_block("results/claims.md", "claims") == (DOCS / "claims.md").read_text()


def test_the_sweep_page_embeds_the_committed_sweep_table():
    assert _page_block("results/sweep.md", "sweep") == (DOCS / "sweep" / "summary.md").read_text()


def test_the_evaluation_page_embeds_the_committed_controllers_table():
    assert _page_block("results/evaluation.md", "controllers") == (DOCS / "evaluate" / "controllers.md").read_text()


def test_the_robustness_page_embeds_the_table_of_the_committed_summary():
    import pandas as pd
    import yaml

    from bubblerep.experiments.robustness.perturbed import summary_markdown

    committed = (DOCS / "robustness" / "summary.md").read_text()
    assert _page_block("results/robustness.md", "robustness") == committed
    radius0_um = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["bubble"]["equilibrium_radius_um"]
    assert committed == summary_markdown(pd.read_csv(DOCS / "robustness" / "summary.csv"), radius0_um)


def test_the_velocity_maps_page_embeds_the_table_of_the_committed_summary():
    import pandas as pd
    import yaml

    from bubblerep.experiments.maps.velocity_map import point_markdown

    committed = (DOCS / "velocity_maps" / "summary.md").read_text()
    assert _page_block("results/velocity-maps.md", "velocity-maps") == committed
    bar = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["velocity_map"]["neighbourhood_bar"]
    assert committed == point_markdown(pd.read_csv(DOCS / "velocity_maps" / "summary.csv"), bar)


def test_the_sweep_statistics_page_embeds_the_tables_of_the_committed_dataset():
    from bubblerep.experiments.sweep_statistics.summary import markdown_tables, tables
    from bubblerep.io import load_netcdf

    committed = (DOCS / "sweep" / "statistics" / "statistics.md").read_text()
    assert _page_block("results/sweep-statistics.md", "sweep-statistics") == committed
    assert committed == markdown_tables(tables(load_netcdf(DOCS / "sweep" / "statistics" / "statistics.nc")))


def test_the_universal_pages_compute_tables_are_the_committed_logs_own_clocks():
    from bubblerep.bookkeeping.training_clock import clock_table

    study = DOCS / "universal" / "study"
    runs = ("universal_centred", "universal_relu3", "universal_relu3_centred", "universal_relu3_centred_120k")
    assert _page_block("results/universal.md", "universal-compute") == clock_table({r: study / r for r in runs})
    assert _page_block("results/universal.md", "universal-first-compute") == clock_table(
        {"universal": study / "universal"})


def test_the_sweep_statistics_pages_compute_table_is_the_shipped_seeds_own_clocks():
    from bubblerep.bookkeeping.training_clock import clock_table

    runs = ("relu_128", "relu_64_64", "relu_128_128", "relu_256_256", "relu_128_128_128", "relu_256_256_256",
            "tanh_128_128", "tanh_256_256")
    assert _page_block("results/sweep-statistics.md", "sweep-statistics-compute") == clock_table(
        {r: DOCS / "sweep" / "seeds" / r for r in runs})


def test_the_agents_pages_compute_table_is_every_shipped_runs_own_clock():
    from bubblerep.bookkeeping.training_clock import clock_table

    runs = sorted(p for p in (DOCS / "agents" / "runs").iterdir() if p.is_dir())
    assert _page_block("results/agents.md", "agents-compute") == clock_table({p.name: p for p in runs})


def test_the_universal_page_embeds_the_tables_of_the_committed_radius_study():
    from bubblerep.experiments.robustness.radius_study import universal_markdown
    from bubblerep.io import load_netcdf

    committed = (DOCS / "universal" / "radius_study.md").read_text()
    assert _page_block("results/universal.md", "universal") == committed
    assert committed == universal_markdown(load_netcdf(DOCS / "universal" / "universal.nc"))


def test_the_paper_run_page_stage_times_are_generated_from_the_committed_benchmark_files():
    from bubblerep.bookkeeping.stage_times import read_benchmarks, stage_table

    assert _page_block("results/paper-run.md", "stage-times") == stage_table(read_benchmarks(DOCS / "stage_times"))


def test_the_paper_run_page_packing_is_generated_from_the_committed_log_benchmark_files_and_record():
    from bubblerep.bookkeeping.packing import kernel_packing, packing_table, run_packing
    from bubblerep.bookkeeping.stage_times import read_benchmarks

    packing = run_packing(DOCS / "paper_run.log", read_benchmarks(DOCS / "stage_times"), cores=2)
    kernel = kernel_packing(json.loads((DOCS / "paper_run.json").read_text()))
    assert _page_block("results/paper-run.md", "packing") == packing_table(packing, kernel)


def test_the_paper_run_pages_estimate_for_the_other_cpu_is_generated_from_both_runs_benchmark_files():
    from bubblerep.bookkeeping.stage_times import estimate_table, other_cpu_estimate, read_benchmarks

    estimate = other_cpu_estimate(read_benchmarks(DOCS / "stage_times"),
                                  read_benchmarks(DOCS / "paper_run_xeon" / "stage_times"))
    assert _page_block("results/paper-run.md", "xeon-estimate") == estimate_table(estimate, "AMD EPYC", "Intel Xeon")


def test_no_page_holds_a_control_character():
    """A TeX backslash written through a Python string (\\f, \\t, \\b) becomes a control character that renders
    as nothing: no Markdown page carries one."""
    bad = [str(path.relative_to(ROOT)) for path in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
           if any(ch in path.read_text() for ch in "\x08\x0b\x0c\t\r")]
    assert not bad, bad


def test_the_readme_is_short_and_links_the_site():
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 150
    assert "mkdocs build --strict" in readme and "docs/getting-started.md" in readme
    assert not re.search(r"\b[0-9a-f]{7}\b", readme), "the README carries no commit hashes"


def test_the_documentation_site_builds_strictly(tmp_path):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path)],
                          cwd=ROOT, capture_output=True, text=True, env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "index.html").is_file() and (tmp_path / "results" / "claims.html").is_file()
    # every page opens from disk, the 404 page too: no site-root link (docs/hooks/relative_404.py)
    import re

    assert not re.findall(r'(?:href|src)="/(?!/)', (tmp_path / "404.html").read_text())
    assert not (tmp_path / "hooks").exists()


def test_the_generated_reference_pages_are_current():
    from bubblerep.cli.reference import cli_markdown, schema_markdown
    from bubblerep.config import read_config

    assert (DOCS / "reference" / "configuration.md").read_text() == schema_markdown(
        read_config(ROOT / "config" / "config.yaml")), "run: bubblerep-reference"
    assert (DOCS / "reference" / "cli.md").read_text() == cli_markdown(), "run: bubblerep-reference"
    from bubblerep.cli.reference import env_markdown

    assert (DOCS / "reference" / "environment.md").read_text() == env_markdown(), "run: bubblerep-reference"
    assert (DOCS / "reference" / "two-bubble-environment.md").read_text() == env_markdown(two_bubbles=True), \
        "run: bubblerep-reference"


def test_the_install_commands_take_the_lock_file_and_it_is_what_is_installed():
    from importlib.metadata import version

    readme = (ROOT / "README.md").read_text()
    assert readme.count("pip install -q -c constraints.txt torch==2.13.0") == 2
    pins = dict(line.split("==") for line in (ROOT / "constraints.txt").read_text().splitlines()
                if line and not line.startswith("#"))
    for name in ("torch", "numba", "numpy", "scipy", "gymnasium", "xarray", "snakemake"):
        assert version(name).split("+")[0] == pins[name], name
