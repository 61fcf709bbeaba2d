import os

import pytest
from hypothesis import settings

from entrain.walkers import Walker

# The property tests (test_hostile_*, test_env) draw the same examples on every run, so that the
# suite's verdict repeats and a CI failure can be reproduced as it happened. To hunt for new
# failures, draw fresh examples: HYPOTHESIS_PROFILE=explore python -m pytest tests/test_hostile_properties.py
settings.register_profile("repeatable", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "repeatable"))


@pytest.fixture(scope="session")
def standard_walk():
    """120 s of the standard walk (published parameters, u0 = 5.5, dt = 2.5e-4), shared by tests."""
    return Walker().run(120.0)
