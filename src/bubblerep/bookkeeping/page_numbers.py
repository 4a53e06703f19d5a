"""Every measured number a results page states in its prose, bound to the committed file it comes from.

A *quote* is a number in a page's prose (outside code, link targets and the generated blocks between
``<!-- NAME: begin -->`` and ``<!-- NAME: end -->``, which their own tests hold): a decimal, a percentage, a
ratio (``1.55 ×``) or a count with a unit of measure (``300 cycles``, ``46 ms``). Figure numbers, sizes such as
``21 × 21`` read as a ratio are quotes too, and bind to the config.

The ledger (``docs/results/numbers.json``) holds, per page and in the page's order, each quote with the words
before it and where its value lies (``bound``): a file (one the page cites, the page's own generated blocks, or the
config) and the index of the value in that file's stream of numbers (:func:`file_numbers`), and whether the
page shows it as a percentage of a fraction. :func:`check` reads every value again: a quote that its file no
longer gives (a remade run) or that has no entry (a new sentence) is a problem. :func:`bind` gives new quotes
their entries, from the page's own sources first; it never rebinds a quote whose entry disagrees, since then
the prose must follow the file. A quote that no source gives yet is listed under ``pending`` (a number whose
dataset is not committed, a sum of quotes, an estimate): the list may shrink, never grow, so that every new
number of a page comes with its source. A pending entry with a ``no_source`` reason (:data:`NO_SOURCE`) is one a
person checked, whose value a source shows only by chance (0.1287 read as "13 %"): :func:`bind` leaves it.

A binding finds *a* cell that shows the number, the page's own sources first: a number that a cited file holds
by chance in another cell binds there. Citing the file a sentence quotes, next to it, is what keeps that rare.
"""

from __future__ import annotations

import csv
import json
import math
import re
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

RESULTS = Path("docs") / "results"
NOT_TABLES = ("docs/published.json",)  # the publish's manifest: hashes and records, whose numbers say nothing
NO_SOURCE = "no_source"  # a pending entry a person checked: why no source gives it (a source shows it by chance)
LEDGER = RESULTS / "numbers.json"
CONFIG = Path("config") / "config.yaml"
DATA_SUFFIXES = (".csv", ".tsv", ".json", ".nc", ".yaml", ".md")  # .tsv: a rule's benchmark file
NC_MAX_VALUES = 5000  # a variable larger than this is a map, not something prose quotes
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
BLOCK = re.compile(r"<!-- ([a-z0-9_-]+): begin -->(.*?)<!-- \1: end -->", re.S)
UNITS = ("%", "×", "cycles", "ms", "s", "min", "minutes", "h", "core-minutes", "steps", "actions", "µm", "kHz",
         "MB", "MiB", "GiB", "bar", "λ0")
# a number as the pages write it: 60 000 (thin or plain space between thousands), 0.065, 87.8; then its unit
QUOTE = re.compile(r"(?<![\w.\-/#])(\d{1,3}(?:[ \u2009\u202f]\d{3})+(?![\d.])|\d+(?:\.\d+)?)(?![\w.])"
                   r"(?:\s?(" + "|".join(map(re.escape, UNITS)) + r")(?![\w-]))?")


# a duration as the pages write one (minutes_text: "12 min 05 s"), read as one quote of that many seconds
DURATION = re.compile(r"(?<![\w.\-/#])(\d+) min (\d{1,2}) s(?![\w-])")
SECONDS_AS_MIN_S = "min s"  # a duration quote's unit


class Quote(NamedTuple):
    """One number of a page's prose."""

    text: str      # as written: "87.8 %", "1.55 ×", "300 cycles", "0.065"
    digits: str    # the number alone
    unit: str      # its unit ("" for none)
    context: str   # the words before it (up to 40 characters, whitespace folded): how the ledger finds it
    line: int      # its line on the page


def prose(page_text: str) -> str:
    """The page's prose: fenced and inline code, link targets, comments and generated blocks blanked (each
    replaced by spaces and its newlines, so that line numbers stay)."""
    def blank(match):
        return re.sub(r"[^\n]", " ", match.group(0))

    text = BLOCK.sub(blank, page_text)
    for pattern in (r"```.*?```", r"<!--.*?-->", r"`[^`\n]*`", r"\]\([^)\s]*\)"):
        text = re.sub(pattern, blank, text, flags=re.S)
    return text


