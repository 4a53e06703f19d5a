"""The headline numbers the README, the site's front page and the results pages state in prose are the
committed results' (docs/): a remade paper run that changes one fails here until the prose follows."""

import csv
import re
from collections import Counter
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _rows(path: Path) -> list[dict]:
    with path.open() as f:
        return list(csv.DictReader(f))


def _pct(value: str) -> str:
    return f"{100 * float(value):.1f} %"


@pytest.fixture(scope="module")
def controllers() -> dict:
    return {row["controller"]: row for row in _rows(DOCS / "evaluate" / "controllers.csv")}


@pytest.fixture(scope="module")
def combined() -> dict:
    return {row["policy"]: row for row in _rows(DOCS / "robustness" / "summary.csv")
            if row["perturbation"] == "combined"}


@pytest.mark.parametrize("page", ["README.md", "docs/index.md", "docs/results/evaluation.md"])
def test_the_policys_map_success_and_case_study(page, controllers):
    text = (ROOT / page).read_text()
    policy, push = controllers["policy"], controllers["constant_push"]
    assert _pct(policy["success"]) in text and f"{_pct(policy['success_within_15_steps'])} within 15 steps" in text
    assert f"{int(float(policy['case_cycles']))} cycles" in text
    assert f"{int(float(push['case_cycles']))}" in text and f"{float(push['case_ratio_to_policy']):.1f} ×" in text


@pytest.mark.parametrize("page", ["README.md", "docs/index.md", "docs/results/robustness.md"])
def test_the_robust_policys_success_under_every_perturbation(page, combined):
    assert _pct(combined["robust"]["success_mean"]) in (ROOT / page).read_text()


def test_the_claims_count():
    verdicts = Counter(row["verdict"] for row in _rows(DOCS / "claims.csv"))
    total = sum(verdicts.values())
    assert f"{verdicts['reproduced']} of the paper's {total} claims are reproduced" in (ROOT / "README.md").read_text()
    assert f"{total} claims with their criteria" in (DOCS / "index.md").read_text()


@pytest.mark.parametrize("page", ["README.md", "docs/index.md"])
def test_the_training_findings_on_many_seeds(page):
    findings = _rows(DOCS / "sweep" / "statistics" / "findings.csv")
    verdicts = Counter(row["verdict"] for row in findings)
    one_seed = Counter()  # seed -> findings reproduced on that seed alone
    for row in findings:
        for item in row["one_seed_verdicts"].split():
            seed, verdict = item.split(":")
            one_seed[seed] += verdict == "reproduced"
    text = (ROOT / page).read_text()
    assert f"{verdicts['contradicted']} contradicted" in text and f"{verdicts['unresolved']} unresolved" in text
    assert f"{min(one_seed.values())} to {max(one_seed.values())} of {len(findings)}" in text


@pytest.mark.parametrize("page", ["README.md", "docs/index.md"])
def test_the_universal_policys_success_over_its_training_range(page):
    rows = {float(row["level"]): row for row in _rows(DOCS / "robustness" / "summary.csv")
            if row["policy"] == "universal" and row["perturbation"] in ("nominal", "radius")}
    inner = [float(rows[level]["success_mean"]) for level in rows if -0.1 <= level <= 0.05 + 1e-9]  # 54-63 um
    text = (ROOT / page).read_text()
    assert f"{100 * min(inner):.1f}–{100 * max(inner):.1f} %" in text
    assert f"{_pct(rows[0.1]['success_mean'])} at 66 µm" in text


@pytest.mark.parametrize("page", ["README.md", "docs/index.md", "docs/results/evaluation.md"])
def test_the_case_studys_ensemble_and_the_push_over_the_agent_on_the_medians(page, controllers):
    """The ensemble's numbers are the committed digest's members (tests/data/digests.json, the paper config, this
    code); the push's ensemble is every member alike (weak driving is regular), its one trajectory's cycles."""
    import json
    import re

    from bubblerep.experiments.evaluate.ensemble import summarise

    digests = json.loads((ROOT / "tests" / "data" / "digests.json").read_text())["entries"]
    cycles = digests["case_study_ensemble"]["values"]["cycles"]
    summary = summarise(cycles)
    reached = sum(c >= 0 for c in cycles)
    text = " ".join((ROOT / page).read_text().split())
    assert re.search(rf"median \**{summary.median:.0f} cycles\**|median {summary.median:.0f} \(", text)
    assert f"{summary.q1:.0f}–{summary.q3:.0f}" in text and f"{reached} of {len(cycles)}" in text
    ratio = float(controllers["constant_push"]["case_cycles"]) / summary.median
    assert f"{ratio:.1f} × on the" in text or f"**{ratio:.1f} ×** on the medians" in text


