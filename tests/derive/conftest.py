"""Fixtures: the standard grammar built by hand, and (when the compiler exists) from ``.rg``."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fixtures import standard_grammar, toy_grammar

from rgdsl.derive.grammar import Grammar

#: The FrozenLake README sequence of original-semantics §1.11.
FROZEN_LAKE = [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]


def compiled_standard() -> Grammar:
    """``load_grammar("standard")``, or skip while the ``.rg`` compiler is not there yet."""
    lang = pytest.importorskip("rgdsl.lang")
    load = getattr(lang, "load_grammar", None)
    if load is None:
        pytest.skip("rgdsl.lang.load_grammar is not available yet")
    return load("standard")


@pytest.fixture
def standard() -> Grammar:
    return standard_grammar()


@pytest.fixture
def toy() -> Grammar:
    return toy_grammar()


@pytest.fixture(params=["hand-built", "compiled"])
def any_standard(request: pytest.FixtureRequest) -> Grammar:
    """The standard grammar both ways; the tests must agree for both."""
    if request.param == "hand-built":
        return standard_grammar()
    return compiled_standard()
