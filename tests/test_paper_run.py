"""docs/paper_run.json, the record of the committed paper run (one segment per start), the manifest of what it
published (docs/published.json), and the documentation's account of both: every committed result comes from the
record's commit, but the exceptions the paper-run page lists, each with its own commit."""

import datetime as dt
import fnmatch
import hashlib
import json
import re
from pathlib import Path

import netCDF4

from bubblerep.bookkeeping.stage_times import minutes_text

ROOT = Path(__file__).resolve().parents[1]
RECORD = json.loads((ROOT / "docs" / "paper_run.json").read_text())
PUBLISH = json.loads((ROOT / "docs" / "paper_publish.json").read_text())  # the publish, after the run
MANIFEST = json.loads((ROOT / "docs" / "published.json").read_text())
PAGE = (ROOT / "docs" / "results" / "paper-run.md").read_text()
# committed results that `all` does not compute (the paper-run page's "Not from this run"), by the commit whose
# code computed them: the studies shipped beside the run, and what the run plays without training it
NOT_FROM_THE_RUN = {
    "docs/sweep/seeds/*": "8b66181",
    "docs/universal/study/universal/*": "ec8c524",
    "docs/universal/study/universal_centred/*": "cf01878",
    "docs/universal/study/universal_relu3/*": "cf01878",
    "docs/universal/study/universal_relu3_centred/*": "cf01878",
    "docs/universal/study/universal_relu3_centred_120k/*": "34bf732",
    "models/universal_training/*": "34bf732",
    "models/universal_policy.*": "34bf732",
    "docs/universal/study/measurements/*": "8ee13ea",
    "docs/ablation/*": "3b78b6f",
    "docs/figures/learning_ablation.*": "55df1e4",
    "docs/figures/learning_ablation_terminal_reward.*": "3b78b6f",
    "docs/cluster/*": "0381427",
    "docs/agents/runs/ppo/*": "0fe1aef",  # the SB3 variants and demos, at the commit that built them
    "docs/agents/runs/rppo/*": "0fe1aef",
    "docs/agents/goals.*": "c18b568",  # the pick's goals, its shipped seed and Figs. 6-7 beside the paper's agent
    "docs/agents/selection.json": "c18b568",
    "docs/agents/chosen_seeds.nc": "c18b568",
    "docs/figures/agents_beside.*": "c18b568",
    "models/agents_policy.*": "0fe1aef",  # seed 1 of sac, its card naming the commit that trained it
    "docs/agents/runs/sac/seed3/*": "5b9186f",  # the pick's seeds 3-5, at the commit that picked it
    "docs/agents/runs/sac/seed4/*": "5b9186f",
    "docs/agents/runs/sac/seed5/*": "5b9186f",
    "docs/agents/runs/sac/*": "0fe1aef",
    "docs/agents/runs/sb3_ddpg/*": "0fe1aef",
    "docs/agents/runs/demos/*": "0fe1aef",
    "docs/two_bubbles/search_pilot/sample_search_part1_terminate.nc": "117f661",  # the same part, the window ending it
    "docs/two_bubbles/search_pilot/sample_search_part1_reachable.nc": "117f661",  # ...with reachable targets
    "docs/two_bubbles/sample_search.nc": "e5013b0",  # the search's reference on the settled task, its parts' times
    "docs/two_bubbles/stage_times/sample_search_part*": "e5013b0",
    "docs/two_bubbles/ladder/*": "4b05ce7",  # the coarser searches on the sample
    "docs/two_bubbles/stage_times/ladder_*": "4b05ce7",
    "docs/two_bubbles/runs/*": "e5013b0",  # the pair's SAC seeds, trained on the settled task
    "docs/two_bubbles/stage_times/sac_*": "e5013b0",
    "models/two_bubble_policy.*": "e5013b0",  # seed 2 of them, its card naming the commit that trained it
    "docs/two_bubbles/*_play.nc": "18ee476",  # the shipped policy's plays, the comparison and its figures
    "docs/two_bubbles/seeds/*": "18ee476",
    "docs/two_bubbles/comparison.csv": "18ee476",
    "docs/two_bubbles/selection.json": "18ee476",
    "docs/two_bubbles/stage_times/*_play*": "18ee476",
    "docs/two_bubbles/stage_times/drift*": "18ee476",
    "docs/figures/two_bubble_*": "18ee476",
    "docs/two_bubbles/slice_search.nc": "4b05ce7",  # the success map's slice, after its rounding was allowed
    "docs/two_bubbles/stage_times/slice_search_part*": "4b05ce7",
    "docs/two_bubbles/search_pilot/sample_search_part?_worst.nc": "9534dbf",  # parts 1-2, the worse bubble's reward
    "docs/two_bubbles/search_pilot/sample_search_part2.nc": "ac6955d",  # the sample's parts 2-3 on the paper config
    "docs/two_bubbles/search_pilot/sample_search_part3.nc": "ac6955d",
    "docs/two_bubbles/search_pilot/*": "53eb576",  # the two-bubble search's first part on the paper config
    "docs/agents/runs/*": "2c43ba3",
    "docs/figures/agents.*": "6b70882",
    # the many-seed statistics re-scored from the shipped seeds after the run (the stage's code is the run's)
    "docs/sweep/statistics/*": "7aa8d5e",
    "docs/figures/fig3_seeds.*": "7aa8d5e",
    "docs/figures/fig4_seeds.*": "7aa8d5e",
    "docs/figures/improvement.*": "7aa8d5e",
}
RESULT_FOLDERS = ("docs/figures", "docs/sweep", "docs/evaluate", "docs/velocity_maps", "docs/robustness",
                  "docs/universal", "docs/ablation", "docs/cluster", "docs/agents", "docs/two_bubbles", "docs/physics",
                  "docs/chaos", "models")