def test_the_universal_pages_first_table_is_the_committed_datasets():
    """The opening table of *Universal control* (why a policy needs R0) quotes the datasets the page's generated
    tables come from, to 0.1 %: it once held rounded numbers of another measurement."""
    from bubblerep.io import load_netcdf

    docs = Path(__file__).resolve().parents[1] / "docs"
    text = (docs / "results" / "universal.md").read_text()
    block = text.split("<!-- why-r0: begin -->\n", 1)[1].split("<!-- why-r0: end -->", 1)[0]
    rows = [line.strip("|").split("|") for line in block.splitlines()[2:]]
    quoted = {cells[0].strip(): [float(c.strip().rstrip(" %")) for c in cells[1:]] for cells in rows}
    radii = [54.0, 57.0, 60.0, 63.0, 66.0]
    ours = load_netcdf(docs / "universal" / "universal.nc")
    first = load_netcdf(docs / "universal" / "study" / "measurements" / "universal_seed2" / "universal.nc")

    def pct(values):
        return [round(100 * float(v), 1) for v in values]

    expected = {
        "nominal policy": pct(ours.grid_success.sel(policy="nominal", grid_radius_um=radii).values),
        "robust policy": pct(ours.grid_success.sel(policy="robust", grid_radius_um=radii).values),
        "direct search": pct(ours.map_success.sel(controller="direct_search", map_radius_um=radii).values),
        "the first universal policy": pct(first.grid_success.sel(policy="universal", grid_radius_um=radii).values),
        "the universal policy": pct(ours.grid_success.sel(policy="universal", grid_radius_um=radii).values),
    }
    for name, values in expected.items():
        row = next(v for label, v in quoted.items() if label.split(" (")[0].split(",")[0] == name)
        assert row == values, name
    assert len(quoted) == len(expected)


def test_every_bound_number_of_the_results_pages_is_what_its_file_gives():
    """docs/results/numbers.json binds each measured number of a results page's prose to a value of a committed file
    (bubblerep.bookkeeping.page_numbers): a remade run that changes one, or a new number without a source, fails."""
    from bubblerep.bookkeeping.page_numbers import check

    assert check(ROOT) == []


def test_the_pending_numbers_only_shrink():
    """Quotes that no committed file gives yet (a dataset not committed, a sum, an estimate) are listed as pending;
    the list started at 217 and may only shrink: a new number comes with its source (113 after the earlier
    draws' tables and the claims table were cited, and the studies' compute tables generated; 76 after the
    pages cited the studies' logs, the many-seed comparisons and the Xeon run's controllers table; 16 after
    the publish derived the tables of the datasets too large to commit; 12 once a sentence
    stopped quoting a band of the growth map; 6 once the drift check was a stage and the Xeon run's packing a
    committed table). What is left is a goal or an estimate, and says so: no measurement is pending."""
    import json

    from bubblerep.bookkeeping.page_numbers import NO_SOURCE

    ledger = json.loads((DOCS / "results" / "numbers.json").read_text())
    pending = [entry for entries in ledger["pending"].values() for entry in entries]
    assert len(pending) <= 6 and all(NO_SOURCE in entry for entry in pending)
    assert all(re.search(r"\bgoal|\bestimate", entry[NO_SOURCE]) for entry in pending), pending


def test_a_pending_number_a_person_checked_is_not_bound_by_chance(tmp_path):
    from bubblerep.bookkeeping import page_numbers as pn

    page = _tiny_repo(tmp_path, value="0.1287")  # "87.5 %" is not there; a page's "13 %" would read 0.1287
    page.write_text("From `docs/scores.csv`: the drift agrees within 13 %.\n")
    ledger, _ = pn.bind(tmp_path)
    assert ledger["bound"]["docs/results/page.md"][0]["source"] == "docs/scores.csv"  # by chance
    entry = ledger["bound"].pop("docs/results/page.md")[0]
    ledger["pending"] = {"docs/results/page.md": [{"quote": entry["quote"], "context": entry["context"],
                                                    pn.NO_SOURCE: "a sum over the bins, no file holds it"}]}
    pn.write_ledger(tmp_path, ledger)
    again, unbound = pn.bind(tmp_path)
    assert unbound == [] and "docs/results/page.md" not in again["bound"]
    assert again["pending"]["docs/results/page.md"][0][pn.NO_SOURCE].startswith("a sum")
    assert pn.check(tmp_path) == []