def quotes(page_text: str) -> list[Quote]:
    """The page's quotes, in order.

    Args:
        page_text: a results page's Markdown.

    Returns:
        every decimal, every number with a unit of :data:`UNITS` and every duration (``12 min 05 s``: one
        quote of its seconds, unit :data:`SECONDS_AS_MIN_S`); not the bare integers (counts, figure and section
        numbers, years).
    """
    text = prose(page_text)
    found = [(match.start(), match.group(0), str(60 * int(match.group(1)) + int(match.group(2))), SECONDS_AS_MIN_S)
             for match in DURATION.finditer(text)]
    durations = [match.span() for match in DURATION.finditer(text)]
    for match in QUOTE.finditer(text):
        if any(start <= match.start() < end for start, end in durations):
            continue  # part of a duration, quoted whole above
        digits = re.sub(r"[ \u2009\u202f]", "", match.group(1))
        unit = match.group(2) or _column_unit(text, match.start())
        if "." not in digits and not unit or re.search(r"(Section|Sec\.|Table|Fig\.|Figs\.|Eq\.)\s*$",
                                                         text[max(0, match.start() - 12):match.start()]):
            continue  # a count, a size, a year; a section's, table's or figure's number
        found.append((match.start(), " ".join(match.group(0).split()), digits, unit))
    return [Quote(quote, digits, unit, " ".join(text[max(0, at - 120):at].split())[-40:],
                  text.count("\n", 0, at) + 1) for at, quote, digits, unit in sorted(found)]


def _column_unit(text: str, at: int) -> str:
    """The unit a Markdown table's column header gives in parentheses ("RKCK45 (ms)") for a number at ``at`` in one
    of its rows; "" outside a table or without one."""
    start = text.rfind("\n", 0, at) + 1
    line = text[start:text.find("\n", at) if "\n" in text[at:] else len(text)]
    if not line.lstrip().startswith("|"):
        return ""
    lines = text[:start].split("\n")[:-1]
    header = line
    for previous in reversed(lines):  # the table's first line: its header
        if not previous.lstrip().startswith("|"):
            break
        header = previous
    column = line[:at - start].count("|") - 1
    cells = header.strip().strip("|").split("|")
    found = re.search(r"\((" + "|".join(map(re.escape, UNITS)) + r")\)", cells[column]) if column < len(cells) else None
    return found.group(1) if found else ""


def file_numbers(path: Path) -> list[float]:
    """Every finite number of a committed file, in a fixed order: a CSV cell by cell (a text cell's numbers in
    turn), JSON and YAML in document order, a NetCDF's variables by name (those of at most
    :data:`NC_MAX_VALUES` values) then its attributes, a Markdown file's numbers as written.

    Args:
        path: the file.

    Returns:
        its numbers (an unreadable file: none).
    """
    values: list[float] = []

    def add(value) -> None:
        if isinstance(value, bool):
            return
        if isinstance(value, (int, float)):
            if math.isfinite(value):
                values.append(float(value))
        elif isinstance(value, str):
            values.extend(float(t) for t in NUMBER.findall(value) if math.isfinite(float(t)))
        elif isinstance(value, dict):
            for item in value.values():
                add(item)
        elif isinstance(value, (list, tuple)):
            for item in value:
                add(item)

    if path.suffix in (".csv", ".tsv"):
        with path.open(newline="") as f:
            for row in csv.reader(f, delimiter="," if path.suffix == ".csv" else "\t"):
                for cell in row:
                    add(cell)
    elif path.suffix == ".json":
        add(json.loads(path.read_text()))
    elif path.suffix == ".yaml":
        import yaml

        add(yaml.safe_load(path.read_text()))
    elif path.suffix == ".md":
        add(path.read_text())
    elif path.suffix == ".nc":
        import numpy as np
        import xarray as xr

        with xr.open_dataset(path) as ds:
            for name in sorted(map(str, [*ds.data_vars, *ds.coords])):
                array = np.asarray(ds[name].values)
                if array.dtype.kind in "fiu" and array.size <= NC_MAX_VALUES:
                    values.extend(float(v) for v in array.ravel() if np.isfinite(v))
            for key in sorted(ds.attrs):
                add(ds.attrs[key].item() if hasattr(ds.attrs[key], "item") else ds.attrs[key])
    return values


