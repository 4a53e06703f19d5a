"""docs/paper_run.json, the record of the committed paper run, and the documentation's account of it."""

import datetime as dt
import json
import re
from pathlib import Path

from bubblerep.bookkeeping.stage_times import minutes_text, read_benchmarks

ROOT = Path(__file__).resolve().parents[1]
RECORD = json.loads((ROOT / "docs" / "paper_run.json").read_text())


def _utc(text: str) -> dt.datetime:
    return dt.datetime.fromisoformat(text)


def test_the_record_has_every_field_and_they_agree():
    assert RECORD["exit_code"] == 0
    assert re.fullmatch(r"[0-9a-f]{40}", RECORD["commit"])  # a clean checkout: no -dirty
    start, end = _utc(RECORD["start_utc"]), _utc(RECORD["end_utc"])
    assert start.utcoffset() == dt.timedelta(0) and end.utcoffset() == dt.timedelta(0)
    assert abs((end - start).total_seconds() - RECORD["wall_seconds"]) <= 2.0
    assert RECORD["cores"] == 2 and "--cores 2 all" in RECORD["command"]
    assert RECORD["machine"]["logical_cores"] >= RECORD["cores"] and RECORD["machine"]["cpu"]
    # every job but the `all` target (and the figure targets that only gather files) wrote a benchmark
    assert len(read_benchmarks(ROOT / "docs" / "stage_times")) < RECORD["jobs"]


def test_the_paper_run_page_states_the_records_numbers():
    section = (ROOT / "docs" / "results" / "paper-run.md").read_text()
    assert f"**{minutes_text(RECORD['wall_seconds'])}**" in section
    assert f"commit `{RECORD['commit'][:7]}`" in section
    assert f"{RECORD['jobs']} jobs" in section
    for stamp in (RECORD["start_utc"], RECORD["end_utc"]):
        assert _utc(stamp).strftime("%H:%M:%S") in section
