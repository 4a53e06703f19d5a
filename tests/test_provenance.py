"""Provenance in committed files: no machine's path, no dirty tree (the code that wrote a file is a commit's),
but for the files the remade paper run rewrites, listed here until it lands (docs "The paper run")."""

import json
import re
from pathlib import Path

import netCDF4

ROOT = Path(__file__).resolve().parents[1]
# written from a dirty tree before the writers were fixed; the paper run's publish rewrites them
WAITING = {"models/case_study_policy.json", "models/case_study_seed1.json", "models/case_study_seed2.json",
           "models/robust_policy.json"}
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
    bad = {name: found_ for name, found_ in found.items() if found_ and name not in WAITING}
    assert len(found) >= 10 and not bad, bad


def test_no_committed_dataset_names_a_dirty_tree_or_a_machines_path():
    bad = {}
    for path in committed("*.nc"):
        with netCDF4.Dataset(path) as ds:
            attrs = {key: ds.getncattr(key) for key in ds.ncattrs() if key != "config"}
        name = path.relative_to(ROOT).as_posix()
        if offences(attrs) and name not in WAITING:
            bad[name] = offences(attrs)
    assert not bad, bad


def test_every_waiting_file_still_offends():
    """An exception that no longer applies is taken off the list."""
    for name in WAITING:
        path = ROOT / name
        if path.suffix == ".nc":
            with netCDF4.Dataset(path) as ds:
                values = {key: ds.getncattr(key) for key in ds.ncattrs() if key != "config"}
        else:
            values = {"written_by": json.loads(path.read_text()).get("written_by")}
        assert offences(values), f"{name} is clean now: take it off WAITING"
