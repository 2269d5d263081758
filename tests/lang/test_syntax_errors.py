"""The friendly syntax-error catalogue: each example yields its own code, never lark internals."""

from __future__ import annotations

import pytest

from rgdsl.lang.compile import compile_source
from rgdsl.lang.syntax_errors import SYNTAX_ERRORS

EXAMPLES = [(e.code, ex) for e in SYNTAX_ERRORS for ex in e.examples]


@pytest.mark.parametrize(("code", "example"), EXAMPLES)
def test_catalogue_example_is_reported_with_its_code(code: str, example: str) -> None:
    grammar, diags = compile_source(example, path="ex.rg")
    assert grammar is None
    assert [d.code for d in diags] == [code]


@pytest.mark.parametrize(("code", "example"), EXAMPLES)
def test_messages_never_show_lark_terminal_names(code: str, example: str) -> None:
    _, diags = compile_source(example, path="ex.rg")
    for d in diags:
        text = " ".join([d.message, d.help or "", *d.notes])
        assert "__ANON" not in text
        assert "RBRACE" not in text and "$END" not in text


def test_keyword_used_as_a_name_is_explained() -> None:
    _, diags = compile_source("rg 1\nnode rule\n", path="k.rg")
    assert diags[0].code == "RG108"
    assert "'rule' is a keyword" in diags[0].message


def test_end_of_file_error_points_at_the_end_of_the_file() -> None:
    text = "rg 1\ngrammar g\nlink a {\n  length: 1 m"
    _, diags = compile_source(text, path="t.rg")
    assert diags[0].code == "RG109"
    assert (diags[0].span.line, diags[0].span.column) == (4, 14)


def test_unfinished_statement_is_reported_where_the_next_one_starts() -> None:
    text = "rg 1\nrule a { lhs { x: s }\nrule b: s => t\n"
    _, diags = compile_source(text, path="t.rg")
    assert [(d.code, d.span.line, d.span.column) for d in diags] == [("RG105", 3, 1)]
    assert "cut short by 'rule'" in diags[0].notes[-1]


def test_each_broken_rule_reports_its_own_error() -> None:
    text = "\n".join(
        [
            "rg 1",
            "rule a { lhs { x = s } rhs { } }",
            "rule b { lhs { x: s } rhs { y: } }",
            "rule c: s t",
            "rule d { lhs { x: s } rhs { x } }",
            "link e { length 1 m }",
        ]
    )
    _, diags = compile_source(text, path="t.rg")
    assert [(d.code, d.span.line) for d in diags] == [
        ("RG101", 2),
        ("RG100", 3),
        ("RG113", 4),
        ("RG104", 6),
    ]
