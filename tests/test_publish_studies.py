"""A study published from its own run (experiments/publish/studies.py): on a two-rule workflow run for real in
its own git checkout, the entry finds the run file each published file copies, keeps the records upstream of
it, and is judged current at the same code and stale, with the rule and Snakemake's reason, after an edit
of the rule that made it; a file two checkouts made stays with the first."""

import json
import shutil
import subprocess
import sys

import pytest
from test_provenance import SNAKEFILE as TWO_RULES

from bubblerep.experiments.publish.currency import currency_table, stale_study_files
from bubblerep.experiments.publish.studies import merged_config, study_entry, upstream_records, with_entry

SNAKEFILE = TWO_RULES.replace("out/", "results/")  # a study writes under results/, as the pipeline does


def _git(folder, *args):
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=folder, check=True,
                   capture_output=True)


@pytest.fixture
def study(tmp_path):
    """A study's checkout (committed, its config on value 1) run in place, and a repository holding a copy of
    its results/b.txt and a file no job made."""
    checkout = tmp_path / "study-checkout"
    (checkout / "config").mkdir(parents=True)
    (checkout / "Snakefile").write_text(SNAKEFILE)
    (checkout / "reference.txt").write_text("reference\n")
    (checkout / "config" / "config.yaml").write_text("value: 1\n")
    _git(checkout, "init", "-q")
    _git(checkout, "add", ".")
    _git(checkout, "commit", "-qm", "the study's code")
    subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "results/b.txt", "--configfile",
                    "config/config.yaml"], cwd=checkout, check=True, capture_output=True)
    repo = tmp_path / "repo"
    (repo / "docs" / "study").mkdir(parents=True)
    shutil.copyfile(checkout / "results" / "b.txt", repo / "docs" / "study" / "b.txt")
    (repo / "docs" / "study" / "notes.txt").write_text("written by hand\n")
    published = sorted((repo / "docs" / "study").iterdir())
    return checkout, repo, study_entry("s", checkout, {"value": 1}, published, repo)


def test_the_entry_names_the_copied_run_file_its_records_and_the_committed_inputs(study):
    checkout, _, entry = study
    assert entry["sources"] == {"docs/study/b.txt": {"made_by": "copy", "from": ["results/b.txt"]}}
    assert sorted(entry["records"]) == ["results/a.txt", "results/b.txt"]  # b and what it was made from
    assert list(entry["checkout_inputs"]) == ["reference.txt"] and str(checkout) not in json.dumps(entry)
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=checkout, capture_output=True, text=True).stdout.strip()
    assert entry["commit"] == head and entry["checkout"] == "study-checkout"


def test_the_study_is_current_at_its_own_code_and_stale_after_an_edit_of_its_rule(study, tmp_path):
    checkout, _, entry = study
    head = tmp_path / "head"
    shutil.copytree(checkout, head, ignore=shutil.ignore_patterns(".snakemake", "results", ".git"))
    assert stale_study_files(entry, head) == {}
    (head / "Snakefile").write_text(SNAKEFILE.replace("cat {input.a} {input.reference}",
                                                      "cat {input.reference} {input.a}"))
    stale = stale_study_files(entry, head)
    assert list(stale) == ["docs/study/b.txt"]
    assert stale["docs/study/b.txt"].startswith(f"study s (study-checkout, {entry['commit'][:7]}): ")
    assert stale["docs/study/b.txt"].endswith("results/b.txt would be remade (rule b: rule implementation changed)")


def test_a_file_two_checkouts_made_stays_with_the_first_and_an_entry_is_replaced_whole():
    old = {"study": "s", "checkout": "one", "sources": {"x": {}}, "files": {"x": "1"}}
    new = {"study": "s", "checkout": "two", "sources": {"x": {}, "y": {}}, "files": {"x": "1", "y": "2"}}
    merged = with_entry([old], new)  # two's x: a copy of one's (a selection copies a trained policy)
    assert [(e["checkout"], sorted(e["sources"])) for e in merged] == [("one", ["x"]), ("two", ["y"])]
    again = with_entry(merged, {**old, "sources": {"z": {}}, "files": {"z": "3"}})
    assert [(e["checkout"], sorted(e["sources"])) for e in again] == [("one", ["z"]), ("two", ["y"])]
    assert with_entry([], {**old, "sources": {}, "files": {}}) == []  # an entry with no file is not kept


def test_configs_merge_as_snakemakes_configfiles_and_records_upstream_are_followed():
    assert merged_config({"a": {"b": 1, "c": 2}, "d": 1}, {"a": {"c": 3}, "e": 4}) == {
        "a": {"b": 1, "c": 3}, "d": 1, "e": 4}
    records = {"z": {"rule": "c", "input": ["y"]}, "y": {"rule": "b", "input": ["{root}/ref", "x"]},
               "y2": {"rule": "b", "input": ["{root}/ref", "x"]}, "x": {"rule": "a"}, "w": {"rule": "d"}}
    assert list(upstream_records(records, ["z"])) == ["x", "y", "y2", "z"]  # y2: y's job's other output


def test_the_currency_table_counts_each_checkouts_current_files_and_names_why_the_rest_are_not(study, tmp_path):
    checkout, _, entry = study
    head = tmp_path / "head"
    shutil.copytree(checkout, head, ignore=shutil.ignore_patterns(".snakemake", "results", ".git"))
    (head / "Snakefile").write_text(SNAKEFILE.replace('echo {params.value} >', 'echo {params.value} >>'))
    row = currency_table({"studies": [entry]}, head).splitlines()[2]
    assert row == f"| s (study-checkout) | `{entry['commit'][:7]}` | 1 | 0 | rule a: rule implementation changed (1) |"
