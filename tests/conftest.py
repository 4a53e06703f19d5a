import pytest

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