def cited_files(page_text: str, page: Path, root: Path) -> list[Path]:
    """The committed data files a page names (in code spans or links; a folder: its data files), in order.

    Args:
        page_text: the page's Markdown.
        page: its path, relative to ``root``.
        root: the repository.

    Returns:
        paths relative to ``root``, each once.
    """
    found: dict[Path, None] = {}
    for name in re.findall(r"`([^`\s]+)`", page_text) + re.findall(r"\]\(([^)#\s]+)", page_text):
        name = name.rstrip("/.,:;")
        for base in (root, root / page.parent):
            path = (base / name).resolve()
            if not path.is_relative_to(root.resolve()) or not path.exists():
                continue
            # a folder: its tables and records, not its raw datasets (a training log's hundreds of values would
            # give nearly any number a source by chance)
            files = [path] if path.is_file() else [f for f in sorted(path.rglob("*")) if f.suffix != ".nc"]
            for file in files:
                relative = file.relative_to(root.resolve())
                if file.is_file() and file.suffix in DATA_SUFFIXES and _is_table(relative):
                    found[relative] = None
            break
    return list(found)


def _is_table(path: Path) -> bool:
    """Whether a cited file holds data: a CSV, JSON, YAML or NetCDF file, or a generated Markdown table (in a
    folder under docs/, not a page of the site, whose numbers move whenever its prose is edited); nothing under
    docs/results/ (the pages and this ledger)."""
    if path.parent == RESULTS or path.as_posix() in NOT_TABLES:
        return False
    return path.suffix != ".md" or (len(path.parts) > 2 and path.parts[0] == "docs")


def shows(quote: Quote, value: float, scale: float) -> bool:
    """Whether ``value`` times ``scale``, rounded as the quote is written, is the quote."""
    decimals = len(quote.digits.partition(".")[2])
    return f"{abs(value) * scale:.{decimals}f}" == quote.digits


# how a file's value may be shown with a unit: a fraction as a percentage, seconds as ms, minutes or hours
SCALES = {"%": (1.0, 100.0), "ms": (1.0, 1000.0), "min": (1.0, 1 / 60), "minutes": (1.0, 1 / 60),
          "core-minutes": (1.0, 1 / 60), "h": (1.0, 1 / 3600)}


def _scales(quote: Quote) -> tuple[float, ...]:
    return SCALES.get(quote.unit, (1.0,))


class Sources:
    """The numbers of the files a page may quote, read once each."""

    def __init__(self, root: Path):
        self.root, self._numbers = root, {}

    def numbers(self, source: str) -> list[float]:
        """A source's numbers: a file (relative to the root), or ``PAGE#blocks`` for a page's generated blocks."""
        if source not in self._numbers:
            path, _, part = source.partition("#")
            if part == "blocks":
                text = " ".join(body for _, body in BLOCK.findall((self.root / path).read_text()))
                self._numbers[source] = [float(t) for t in NUMBER.findall(text)]
            else:
                self._numbers[source] = file_numbers(self.root / path)
        return self._numbers[source]


def page_sources(page: Path, root: Path) -> list[str]:
    """Where a page's quotes may come from, in the order :func:`bind` tries them: the page's own generated blocks,
    the files it cites, the config."""
    return [f"{page.as_posix()}#blocks", *(p.as_posix() for p in cited_files((root / page).read_text(), page, root)),
            CONFIG.as_posix()]


def _entries_by_key(entries: list[dict]) -> dict[tuple[str, str], list[dict]]:
    keyed: dict[tuple[str, str], list[dict]] = {}
    for entry in entries:
        keyed.setdefault((entry["quote"], entry["context"]), []).append(entry)
    return keyed


def _matched(page_quotes: list[Quote], entries: list[dict]) -> Iterator[tuple[Quote, dict | None]]:
    """Each quote with its ledger entry (the same text and words before it, in order), or None."""
    keyed = _entries_by_key(entries)
    for quote in page_quotes:
        candidates = keyed.get((quote.text, quote.context), [])
        yield quote, (candidates.pop(0) if candidates else None)


