import pytest

from bubblerep.params import Solver, System


@pytest.fixture(scope="session")
def system():
    return System()


@pytest.fixture(scope="session")
def solver():
    return Solver()