def _tiny_repo(tmp_path, value="0.875"):
    (tmp_path / "docs" / "results").mkdir(parents=True)
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_text("env: {step_cycles: 50}\n")
    (tmp_path / "docs" / "scores.csv").write_text(f"run,success\na,{value}\n")
    page = tmp_path / "docs" / "results" / "page.md"
    page.write_text("From `docs/scores.csv`: run a reaches **87.5 %** in 50 cycles.\n")
    return page


def test_a_remade_file_or_a_new_sentence_is_a_problem_and_never_rebound(tmp_path):
    from bubblerep.bookkeeping import page_numbers as pn

    page = _tiny_repo(tmp_path)
    ledger, unbound = pn.bind(tmp_path)
    assert unbound == [] and [(e["quote"], e["source"], e["scale"]) for e in ledger["bound"]["docs/results/page.md"]] \
        == [("87.5 %", "docs/scores.csv", 100.0), ("50 cycles", "config/config.yaml", 1.0)]
    pn.write_ledger(tmp_path, ledger)
    assert pn.check(tmp_path) == []
    (tmp_path / "docs" / "scores.csv").write_text("run,success\na,0.9\n")  # a remade run
    [problem] = pn.check(tmp_path)
    assert "'87.5 %'" in problem and "now gives 90" in problem
    assert pn.bind(tmp_path)[0]["bound"]["docs/results/page.md"][0]["index"] == ledger["bound"][
        "docs/results/page.md"][0]["index"]  # kept as it was: the prose must follow
    (tmp_path / "docs" / "scores.csv").write_text("run,success\nb,0.5\na,0.875\n")  # a row added: the value moved
    [problem] = pn.check(tmp_path)
    assert "moved within it" in problem
    pn.write_ledger(tmp_path, pn.bind(tmp_path)[0])
    assert pn.check(tmp_path) == []
    page.write_text(page.read_text() + "It took 12.5 min.\n")  # a new number, from no file
    assert any("'12.5 min'" in p and "no source" in p for p in pn.check(tmp_path))
    [unbound] = pn.bind(tmp_path)[1]
    assert unbound.startswith("docs/results/page.md:2: '12.5 min' (after '") and "It took" in unbound


def test_quotes_skip_code_links_and_generated_blocks_and_read_spaced_thousands():
    from bubblerep.bookkeeping.page_numbers import quotes

    text = ("`0.5 s` [a](b/1.5.md) <!-- t: begin -->| 2.5 % |<!-- t: end --> 120 000 steps, 0.065 ms, "
            "Fig. 7, Section 3.1, 3 seeds, 1.55 ×, 29.4\nminutes")
    assert [(q.text, q.digits, q.unit) for q in quotes(text)] == [
        ("120 000 steps", "120000", "steps"), ("0.065 ms", "0.065", "ms"), ("1.55 ×", "1.55", "×"),
        ("29.4 minutes", "29.4", "minutes")]
    table = "| case | RKCK45 (ms) | steps |\n|---|---|---|\n| 0.2 | 4.56 | 155 |\n"
    assert [(q.text, q.unit) for q in quotes(table)] == [("0.2", ""), ("4.56", "ms")]  # a column's unit
    durations = quotes("took 12 min 05 s, then 2.5 s and 147 min 33 s")  # one quote each, of its seconds
    assert [(q.text, q.digits) for q in durations] == [("12 min 05 s", "725"), ("2.5 s", "2.5"),
                                                       ("147 min 33 s", "8853")]


def test_a_duration_binds_to_a_benchmark_files_seconds_and_the_manifest_is_no_source(tmp_path):
    from bubblerep.bookkeeping import page_numbers as pn

    page = _tiny_repo(tmp_path)
    (tmp_path / "docs" / "job.benchmark.tsv").write_text("s\th:m:s\tcpu_time\n774.59\t0:12:54\t751.74\n")
    (tmp_path / "docs" / "published.json").write_text('{"files": {"a": 775}}')
    page.write_text("The job (`docs/published.json`, `docs/job.benchmark.tsv`) took 12 min 55 s, 12 min 32 s "
                    "of CPU time.\n")
    ledger, unbound = pn.bind(tmp_path)
    assert unbound == [] and [(e["quote"], e["source"], e["index"]) for e in ledger["bound"]["docs/results/page.md"]] \
        == [("12 min 55 s", "docs/job.benchmark.tsv", 0), ("12 min 32 s", "docs/job.benchmark.tsv", 4)]
