"""The committed judgement of the published files (docs/published_check.md, on the paper-run page) is what the
code at HEAD judges them: the run's files and each study checkout's, counted current or stale with the change
they come from (bubblerep published-check --markdown). In the slow tier: one Snakemake DAG per checkout."""

import json
from pathlib import Path

import pytest

from bubblerep.experiments.publish.currency import currency_table

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.slow


def test_the_committed_currency_table_is_the_judgement_at_head():
    manifest = json.loads((ROOT / "docs" / "published.json").read_text())
    assert currency_table(manifest, ROOT) == (ROOT / "docs" / "published_check.md").read_text()
