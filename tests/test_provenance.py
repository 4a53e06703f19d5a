"""Published results judged by stage (bookkeeping/provenance.py): on a two-rule workflow run for real, the kept
records say nothing is to be remade at the same code, and name exactly the changed job and those downstream
after an edit of its params, its shell text or a committed file it reads; a new rule upstream of nothing
leaves the run current."""

import subprocess
import sys

import pytest

from bubblerep.bookkeeping.provenance import (
    NOT_IN_DAG,
    ROOT_TOKEN,
    UPSTREAM,
    file_digests,
    kept_records,
    outputs_to_remake,
    pending_outputs,
    record_path,
    repository_inputs,
)

SNAKEFILE = '''
rule all:
    input: "out/b.txt"

rule a:
    output: "out/a.txt"
    params: value=config["value"]
    shell: "echo {params.value} > {output}"

rule b:
    input: a=rules.a.output, reference=workflow.basedir + "/reference.txt"
    output: "out/b.txt"
    shell: "cat {input.a} {input.reference} > {output}"
'''


@pytest.fixture
def run(tmp_path):
    """A checkout (its Snakefile and a committed reference) and a run of it in its own working directory."""
    root = tmp_path / "checkout"
    root.mkdir()
    (root / "Snakefile").write_text(SNAKEFILE)
    (root / "reference.txt").write_text("reference\n")
    workdir = tmp_path / "run"
    subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(root / "Snakefile"), "--directory",
                    str(workdir), "--cores", "1", "all", "--config", "value=1"], check=True, capture_output=True)
    return root, kept_records(workdir, root, ["out/"])


def test_the_kept_records_hold_the_checkout_as_a_token_and_name_its_files(run):
    root, records = run
    assert sorted(records) == ["out/a.txt", "out/b.txt"]
    assert records["out/b.txt"]["rule"] == "b" and "starttime" not in records["out/b.txt"]
    assert f"{ROOT_TOKEN}/reference.txt" in records["out/b.txt"]["input"] and str(root) not in str(records)
    assert repository_inputs(records) == ["reference.txt"]
    assert file_digests(root, ["reference.txt", "gone.txt"])["gone.txt"] is None


def test_at_the_same_code_nothing_is_remade_and_a_new_rule_changes_nothing(run):
    root, records = run
    assert outputs_to_remake(records, root, {"value": 1}, ["all"]) == {}
    (root / "Snakefile").write_text(SNAKEFILE + '\nrule c:\n    output: "out/c.txt"\n    shell: "touch {output}"\n')
    assert outputs_to_remake(records, root, {"value": 1}, ["all"]) == {}


def test_a_changed_param_remakes_its_job_and_those_downstream(run):
    root, records = run
    assert outputs_to_remake(records, root, {"value": 2}, ["all"]) == {"out/a.txt": "rule a: params changed",
                                                                    "out/b.txt": f"rule b: {UPSTREAM}"}


def test_a_changed_shell_text_remakes_that_job_alone(run):
    root, records = run
    (root / "Snakefile").write_text(SNAKEFILE.replace("cat {input.a} {input.reference}",
                                                      "cat {input.reference} {input.a}"))
    remade = outputs_to_remake(records, root, {"value": 1}, ["all"])
    assert remade == {"out/b.txt": "rule b: rule implementation changed"}


def test_a_record_lies_where_snakemake_keeps_it(tmp_path):
    long = "results/" + "x" * 400 + ".nc"
    assert record_path("out/a.txt").name == "b3V0L2EudHh0"
    parts = record_path(long).parts
    assert all(part.startswith("@") for part in parts[:-1]) and len(parts) > 1
    assert "".join(p.removeprefix("@") for p in parts).startswith("cmVzdWx0cy94eHh4")


def test_a_table_that_is_not_a_summary_is_refused():
    with pytest.raises(ValueError, match="not a snakemake --summary"):
        pending_outputs("Building DAG of jobs...\n")
    table = ("output_file\tdate\trule\tlog-file(s)\tstatus\tplan\n"
             "a\t-\tr\t\tok\tno update\nb\t-\ts\t\tx\tupdate pending\n")
    assert pending_outputs(table) == ({"b": "rule s: x"}, {"a", "b"})


def test_an_output_its_targets_no_longer_make_is_to_be_remade(run):
    root, records = run
    (root / "Snakefile").write_text(SNAKEFILE.replace('input: "out/b.txt"', 'input: "out/a.txt"'))
    assert outputs_to_remake(records, root, {"value": 1}, ["all"]) == {"out/b.txt": NOT_IN_DAG}


def test_the_checkout_judged_must_be_a_workflow(run, tmp_path):
    _, records = run
    (tmp_path / "empty").mkdir()
    with pytest.raises(RuntimeError, match="snakemake --summary failed"):
        outputs_to_remake(records, tmp_path / "empty", {"value": 1}, ["all"])
