"""Fixtures: the standard grammar built by hand, and (when the compiler exists) from ``.rg``."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from derive_fixtures import compiled_standard, standard_grammar, toy_grammar

from rgdsl.derive.grammar import Grammar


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
