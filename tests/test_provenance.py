"""Provenance in committed files: no machine's path, no dirty tree (the code that wrote a file is a commit's)."""

import json
import re
from pathlib import Path

import netCDF4

ROOT = Path(__file__).resolve().parents[1]
MACHINE_PATH = re.compile(r"(?:^|[\s:=\"'])/(?:work|home|tmp|root|Users|opt|mnt)/")


def committed(pattern: str) -> list[Path]:
    return sorted(p for top in ("docs", "models") for p in (ROOT / top).rglob(pattern))


def offences(values: dict) -> list[str]:
    return [f"{key}: {value!r:.80}" for key, value in values.items() if isinstance(value, str)
            and (value.endswith("-dirty") or MACHINE_PATH.search(value))]


def test_no_card_names_a_dirty_tree_or_a_machines_path():
    found = {}
    for path in committed("*.json"):
        card = json.loads(path.read_text())
        if isinstance(card, dict) and "policy_sha256" in card:
            found[path.relative_to(ROOT).as_posix()] = offences({"written_by": card.get("written_by"),
                                                                 **card.get("training", {})})
    bad = {name: found_ for name, found_ in found.items() if found_}
    assert len(found) >= 10 and not bad, bad


def test_no_committed_dataset_names_a_dirty_tree_or_a_machines_path():
    bad = {}
    for path in committed("*.nc"):
        with netCDF4.Dataset(path) as ds:
            attrs = {key: ds.getncattr(key) for key in ds.ncattrs() if key != "config"}
        name = path.relative_to(ROOT).as_posix()
        if offences(attrs):
            bad[name] = offences(attrs)
    assert not bad, bad
