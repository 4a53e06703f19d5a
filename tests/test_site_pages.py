"""The documentation pages as a reader meets them: lists that render as lists, headings on long pages, every
committed figure shown, no markup the browser would swallow. (The strict build catches none of these.)"""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def pages() -> list[Path]:
    """The site's pages: every Markdown file but what mkdocs.yml's exclude_docs leaves out (the committed study
    files, and the table fragments a page embeds)."""
    import pathspec
    import yaml

    excluded = yaml.safe_load((ROOT / "mkdocs.yml").read_text())["exclude_docs"]
    spec = pathspec.GitIgnoreSpec.from_lines(excluded.splitlines())
    return sorted(p for p in DOCS.rglob("*.md") if not spec.match_file(p.relative_to(DOCS).as_posix()))


def prose_lines(text: str):
    """(line number, line) outside fenced code blocks."""
    fenced = False
    for number, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if not fenced:
            yield number, line


LIST_ITEM = re.compile(r"^(\s*)([-*+]|\d+\.) ")


def glued_lists(text: str) -> list[int]:
    """Lines that start a list straight after a paragraph line: Python-Markdown renders them as run-on text."""
    glued, previous = [], ""
    for number, line in prose_lines(text):
        starts_list = LIST_ITEM.match(line) and not line.startswith(" ")
        after_prose = (previous.strip() and not LIST_ITEM.match(previous) and not previous.startswith((" ", "#", "|",
                                                                                                        "<", "!!!")))
        if starts_list and after_prose:
            glued.append(number)
        previous = line
    return glued


def test_the_list_check_finds_a_list_glued_to_its_paragraph():
    assert glued_lists("Some text:\n- one\n- two\n") == [2]
    assert glued_lists("Some text:\n\n- one\n- two\n  more of two\n- three\n") == []
    assert glued_lists("```\ntext\n- not a list\n```\n") == []


@pytest.mark.parametrize("page", pages(), ids=lambda p: p.relative_to(DOCS).as_posix())
def test_every_list_has_a_blank_line_before_it(page):
    assert glued_lists(page.read_text()) == [], f"{page.relative_to(ROOT)}: add a blank line before these lines"


def words(text: str) -> int:
    return sum(len(line.split()) for _, line in prose_lines(text))


@pytest.mark.parametrize("page", pages(), ids=lambda p: p.relative_to(DOCS).as_posix())
def test_no_page_over_800_words_without_a_section_heading(page):
    text = page.read_text()
    assert words(text) <= 800 or any(line.startswith("## ") for _, line in prose_lines(text)), (
        f"{page.relative_to(ROOT)}: {words(text)} words and no ## heading")


def test_every_committed_figure_is_shown_on_a_page():
    shown = set()
    for page in pages():
        shown |= {Path(m).name for m in re.findall(r"!\[[^\]]*\]\(([^)\s]+\.png)\)", page.read_text())}
    committed = {p.name for p in (DOCS / "figures").glob("*.png")}
    assert committed - shown == set(), "embed these figures (![caption](...png)) on a page"


@pytest.mark.parametrize("page", pages(), ids=lambda p: p.relative_to(DOCS).as_posix())
def test_no_angle_bracket_placeholder_outside_code(page):
    """``<run_name>`` in prose is an HTML tag to the browser, which swallows it."""
    bad = []
    for number, line in prose_lines(page.read_text()):
        prose = re.sub(r"`[^`]*`", "", line)
        if re.search(r"<[a-z_]+>", prose) and not re.search(r"<(br|sub|sup|b|i|em|strong|code|details|summary)>",
                                                              prose):
            bad.append(number)
    assert bad == [], f"{page.relative_to(ROOT)}: put these placeholders in backticks"


@pytest.mark.parametrize("page", sorted((DOCS / "results").glob("*.md")), ids=lambda p: p.name)
def test_a_results_page_states_results_and_leaves_history_to_the_changelog(page):
    """No long paragraph of commit hashes on a results page: how a run was remade, which commit failed and why,
    is the changelog's or the run record's (a paragraph of 200 words or more naming two commits or more)."""
    for paragraph in page.read_text().split("\n\n"):
        if all(line.startswith(("|", "<!--")) for line in paragraph.strip().splitlines()):
            continue  # a table (in its generated block's markers)
        commits = set(re.findall(r"`([0-9a-f]{7,40})`", paragraph))
        assert not (len(paragraph.split()) >= 200 and len(commits) >= 2), paragraph[:300]
