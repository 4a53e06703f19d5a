"""What counts as publish's own code (experiments/publish/currency.py): its modules, the publish rule's file and
the report's captions; a test or a page is not."""

import shutil
from pathlib import Path

from conftest import append_edit

from bubblerep.experiments.publish.currency import publish_code_hash

ROOT = Path(__file__).resolve().parents[1]


def test_publishs_hash_covers_its_rule_and_the_reports_captions_and_not_a_test(tmp_path):
    for folder in ("src", "workflow", "tests"):
        shutil.copytree(ROOT / folder, tmp_path / folder, ignore=shutil.ignore_patterns("__pycache__"))
    before = publish_code_hash(tmp_path)
    assert before == publish_code_hash(ROOT)  # the checkout's path is not in it
    append_edit(tmp_path / "tests" / "test_currency.py")
    assert publish_code_hash(tmp_path) == before
    for edited in ("workflow/report/fig1.rst", "workflow/rules/publish.smk",
                   "src/bubblerep/experiments/publish/release.py"):
        with open(tmp_path / edited, "a") as f:
            f.write("\n")
        assert publish_code_hash(tmp_path) != before, edited
        before = publish_code_hash(tmp_path)
