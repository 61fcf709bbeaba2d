import pytest

from entrain.walkers import Walker


@pytest.fixture(scope="session")
def standard_walk():
    """120 s of the standard walk (published parameters, u0 = 5.5, dt = 2.5e-4), shared by tests."""
    return Walker().run(120.0)