def check(root: Path, ledger: dict | None = None) -> list[str]:
    """Every quote of every results page against its ledger entry.

    Args:
        root: the repository.
        ledger: the ledger (default: :data:`LEDGER` read).

    Returns:
        one line per problem: a quote neither bound nor pending, or whose source no longer gives it.
    """
    ledger = json.loads((root / LEDGER).read_text()) if ledger is None else ledger
    sources, problems = Sources(root), []
    for page in sorted((root / RESULTS).glob("*.md")):
        name = page.relative_to(root).as_posix()
        entries = ledger.get("bound", {}).get(name, []) + ledger.get("pending", {}).get(name, [])
        for quote, entry in _matched(quotes(page.read_text()), entries):
            where = f"{name}:{quote.line}: {quote.text!r} (after '{quote.context}')"
            if entry is None:
                problems.append(f"{where}: no source; cite the file it comes from, then bubblerep page-numbers --bind")
            elif "source" in entry:
                values = sources.numbers(entry["source"])
                value = values[entry["index"]] if entry["index"] < len(values) else math.nan
                if not shows(quote, value, entry["scale"]):
                    moved = _find(quote, [entry["source"]], sources) is not None
                    problems.append(f"{where}: {entry['source']} now gives {value * entry['scale']:g} there" + (
                        "; the value moved within it: bubblerep page-numbers --bind" if moved else
                        ": the prose must follow the file (then delete the entry and --bind)"))
    return problems


def bind(root: Path, allow_pending: bool = False) -> tuple[dict, list[str]]:
    """The ledger with an entry for every quote that has none, from the first source of :func:`page_sources` that
    gives it; entries that still match are kept, one whose value moved within its source (a table grew) follows
    it there, and one whose source no longer holds it is kept as it is (a problem for :func:`check`); a pending
    entry with a :data:`NO_SOURCE` reason stays pending.

    Args:
        root: the repository.
        allow_pending: list a quote that no source gives under ``pending`` (the first ledger); else it stays out
            and is reported.

    Returns:
        (the new ledger, the quotes no source gives that are not pending).
    """
    path = root / LEDGER
    old = json.loads(path.read_text()) if path.is_file() else {}
    sources, bound, pending, unbound = Sources(root), {}, {}, []
    for page in sorted((root / RESULTS).glob("*.md")):
        name = page.relative_to(root).as_posix()
        entries = old.get("bound", {}).get(name, []) + old.get("pending", {}).get(name, [])
        for quote, entry in _matched(quotes(page.read_text()), entries):
            if entry is not None and "source" in entry and not _still_shows(quote, entry, sources):
                # the same source, the value moved (a table grew): follow it; a value gone stays a problem
                entry = _find(quote, [entry["source"]], sources) or entry
            if entry is None or ("source" not in entry and NO_SOURCE not in entry):
                found = _find(quote, page_sources(page.relative_to(root), root), sources)
                if found is not None:
                    entry = found
                elif entry is None and not allow_pending:
                    unbound.append(f"{name}:{quote.line}: {quote.text!r} (after '{quote.context}')")
                    continue
                else:
                    entry = {"quote": quote.text, "context": quote.context}
            (bound if "source" in entry else pending).setdefault(name, []).append(entry)
    return {"bound": bound, "pending": pending}, unbound


def _still_shows(quote: Quote, entry: dict, sources: Sources) -> bool:
    values = sources.numbers(entry["source"])
    return entry["index"] < len(values) and shows(quote, values[entry["index"]], entry["scale"])


def _find(quote: Quote, candidates: list[str], sources: Sources) -> dict | None:
    for source in candidates:
        for index, value in enumerate(sources.numbers(source)):
            for scale in _scales(quote):
                if shows(quote, value, scale):
                    return {"quote": quote.text, "context": quote.context, "source": source, "index": index,
                            "scale": scale}
    return None


def write_ledger(root: Path, ledger: dict) -> Path:
    """Write the ledger (:data:`LEDGER`), one entry a line, so that a diff shows which quotes moved.

    Args:
        root: the repository.
        ledger: what :func:`bind` returned.

    Returns:
        its path.
    """
    lines = ["{"]
    for k, part in enumerate(("bound", "pending")):
        lines.append(f' "{part}": {{')
        pages = list(ledger[part].items())
        for i, (name, entries) in enumerate(pages):
            lines.append(f'  "{name}": [')
            lines += [f"   {json.dumps(e, ensure_ascii=False)}{',' if j < len(entries) - 1 else ''}"
                      for j, e in enumerate(entries)]
            lines.append(f"  ]{',' if i < len(pages) - 1 else ''}")
        lines.append(f" }}{',' if k == 0 else ''}")
    lines.append("}")
    path = root / LEDGER
    path.write_text("\n".join(lines) + "\n")
    return path