def _utc(text: str) -> dt.datetime:
    return dt.datetime.fromisoformat(text)


def _exception(name: str) -> str | None:
    for pattern, commit in NOT_FROM_THE_RUN.items():
        if fnmatch.fnmatch(name, pattern):
            return commit
    return None


def _committed_results() -> list[str]:
    return sorted(p.relative_to(ROOT).as_posix() for top in RESULT_FOLDERS for p in (ROOT / top).rglob("*")
                  if p.is_file() and p.name != ".gitattributes")


def test_the_record_has_every_field_and_its_segments_add_up():
    assert re.fullmatch(r"[0-9a-f]{40}", RECORD["commit"])  # a clean checkout: no -dirty
    assert RECORD["cores"] == 2 and "--cores 2 all publish" in RECORD["command"]
    start, end = _utc(RECORD["start_utc"]), _utc(RECORD["end_utc"])
    assert start.utcoffset() == dt.timedelta(0) and (end - start).total_seconds() >= RECORD["wall_seconds"] - 2
    segments = RECORD["segments"]
    assert abs(sum(s["wall_seconds"] for s in segments) - RECORD["wall_seconds"]) <= 0.1 * len(segments)
    for segment in segments:
        assert segment["machine"]["cpu"] and segment["torch_cpu_capability"] and segment["cores"] == 2
        assert segment["state"] in ("finished", "interrupted", "lost", "failed")
    # every job of `all` finished, and the publish with them
    log = (ROOT / "docs" / "paper_run.log").read_text()
    assert re.findall(r"^Error in rule (\w+):", log.split("# run-record: segment")[-1], re.M) == []
    assert "Finished jobid: 0 (Rule: all)" in log
    assert PUBLISH["exit_code"] == 0 and PUBLISH["commit"] == MANIFEST["published_by"]
    assert "publish" in PUBLISH["command"] and "--cores 2" in PUBLISH["command"]


def test_the_paper_run_page_states_the_records_numbers():
    assert f"**{minutes_text(RECORD['wall_seconds'])}**" in PAGE
    assert f"commit `{RECORD['commit'][:7]}`" in PAGE and f"from commit `{PUBLISH['commit'][:7]}`" in PAGE
    for segment in RECORD["segments"]:
        assert minutes_text(segment["wall_seconds"]) in PAGE
        for stamp in (segment["start_utc"], segment["end_utc"]):
            assert _utc(stamp).strftime("%H:%M:%S") in PAGE


def test_every_published_file_is_committed_as_the_run_wrote_it():
    assert MANIFEST["commit"] == RECORD["commit"]
    changed = [name for name, digest in MANIFEST["files"].items()
               if hashlib.sha256((ROOT / name).read_bytes()).hexdigest() != digest]
    assert len(MANIFEST["files"]) > 100 and not changed, changed


def test_every_committed_result_is_the_runs_or_a_listed_exception():
    """A figure, table, dataset or policy that the run did not publish is one the page lists, with its commit."""
    strays = [name for name in _committed_results() if name not in MANIFEST["files"] and _exception(name) is None]
    assert not strays, strays
    for pattern, commit in NOT_FROM_THE_RUN.items():
        assert f"`{pattern.rstrip('*')}" in PAGE, pattern
        assert f"`{commit}`" in PAGE, (pattern, commit)


def test_each_study_checkout_in_the_manifest_is_the_one_the_page_lists_and_its_files_are_committed_as_copied():
    """The manifest's studies (bubblerep publish-study) name, for each file, the checkout whose job made it: its
    code commit is the one the page's list gives that file, and the committed copy is the bytes it recorded."""
    studies = MANIFEST["studies"]
    assert {s["study"] for s in studies} == {"agents", "two_bubbles"}
    for study in studies:
        for name, digest in study["files"].items():
            assert name not in MANIFEST["files"] and _exception(name) == study["commit"][:7], (name, study["checkout"])
            assert hashlib.sha256((ROOT / name).read_bytes()).hexdigest() == digest, name
            assert study["sources"][name]["from"] and all(s in study["records"] for s in study["sources"][name]["from"])


def _commits_named(name: str) -> list[str]:
    """The commits a committed file names as the one that computed it: a dataset's ``git_commit``, a card's
    training commit."""
    if name.endswith(".nc"):
        with netCDF4.Dataset(ROOT / name) as ds:
            return [ds.git_commit] if "git_commit" in ds.ncattrs() else []
    if name.endswith(".json") and name.startswith("models/"):
        return [json.loads((ROOT / name).read_text())["training"]["git_commit"]]
    return []


def test_the_cards_the_run_trained_were_written_by_its_publish():
    cards = [name for name in MANIFEST["files"] if name.startswith("models/") and name.endswith(".json")]
    assert len(cards) >= 4
    for name in cards:
        assert json.loads((ROOT / name).read_text())["written_by"] == MANIFEST["published_by"], name


def test_every_commit_a_committed_dataset_or_card_names_is_the_runs_or_its_exceptions():
    wrong = {}
    for name in _committed_results():
        expected = RECORD["commit"][:7] if name in MANIFEST["files"] else _exception(name)
        found = [commit[:12] for commit in _commits_named(name) if not commit.startswith(expected)]
        if found:
            wrong[name] = (found, expected)
    assert not wrong, wrong
