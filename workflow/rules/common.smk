# Helpers shared by the rules: the command, the config sections a rule depends on, source hashes.
import hashlib
import os
import sys
from pathlib import Path

import bubblerep
from bubblerep.config import PHYSICS_SECTIONS, sections_json, validate_config
from bubblerep.io import config_json

# the bubblerep command of the interpreter running Snakemake (no activated environment needed)
BUBBLEREP = f'"{sys.executable}" -m bubblerep'
PACKAGE = Path(bubblerep.__file__).parent

# ranges and cross-key rules of every section, checked before any job starts
SETTINGS = validate_config(config)
# each config writes under its own root, so a quick run never replaces the paper run
RESULTS, FIGURES, LOGS = (f"{top}/{SETTINGS.run_name}" for top in ("results", "figures", "logs"))


def source_hash(*parts):
    """SHA-256 of the package files a stage depends on (paths relative to src/bubblerep)."""
    digest = hashlib.sha256()
    for part in parts:
        path = PACKAGE / part
        files = sorted(path.rglob("*.py")) if path.is_dir() else [path]
        for file in files:
            digest.update(str(file.relative_to(PACKAGE)).encode())
            digest.update(file.read_bytes())
    return digest.hexdigest()[:16]


def stage_config(*sections):
    """Canonical JSON of the config sections a rule depends on: its params and its CLI input."""
    return sections_json(config, *sections)


# source of the simulation core, shared by every stage that integrates the model
CORE_SOURCE = ("params.py", "physics/model.py", "solvers", "io.py")


def pa1_tag(value):
    return f"{value:.3f}"


def figure_outputs(stem):
    return [f"{FIGURES}/{stem}.png", f"{FIGURES}/{stem}.pdf"]
