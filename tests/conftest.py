"""Fixtures shared by the test modules.

A reaction run is the suite's most expensive step (seconds to tens of
seconds of simulated physics); ``reaction_runs`` simulates each distinct
run once per session and hands the same record to every test that asks
for it (tests/reaction_runs.py).
"""

import pytest
from reaction_runs import RUNS, ReactionRuns


@pytest.fixture(scope="session")
def reaction_runs() -> ReactionRuns:
    """The session's reaction runs, each simulated once."""
    return RUNS
