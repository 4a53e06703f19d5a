import shutil

import pytest

from bubblerep.bookkeeping.stage_sources import ROOT as PACKAGE_ROOT
from bubblerep.params import Solver, System


@pytest.fixture(scope="session")
def system():
    return System()


@pytest.fixture(scope="session")
def solver():
    return Solver()


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    """The tiny config's DAG run once (``test_pipeline.TARGETS``), read by every test that needs its outputs."""
    from test_pipeline import TARGETS, TINY, snakemake

    path = tmp_path_factory.mktemp("dag")
    proc = snakemake(path, TINY, *TARGETS)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return path


@pytest.fixture
def package(tmp_path):
    """A copy of the bubblerep package folder, to edit without touching the tree (the code-hash tests)."""
    root = tmp_path / "bubblerep"
    shutil.copytree(PACKAGE_ROOT, root, ignore=shutil.ignore_patterns("__pycache__"))
    return root


def append_edit(path):
    """An edit of a source file that changes its bytes and nothing it does."""
    with open(path, "a") as f:
        f.write("\n# an edit\n")
