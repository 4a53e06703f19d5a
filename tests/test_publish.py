"""`snakemake publish` on the tiny run: it writes, in one step, every file of the kind the committed paper run
put in docs/ and models/ (the ones the page tests compare), copies equal to the run's own, and runs nothing
else."""

import hashlib
import json
import re
import shutil
from pathlib import Path

import pytest
from conftest import append_edit
from test_pipeline import ROOT, TARGETS, TINY, snakemake

from bubblerep.cli import main
from bubblerep.experiments.publish.currency import stale_files
from bubblerep.io import git_commit

pytestmark = pytest.mark.slow

# what the committed tree holds from the paper run, by the names the pages and their tests read
TABLES = ["docs/claims.csv", "docs/claims.md", "docs/sweep/summary.csv", "docs/sweep/summary.md",
          "docs/evaluate/controllers.csv", "docs/evaluate/controllers.md", "docs/velocity_maps/summary.csv",
          "docs/velocity_maps/summary.md", "docs/robustness/summary.csv", "docs/robustness/summary.md",
          "docs/stage_times.md", "docs/report.html", "docs/evaluate/push_scan.nc", "docs/chaos/chaos.nc",
          "docs/velocity_maps/ensemble.nc", "docs/evaluate/case_study_steps.csv",
          "docs/evaluate/linear_vs_simulated.csv", "docs/evaluate/push_map_summary.csv", "docs/chaos/integrators.csv",
          "docs/physics/bifurcation_ends.csv"]
CARDS = ["case_study_policy", "case_study_seed1", "case_study_seed2", "robust_policy"]


@pytest.fixture(scope="module")
def published(tiny_run, tmp_path_factory):
    work = tmp_path_factory.mktemp("publish") / "run"
    shutil.copytree(tiny_run, work, symlinks=True)  # the run's files with their times: only publish is to run
    proc = snakemake(work, TINY, "publish")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return work, proc.stdout + proc.stderr


def test_publish_runs_nothing_but_itself(published):
    _, log = published
    assert set(re.findall(r"\(Rule: (\w+)\)", log)) == {"publish"}


def test_publish_writes_every_table_the_pages_read_and_the_run_made(published):
    work, _ = published
    missing = [name for name in TABLES if not (work / name).is_file()]
    assert not missing
    assert (work / "docs/claims.csv").read_bytes() == (work / "results/tiny/claims.csv").read_bytes()
    assert "Per stage:" in (work / "docs/stage_times.md").read_text()
    assert "<html" in (work / "docs/report.html").read_text()[:2000].lower()
    committed_kinds = {p.relative_to(ROOT / "docs" / "stage_times").parts[0] for p in
                       (ROOT / "docs" / "stage_times").iterdir()}
    published_kinds = {p.name for p in (work / "docs" / "stage_times").iterdir()}
    assert committed_kinds <= published_kinds  # every stage the paper run timed, the tiny run's too


def test_publish_copies_every_figure_of_the_run(published):
    work, _ = published
    figures = sorted(p.name for p in (work / "figures" / "tiny").iterdir())
    assert figures and all((work / "docs" / "figures" / name).read_bytes() ==
                           (work / "figures" / "tiny" / name).read_bytes() for name in figures)
    committed = {p.name for p in (ROOT / "docs" / "figures").iterdir()}
    assert {"fig1_linear_theory.png", "fig6_case_study.png", "fig7_velocity_maps.png"} <= committed & set(figures)


def test_publish_writes_a_card_beside_each_policy_the_run_trained(published):
    work, _ = published
    chosen = json.loads((work / "results/tiny/case_study/policy.json").read_text())
    for name in CARDS:
        card = json.loads((work / "models" / f"{name}.json").read_text())
        policy = (work / "models" / f"{name}.pt").read_bytes()
        assert card["policy_sha256"] == hashlib.sha256(policy).hexdigest() and card["grid_evaluation"]
    case = json.loads((work / "models/case_study_policy.json").read_text())
    assert case["config"]["training"]["seed"] == chosen["seed"]
    shipped = (work / "models/case_study_policy.pt").read_bytes()
    assert shipped == (work / "results/tiny/case_study/policy.pt").read_bytes()
    robust = json.loads((work / "models/robust_policy.json").read_text())
    assert {r["perturbation"] for r in robust["robustness_evaluation"]} >= {"nominal", "combined"}
    assert not (work / "models" / "universal_policy.json").exists()  # the tiny run took it from models/


