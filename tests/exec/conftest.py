"""Fixtures of the evaluation tests: a real design derived from the shipped grammar."""

from __future__ import annotations

import pytest

#: The original README's FrozenLake design as rule indices (original-semantics §1.11).
FROZEN_LAKE = [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]
FROZEN_LAKE_TEXT = ",".join(map(str, FROZEN_LAKE))


@pytest.fixture(scope="session")
def standard():
    """The shipped standard grammar: a grammar that does not load fails these tests."""
    from rgdsl.lang import load_grammar

    return load_grammar("standard")


@pytest.fixture(scope="session")
def frozen_lake(standard):
    """Design graph of the README's FrozenLake sequence."""
    from rgdsl.derive import replay, replay_indices

    return replay(standard, replay_indices(standard, FROZEN_LAKE))


@pytest.fixture
def frozen_lake_text() -> str:
    """The FrozenLake sequence as ``--indices`` takes it."""
    return FROZEN_LAKE_TEXT
