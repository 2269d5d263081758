"""Which method counts a grammar's designs (``rgdsl.app.counting``), one rule each."""

from __future__ import annotations

import pytest
from toy_grammars import TWINS

from rgdsl.app.counting import count, naive_check
from rgdsl.diag import ConfigError
from rgdsl.lang import compile_source, load_grammar


@pytest.fixture(scope="module")
def twins():
    grammar, diags = compile_source(TWINS, path="twins.rg")
    assert grammar is not None, diags
    return grammar


def test_the_generating_polynomials_answer_by_default() -> None:
    report = count(load_grammar("standard"), 6, verify_steps=0)
    assert report.dp is not None and report.states is None and report.fallback == ""


def test_first_match_counts_with_the_state_search() -> None:
    report = count(load_grammar("standard"), 5, first_match=True)
    assert report.dp is None and report.states is not None and report.states.mode == "first"


def test_first_match_with_the_polynomials_is_refused() -> None:
    with pytest.raises(ConfigError, match="--first-match needs --method states"):
        count(load_grammar("standard"), 5, method="dp", first_match=True)


def test_a_grammar_outside_their_class_falls_back_and_says_why_first(twins) -> None:
    heard: list[str] = []
    report = count(twins, 3, note=heard.append)
    assert report.dp is None and report.states is not None
    assert heard == [report.fallback] and "interchangeable" in report.fallback
    assert report.count == 3  # {l1, l1}, {l1, l2}, {l2, l2}


def test_enumerating_runs_both_methods_and_they_agree() -> None:
    report = count(load_grammar("standard"), 7, enumerate=True, verify_steps=0)
    assert report.dp is not None and report.states is not None
    assert report.dp.by_steps == report.states.by_steps == {4: 1, 7: 16}


def test_the_naive_walk_finds_the_state_searchs_designs(twins) -> None:
    report = count(twins, 3, method="states", enumerate=True)
    check = naive_check(twins, report)
    assert check.designs == 3 and check.walked > 3
