"""A missing '}' is reported with the brace that was left open, not a list of tokens."""

from __future__ import annotations

from rgdsl.lang.compile import compile_source

HEAD = "rg 1\ngrammar g\nstart robot\nnode robot\nterminal node link\n"


def _only(text: str):
    _, diags = compile_source(text, path="t.rg")
    assert [d.code for d in diags] == ["RG109"]
    return diags[0]


def test_an_unclosed_lhs_block_is_named_with_its_place() -> None:
    diag = _only(HEAD + "rule r {\n  lhs { robot: robot\n  rhs { x: link }\n}\n")
    assert diag.span.line == 8
    assert diag.notes == (
        "the 'lhs {' opened at line 7, column 7 is not closed before this; add '}' where that "
        "block ends",
    )


def test_braces_in_comments_do_not_count() -> None:
    text = HEAD + "rule r {\n  lhs { robot: robot  # } not this one\n  rhs { x: link }\n}\n"
    assert "'lhs {' opened at line 7" in _only(text).notes[0]


def test_an_unclosed_component_names_the_component() -> None:
    diag = _only(HEAD + "link a { length: 1 m\nrule r: robot => link\n")
    assert diag.notes[0].startswith("the 'a {' opened at line 6, column 8 is not closed")