def test_publish_ends_with_a_manifest_of_every_file_it_wrote_and_a_manifest_alone_finds_the_same(published):
    """The manifest: the run's commit, the publishing checkout's and the digest of each published file, the
    report too; written alone (--manifest-only, for a run published before the manifest) it names the same
    files, with the commit of the run's record."""
    work, _ = published
    manifest = json.loads((work / "docs/published.json").read_text())
    assert manifest["commit"] == manifest["published_by"] == git_commit()  # the tiny run keeps no record
    files = manifest["files"]
    figures = {f"docs/figures/{p.name}" for p in (work / "figures" / "tiny").iterdir()}
    assert figures | {*TABLES, *(f"models/{name}.{ext}" for name in CARDS for ext in ("json", "pt"))} <= set(files)
    assert all(hashlib.sha256((work / name).read_bytes()).hexdigest() == digest for name, digest in files.items())
    record = work / "runs" / "tiny" / "record.json"
    record.parent.mkdir(parents=True, exist_ok=True)
    record.write_text(json.dumps({"commit": "0" * 40}))
    before = (work / "docs/published.json").read_text()
    assert main(["publish", "--run", "tiny", "--root", str(work), "--manifest-only", "--also", "docs/report.html"]) == 0
    alone = json.loads((work / "docs/published.json").read_text())
    (work / "docs/published.json").write_text(before)  # the provenance tests read the publish's own
    assert alone == {"commit": "0" * 40, "published_by": git_commit(), "files": files}


def _tiny_manifest(work):
    """The publish's manifest, its targets the ones the tiny run ran (the publish rule records ``all``)."""
    manifest = json.loads((work / "docs/published.json").read_text())
    manifest["provenance"]["targets"] = list(TARGETS)
    return manifest


def test_the_manifest_says_what_each_published_file_is_made_from(published):
    work, _ = published
    manifest = json.loads((work / "docs/published.json").read_text())
    sources = manifest["provenance"]["sources"]
    assert set(sources) == set(manifest["files"])
    assert sources["docs/figures/fig1_linear_theory.png"] == {"made_by": "copy",
                                                               "from": ["figures/tiny/fig1_linear_theory.png"]}
    assert sources["docs/stage_times/fig1.benchmark.tsv"]["from"] == ["figures/tiny/fig1_linear_theory.pdf",
                                                                     "figures/tiny/fig1_linear_theory.png"]
    card = sources["models/case_study_policy.json"]
    assert card["made_by"] == "publish" and "results/tiny/evaluate/map_policy.nc" in card["from"]
    records = manifest["provenance"]["records"]
    assert records["results/tiny/linear_theory.nc"]["rule"] == "linear_theory" and str(ROOT) not in str(records)


def _checkout_copy(tmp_path):
    """The checkout without its history, environment and run folders: to edit without touching the tree."""
    copy, everywhere = tmp_path / "checkout", shutil.ignore_patterns(".git", ".venv", "__pycache__", ".pytest_cache")
    runs = {"results", "figures", "logs", "runs", ".snakemake"}  # at the top only: benchmarks/results is the code's

    def ignore(folder, names):
        return everywhere(folder, names) | (runs & set(names) if Path(folder) == ROOT else set())

    shutil.copytree(ROOT, copy, ignore=ignore)
    return copy


def test_a_checkout_elsewhere_finds_every_file_current_and_a_page_or_test_edit_changes_none(published, tmp_path):
    work, _ = published
    copy = _checkout_copy(tmp_path)
    append_edit(copy / "docs" / "index.md")
    append_edit(copy / "tests" / "test_publish.py")
    assert stale_files(_tiny_manifest(work), copy) == {}


def test_an_edit_of_one_figures_code_makes_that_figure_and_what_is_made_from_it_stale(published, tmp_path):
    work, _ = published
    copy = _checkout_copy(tmp_path)
    append_edit(copy / "src" / "bubblerep" / "plots" / "fig1.py")
    stale = stale_files(_tiny_manifest(work), copy)
    assert set(stale) == {"docs/figures/fig1_linear_theory.png", "docs/figures/fig1_linear_theory.pdf",
                          "docs/stage_times/fig1.benchmark.tsv", "docs/stage_times.md", "docs/report.html"}
    assert "rule fig1" in stale["docs/figures/fig1_linear_theory.png"]


def test_an_edit_of_a_committed_reference_a_job_read_makes_what_is_downstream_stale(published, tmp_path):
    work, _ = published
    manifest = _tiny_manifest(work)
    read = manifest["provenance"]["checkout_inputs"]
    assert read, "the tiny run reads no committed file"
    copy = _checkout_copy(tmp_path)
    name = sorted(read)[0]
    with open(copy / name, "ab") as f:
        f.write(b"\n")
    stale = stale_files(manifest, copy)  # Snakemake sees no change (the placeholders are newer): the digest does
    assert stale and set(stale.values()) == {"a committed file a job upstream of it read has changed"}, (name, stale)
