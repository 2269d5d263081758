"""The keywords of ``.rg`` are read from ``rg.lark`` (one source), and they are the language
the documentation describes."""

from __future__ import annotations

import re
from pathlib import Path

from rgdsl.lang.syntax import contextual_keywords, keywords, name_pattern, statement_keywords

DOC = (Path(__file__).resolve().parents[2] / "docs" / "language.md").read_text()


def _documented_reserved() -> set[str]:
    """The words of the "The keywords `...` are reserved" sentence of docs/language.md."""
    found = re.search(r"The keywords `([^`]+)`\s+are reserved", DOC)
    assert found, "docs/language.md no longer lists the reserved keywords"
    return set(found.group(1).split())


def test_the_reserved_keywords_are_the_documented_ones() -> None:
    assert keywords() - contextual_keywords() == _documented_reserved()


def test_link_and_joint_are_keywords_that_may_still_be_names() -> None:
    assert contextual_keywords() == {"link", "joint"}
    assert {"link", "joint"} <= keywords()


def test_a_reserved_keyword_is_not_a_name_but_a_longer_word_is() -> None:
    assert not name_pattern().fullmatch("rule")
    assert name_pattern().fullmatch("rules")
    assert name_pattern().fullmatch("link")


def test_the_statements_start_with_the_keywords_of_the_language_reference() -> None:
    assert statement_keywords() == {
        "rg",
        "grammar",
        "start",
        "max_steps",
        "node",
        "edge",
        "terminal",
        "link",
        "joint",
        "rule",
    }
